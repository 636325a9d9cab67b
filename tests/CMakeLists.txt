find_package(GTest REQUIRED)
include(GoogleTest)

# The shared pieces and the name tables of every library (no deal.II).
add_executable(test_common common/test_name_table.cc common/test_files.cc common/test_units.cc
                           common/test_statistics_common.cc common/test_bath_tail.cc)
target_link_libraries(test_common PRIVATE granscale_scenes granscale_closures GTest::gtest_main)
gtest_discover_tests(test_common DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Particle-engine tests: no deal.II, build in seconds.
add_executable(test_particles
  particles/test_event_queue.cc
  particles/test_conservation.cc
  particles/test_initial_state.cc
  particles/test_walls.cc
  particles/test_rods.cc
  particles/test_bath.cc
  particles/test_dsmc.cc
)
target_link_libraries(test_particles PRIVATE granscale_particles GTest::gtest_main)
gtest_discover_tests(test_particles DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# The scenes (engine, coarse-graining and output together): no deal.II.
add_executable(test_scenes
  scenes/test_homogeneous.cc
  scenes/test_walled_scenes.cc
  scenes/test_double_well.cc
  scenes/test_measurements.cc
)
target_link_libraries(test_scenes PRIVATE granscale_scenes GTest::gtest_main)
gtest_discover_tests(test_scenes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Command-line tests: run the granscale executable on good and bad input.
add_executable(test_cli app/test_cli.cc)
target_link_libraries(test_cli PRIVATE GTest::gtest_main)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli PRIVATE GRANSCALE_BINARY="$<TARGET_FILE:granscale>"
  GRANSCALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRANSCALE_PYTHON="${GRANSCALE_PYTHON}")
add_dependencies(test_cli granscale)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Continuum closures and wall laws: templates without deal.II, build in seconds.
add_executable(test_closures continuum/test_closures.cc)
target_link_libraries(test_closures PRIVATE granscale_closures GTest::gtest_main)
target_include_directories(test_closures PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_closures DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Continuum solvers (deal.II, SUNDIALS): convergence, budgets, homogeneous problem.
add_executable(test_continuum_solvers continuum/test_continuum_solvers.cc)
target_link_libraries(test_continuum_solvers granscale_continuum GTest::gtest_main)
deal_ii_setup_target(test_continuum_solvers)
gtest_discover_tests(test_continuum_solvers DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)
add_executable(test_transient continuum/test_transient.cc)
target_link_libraries(test_transient granscale_continuum GTest::gtest_main)
deal_ii_setup_target(test_transient)
gtest_discover_tests(test_transient DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Coarse-graining and the studies' arithmetic (no deal.II).
add_executable(test_coupling coupling/test_slab_fields.cc coupling/test_statistics.cc coupling/test_compare.cc
  coupling/test_profile_pairing.cc coupling/test_mode_rates.cc coupling/test_point_fields.cc coupling/test_flow_pairing.cc
  coupling/test_lateral_modes.cc)
target_link_libraries(test_coupling PRIVATE granscale_coupling granscale_particles GTest::gtest_main)
gtest_discover_tests(test_coupling DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)
add_executable(test_coupling_engine coupling/test_slab_observer.cc)
target_link_libraries(test_coupling_engine PRIVATE granscale_coupling granscale_particles GTest::gtest_main)
gtest_discover_tests(test_coupling_engine DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# The continuum's wall laws against the engine's wall rules (no deal.II).
add_executable(test_wall_laws coupling/test_wall_laws.cc)
target_link_libraries(test_wall_laws PRIVATE granscale_closures granscale_particles GTest::gtest_main)
target_include_directories(test_wall_laws PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_wall_laws DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# Paired studies end to end (the granscale executable, MPI, the report script); the reports are
# rendered in headless Chromium (scripts/test.sh installs it) and screenshotted into the build.
find_program(GRANSCALE_CHROMIUM NAMES chromium chromium-browser)
add_executable(test_study app/test_study.cc)
target_link_libraries(test_study PRIVATE granscale_hdf5 GTest::gtest_main)
target_include_directories(test_study PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_study PRIVATE GRANSCALE_BINARY="$<TARGET_FILE:granscale>"
  GRANSCALE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRANSCALE_VERSION="${PROJECT_VERSION}" GRANSCALE_PYTHON="${GRANSCALE_PYTHON}"
  GRANSCALE_CHROMIUM="${GRANSCALE_CHROMIUM}" GRANSCALE_SCREENSHOTS="${CMAKE_BINARY_DIR}/report_screenshots")
add_dependencies(test_study granscale)
gtest_discover_tests(test_study DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

# 2D/3D Navier-Stokes on p4est and PETSc (the test's own main starts MPI and PETSc).
add_executable(test_navier_stokes continuum/test_navier_stokes.cc)
target_link_libraries(test_navier_stokes granscale_continuum GTest::gtest)
deal_ii_setup_target(test_navier_stokes)
gtest_discover_tests(test_navier_stokes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)
add_executable(test_navier_stokes_walls continuum/test_navier_stokes_walls.cc)
target_link_libraries(test_navier_stokes_walls granscale_continuum granscale_coupling GTest::gtest)
deal_ii_setup_target(test_navier_stokes_walls)
gtest_discover_tests(test_navier_stokes_walls DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)

add_executable(test_flow_terms continuum/test_flow_terms.cc)
target_link_libraries(test_flow_terms PRIVATE granscale_closures GTest::gtest_main)
target_include_directories(test_flow_terms PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_flow_terms DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 ENVIRONMENT GRANSCALE_STRICT_UNITS=1)
