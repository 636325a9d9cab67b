find_package(GTest REQUIRED)
include(GoogleTest)

# Particle-engine tests: no deal.II, build in seconds.
add_executable(test_particles
  particles/test_event_queue.cc
  particles/test_conservation.cc
  particles/test_homogeneous.cc
)
target_link_libraries(test_particles PRIVATE granscale_particle_scenes GTest::gtest_main)
gtest_discover_tests(test_particles DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
