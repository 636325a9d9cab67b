// The time series of a walled scene, one row per sample window: the temperature, the energy the
// walls put in and the collisions take out, the walls' impulses (what carries the weight), the
// flow and the walls' shear; and what summary.json says of them over the production (the
// balances, the wall pressures, the steady-state checks).  output.h5 /timeseries; the columns of
// statistics.txt.
#pragma once

#include "common/binary_io.h"
#include "common/json.h"
#include "scenes/statistics_file.h"
#include "scenes/walled_scene.h"

#include <cstdint>
#include <vector>

namespace granscale
{
  class Hdf5File;
}

namespace granscale::scenes
{
  /// One sample window of a walled scene (sums over the window, or values at its end).
  struct WalledWindow
  {
    double time = 0, window = 0, temperature = 0, collisions = 0;
    double injected = 0, dissipated = 0;         ///< energy by the driving walls (net), in collisions and walls
    double floor_energy = 0, lid_energy = 0;     ///< energy each wall gave the particles
    double floor_impulse = 0, lid_impulse = 0;   ///< normal impulse of each wall on the particles
    double leftmost_fraction = 0;                ///< the lowest particle's share of the kinetic energy
    double flow = 0;                             ///< mean velocity along axis 0
    double shear = 0;                            ///< tangential impulse of the walls
    std::uint64_t lid_hits = 0;
  };

  class WalledSeries
  {
  public:
    WalledSeries(const WalledSceneSettings &s, double cross_section);

    void add(const WalledWindow &w);
    std::size_t size() const { return time_.size(); }
    /// The samples of the production (the windows that start after the transient).
    std::vector<std::size_t> production() const;

    /// The columns of statistics.txt and the last sample's line.
    static StatisticsFile::Columns columns();
    std::vector<double> last_line() const;

    void save(BinaryWriter &put) const;
    void load(BinaryReader &get);
    /// The production's temperature, powers, balances, wall pressures and steady-state checks.
    void summarize(JsonObject &j) const;
    /// /timeseries.
    void write(Hdf5File &h5) const;

  private:
    /// Every series, in one order for writing and reading.
    template <class Self, class F>
    static void each_series(Self &self, F &f)
    {
      for (auto *v : {&self.time_, &self.window_, &self.temperature_, &self.collisions_, &self.injected_,
                      &self.dissipated_, &self.floor_energy_, &self.lid_energy_, &self.floor_impulse_,
                      &self.lid_impulse_, &self.leftmost_fraction_, &self.flow_, &self.shear_})
        f(*v);
    }

    WalledSceneSettings s_;
    double cross_section_;
    std::uint64_t lid_hits_ = 0; ///< over the production
    std::vector<double> time_, window_, temperature_, collisions_, injected_, dissipated_, floor_energy_,
      lid_energy_, floor_impulse_, lid_impulse_, leftmost_fraction_, flow_, shear_;
  };
} // namespace granscale::scenes
