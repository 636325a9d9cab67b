# The event-driven engine: no deal.II here.
add_library(granscale_particles STATIC
  engine.cc
  dsmc.cc
  engine_state.cc
  initial_state.cc
)
target_include_directories(granscale_particles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granscale_particles PUBLIC granscale_common)
