// The particles' density, momentum and energy modes at the box's lowest wavevectors
// k_a = 2 pi e_a / L_a: per axis a, Re and Im of sum exp(-i k.x) and of sum v_b exp(-i k.x) for each
// b, then per axis Re and Im of sum |v|^2 exp(-i k.x): one row of 2 (2 + d) d values per sample.
// The linear modes of the cooling state (docs/models.md) are read from these by a study.
// output.h5 /timeseries/fourier_modes.
#pragma once

#include "scenes/measurements/measurement.h"

#include <vector>

namespace granscale::scenes
{
  class FourierModes : public Measurement
  {
  public:
    explicit FourierModes(int dim);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &) const override {}
    void write(Hdf5File &h5) const override;

  private:
    int dim_, row_;
    std::vector<double> modes_; ///< one row per sample
  };
} // namespace granscale::scenes
