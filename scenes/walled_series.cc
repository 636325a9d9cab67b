#include "scenes/walled_series.h"

#include "common/hdf5_file.h"
#include "common/statistics.h"
#include "scenes/summary_keys.h"

#include <cmath>
#include <limits>

namespace granscale::scenes
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    std::vector<double> pick(const std::vector<double> &x, const std::vector<std::size_t> &k)
    {
      std::vector<double> out;
      for (auto i : k)
        out.push_back(x[i]);
      return out;
    }

    /// Rates per unit time: window sums divided by window lengths.
    std::vector<double> rate(const std::vector<double> &x, const std::vector<double> &window,
                             const std::vector<std::size_t> &k)
    {
      std::vector<double> out;
      for (auto i : k)
        out.push_back(window[i] > 0 ? x[i] / window[i] : nan);
      return out;
    }

    /// First against second half of the production: both means and whether they agree within 3
    /// combined errors (blocks of 10).
    struct Halves
    {
      double first, second;
      bool agree;
    };
    Halves halves(const std::vector<double> &x, const std::vector<std::size_t> &k)
    {
      std::vector<double> a, b;
      for (std::size_t m = 0; m < k.size(); ++m)
        (m < k.size() / 2 ? a : b).push_back(x[k[m]]);
      const Estimate ea = block_average(a, 10), eb = block_average(b, 10);
      return {ea.mean, eb.mean, std::abs(ea.mean - eb.mean) < 3.0 * std::hypot(ea.error, eb.error)};
    }
  } // namespace

  WalledSeries::WalledSeries(const WalledSceneSettings &s, double cross_section)
    : s_(s)
    , cross_section_(cross_section)
  {}

  void WalledSeries::add(const WalledWindow &w)
  {
    time_.push_back(w.time);
    window_.push_back(w.window);
    temperature_.push_back(w.temperature);
    collisions_.push_back(w.collisions);
    injected_.push_back(w.injected);
    dissipated_.push_back(w.dissipated);
    floor_impulse_.push_back(w.floor_impulse);
    lid_impulse_.push_back(w.lid_impulse);
    floor_energy_.push_back(w.floor_energy);
    lid_energy_.push_back(w.lid_energy);
    if (s_.in_production(w.time - w.window))
      lid_hits_ += w.lid_hits;
    leftmost_fraction_.push_back(w.leftmost_fraction);
    flow_.push_back(w.flow);
    shear_.push_back(w.shear);
  }

  std::vector<std::size_t> WalledSeries::production() const
  {
    std::vector<std::size_t> k;
    for (std::size_t i = 0; i < time_.size(); ++i)
      if (s_.in_production(time_[i] - window_[i]))
        k.push_back(i);
    return k;
  }

  StatisticsFile::Columns WalledSeries::columns()
  {
    return {{"time", "simulated time at the end of the window"},
            {"window", "length of the window"},
            {"temperature", "2 E / (d N) with E the kinetic energy, instantaneous"},
            {"collisions", "binary collisions since t = 0"},
            {"energy_injected", "by the driving walls (net) during the window"},
            {"energy_dissipated", "in collisions and at inelastic walls during the window"},
            {"floor_energy", "energy the floor gave the particles during the window"},
            {"lid_energy", "energy the lid gave the particles during the window"},
            {"floor_impulse", "normal impulse of the floor on the particles during the window"},
            {"lid_impulse", "normal impulse of the lid on the particles during the window"},
            {"flow", "mean velocity along axis 0, instantaneous"},
            {"shear", "tangential impulse of the walls during the window"}};
  }

  std::vector<double> WalledSeries::last_line() const
  {
    return {time_.back(),         window_.back(),     temperature_.back(),   collisions_.back(),
            injected_.back(),     dissipated_.back(), floor_energy_.back(),  lid_energy_.back(),
            floor_impulse_.back(), lid_impulse_.back(), flow_.back(),        shear_.back()};
  }

  void WalledSeries::save(BinaryWriter &put) const
  {
    put(lid_hits_);
    each_series(*this, put);
  }

  void WalledSeries::load(BinaryReader &get)
  {
    get(lid_hits_);
    each_series(*this, get);
  }

  void WalledSeries::summarize(JsonObject &j) const
  {
    const auto k = production();
    auto put = [&](const std::string &key, const Estimate &e) {
      j.set(key, e.mean);
      j.set(key + "_error", e.error);
    };
    j.set("production_samples", static_cast<int>(k.size()));
    put(keys::granular_temperature, block_average(pick(temperature_, k)));
    put("power_injected", block_average(rate(injected_, window_, k)));
    put("power_dissipated", block_average(rate(dissipated_, window_, k)));
    put(keys::floor_power, block_average(rate(floor_energy_, window_, k)));
    put(keys::lid_power, block_average(rate(lid_energy_, window_, k)));
    double injected = 0, dissipated = 0;
    for (auto i : k)
      {
        injected += injected_[i];
        dissipated += dissipated_[i];
      }
    j.set("energy_injected", injected);
    j.set("energy_dissipated", dissipated);
    // momentum balance: the floor and the lid carry the weight
    std::vector<double> support;
    for (auto i : k)
      support.push_back(window_[i] > 0 ? (floor_impulse_[i] + lid_impulse_[i]) / window_[i] : nan);
    put("wall_force", block_average(support));
    j.set("weight", s_.n * s_.gravity);
    j.set("lid_hits", lid_hits_);
    const Estimate floor_force = block_average(rate(floor_impulse_, window_, k));
    j.set(keys::floor_pressure, floor_force.mean / cross_section_);
    j.set("floor_pressure_error", floor_force.error / cross_section_);
    const Estimate lid_force = block_average(rate(lid_impulse_, window_, k));
    j.set(keys::lid_pressure, -lid_force.mean / cross_section_);
    j.set("lid_pressure_error", lid_force.error / cross_section_);
    if (s_.scene == WalledScene::inclined_channel)
      {
        const Estimate u = block_average(pick(flow_, k));
        put(keys::flow_velocity, u);
        put(keys::wall_shear_force, block_average(rate(shear_, window_, k)));
        j.set("gravity_along", s_.gravity_along);
        j.set("driving_force", s_.n * s_.gravity_along);
        j.set("gravity_power", s_.n * s_.gravity_along * u.mean);
        j.set("gravity_power_error", s_.n * s_.gravity_along * u.error);
        // drift of the flow
        const Halves flow = halves(flow_, k);
        j.set("flow_velocity_first_half", flow.first);
        j.set("flow_velocity_second_half", flow.second);
        j.set("flow_steady", flow.agree);
      }
    if (s_.scene == WalledScene::dlk_thermal_wall)
      {
        put("leftmost_energy_fraction", block_average(pick(leftmost_fraction_, k)));
        j.set("leftmost_energy_fraction_equipartition", 1.0 / s_.n);
      }
    // steady-state check: first and second half of the production agree
    const Halves temperature = halves(temperature_, k);
    j.set("steady", temperature.agree);
    j.set("temperature_first_half", temperature.first);
    j.set("temperature_second_half", temperature.second);
  }

  void WalledSeries::write(Hdf5File &h5) const
  {
    h5.write("/timeseries/time", time_);
    h5.write("/timeseries/window", window_);
    h5.write("/timeseries/temperature", temperature_);
    h5.write("/timeseries/collisions", collisions_);
    h5.write("/timeseries/energy_injected", injected_);
    h5.write("/timeseries/energy_dissipated", dissipated_);
    h5.write("/timeseries/floor_impulse", floor_impulse_);
    h5.write("/timeseries/lid_impulse", lid_impulse_);
    h5.write("/timeseries/floor_energy", floor_energy_);
    h5.write("/timeseries/lid_energy", lid_energy_);
    if (s_.scene == WalledScene::dlk_thermal_wall)
      h5.write("/timeseries/leftmost_energy_fraction", leftmost_fraction_);
    if (s_.scene == WalledScene::inclined_channel)
      {
        h5.write("/timeseries/flow_velocity", flow_);
        h5.write("/timeseries/wall_shear", shear_);
      }
  }
} // namespace granscale::scenes
