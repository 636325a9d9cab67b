#include "scenes/measurements/velocity_slabs.h"

#include "common/hdf5_file.h"
#include "coupling/seed_statistics.h"

#include <algorithm>
#include <cmath>

namespace granscale::scenes
{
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
        histograms_.assign(2 * std::size_t(slabs_), std::vector<double>(coupling::component_histogram_bins, 0.0));
        sums_.assign(std::size_t(slabs_) * (1 + 2 * dim), 0.0);
      }
    const std::size_t n = sample.size();
    std::vector<int> slab_of(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        const int k = std::clamp(int(sample.position(i, axis_) / width_), 0, slabs_ - 1);
        slab_of[i] = k;
        double *sum = &sums_[std::size_t(k) * (1 + 2 * dim)];
        sum[0] += 1.0;
        for (int a = 0; a < dim; ++a)
          {
            const double u = sample.velocity(i, a);
            sum[1 + a] += u;
            sum[1 + dim + a] += u * u;
          }
      }
    const double limit = coupling::component_histogram_limit, bin = 2.0 * limit / coupling::component_histogram_bins;
    for (std::size_t i = 0; i < n; ++i)
      {
        const int k = slab_of[i];
        const double *sum = &sums_[std::size_t(k) * (1 + 2 * dim)];
        for (int a = 0; a < dim; ++a)
          {
            // each component by its own mean and temperature: near a floor the walled one is hotter
            // than the others, and one T for both would make a mixture of two widths
            const double mean = sum[1 + a] / sum[0], T = sum[1 + dim + a] / sum[0] - mean * mean;
            if (!(T > 0))
              continue;
            const double c = (sample.velocity(i, a) - mean) / std::sqrt(2.0 * T);
            const int b = int(std::floor((c + limit) / bin));
            if (b >= 0 && b < coupling::component_histogram_bins)
              histograms_[2 * std::size_t(k) + (a == axis_ ? 1 : 0)][b] += 1.0;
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
    for (int d = 0; d < 2; ++d)
      {
        Direction &out = r.direction[d];
        out.pooled.assign(coupling::component_histogram_bins, 0.0);
        for (int k = 0; k < slabs_; ++k)
          {
            const auto &hk = histograms_[2 * std::size_t(k) + d];
            for (std::size_t b = 0; b < hk.size(); ++b)
              out.pooled[b] += hk[b];
            const auto fit = coupling::fit_tails(hk, range_);
            out.exponents.push_back(fit.exponent);
            out.exponent_errors.push_back(fit.exponent_error);
            out.chi2.push_back(fit.chi2);
            out.dof.push_back(fit.dof);
            out.histograms.insert(out.histograms.end(), hk.begin(), hk.end());
          }
        out.all = coupling::fit_tails(out.pooled, range_);
      }
    for (int k = 0; k < slabs_; ++k)
      r.centres.push_back((k + 0.5) * width_);
    return r;
  }

  void VelocitySlabs::summarize(JsonObject &j) const
  {
    if (histograms_.empty())
      return;
    const Result r = evaluate();
    for (int d = 0; d < 2; ++d)
      {
        const Direction &out = r.direction[d];
        const std::string suffix = d == 0 ? "" : "_vertical";
        j.set("tail_exponent_slabs" + suffix, out.exponents);
        j.set("tail_exponent_slabs" + suffix + "_fit_error", out.exponent_errors);
        j.set("tail_fit_chi2_slabs" + suffix, out.chi2);
        j.set("tail_fit_dof_slabs" + suffix, out.dof);
        coupling::set_tail_fit(j, "_pooled" + suffix, out.all);
      }
    j.set("tail_fit_min", range_.min);
    j.set("tail_fit_max", range_.max);
  }

  void VelocitySlabs::write(Hdf5File &h5) const
  {
    if (histograms_.empty())
      return;
    const Result r = evaluate();
    h5.write("/statistics/velocity_slabs/centres", r.centres);
    for (int d = 0; d < 2; ++d)
      {
        const Direction &out = r.direction[d];
        const std::string suffix = d == 0 ? "" : "_vertical";
        h5.write("/statistics/velocity_slabs/histograms" + suffix, out.histograms, std::size_t(slabs_),
                 std::size_t(coupling::component_histogram_bins));
        h5.write("/statistics/velocity_slabs/pooled" + suffix, out.pooled);
        h5.write("/statistics/velocity_slabs/tail_exponent" + suffix, out.exponents);
      }
    h5.attribute("/statistics/velocity_slabs", "description",
                 "per slab of the walled axis: histograms of the velocity components, each rescaled by the slab's "
                 "mean and temperature of that component over the production so far, c = (v_k - u_k)/sqrt(2 T_k), "
                 "bins of 0.1 over [-8, 8): histograms (the components across the walled axis, pooled) and "
                 "histograms_vertical (the walled component); tail exponent alpha of P ~ exp(-b |c|^alpha) by "
                 "Poisson maximum likelihood over the summary's tail_fit_min .. tail_fit_max");
  }
} // namespace granscale::scenes
