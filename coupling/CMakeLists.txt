# Where particle data meet the continuum: the coarse-graining (slab and grid
# fields, streamed from the engine or replayed from an event log), the seed's
# statistics, and the pairing of a particle scene with its continuum problem
# (wall translation, replica arithmetic, comparison at equal resolution, local
# constitutive tests).  Plain C++17, no deal.II.
add_library(granscale_coupling STATIC
  slab_fields.cc grid_fields.cc statistics.cc correlation_integral.cc velocity_statistics.cc seed_statistics.cc
  compare.cc local_terms.cc profile_pairing.cc flow_pairing.cc mode_rates.cc point_fields.cc lateral_modes.cc event_log.cc)
target_include_directories(granscale_coupling PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(granscale_coupling PUBLIC granscale_common granscale_closures PRIVATE Eigen3::Eigen)
