// The seed's intermittent fluidised bed (section 4: "rapid and large fluctuations, sudden
// explosions (bubbles) followed by the formation of large particle clusters travelling coherently
// downward"), measured: in square cells of a given side, whether the denser cells of a height move
// down and the sparser up (the within-row correlation of a cell's particle count with its mean
// walled velocity, and the mean of that velocity over the occupied cells, which the particle-
// weighted mean keeps at zero), and how the bed's centre of mass fluctuates (its rms, skewness and
// the flatness and skewness of its increments from one sample to the next).  Sudden explosions
// confined to part of the bed, or seen in the velocities rather than the heights, are looked for
// in the same way in the centre of mass of each column of cells and in the bed's kinetic energy per
// particle, with the share of the particles that carry it (a burst carried by a few particles shot
// from the floor is no explosion of the bed).  In equilibrium (elastic, thermal walls) positions and velocities are independent: the
// correlation and the cell velocity vanish and the increments are Gaussian.  summary.json
// intermittency_*; output.h5 /intermittency.
#pragma once

#include "scenes/measurements/measurement.h"

#include <array>
#include <vector>

namespace granscale::scenes
{
  class Intermittency : public Measurement
  {
  public:
    /// Cells of about `cell` along each periodic axis of `box` (a whole number per axis) and of
    /// `cell` along the walled `axis` from 0 to `height`; samples `sample_interval` apart.
    Intermittency(int dim, int axis, const double *box, double height, double cell, double sample_interval);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

    /// Per row over the occupied cells and samples: how many, and the sums of u, N, N u, N^2, u^2
    /// (N a cell's particles, u their mean walled velocity).
    enum Sum
    {
      cells,
      u,
      count,
      count_u,
      count_count,
      u_u,
      sums
    };

  private:
    /// The within-row correlation of N and u in `row` (all rows pooled: -1).
    double correlation(int row) const;

    int dim_, axis_, rows_, per_row_ = 1; ///< rows along the walled axis, cells in each
    std::array<int, 3> columns_{1, 1, 1};
    std::array<double, 3> box_{1, 1, 1};
    double cell_, sample_interval_;
    std::vector<double> row_sums_;       ///< rows_ x sums
    std::vector<double> centre_of_mass_; ///< per sample, along the walled axis
    std::vector<double> energy_;         ///< per sample: the kinetic energy per particle
    std::vector<double> participation_;  ///< per sample: (sum e_i)^2 / (N sum e_i^2), e_i a particle's
    std::vector<double> column_heights_; ///< per sample, per_row_ columns: their centre of mass (NaN: empty)
  };
} // namespace granscale::scenes
