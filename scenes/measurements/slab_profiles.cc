#include "scenes/measurements/slab_profiles.h"

#include "common/hdf5_file.h"
#include "common/statistics.h"
#include "common/vec.h"
#include "coupling/compare.h"
#include "coupling/slab_moments.h"
#include "scenes/summary_keys.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granscale::scenes
{
  namespace
  {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    template <int dim>
    coupling::PooledMoments add_moments(std::vector<double> &moments, int bins, const std::vector<int> &bin,
                                        const ParticleSample &sample)
    {
      std::vector<Vec<dim>> v(sample.size());
      for (std::size_t i = 0; i < v.size(); ++i)
        for (int a = 0; a < dim; ++a)
          v[i][a] = sample.velocity(i, a);
      return coupling::accumulate_slab_moments<dim>(moments, bins, bin, v);
    }
  } // namespace

  SlabProfiles::SlabProfiles(int dim, int axis, double height, double bin, double cross_section,
                             double minimum_density)
    : dim_(dim)
    , axis_(axis)
    , bins_(std::max(1, static_cast<int>(std::ceil(height / bin))))
    , bin_(bin)
    , cross_section_(cross_section)
    , minimum_density_(minimum_density)
  {}

  int SlabProfiles::bin_of(double y) const { return std::clamp(static_cast<int>(y / bin_), 0, bins_ - 1); }

  void SlabProfiles::add(const ParticleSample &sample)
  {
    const int dim = dim_, stride = 1 + dim + dim * dim;
    std::vector<double> bins(std::size_t(bins_) * stride, 0.0);
    std::vector<int> bin(sample.size());
    for (std::size_t i = 0; i < sample.size(); ++i)
      {
        bin[i] = bin_of(sample.position(i, axis_));
        double *row = &bins[std::size_t(bin[i]) * stride];
        row[0] += 1.0;
        for (int a = 0; a < dim; ++a)
          {
            const double va = sample.velocity(i, a);
            row[1 + a] += va;
            for (int c = 0; c < dim; ++c)
              row[1 + dim + a * dim + c] += va * sample.velocity(i, c);
          }
      }
    samples_.push_back(std::move(bins));
    const coupling::PooledMoments m = dim == 1   ? add_moments<1>(moments_, bins_, bin, sample)
                                      : dim == 2 ? add_moments<2>(moments_, bins_, bin, sample)
                                                 : add_moments<3>(moments_, bins_, bin, sample);
    pooled_a2_.insert(pooled_a2_.end(), {m.x, m.x2, m.count});
  }

  void SlabProfiles::save(BinaryWriter &put) const
  {
    put(moments_);
    put(pooled_a2_);
    put(std::uint64_t(samples_.size()));
    for (const auto &p : samples_)
      put(p);
  }

  void SlabProfiles::load(BinaryReader &get)
  {
    get(moments_);
    get(pooled_a2_);
    std::uint64_t count = 0;
    get(count);
    samples_.assign(count, {});
    for (auto &p : samples_)
      get(p);
  }

  void SlabProfiles::summarize(JsonObject &j) const
  {
    std::vector<coupling::PooledMoments> samples;
    for (std::size_t i = 0; i + 2 < pooled_a2_.size(); i += 3)
      samples.push_back({pooled_a2_[i], pooled_a2_[i + 1], pooled_a2_[i + 2]});
    const auto [mean, error] = coupling::pooled_sonine_a2(samples, dim_);
    j.set(keys::slab_sonine_a2, mean);
    j.set("slab_sonine_a2_error", error);
    // the temperature minimum over the bins dense enough, and T ~ n^(-beta) above it (whether the
    // minimum is interior or in the first such bin: the seed's "minimum near y = 0")
    const Profiles p = profiles();
    std::vector<bool> use(p.y.size());
    for (std::size_t b = 0; b < use.size(); ++b)
      use[b] = p.n[b] >= minimum_density_ && std::isfinite(p.t[b]) && std::isfinite(p.dt[b]);
    const coupling::ProfileMinimum m = coupling::profile_minimum(p.y, p.t, p.dt, use);
    const coupling::DensityPowerLaw above = coupling::density_power_law_above(m, p.n, p.t, p.dn, p.dt, use);
    JsonObject t;
    t.set("bins", int(std::count(use.begin(), use.end(), true)));
    t.set("interior", m.interior);
    t.set("at_first_bin", m.first);
    t.set("y", m.y);
    t.set("temperature", m.value);
    t.set("temperature_error", m.error);
    t.set("rise", m.rise);
    t.set("rise_z", m.rise_z);
    t.set("beta_above", above.beta);
    t.set("beta_above_error", above.error);
    t.set("beta_above_chi2", above.chi2);
    t.set("beta_above_dof", above.dof);
    t.set("beta_above_points", above.points);
    t.set("density_span_above", above.density_span);
    j.set(keys::profile_temperature_minimum, t);
  }

  SlabProfiles::Profiles SlabProfiles::profiles() const
  {
    // block averages over 20 blocks of samples
    const int dim = dim_, stride = 1 + dim + dim * dim;
    const std::size_t count = samples_.size();
    const int blocks = std::min<int>(20, static_cast<int>(count));
    const double bin_volume = bin_ * cross_section_;
    std::vector<std::vector<double>> n_blocks(bins_), u_blocks(std::size_t(bins_) * dim), t_blocks(bins_),
      s_blocks(std::size_t(bins_) * dim * dim);
    const std::size_t per_block = blocks > 0 ? count / blocks : 0;
    for (int blk = 0; blk < blocks; ++blk)
      {
        std::vector<double> sum(std::size_t(bins_) * stride, 0.0);
        for (std::size_t m = blk * per_block; m < (blk + 1) * per_block; ++m)
          for (std::size_t q = 0; q < sum.size(); ++q)
            sum[q] += samples_[m][q];
        for (int b = 0; b < bins_; ++b)
          {
            const double *row = &sum[std::size_t(b) * stride];
            const double particles = row[0];
            n_blocks[b].push_back(particles / (per_block * bin_volume));
            double trace = 0.0;
            for (int a = 0; a < dim; ++a)
              {
                const double u = particles > 0 ? row[1 + a] / particles : nan;
                u_blocks[std::size_t(b) * dim + a].push_back(u);
                for (int c = 0; c < dim; ++c)
                  {
                    const double uc = particles > 0 ? row[1 + c] / particles : nan;
                    // kinetic stress sum m (v - u)(v - u) per volume
                    const double stress =
                      particles > 0 ? (row[1 + dim + a * dim + c] - particles * u * uc) / (per_block * bin_volume)
                                    : nan;
                    s_blocks[(std::size_t(b) * dim + a) * dim + c].push_back(stress);
                    if (a == c && particles > 0)
                      trace += row[1 + dim + a * dim + c] / particles - u * u;
                  }
              }
            t_blocks[b].push_back(particles > 1 ? trace / dim : nan);
          }
      }
    const auto summarize = [&](const std::vector<std::vector<double>> &data, std::vector<double> &mean,
                               std::vector<double> &error) {
      // blocks in which a bin was empty have no velocity, temperature or stress there (NaN): the
      // bin's estimate is over the blocks that visited it (NaN if none; no error below two)
      for (const auto &d : data)
        {
          std::vector<double> visited;
          for (double v : d)
            if (!std::isnan(v))
              visited.push_back(v);
          const Estimate e = block_average(visited, static_cast<int>(visited.size()));
          mean.push_back(visited.empty() ? nan : e.mean);
          error.push_back(visited.size() < 2 ? nan : e.error);
        }
    };
    Profiles p;
    p.y.resize(bins_);
    for (int b = 0; b < bins_; ++b)
      p.y[b] = (b + 0.5) * bin_;
    summarize(n_blocks, p.n, p.dn);
    summarize(u_blocks, p.u, p.du);
    summarize(t_blocks, p.t, p.dt);
    summarize(s_blocks, p.st, p.dst);
    return p;
  }

  void SlabProfiles::write(Hdf5File &h5) const
  {
    const int dim = dim_;
    const auto [y, n, dn, u, du, t, dt, st, dst] = profiles();
    h5.write("/profiles/position", y);
    h5.write("/profiles/density", n);
    h5.write("/profiles/density_error", dn);
    h5.write("/profiles/velocity", u, bins_, dim);
    h5.write("/profiles/velocity_error", du, bins_, dim);
    h5.write("/profiles/temperature", t);
    h5.write("/profiles/temperature_error", dt);
    h5.write("/profiles/kinetic_stress", st, bins_, dim * dim);
    h5.write("/profiles/kinetic_stress_error", dst, bins_, dim * dim);
    if (!moments_.empty())
      {
        // non-Gaussianity per bin, pooled over the samples
        h5.write("/profiles/sonine_a2", coupling::slab_sonine_a2(moments_, dim));
        h5.write("/profiles/flatness_x", coupling::slab_flatness(moments_));
      }
  }
} // namespace granscale::scenes
