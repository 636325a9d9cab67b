// Statistical helpers for time series of a stationary run.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace granscale
{
  struct Estimate
  {
    double mean = std::numeric_limits<double>::quiet_NaN();
    double error = std::numeric_limits<double>::quiet_NaN(); ///< standard error of the mean
    int blocks = 0;
  };

  namespace detail
  {
    /// Standard error of the mean of `x` from `n_blocks` equal consecutive blocks.
    inline double block_error(const std::vector<double> &x, int n_blocks)
    {
      const int n = static_cast<int>(x.size());
      if (n_blocks < 2 || n < n_blocks)
        return std::numeric_limits<double>::quiet_NaN();
      const int size = n / n_blocks;
      std::vector<double> means(n_blocks, 0.0);
      for (int b = 0; b < n_blocks; ++b)
        {
          for (int k = 0; k < size; ++k)
            means[b] += x[b * size + k];
          means[b] /= size;
        }
      double m = 0.0;
      for (double v : means)
        m += v;
      m /= n_blocks;
      double var = 0.0;
      for (double v : means)
        var += (v - m) * (v - m);
      var /= (n_blocks - 1);
      return std::sqrt(var / n_blocks);
    }
  } // namespace detail

  /// Mean and its standard error from block averages.  The error is the
  /// larger of the estimates from `n_blocks` and from `n_blocks / 2` blocks:
  /// block means are independent only if blocks are longer than the
  /// correlation time, and for slow systems (a vibrated bed: docs/
  /// validation.md) 20 blocks underestimated the replica-to-replica scatter;
  /// halving the count doubles the block length.  Fewer than 2 blocks: NaN.
  inline Estimate block_average(const std::vector<double> &x, int n_blocks = 20)
  {
    Estimate e;
    const int n = static_cast<int>(x.size());
    if (n == 0)
      return e;
    double sum = 0.0;
    for (double v : x)
      sum += v;
    e.mean = sum / n;
    n_blocks = std::min(n_blocks, n);
    if (n_blocks < 2)
      return e;
    e.error = detail::block_error(x, n_blocks);
    if (n_blocks >= 8)
      e.error = std::max(e.error, detail::block_error(x, n_blocks / 2));
    e.blocks = n_blocks;
    return e;
  }

  /// Mean of independent values (replicas, independent blocks) and its standard error from their
  /// scatter, sqrt(var / n) with the unbiased variance; the error NaN below two values.
  inline Estimate mean_of_independent(const std::vector<double> &x)
  {
    Estimate e;
    const std::size_t n = x.size();
    if (n == 0)
      return e;
    double m = 0, v = 0;
    for (double a : x)
      m += a / n;
    e.mean = m;
    e.blocks = int(n);
    if (n < 2)
      return e;
    for (double a : x)
      v += (a - m) * (a - m);
    e.error = std::sqrt(v / (n - 1) / n);
    return e;
  }

  inline Estimate fit_slope_weighted(const std::vector<double> &x, const std::vector<double> &y,
                                     const std::vector<double> &w);

  /// Least-squares line y = a + b x; returns slope b and its standard error
  /// from the residuals (NaN with fewer than 3 points).
  inline Estimate fit_slope(const std::vector<double> &x, const std::vector<double> &y)
  {
    // equal weights: sums of 1.0 * terms are the plain sums, to the last bit
    return fit_slope_weighted(x, y, std::vector<double>(std::min(x.size(), y.size()), 1.0));
  }

  /// Weighted least-squares slope of y against x, weights w proportional to the inverse variances of
  /// the y (known up to a common factor): its standard error from the weighted residuals,
  /// sqrt(sum w r^2 / (n - 2) / sum w (x - <x>_w)^2), NaN below three points.
  inline Estimate fit_slope_weighted(const std::vector<double> &x, const std::vector<double> &y,
                                     const std::vector<double> &w)
  {
    Estimate e;
    const std::size_t n = std::min({x.size(), y.size(), w.size()});
    double sw = 0, sx = 0, sy = 0;
    for (std::size_t k = 0; k < n; ++k)
      {
        sw += w[k];
        sx += w[k] * x[k];
        sy += w[k] * y[k];
      }
    if (n < 2 || !(sw > 0))
      return e;
    const double mx = sx / sw, my = sy / sw;
    double sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < n; ++k)
      {
        sxx += w[k] * (x[k] - mx) * (x[k] - mx);
        sxy += w[k] * (x[k] - mx) * (y[k] - my);
      }
    e.mean = sxy / sxx;
    if (n > 2)
      {
        double ss = 0;
        for (std::size_t k = 0; k < n; ++k)
          {
            const double r = y[k] - my - e.mean * (x[k] - mx);
            ss += w[k] * r * r;
          }
        e.error = std::sqrt(ss / (n - 2) / sxx);
      }
    e.blocks = static_cast<int>(n);
    return e;
  }

  /// The standard score of `value` against `reference`, their errors combined in quadrature; NaN where
  /// either is not finite or neither error exceeds round-off (1e-12 of the larger magnitude): a
  /// difference over no error is no verdict (replicas that agree to the last digits, a deterministic
  /// quantity).
  inline double z_score(double value, double error, double reference, double reference_error)
  {
    const double combined = std::hypot(error, reference_error);
    const double scale = std::max(std::abs(value), std::abs(reference));
    if (!std::isfinite(value) || !std::isfinite(reference) || !(combined > 1e-12 * scale) || !(combined > 0))
      return std::numeric_limits<double>::quiet_NaN();
    return (value - reference) / combined;
  }
} // namespace granscale
