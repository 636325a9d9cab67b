#include "common/units.h"

#include <string>
#include <utility>

namespace granscale
{
  namespace
  {
    using Entry = std::pair<std::string_view, const char *>;

    // by the whole path (checked first)
    constexpr Entry by_path[] = {
      {"/timeseries/dissipation", "epsilon/tau (periodic box: over the box) or epsilon sigma^(1-d)/tau (bed: per unit width)"},
      {"/timeseries/energy", "epsilon (over the box)"},
      {"/timeseries/energy_rate", "epsilon/tau (over the box)"},
      {"/timeseries/bath_power", "epsilon/tau (over the box)"},
      {"/timeseries/mass", "m (over the box)"},
      {"/timeseries/mode_amplitude", "1 (relative to the mean)"},
      {"/timeseries/scaled_time", "tau epsilon^(1/2) (int sqrt(<T>) dt)"},
      {"/timeseries/fourier_modes", "by column: sum exp(-ik.x) 1, sum v exp(-ik.x) sigma/tau, sum |v|^2 exp(-ik.x) sigma^2/tau^2"},
      {"/transient/mass", "m sigma^(1-d) (per unit cross section)"},
      {"/pairing/particle_grid", "by component: density sigma^-d, velocity sigma/tau, temperature epsilon"},
      {"/events/flights", "by column, docs/outputs.md (events.h5): times tau, positions sigma, velocities sigma/tau"},
      {"/events/collisions", "by column, docs/outputs.md (events.h5): times tau, positions sigma, impulses m sigma/tau"},
      {"/events/wall_hits", "by column, docs/outputs.md (events.h5): times tau, positions sigma, impulses m sigma/tau"},
      {"/events/windows", "by column, docs/outputs.md (events.h5): times tau, row indices 1"},
      {"/particles/dissipation", "epsilon sigma^-d/tau"},
      {"/intermittency/cell_velocity", "sigma/tau"},
      {"/intermittency/density_velocity_correlation", "1"},
      {"/intermittency/occupancy", "1 (particles per occupied cell)"},
      {"/intermittency/occupied_fraction", "1"},
      {"/intermittency/centre_of_mass", "sigma"},
    };

