# The scenes: each drives the engine (particles/) through one scene of the
# founding paper and samples it with the coarse-graining and statistics of
# coupling/; set-up, sampling, checkpoints and output (HDF5, JSON).  No deal.II.
add_library(granscale_scenes STATIC
  double_well.cc
  field_output.cc
  homogeneous_scene.cc
  homogeneous_series.cc
  measurements/fourier_modes.cc
  measurements/intermittency.cc
  measurements/lateral_rolls.cc
  measurements/seed_statistics.cc
  measurements/slab_correlations.cc
  measurements/slab_profiles.cc
  measurements/velocity_slabs.cc
  walled_scene.cc
  walled_series.cc
)
target_link_libraries(granscale_scenes PUBLIC granscale_particles granscale_coupling granscale_closures granscale_hdf5)
