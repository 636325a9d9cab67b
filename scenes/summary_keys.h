// The keys of a scene's summary.json that other parts read back (the studies combine replicas and
// sweep points by them): each written and read through these names only, so that a renamed key
// cannot go unnoticed; a reader that misses one is an error (app/study_common.h Summary::number).
// Every key, with its meaning: docs/outputs.md.
#pragma once

namespace granscale::scenes::keys
{
  // every scene
  inline constexpr const char *scene = "scene";
  inline constexpr const char *dimension = "dimension";
  inline constexpr const char *restitution = "restitution";
  inline constexpr const char *collisions = "collisions";
  inline constexpr const char *simulated_time = "simulated_time";
  inline constexpr const char *wall_seconds = "wall_seconds";
  inline constexpr const char *granular_temperature = "granular_temperature";
  inline constexpr const char *dynamics = "dynamics"; ///< event_driven or dsmc (particle scenes)
  /// dsmc only: collisions of a pair whose previous collisions were with each other, over all
  inline constexpr const char *dsmc_repeated_collision_fraction = "dsmc_repeated_collision_fraction";
  // the homogeneous scenes
  inline constexpr const char *packing_fraction = "packing_fraction";
  inline constexpr const char *particles = "N";
  inline constexpr const char *box_length = "box_length";
  inline constexpr const char *initial_temperature = "initial_temperature";
  inline constexpr const char *bath_temperature = "bath_temperature";
  inline constexpr const char *damping_time = "damping_time";
  inline constexpr const char *kick_interval = "kick_interval";
  // the walled scenes: the walls' power into the gas, normal stress and traction per unit area
  inline constexpr const char *floor_power = "floor_power";
  inline constexpr const char *lid_power = "lid_power";
  inline constexpr const char *floor_pressure = "floor_pressure";
  inline constexpr const char *lid_pressure = "lid_pressure";
  inline constexpr const char *wall_shear_force = "wall_shear_force";
  inline constexpr const char *flow_velocity = "flow_velocity";
  inline constexpr const char *slab_sonine_a2 = "slab_sonine_a2";
  /// the walled scenes' temperature profile: its minimum and T ~ n^(-beta) above it (an object)
  inline constexpr const char *profile_temperature_minimum = "profile_temperature_minimum";
  // the walled scenes with Statistics/Lateral modes: the largest roll amplitude, its mode and height
  inline constexpr const char *lateral_roll_amplitude = "lateral_roll_amplitude";
  inline constexpr const char *lateral_roll_mode = "lateral_roll_mode";
  inline constexpr const char *lateral_roll_height = "lateral_roll_height";
  /// the time at which the roll mode's time correlation over the whole bed falls below 1/e
  inline constexpr const char *lateral_roll_correlation_time = "lateral_roll_correlation_time";
  // the walled scenes with Statistics/Intermittency cell (scenes/measurements/intermittency.h)
  inline constexpr const char *intermittency_cell = "intermittency_cell";
  inline constexpr const char *intermittency_density_velocity_correlation = "intermittency_density_velocity_correlation";
  inline constexpr const char *intermittency_cell_velocity = "intermittency_cell_velocity";
  inline constexpr const char *intermittency_centre_of_mass_rms = "intermittency_centre_of_mass_rms";
  inline constexpr const char *intermittency_centre_of_mass_skewness = "intermittency_centre_of_mass_skewness";
  inline constexpr const char *intermittency_increment_skewness = "intermittency_increment_skewness";
  inline constexpr const char *intermittency_increment_flatness = "intermittency_increment_flatness";
  inline constexpr const char *intermittency_increment_lags = "intermittency_increment_lags";
  inline constexpr const char *intermittency_increment_skewness_lags = "intermittency_increment_skewness_lags";
  inline constexpr const char *intermittency_increment_flatness_lags = "intermittency_increment_flatness_lags";
  inline constexpr const char *intermittency_columns = "intermittency_columns";
  inline constexpr const char *intermittency_column_increment_skewness_lags = "intermittency_column_increment_skewness_lags";
  inline constexpr const char *intermittency_column_increment_flatness_lags = "intermittency_column_increment_flatness_lags";
  inline constexpr const char *intermittency_energy_relative_rms = "intermittency_energy_relative_rms";
  inline constexpr const char *intermittency_energy_skewness = "intermittency_energy_skewness";
  inline constexpr const char *intermittency_energy_increment_skewness_lags = "intermittency_energy_increment_skewness_lags";
  inline constexpr const char *intermittency_energy_increment_flatness_lags = "intermittency_energy_increment_flatness_lags";
  inline constexpr const char *intermittency_energy_bursts = "intermittency_energy_bursts";
  inline constexpr const char *intermittency_energy_participation = "intermittency_energy_participation";
  inline constexpr const char *intermittency_energy_burst_participation = "intermittency_energy_burst_participation";
} // namespace granscale::scenes::keys
