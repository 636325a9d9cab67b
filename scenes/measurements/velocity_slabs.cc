#include "scenes/measurements/velocity_slabs.h"

#include "common/hdf5_file.h"
#include "coupling/seed_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granscale::scenes
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  }

  VelocitySlabs::VelocitySlabs(int dim, int axis, double height, double width, const coupling::TailRange &range)
    : dim_(dim)
    , axis_(axis)
    , slabs_(std::max(1, int(std::ceil(height / width))))
    , width_(width)
    , range_(range)
  {}

  void VelocitySlabs::add(const ParticleSample &sample)
  {
    const int dim = dim_;
    if (histograms_.empty())
      {
        histograms_.assign(std::size_t(slabs_), std::vector<double>(coupling::component_histogram_bins, 0.0));
        sums_.assign(std::size_t(slabs_) * (2 + dim), 0.0);
      }
    const std::size_t n = sample.size();
    std::vector<int> slab_of(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        const int k = std::clamp(int(sample.position(i, axis_) / width_), 0, slabs_ - 1);
        slab_of[i] = k;
        double *sum = &sums_[std::size_t(k) * (2 + dim)];
        sum[0] += 1.0;
        for (int a = 0; a < dim; ++a)
          {
            const double u = sample.velocity(i, a);
            sum[1 + a] += u;
            sum[1 + dim] += u * u;
          }
      }
    const double limit = coupling::component_histogram_limit, bin = 2.0 * limit / coupling::component_histogram_bins;
    for (std::size_t i = 0; i < n; ++i)
      {
        const int k = slab_of[i];
        const double *sum = &sums_[std::size_t(k) * (2 + dim)];
        double mean[3] = {0, 0, 0}, u2 = 0;
        for (int a = 0; a < dim; ++a)
          {
            mean[a] = sum[1 + a] / sum[0];
            u2 += mean[a] * mean[a];
          }
        const double T = (sum[1 + dim] / sum[0] - u2) / dim;
        if (!(T > 0))
          continue;
        for (int a = 0; a < dim; ++a)
          {
            const double c = (sample.velocity(i, a) - mean[a]) / std::sqrt(2.0 * T);
            const int b = int(std::floor((c + limit) / bin));
            if (b >= 0 && b < coupling::component_histogram_bins)
              histograms_[k][b] += 1.0;
          }
      }
  }

  void VelocitySlabs::save(BinaryWriter &put) const
  {
    put(sums_);
    put(std::uint64_t(histograms_.size()));
    for (const auto &h : histograms_)
      put(h);
  }

  void VelocitySlabs::load(BinaryReader &get)
  {
    get(sums_);
    std::uint64_t count = 0;
    get(count);
    histograms_.assign(count, {});
    for (auto &h : histograms_)
      get(h);
  }

  VelocitySlabs::Result VelocitySlabs::evaluate() const
  {
    Result r;
    r.pooled.assign(coupling::component_histogram_bins, 0.0);
    for (int k = 0; k < slabs_; ++k)
      {
        const auto &hk = histograms_[k];
        for (std::size_t b = 0; b < hk.size(); ++b)
          r.pooled[b] += hk[b];
        const auto fit = coupling::fit_tails(hk, range_);
        r.exponents.push_back(fit.exponent);
        r.exponent_errors.push_back(fit.exponent_error);
        r.chi2.push_back(fit.chi2);
        r.dof.push_back(fit.dof);
        r.centres.push_back((k + 0.5) * width_);
        r.histograms.insert(r.histograms.end(), hk.begin(), hk.end());
      }
    r.all = coupling::fit_tails(r.pooled, range_);
    return r;
  }

  void VelocitySlabs::summarize(JsonObject &j) const
  {
    if (histograms_.empty())
      return;
    const Result r = evaluate();
    j.set("tail_exponent_slabs", r.exponents);
    j.set("tail_exponent_slabs_fit_error", r.exponent_errors);
    j.set("tail_fit_chi2_slabs", r.chi2);
    j.set("tail_fit_dof_slabs", r.dof);
    coupling::set_tail_fit(j, "_pooled", r.all);
    j.set("tail_fit_min", range_.min);
    j.set("tail_fit_max", range_.max);
  }

  void VelocitySlabs::write(Hdf5File &h5) const
  {
    if (histograms_.empty())
      return;
    const Result r = evaluate();
    h5.write("/statistics/velocity_slabs/centres", r.centres);
    h5.write("/statistics/velocity_slabs/histograms", r.histograms, std::size_t(slabs_),
             std::size_t(coupling::component_histogram_bins));
    h5.write("/statistics/velocity_slabs/pooled", r.pooled);
    h5.write("/statistics/velocity_slabs/tail_exponent", r.exponents);
    h5.attribute("/statistics/velocity_slabs", "description",
                 "per slab of the walled axis: histogram of the velocity components rescaled by the slab's mean "
                 "velocity and temperature over the production so far, c = (v - u)/sqrt(2T), bins of 0.1 over "
                 "[-8, 8); tail exponent alpha of log P = a - b |c|^alpha fitted over |c| in [1, 4]");
  }
} // namespace granscale::scenes
