// The seed's slab-conditioned correlation integral C_dy(y, R) of a walled scene
// (coupling/statistics.h add_pairs_in_slab): per sample and slab one row of pair counts, so that
// blocks of samples give d2 its error bar.  summary.json slab_d2, slab_d2_error; output.h5
// /statistics/slab_correlation.
#pragma once

#include "scenes/measurements/measurement.h"
#include "scenes/scene_settings.h"

#include <vector>

namespace granscale::scenes
{
  class SlabCorrelations : public Measurement
  {
  public:
    /// Slabs of `thickness` centred on `positions` along `axis`; radii and fit range from
    /// `correlation` (fit range 0 .. 0: [2 diameters, r_max]).
    SlabCorrelations(int axis, const std::vector<double> &positions, double thickness,
                     const CorrelationSettings &correlation, double diameter);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

  private:
    struct Result
    {
      std::vector<double> d2, d2_error, C;
    };
    Result evaluate() const;

    int axis_;
    std::vector<double> positions_;
    double thickness_;
    CorrelationSettings c_;
    double fit_min_, fit_max_;
    std::vector<double> pairs_; ///< per sample and slab: pair counts per radius, N (N - 1)
    std::uint64_t samples_ = 0;
  };
} // namespace granscale::scenes
