# Benchmarks are not tests: they print figures (see docs/performance.md).
find_package(benchmark REQUIRED)
add_executable(engine_benchmark engine_benchmark.cc)
target_link_libraries(engine_benchmark PRIVATE granscale_particles benchmark::benchmark)
add_executable(engine_profile engine_profile.cc)
target_link_libraries(engine_profile PRIVATE granscale_particles)

# Work-precision tables of the continuum solvers (prints; not a test).
add_executable(continuum_work_precision continuum_work_precision.cc)
target_link_libraries(continuum_work_precision granscale_continuum)
deal_ii_setup_target(continuum_work_precision)

# Cost of the grid coarse-graining per window, one width against ten (prints; not a test).
add_executable(grid_cg_cost grid_cg_cost.cc)
target_link_libraries(grid_cg_cost PRIVATE granscale_particles granscale_coupling)

# The event heap alone (prints; not a test).
add_executable(event_queue_cost event_queue_cost.cc)
target_link_libraries(event_queue_cost PRIVATE granscale_particles)

# Two cell occupancies in one process, alternated (prints; not a test).
add_executable(engine_paired engine_paired.cc)
target_link_libraries(engine_paired PRIVATE granscale_particles)

# Work against precision of the 2D Navier-Stokes solver (prints; not a test; runs under mpirun).
add_executable(navier_stokes_work_precision navier_stokes_work_precision.cc)
target_link_libraries(navier_stokes_work_precision granscale_continuum)
target_include_directories(navier_stokes_work_precision PRIVATE ${PROJECT_SOURCE_DIR})
deal_ii_setup_target(navier_stokes_work_precision)
