# The command-line driver: the only place outside continuum/ with deal.II
# (ParameterHandler).
add_executable(granscale main.cc input.cc input_continuum.cc)
target_link_libraries(granscale granscale_particle_scenes granscale_continuum)
deal_ii_setup_target(granscale)
set_target_properties(granscale PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
