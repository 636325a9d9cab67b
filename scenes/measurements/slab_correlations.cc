#include "scenes/measurements/slab_correlations.h"

#include "common/hdf5_file.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granscale::scenes
{
  SlabCorrelations::SlabCorrelations(int axis, const std::vector<double> &positions, double thickness,
                                     const CorrelationSettings &correlation, double diameter)
    : axis_(axis)
    , positions_(positions)
    , thickness_(thickness)
    , c_(correlation)
    , fit_min_(correlation.fit_min > 0 ? correlation.fit_min : 2.0 * diameter)
    , fit_max_(correlation.fit_max > 0 ? correlation.fit_max : correlation.r_max)
  {}

  void SlabCorrelations::add(const ParticleSample &sample)
  {
    for (double y : positions_)
      {
        auto c = coupling::make_correlation_integral(c_.r_min, c_.r_max, c_.radii);
        coupling::add_pairs_in_slab(sample.points, axis_, y, thickness_, c);
        pairs_.insert(pairs_.end(), c.pairs.begin(), c.pairs.end());
        pairs_.push_back(c.normalisation);
      }
    ++samples_;
  }

  void SlabCorrelations::save(BinaryWriter &put) const
  {
    put(samples_);
    put(pairs_);
  }

  void SlabCorrelations::load(BinaryReader &get)
  {
    get(samples_);
    get(pairs_);
  }

  /// d2 per slab over all samples, with the spread of 10 blocks.
  SlabCorrelations::Result SlabCorrelations::evaluate() const
  {
    const std::size_t slabs = positions_.size(), row = std::size_t(c_.radii) + 1;
    const auto integral = [&](std::size_t slab, std::size_t from, std::size_t to) {
      auto c = coupling::make_correlation_integral(c_.r_min, c_.r_max, c_.radii);
      for (std::size_t t = from; t < to; ++t)
        {
          const double *r = &pairs_[(t * slabs + slab) * row];
          for (int k = 0; k < c_.radii; ++k)
            c.pairs[k] += r[k];
          c.normalisation += r[c_.radii];
        }
      return c;
    };
    Result out;
    out.d2.resize(slabs);
    out.d2_error.resize(slabs);
    const std::size_t samples = samples_, blocks = std::min<std::size_t>(10, samples);
    for (std::size_t slab = 0; slab < slabs; ++slab)
      {
        const auto all = integral(slab, 0, samples);
        const auto values = all.C();
        out.C.insert(out.C.end(), values.begin(), values.end());
        out.d2[slab] = coupling::correlation_dimension(all, fit_min_, fit_max_)[0];
        std::vector<double> b;
        for (std::size_t k = 0; k < blocks && blocks >= 2; ++k)
          b.push_back(coupling::correlation_dimension(
            integral(slab, k * samples / blocks, (k + 1) * samples / blocks), fit_min_, fit_max_)[0]);
        double m = 0, v = 0;
        for (double x : b)
          m += x / b.size();
        for (double x : b)
          v += (x - m) * (x - m);
        out.d2_error[slab] =
          b.size() >= 2 ? std::sqrt(v / (b.size() - 1) / b.size()) : std::numeric_limits<double>::quiet_NaN();
      }
    return out;
  }

  void SlabCorrelations::summarize(JsonObject &j) const
  {
    if (positions_.empty() || samples_ == 0)
      return;
    const Result r = evaluate();
    j.set("slab_positions", positions_);
    j.set("slab_d2", r.d2);
    j.set("slab_d2_error", r.d2_error);
    j.set("slab_d2_fit_min", fit_min_);
    j.set("slab_d2_fit_max", fit_max_);
  }

  void SlabCorrelations::write(Hdf5File &h5) const
  {
    if (positions_.empty() || samples_ == 0)
      return;
    const Result r = evaluate();
    const auto radii = coupling::make_correlation_integral(c_.r_min, c_.r_max, c_.radii).radii;
    h5.write("/statistics/slab_correlation/radii", radii);
    h5.write("/statistics/slab_correlation/positions", positions_);
    h5.write("/statistics/slab_correlation/C", r.C, positions_.size(), radii.size());
    h5.write("/statistics/slab_correlation/d2", r.d2);
    h5.write("/statistics/slab_correlation/d2_error", r.d2_error);
    h5.attribute("/statistics/slab_correlation", "thickness", thickness_);
    h5.attribute("/statistics/slab_correlation", "fit_min", fit_min_);
    h5.attribute("/statistics/slab_correlation", "fit_max", fit_max_);
  }
} // namespace granscale::scenes
