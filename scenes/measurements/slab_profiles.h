// The profiles across the walls of a walled scene: per bin of the walled axis the number density,
// the mean velocity, the temperature and the kinetic stress, as means over 20 blocks of samples
// with their block errors (output.h5 /profiles), and the non-Gaussianity per bin and pooled
// (coupling/slab_moments.h: /profiles/sonine_a2, flatness_x; summary.json slab_sonine_a2).  The
// temperature profile's minimum over the bins dense enough, and the seed's T ~ n^(-beta) above it
// (coupling/compare.h profile_minimum, density_power_law_above; summary.json
// profile_temperature_minimum).
#pragma once

#include "scenes/measurements/measurement.h"

#include <vector>

namespace granscale::scenes
{
  class SlabProfiles : public Measurement
  {
  public:
    /// Bins of `bin` along `axis` from 0 to `height`; `cross_section`: the area of the other axes;
    /// bins of a lower number density than `minimum_density` are left out of the temperature
    /// minimum's analysis.
    SlabProfiles(int dim, int axis, double height, double bin, double cross_section, double minimum_density);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

  private:
    /// The profiles' block means and errors.
    struct Profiles
    {
      std::vector<double> y, n, dn, u, du, t, dt, st, dst;
    };
    Profiles profiles() const;
    int bin_of(double y) const;

    int dim_, axis_, bins_;
    double bin_, cross_section_, minimum_density_;
    std::vector<std::vector<double>> samples_; ///< per sample, per bin: count, sum v, sum v v^T
    std::vector<double> moments_;   ///< per bin: 1, |w|^2, |w|^4, w_0^2, w_0^4
    std::vector<double> pooled_a2_; ///< per sample: the PooledMoments x, x^2, count
  };
} // namespace granscale::scenes
