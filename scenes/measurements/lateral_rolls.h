// Convection rolls of a walled scene: the lateral Fourier modes of the walled velocity per slab
// (coupling/lateral_modes.h), their power beyond the particles' own noise, the roll amplitude and
// the time correlation of the whole bed's modes.  summary.json lateral_roll_*; output.h5
// /lateral_modes.
#pragma once

#include "coupling/lateral_modes.h"
#include "scenes/measurements/measurement.h"

namespace granscale::scenes
{
  class LateralRolls : public Measurement
  {
  public:
    /// Modes m = 1..modes of a bed of `width` and `height` in slabs of `slab`; samples
    /// `sample_interval` apart (the lag of the correlation).
    LateralRolls(int dim, int modes, double width, double height, double slab, double sample_interval);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

  private:
    static constexpr int lags = 200; ///< of the modes' time correlation
    coupling::LateralModeSums sums_;
    double sample_interval_;
  };
} // namespace granscale::scenes
