// Velocity distributions per slab of a walled scene: per slab of the walled axis the histograms of
// the components c = (v_k - u_k) / sqrt(2 T_k), u_k and T_k the slab's mean and temperature of that
// component over the samples so far (this one included), the components across the walled axis
// pooled in one histogram and the one along it in another, with tail fits per slab and pooled
// (coupling/statistics.h fit_tails).  The slab's own T of one sample would not do: with m particles
// a standardised component cannot exceed (m - 1)/sqrt(m), which truncates the tails of thin slabs;
// nor would one T for all components, where the walled one is hotter (next to a vibrating floor).
// summary.json tail_exponent_slabs(_vertical), tail_*_pooled(_vertical); output.h5
// /statistics/velocity_slabs.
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
    struct Direction ///< the components across the walled axis (pooled) or along it
    {
      std::vector<double> pooled, exponents, exponent_errors, chi2, dof, histograms;
      coupling::TailFit all; ///< of the pooled histogram
    };
    struct Result
    {
      Direction direction[2]; ///< 0: across the walled axis, 1: along it
      std::vector<double> centres;
    };
    Result evaluate() const;

    int dim_, axis_, slabs_;
    double width_;
    coupling::TailRange range_;
    std::vector<std::vector<double>> histograms_; ///< per slab: the histograms across and along the walled axis
    std::vector<double> sums_; ///< per slab: count, sums of v_k, sums of v_k^2
  };
} // namespace granscale::scenes
