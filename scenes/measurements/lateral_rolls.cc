#include "scenes/measurements/lateral_rolls.h"

#include "common/hdf5_file.h"
#include "scenes/summary_keys.h"

#include <cmath>

namespace granscale::scenes
{
  LateralRolls::LateralRolls(int dim, int modes, double width, double height, double slab, double sample_interval)
    : sums_(dim, modes, width, height, slab)
    , sample_interval_(sample_interval)
  {}

  void LateralRolls::add(const ParticleSample &sample) { sums_.add(sample.points.x, sample.velocities); }

  void LateralRolls::save(BinaryWriter &put) const
  {
    put(sums_.power);
    put(sums_.self);
    put(sums_.count);
    put(sums_.samples);
    put(sums_.series);
  }

  void LateralRolls::load(BinaryReader &get)
  {
    get(sums_.power);
    get(sums_.self);
    get(sums_.count);
    get(sums_.samples);
    get(sums_.series);
  }

  void LateralRolls::summarize(JsonObject &j) const
  {
    const coupling::LateralModeProfile p = coupling::lateral_mode_profile(sums_);
    j.set(keys::lateral_roll_amplitude, p.roll_amplitude);
    j.set(keys::lateral_roll_mode, p.roll_mode);
    j.set(keys::lateral_roll_height, p.roll_height);
    const std::vector<double> c = coupling::lateral_mode_correlation(sums_, lags);
    j.set(keys::lateral_roll_correlation_time,
          p.roll_mode > 0 ? sample_interval_ * coupling::correlation_time(c, sums_.modes, p.roll_mode - 1)
                          : std::nan(""));
  }

  void LateralRolls::write(Hdf5File &h5) const
  {
    const std::size_t modes = std::size_t(sums_.modes);
    const coupling::LateralModeProfile p = coupling::lateral_mode_profile(sums_);
    h5.write("/lateral_modes/y", p.y);
    h5.write("/lateral_modes/excess_power", p.excess, p.y.size(), modes);
    h5.write("/lateral_modes/amplitude", p.amplitude, p.y.size(), modes);
    h5.write("/lateral_modes/particles", p.particles);
    h5.write("/lateral_modes/temperature", p.temperature);
    h5.write("/lateral_modes/samples", std::vector<double>{sums_.samples});
    if (sums_.samples > 0)
      h5.write("/lateral_modes/series", sums_.series, std::size_t(sums_.samples), 2 * modes);
    const std::vector<double> c = coupling::lateral_mode_correlation(sums_, lags);
    h5.write("/lateral_modes/correlation", c, c.size() / modes, modes);
    h5.attribute("/lateral_modes/correlation", "lag", sample_interval_);
    h5.attribute("/lateral_modes", "description",
                 "per slab (rows) and lateral mode m = 1.. (columns) of the walled velocity: the excess power "
                 "<|sum v exp(-i k x)|^2> - <sum v^2> and the roll amplitude sqrt(2 max(excess, 0)) / (<N> "
                 "sqrt(T)), T = <sum v^2> / <N> (docs/outputs.md)");
  }
} // namespace granscale::scenes
