# The continuum side.  The closures are plain C++ (templates, no deal.II) so
# that their tests build fast; the solvers use deal.II and SUNDIALS.
add_library(granscale_closures STATIC closures.cc wall_laws.cc profile_tools.cc hcs_dispersion.cc lateral_profiles.cc)
target_include_directories(granscale_closures PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granscale_closures PUBLIC granscale_common)

add_library(granscale_continuum STATIC homogeneous.cc steady_1d.cc steady_1d_problem.cc steady_1d_profiles.cc steady_1d_output.cc transient_1d.cc
  navier_stokes.cc navier_stokes_problem.cc navier_stokes_output.cc flow_output.cc periodic_box.cc bed_navier_stokes.cc)
target_link_libraries(granscale_continuum granscale_closures granscale_hdf5)
deal_ii_setup_target(granscale_continuum)
