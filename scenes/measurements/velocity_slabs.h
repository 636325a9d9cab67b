// Velocity distributions per slab of a walled scene: per slab of the walled axis the histogram of
// the components c = (v_k - u_k) / sqrt(2 T), u and T the slab's mean velocity and temperature over
// the samples so far (this one included), with tail fits per slab and pooled (coupling/statistics.h
// fit_tails).  The slab's own T of one sample would not do: with m particles a standardised
// component cannot exceed (m - 1)/sqrt(m), which truncates the tails of thin slabs.
// summary.json tail_exponent_slabs(_fit_error), tail_*_pooled; output.h5 /statistics/velocity_slabs.
#pragma once

#include "coupling/statistics.h"
#include "scenes/measurements/measurement.h"

#include <vector>

namespace granscale::scenes
{
  class VelocitySlabs : public Measurement
  {
  public:
    /// Slabs of `width` along `axis` from 0 to `height`, tails fitted over |c| in `range`.
    VelocitySlabs(int dim, int axis, double height, double width, const coupling::TailRange &range);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

  private:
    struct Result
    {
      std::vector<double> pooled, exponents, exponent_errors, chi2, dof, centres, histograms;
      coupling::TailFit all; ///< of the pooled histogram
    };
    Result evaluate() const;

    int dim_, axis_, slabs_;
    double width_;
    coupling::TailRange range_;
    std::vector<std::vector<double>> histograms_; ///< per slab: component histogram
    std::vector<double> sums_; ///< per slab: count, sum of v, sum of |v|^2
  };
} // namespace granscale::scenes
