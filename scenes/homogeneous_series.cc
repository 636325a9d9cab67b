#include "scenes/homogeneous_series.h"

#include "common/hdf5_file.h"
#include "common/kinetic_theory.h"
#include "common/statistics.h"
#include "coupling/statistics.h"
#include "scenes/summary_keys.h"

#include <cmath>
#include <limits>

namespace granscale::scenes
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  }

  const StatisticsFile::Columns &HomogeneousSeries::columns()
  {
    static const StatisticsFile::Columns columns = {
      {"time", "simulated time at the end of the window"},
      {"window", "length of the window"},
      {"temperature", "granular temperature, instantaneous at the end of the window"},
      {"temperature_mean", "time average over the window, from the kinetic integral"},
      {"pressure", "window average, kinetic + collisional"},
      {"pressure_kinetic", "window average"},
      {"pressure_collisional", "window average"},
      {"collisions", "binary collisions since t = 0"},
      {"collision_frequency", "per particle, window average: 2 C_w / (N window)"},
      {"sonine_a2", "instantaneous"},
      {"flatness", "<v_x^4> / <v_x^2>^2, instantaneous, averaged over the axes"},
      {"energy_injected", "by the bath during the window"},
      {"energy_dissipated", "by collisions during the window"},
      {"kinetic_energy", "instantaneous"},
      {"collisions_per_particle", "2 C / N since t = 0"}};
    return columns;
  }

  HomogeneousSeries::HomogeneousSeries(const HomogeneousSceneSettings &s, int dim)
    : s_(s)
    , dim_(dim)
    , columns_(column_count)
  {}

  void HomogeneousSeries::add(const Row &row, const std::vector<double> &pressure_tensor)
  {
    for (int c = 0; c < column_count; ++c)
      columns_[c].push_back(row[c]);
    pressure_tensor_.insert(pressure_tensor_.end(), pressure_tensor.begin(), pressure_tensor.end());
  }

  std::vector<std::size_t> HomogeneousSeries::production() const
  {
    std::vector<std::size_t> k;
    const auto &t = col(Column::time), &window = col(Column::window);
    for (std::size_t i = 0; i < t.size(); ++i)
      if (s_.in_production(t[i] - window[i]))
        k.push_back(i);
    return k;
  }

  std::vector<double> HomogeneousSeries::last_line() const
  {
    std::vector<double> line;
    for (const auto &column : columns_)
      line.push_back(column.back());
    return line;
  }

  std::vector<double> HomogeneousSeries::pick(Column c, const std::vector<std::size_t> &k) const
  {
    std::vector<double> out;
    for (auto i : k)
      out.push_back(col(c)[i]);
    return out;
  }

  void HomogeneousSeries::summarize(JsonObject &j, const Theory &theory) const
  {
    const auto k = production();
    const bool driven = s_.scene == HomogeneousScene::driven;
    const double number_density = theory.number_density;
    // Weighted window averages of rates are plain means here, because all
    // production windows have the same length except possibly the last.
    auto put = [&](const std::string &key, const Estimate &e) {
      j.set(key, e.mean);
      j.set(key + "_error", e.error);
    };
    const Estimate T = block_average(pick(Column::temperature_mean, k));
    const Estimate p = block_average(pick(Column::pressure, k));
    const Estimate pk = block_average(pick(Column::pressure_kinetic, k));
    const Estimate pc = block_average(pick(Column::pressure_collisional, k));
    const Estimate w = block_average(pick(Column::collision_frequency, k));
    const Estimate a2 = block_average(pick(Column::sonine_a2, k));
    const Estimate fl = block_average(pick(Column::flatness, k));
    // Z = p / (n T) per window, so that fluctuations of T cancel
    std::vector<double> z;
    for (auto i : k)
      z.push_back(col(Column::pressure)[i] / (number_density * col(Column::temperature_mean)[i]));
    const Estimate Z = block_average(z);
    double injected = 0, dissipated = 0, production_time = 0;
    for (auto i : k)
      {
        injected += col(Column::energy_injected)[i];
        dissipated += col(Column::energy_dissipated)[i];
        production_time += col(Column::window)[i];
      }
    // free cooling is stationary only in the elastic limit
    const bool stationary = driven || s_.restitution == 1.0;
    j.set("stationary", stationary);
    if (stationary)
      {
        put(keys::granular_temperature, T);
        put("pressure", p);
        put("pressure_kinetic", pk);
        put("pressure_collisional", pc);
        put("collision_frequency", w);
      }
    else
      {
        // inelastic free cooling: headline values are those of the last window
        const std::size_t last = size() - 1;
        j.set(keys::granular_temperature, col(Column::temperature_mean)[last]);
        j.set("granular_temperature_error", nan);
        j.set("pressure", col(Column::pressure)[last]);
        j.set("pressure_error", nan);
        j.set("pressure_kinetic", col(Column::pressure_kinetic)[last]);
        j.set("pressure_collisional", col(Column::pressure_collisional)[last]);
        j.set("collision_frequency", col(Column::collision_frequency)[last]);
        j.set("collision_frequency_error", nan);
      }
    put("compressibility_factor", Z);
    put("sonine_a2", a2);
    put("flatness", fl);
    j.set("energy_injected", injected);
    j.set("energy_dissipated", dissipated);
    j.set("energy_injection_rate", production_time > 0 ? injected / (s_.n * production_time) : nan);
    j.set("energy_dissipation_rate", production_time > 0 ? dissipated / (s_.n * production_time) : nan);

    // kinetic-theory references at the measured state
    const double nu = s_.packing_fraction;
    j.set("contact_value_theory", kinetic_theory::contact_value(dim_, nu));
    j.set("compressibility_factor_enskog", kinetic_theory::compressibility_factor(dim_, nu, s_.restitution));
    if (std::isfinite(T.mean))
      j.set("collision_frequency_enskog",
            kinetic_theory::collision_frequency(dim_, number_density, nu, T.mean, s_.diameter));
    if (driven)
      {
        const double dt = theory.kick_interval;
        j.set(keys::bath_temperature, s_.bath_temperature);
        j.set(keys::damping_time, s_.damping_time);
        j.set(keys::kick_interval, dt);
        j.set("temperature_ratio", T.mean / s_.bath_temperature);
        j.set("temperature_ratio_error", T.error / s_.bath_temperature);
        j.set("temperature_ratio_theory",
              kinetic_theory::kramers_steady_temperature(dim_, number_density, nu, s_.restitution,
                                                         s_.bath_temperature, s_.damping_time, dt) /
                s_.bath_temperature);
        if (std::isfinite(a2.mean))
          j.set("temperature_ratio_theory_sonine",
                kinetic_theory::kramers_steady_temperature(dim_, number_density, nu, s_.restitution,
                                                           s_.bath_temperature, s_.damping_time, dt, a2.mean) /
                  s_.bath_temperature);
        j.set("sonine_a2_theory_white_noise", kinetic_theory::sonine_a2_white_noise(dim_, s_.restitution));
      }
    else
      {
        // Haff's law: slope of ln T against collisions per particle
        std::vector<double> tau, lnT;
        for (auto i : k)
          {
            tau.push_back(col(Column::collisions_per_particle)[i]);
            lnT.push_back(std::log(col(Column::temperature)[i]));
          }
        const Estimate slope = fit_slope(tau, lnT);
        put("haff_slope", slope);
        j.set("critical_box_size_shear", theory.critical_shear);
        j.set("critical_box_size_longitudinal", theory.critical_longitudinal);
        j.set("box_exceeds_critical_size", theory.box_length > theory.critical_shear);
        const double a2_theory = kinetic_theory::sonine_a2_cooling(dim_, s_.restitution);
        j.set("sonine_a2_theory_cooling", a2_theory);
        j.set("haff_slope_theory", kinetic_theory::haff_slope_per_collision(dim_, s_.restitution, a2_theory));
      }
  }

  void HomogeneousSeries::save(BinaryWriter &put) const
  {
    for (const auto &c : columns_)
      put(c);
    put(pressure_tensor_);
  }

  void HomogeneousSeries::load(BinaryReader &get)
  {
    for (auto &c : columns_)
      get(c);
    get(pressure_tensor_);
  }

  void HomogeneousSeries::write(Hdf5File &h5) const
  {
    const auto &names = columns();
    for (std::size_t c = 0; c < names.size(); ++c)
      h5.write("/timeseries/" + names[c].first, columns_[c]);
    const std::size_t tensor = std::size_t(dim_) * dim_;
    h5.write("/timeseries/pressure_tensor", pressure_tensor_, pressure_tensor_.size() / tensor, tensor);
    const auto k = production();
    const std::vector<int> levels = intermittency_levels(k.size());
    if (levels.empty())
      return;
    h5.write("/intermittency/samples_per_window", std::vector<double>(levels.begin(), levels.end()));
    h5.write("/intermittency/pressure_flatness", coupling::flatness_against_window(pick(Column::pressure, k), levels));
    h5.attribute("/intermittency", "description",
                 "flatness <(p - <p>)^4>/<(p - <p>)^2>^2 of the pressure averaged over windows of m samples "
                 "(3 for Gaussian fluctuations); pressure_mass_flatness: rows are the coarse-graining widths");
  }

  std::vector<int> intermittency_levels(std::size_t production_samples)
  {
    std::vector<int> levels;
    for (int m = 1; m * 8 <= int(production_samples); m *= 2)
      levels.push_back(m);
    return levels;
  }
} // namespace granscale::scenes
