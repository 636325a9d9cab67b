// Non-Gaussianity of the velocities per slab of a walled scene: the sums of
// 1, |w|^2, |w|^4, w_0^2, w_0^4 per profile bin over the samples, with w the
// velocity about its bin's mean in the same sample, and the Sonine a2 and
// flatness from them.  A bin's sample mean of k particles takes one degree of
// freedom, so w is scaled by sqrt(k / (k - 1)): for Gaussian v it is then
// exactly Gaussian with the variance of v about the true mean whatever k, and
// samples of different sparseness pool without the kurtosis of a mixture.
// Bins with fewer than `minimum_slab_count` particles in a sample are left
// out (k = 1 has no w).  The pooled a2 of a sample normalises each |w|^2 by its
// slab's mean |w|^2 so far (once the slab has minimum_slab_visits), so that
// slabs of different temperature do not pool into a mixture (a mixture of
// Gaussians alone has a2 > 0); the ratio <x^2> / <x>^2 is taken over blocks of
// samples, whose sums are large enough for its small-sample bias (-1/n for n
// velocities) to vanish.  Tested on
// synthetic Maxwellian data (tests/coupling/test_statistics.cc).  No deal.II.
#pragma once

#include "common/vec.h"

#include <cmath>
#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace granscale::coupling
{
  /// Fewest particles a profile bin must hold in a sample for its velocities to count.
  inline constexpr int minimum_slab_count = 2;
  /// Fewest counted velocities a bin needs over the run for its a2 and flatness.
  inline constexpr int minimum_slab_visits = 20;

  /// One sample's share of the pooled a2: the sums of x and x^2 and their count, x = |w|^2 over its
  /// slab's mean |w|^2 so far.
  struct PooledMoments
  {
    double x = 0, x2 = 0, count = 0;
  };

  /// The pooled a2 of summed PooledMoments, d <x^2> / ((d + 2) <x>^2) - 1 (NaN without data).
  inline double pooled_sonine_a2(const PooledMoments &m, int dim)
  {
    return m.count > 0 && m.x > 0 ? dim * (m.x2 / m.count) / ((dim + 2.0) * std::pow(m.x / m.count, 2)) - 1.0
                                  : std::numeric_limits<double>::quiet_NaN();
  }

  /// The pooled a2 over blocks of consecutive samples (each block's sums pooled first, so the ratio's
  /// small-sample bias is that of a block), with the standard error of the block values.
  inline std::pair<double, double> pooled_sonine_a2(const std::vector<PooledMoments> &samples, int dim, int blocks = 20)
  {
    blocks = std::min<int>(blocks, int(samples.size()));
    if (blocks < 1)
      return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    std::vector<double> values;
    for (int b = 0; b < blocks; ++b)
      {
        PooledMoments sum;
        for (std::size_t i = samples.size() * b / blocks; i < samples.size() * (b + 1) / blocks; ++i)
          {
            sum.x += samples[i].x;
            sum.x2 += samples[i].x2;
            sum.count += samples[i].count;
          }
        const double a2 = pooled_sonine_a2(sum, dim);
        if (std::isfinite(a2))
          values.push_back(a2);
      }
    double mean = 0, var = 0;
    for (double v : values)
      mean += v / values.size();
    for (double v : values)
      var += (v - mean) * (v - mean);
    const double error = values.size() > 1 ? std::sqrt(var / (values.size() - 1) / values.size())
                                           : std::numeric_limits<double>::quiet_NaN();
    return {values.empty() ? std::numeric_limits<double>::quiet_NaN() : mean, error};
  }

  /// Add one sample: particle i in profile bin `bin[i]` (0 .. bins - 1) with velocity v[i].  `moments`
  /// holds 5 sums per bin (sized here on first use).  Returns the sample's share of the pooled a2.
  template <int dim>
  PooledMoments accumulate_slab_moments(std::vector<double> &moments, int bins, const std::vector<int> &bin,
                                 const std::vector<Vec<dim>> &v)
  {
    if (moments.empty())
      moments.assign(std::size_t(bins) * 5, 0.0);
    std::vector<double> count(bins, 0.0), sum(std::size_t(bins) * dim, 0.0);
    for (std::size_t i = 0; i < v.size(); ++i)
      {
        count[bin[i]] += 1;
        for (int a = 0; a < dim; ++a)
          sum[std::size_t(bin[i]) * dim + a] += v[i][a];
      }
    std::vector<double> w2s(v.size(), -1.0);
    for (std::size_t i = 0; i < v.size(); ++i)
      {
        const int b = bin[i];
        const double k = count[b];
        if (k < minimum_slab_count)
          continue;
        const double bessel = k / (k - 1.0);
        double w2 = 0, w0 = 0;
        for (int a = 0; a < dim; ++a)
          {
            const double wa = v[i][a] - sum[std::size_t(b) * dim + a] / k;
            w2 += wa * wa;
            if (a == 0)
              w0 = wa;
          }
        w2 *= bessel;
        w0 *= std::sqrt(bessel);
        double *m = &moments[std::size_t(b) * 5];
        m[0] += 1;
        m[1] += w2;
        m[2] += w2 * w2;
        m[3] += w0 * w0;
        m[4] += w0 * w0 * w0 * w0;
        w2s[i] = w2;
      }
    // x = |w|^2 over its slab's mean so far
    PooledMoments pooled;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (w2s[i] >= 0)
        {
          const double *m = &moments[std::size_t(bin[i]) * 5];
          const double mean_w2 = m[1] / m[0]; // d T of the slab so far
          if (m[0] >= minimum_slab_visits && mean_w2 > 0)
            {
              const double x = w2s[i] / mean_w2;
              pooled.x += x;
              pooled.x2 += x * x;
              pooled.count += 1;
            }
        }
    return pooled;
  }

  /// a2 per bin, a2 = d <|w|^4> / ((d + 2) <|w|^2>^2) - 1 (NaN below minimum_slab_visits).
  inline std::vector<double> slab_sonine_a2(const std::vector<double> &moments, int dim)
  {
    std::vector<double> a2(moments.size() / 5, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t b = 0; b < a2.size(); ++b)
      {
        const double *m = &moments[b * 5];
        if (m[0] >= minimum_slab_visits && m[1] > 0)
          a2[b] = dim * (m[2] / m[0]) / ((dim + 2.0) * std::pow(m[1] / m[0], 2)) - 1.0;
      }
    return a2;
  }

  /// Flatness <w_0^4> / <w_0^2>^2 per bin (3 for a Gaussian; NaN below minimum_slab_visits).
  inline std::vector<double> slab_flatness(const std::vector<double> &moments)
  {
    std::vector<double> f(moments.size() / 5, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t b = 0; b < f.size(); ++b)
      {
        const double *m = &moments[b * 5];
        if (m[0] >= minimum_slab_visits && m[3] > 0)
          f[b] = (m[4] / m[0]) / std::pow(m[3] / m[0], 2);
      }
    return f;
  }
} // namespace granscale::coupling