    // by the last component of the path
    constexpr Entry by_name[] = {
      {"position", "sigma"},
      {"positions", "sigma"},
      {"y", "sigma"},
      {"slab_y", "sigma"},
      {"profile_y", "sigma"},
      {"centres", "sigma"},
      {"box", "sigma"},
      {"box_length", "sigma"},
      {"extent", "sigma"},
      {"lower", "sigma"},
      {"widths", "sigma"},
      {"diameters", "sigma"},
      {"radii", "sigma"},
      {"correlation_radii", "sigma"},
      {"k_squared", "sigma^-2"},
      {"time", "tau"},
      {"window", "tau"},
      {"single", "tau"},
      {"double", "tau"},
      {"collision_frequency", "1/tau"},
      {"measured_rate", "1/tau"},
      {"predicted_rate", "1/tau"},
      {"heat_measured_rate", "1/tau"},
      {"heat_predicted_rate", "1/tau"},
      {"profile_change_rate", "1/tau"},
      {"continuum_seconds", "s (wall clock)"},
      {"particle_seconds", "s (wall clock)"},
      {"replica_wall_seconds", "s (wall clock)"},
      {"density", "sigma^-d"},
      {"number_density", "sigma^-d"},
      {"density_mass", "sigma^-d"},
      {"particle_density", "sigma^-d"},
      {"continuum_1d_density", "sigma^-d"},
      {"continuum_2d_density", "sigma^-d"},
      {"profile_density_continuum", "sigma^-d"},
      {"profile_density_particles", "sigma^-d"},
      {"temperature", "epsilon"},
      {"temperature_mass", "epsilon"},
      {"temperature_bottom", "epsilon"},
      {"mean_temperature", "epsilon"},
      {"particle_temperature", "epsilon"},
      {"continuum_1d_temperature", "epsilon"},
      {"continuum_2d_temperature", "epsilon"},
      {"profile_temperature_continuum", "epsilon"},
      {"profile_temperature_particles", "epsilon"},
      {"temperature_by_mass", "epsilon"},
      {"temperature_by_mass_rows", "epsilon"},
      {"energy_injected", "epsilon"},
      {"energy_dissipated", "epsilon"},
      {"floor_energy", "epsilon"},
      {"lid_energy", "epsilon"},
      {"kinetic_energy", "epsilon"},
      {"energy_per_width", "epsilon sigma^(1-d)"},
      {"mass_per_width", "m sigma^(1-d)"},
      {"floor_power", "epsilon sigma^(1-d)/tau"},
      {"lid_power", "epsilon sigma^(1-d)/tau"},
      {"gravity_power", "epsilon sigma^(1-d)/tau"},
      {"velocity", "sigma/tau"},
      {"velocities", "sigma/tau"},
      {"flow_velocity", "sigma/tau"},
      {"vertical_velocity", "sigma/tau"},
      {"rms_vertical_velocity", "sigma/tau"},
      {"speed", "sigma/tau"},
      {"series", "sigma/tau"},
      {"excess_power", "sigma^2/tau^2"},
      {"pressure", "epsilon sigma^-d"},
      {"pressure_kinetic", "epsilon sigma^-d"},
      {"pressure_collisional", "epsilon sigma^-d"},
      {"pressure_volume", "epsilon sigma^-d"},
      {"pressure_mass", "epsilon sigma^-d"},
      {"pressure_kinetic_mass", "epsilon sigma^-d"},
      {"pressure_collisional_mass", "epsilon sigma^-d"},
      {"pressure_yy", "epsilon sigma^-d"},
      {"shear_stress", "epsilon sigma^-d"},
      {"kinetic_stress", "epsilon sigma^-d"},
      {"collisional_stress", "epsilon sigma^-d"},
      {"pressure_tensor", "epsilon sigma^-d"},
      {"local_pressure_tensor", "epsilon sigma^-d"},
      {"traction", "epsilon sigma^-d"},
      {"floor_impulse", "m sigma/tau"},
      {"lid_impulse", "m sigma/tau"},
      {"wall_shear", "m sigma/tau"},
      {"heat_flux", "epsilon sigma^(1-d)/tau"},
      {"fourier_flux", "epsilon sigma^(1-d)/tau"},
      {"fourier_mu_part", "epsilon sigma^(1-d)/tau"},
      {"dissipation", "epsilon sigma^-d/tau"},
      {"cooling_term", "epsilon sigma^-d/tau"},
      {"viscosity", "epsilon sigma^-d tau"},
      {"conductivity", "sigma^(2-d)/tau"},
      {"heat_flux_coefficient", "epsilon sigma^2/tau"},
      {"collisions", "1"},
      {"collisions_per_particle", "1"},
      {"cells", "1"},
      {"ids", "1"},
      {"periodic", "1"},
      {"samples", "1"},
      {"samples_per_window", "1"},
      {"record_index", "1"},
      {"compared", "1"},
      {"solid_fraction", "1"},
      {"sonine_a2", "1"},
      {"flatness", "1"},
      {"flatness_x", "1"},
      {"pressure_flatness", "1"},
      {"pressure_mass_flatness", "1"},
      {"local_pressure_flatness", "1"},
      {"knudsen", "1"},
      {"particle_knudsen", "1"},
      {"collisional_share", "1"},
      {"failing_fraction_hydrodynamic", "1"},
      {"failing_fraction_transitional", "1"},
      {"failing_fraction_kinetic", "1"},
      {"rms_density", "1"},
      {"rms_temperature", "1"},
      {"rms_velocity", "1"},
      {"rms_density_hydrodynamic", "1"},
      {"rms_density_transitional", "1"},
      {"rms_density_kinetic", "1"},
      {"rms_temperature_hydrodynamic", "1"},
      {"rms_temperature_transitional", "1"},
      {"rms_temperature_kinetic", "1"},
      {"rms_velocity_hydrodynamic", "1"},
      {"rms_velocity_transitional", "1"},
      {"rms_velocity_kinetic", "1"},
      {"mean_temperature_ratio", "1"},
      {"density_ratio_final", "1"},
      {"temperature_ratio_final", "1"},
      {"temperature_ratio_first", "1"},
      {"temperature_by_mass_relative", "1"},
      {"temperature_by_mass_cells", "1"},
      {"cluster_mass_histogram", "1"},
      {"cluster_mass_poisson", "1"},
      {"cluster_mass_rows", "1"},
      {"correlation_integral", "1"},
      {"C", "1"},
      {"d2", "1"},
      {"tail_exponent", "1"},
      {"histograms", "1"},
      {"pooled", "1"},
      {"histograms_vertical", "1"},
      {"pooled_vertical", "1"},
      {"tail_exponent_vertical", "1"},
      {"velocity_component_histogram", "1"},
      {"velocity_component_histogram_local", "1"},
      {"velocity_component_histogram_local_null", "1"},
      {"amplitude", "1"},
      {"correlation", "1"},
      {"particles", "1"},
      {"roll_amplitude", "1"},
      {"roll_amplitude_continuum", "1"},
      {"roll_amplitude_particles", "1"},
      {"roll_mode", "1"},
      {"continuum_rolls", "1"},
      {"particle_rolls", "1"},
      {"particle_correlation", "1"},
      {"flow_kinetic_ratio", "1"},
      {"leftmost_energy_fraction", "1"},
      {"continuum_cells", "1"},
      {"continuum_tolerance", "1"},
      {"cooling", "1"},
      {"equation_of_state", "1"},
      {"fourier", "1"},
      {"newton", "1"},
      {"z", "1"},
      {"continuum_error", "1 (relative)"},
      {"particle_error", "1 (relative)"},
    };

    const char *find(std::string_view key, const Entry *begin, const Entry *end)
    {
      for (const Entry *e = begin; e != end; ++e)
        if (e->first == key)
          return e->second;
      return nullptr;
    }
  } // namespace

  const char *dataset_units(std::string_view path)
  {
    if (const char *u = find(path, std::begin(by_path), std::end(by_path)))
      return u;
    if (path.find("/z/") != std::string_view::npos)
      return "1"; // z-scores
    std::string_view name = path.substr(path.rfind('/') + 1);
    if (const char *u = find(name, std::begin(by_name), std::end(by_name)))
      return u;
    for (std::string_view suffix : {"_error", "_mean", "_1d"})
      if (name.size() > suffix.size() && name.substr(name.size() - suffix.size()) == suffix)
        name.remove_suffix(suffix.size());
    for (std::string_view prefix : {"min_", "max_", "last_"})
      if (name.size() > prefix.size() && name.substr(0, prefix.size()) == prefix)
        name.remove_prefix(prefix.size());
    return find(name, std::begin(by_name), std::end(by_name));
  }
} // namespace granscale
