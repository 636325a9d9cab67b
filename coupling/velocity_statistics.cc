// Velocity moments, component histograms, tail fits and flatness; see statistics.h.
#include "coupling/statistics_detail.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace granscale::coupling
{
  using namespace statistics_detail;

  double VelocityMoments::a2() const
  {
    if (!(n > 0) || !(s2 > 0))
      return std::nan("");
    const double m2 = s2 / n, m4 = s4 / n;
    return m4 * dim / ((dim + 2.0) * m2 * m2) - 1.0;
  }

  void add_velocities(const std::vector<double> &v, int dim, VelocityMoments &m)
  {
    const std::size_t n = v.size() / dim;
    if (n == 0)
      return;
    m.dim = dim;
    double u[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k)
        u[k] += v[i * dim + k] / n;
    for (std::size_t i = 0; i < n; ++i)
      {
        double w2 = 0;
        for (int k = 0; k < dim; ++k)
          w2 += std::pow(v[i * dim + k] - u[k], 2);
        const double wx = v[i * dim] - u[0];
        m.n += 1;
        m.s2 += w2;
        m.s4 += w2 * w2;
        m.fx2 += wx * wx;
        m.fx4 += wx * wx * wx * wx;
      }
  }

  void add_component_histogram(const std::vector<double> &v, int dim, std::vector<double> &counts)
  {
    const std::size_t n = v.size() / dim;
    counts.resize(component_histogram_bins, 0.0);
    if (n == 0)
      return;
    double u[3] = {0, 0, 0}, w2 = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k)
        u[k] += v[i * dim + k] / n;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k)
        w2 += std::pow(v[i * dim + k] - u[k], 2);
    const double T = w2 / (dim * n), scale = 1.0 / std::sqrt(2.0 * T);
    const double width = 2 * component_histogram_limit / component_histogram_bins;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < dim; ++k)
        {
          const double c = (v[i * dim + k] - u[k]) * scale;
          const int b = int(std::floor((c + component_histogram_limit) / width));
          if (b >= 0 && b < component_histogram_bins)
            counts[b] += 1.0;
        }
  }

  void add_local_component_histogram(const PointSet &p, const std::vector<double> &v,
                                     const std::array<int, 3> &cells, int m_min, int m_max,
                                     std::vector<double> &counts)
  {
    if (m_min < local_tails_smallest_box)
      throw std::invalid_argument("local velocity tails: boxes of at least " +
                                  std::to_string(local_tails_smallest_box) + " particles");
    counts.resize(component_histogram_bins, 0.0);
    const int d = p.dim;
    std::vector<int> box;
    const BoxSums sums = box_sums(p, v, cells, &box);
    const std::vector<double> &cnt = sums.count, &s1 = sums.s1, &s2 = sums.s2;
    const double width = 2 * component_histogram_limit / component_histogram_bins;
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int b = box[i];
        const double m = cnt[b];
        if (m < m_min || m > m_max)
          continue;
        const double others = m - 1;
        double u[3] = {0, 0, 0}, vi2 = 0, u2 = 0;
        for (int k = 0; k < d; ++k)
          {
            u[k] = (s1[std::size_t(b) * d + k] - v[i * d + k]) / others;
            vi2 += v[i * d + k] * v[i * d + k];
            u2 += u[k] * u[k];
          }
        const double t = (s2[b] - vi2 - others * u2) / (d * (others - 1));
        if (!(t > 0))
          continue;
        const double scale = 1.0 / std::sqrt(2 * t * (1 + 1 / others));
        for (int k = 0; k < d; ++k)
          {
            const int bin = int(std::floor(((v[i * d + k] - u[k]) * scale + component_histogram_limit) / width));
            if (bin >= 0 && bin < component_histogram_bins)
              counts[bin] += 1.0;
          }
      }
  }

  std::vector<double> local_component_null(const std::vector<double> &boxes, int dim, int m_min)
  {
    std::vector<double> expected(component_histogram_bins, 0.0);
    const int half = component_histogram_bins / 2;
    const double width = 2 * component_histogram_limit / component_histogram_bins;
    std::vector<double> bin_probability(half);
    for (int m = std::max(m_min, local_tails_smallest_box); m < int(boxes.size()); ++m)
      {
        if (!(boxes[m] > 0))
          continue;
        // Student t of nu = d (m - 2) degrees of freedom in t = sqrt(2) c, each bin by Simpson's rule
        const double nu = dim * (m - 2.0);
        const double norm = std::exp(std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2)) / std::sqrt(nu * M_PI);
        const auto density = [&](double c) {
          const double t = std::sqrt(2.0) * c;
          return std::sqrt(2.0) * norm * std::pow(1 + t * t / nu, -(nu + 1) / 2);
        };
        constexpr int sub = 16;
        for (int b = 0; b < half; ++b)
          {
            const double a = b * width, h = width / sub;
            double sum = density(a) + density(a + width);
            for (int q = 1; q < sub; ++q)
              sum += (q % 2 ? 4 : 2) * density(a + q * h);
            bin_probability[b] = sum * h / 3;
          }
        const double components = boxes[m] * m * dim;
        for (int b = 0; b < half; ++b)
          {
            expected[half + b] += components * bin_probability[b];
            expected[half - 1 - b] += components * bin_probability[b];
          }
      }
    return expected;
  }

  namespace
  {
    /// Poisson maximum likelihood of counts n_i with means exp(a - b x_i): Newton on the concave
    /// log-likelihood (x centred on its weighted mean for conditioning), from the weighted least
    /// squares of log(n + 1/2).  Returns the deviance 2 sum [n ln(n / mu) - (n - mu)].
    double poisson_line_deviance(const std::vector<double> &x, const std::vector<double> &n)
    {
      const std::size_t k = x.size();
      double sw = 0, sx = 0;
      for (std::size_t i = 0; i < k; ++i)
        {
          sw += n[i] + 0.5;
          sx += (n[i] + 0.5) * x[i];
        }
      const double xm = sx / sw;
      // start: weighted least squares of log(n + 1/2) on (1, -(x - xm))
      double swx = 0, swxx = 0, swy = 0, swxy = 0;
      for (std::size_t i = 0; i < k; ++i)
        {
          const double w = n[i] + 0.5, u = x[i] - xm, y = std::log(n[i] + 0.5);
          swx += w * u;
          swxx += w * u * u;
          swy += w * y;
          swxy += w * u * y;
        }
      double a = swy / sw, b = swxx > 0 ? -(swxy - swx * swy / sw) / swxx : 0.0;
      auto log_likelihood = [&](double aa, double bb) {
        double l = 0;
        for (std::size_t i = 0; i < k; ++i)
          {
            const double eta = aa - bb * (x[i] - xm);
            l += n[i] * eta - std::exp(eta);
          }
        return l;
      };
      double l = log_likelihood(a, b);
      for (int it = 0; it < 100; ++it)
        {
          double g0 = 0, g1 = 0, j00 = 0, j01 = 0, j11 = 0;
          for (std::size_t i = 0; i < k; ++i)
            {
              const double u = x[i] - xm, mu = std::exp(a - b * u);
              g0 += n[i] - mu;
              g1 -= u * (n[i] - mu);
              j00 += mu;
              j01 -= mu * u;
              j11 += mu * u * u;
            }
          const double det = j00 * j11 - j01 * j01;
          if (!(det > 0))
            break;
          double da = (j11 * g0 - j01 * g1) / det, db = (j00 * g1 - j01 * g0) / det;
          double next = log_likelihood(a + da, b + db);
          for (int half = 0; half < 40 && !(next >= l); ++half)
            {
              da /= 2;
              db /= 2;
              next = log_likelihood(a + da, b + db);
            }
          if (!(next >= l))
            break;
          a += da;
          b += db;
          const bool done = next - l < 1e-12 * (1 + std::abs(l));
          l = next;
          if (done)
            break;
        }
      double deviance = 0;
      for (std::size_t i = 0; i < k; ++i)
        {
          const double mu = std::exp(a - b * (x[i] - xm));
          deviance += 2 * ((n[i] > 0 ? n[i] * std::log(n[i] / mu) : 0.0) - (n[i] - mu));
        }
      return deviance;
    }
  } // namespace

  namespace
  {
    /// The bins of the positive half of add_component_histogram's whose centres lie in [c_min,
    /// c_max] (both signs pool into them), with their centres.
    std::vector<std::pair<int, double>> tail_bins(double c_min, double c_max)
    {
      const double width = 2 * component_histogram_limit / component_histogram_bins;
      const int half = component_histogram_bins / 2;
      std::vector<std::pair<int, double>> out;
      for (int b = half; b < component_histogram_bins; ++b)
        {
          const double centre = (b - half + 0.5) * width;
          if (centre >= c_min && centre <= c_max)
            out.emplace_back(b, centre);
        }
      return out;
    }
  } // namespace

  TailFit fit_tails(const std::vector<double> &counts, double c_min, double c_max)
  {
    std::vector<double> c, n;
    TailFit fit;
    for (const auto &[b, centre] : tail_bins(c_min, c_max))
      {
        if (b >= int(counts.size()))
          break;
        const double pooled = counts[b] + counts[component_histogram_bins - 1 - b];
        c.push_back(centre);
        n.push_back(pooled);
        if (pooled > 0)
          ++fit.points;
      }
    if (fit.points < 4)
      return fit;
    auto deviance = [&](double alpha) {
      std::vector<double> x(c.size());
      for (std::size_t i = 0; i < c.size(); ++i)
        x[i] = std::pow(c[i], alpha);
      return poisson_line_deviance(x, n);
    };
    fit.dof = int(c.size()) - 3;
    const double fixed_dof = double(c.size()) - 2;
    fit.chi2_gaussian = deviance(2.0) / fixed_dof;
    fit.chi2_stretched = deviance(1.5) / fixed_dof;
    fit.chi2_exponential = deviance(1.0) / fixed_dof;
    constexpr int steps = 390; // alpha = 0.1 + 0.01 k, k = 0 .. steps
    std::vector<double> profile(steps + 1);
    int best = 0;
    for (int k = 0; k <= steps; ++k)
      {
        profile[k] = deviance(0.1 + 0.01 * k);
        if (profile[k] < profile[best])
          best = k;
      }
    if (best == 0 || best == steps)
      {
        fit.chi2 = profile[best];
        fit.exponent = std::nan("");
        return fit;
      }
    // the parabola through the best grid point and its neighbours
    const double curvature = profile[best + 1] - 2 * profile[best] + profile[best - 1];
    double alpha = 0.1 + 0.01 * best;
    fit.chi2 = profile[best];
    if (curvature > 0)
      {
        const double refined = alpha - 0.01 * (profile[best + 1] - profile[best - 1]) / (2 * curvature);
        if (const double d = deviance(refined); d <= fit.chi2)
          {
            alpha = refined;
            fit.chi2 = d;
          }
      }
    fit.exponent = alpha;
    // the exponents where the deviance has risen by max(1, chi2 / dof): one standard error,
    // scaled up where the counts scatter more than Poisson's (correlated samples)
    const double rise = std::max(1.0, fit.dof > 0 ? fit.chi2 / fit.dof : 1.0), level = fit.chi2 + rise;
    auto crossing = [&](int direction) {
      for (int k = best; k + direction >= 0 && k + direction <= steps; k += direction)
        if (profile[k + direction] >= level)
          {
            const double f = (level - profile[k]) / (profile[k + direction] - profile[k]);
            return 0.1 + 0.01 * (k + direction * std::clamp(f, 0.0, 1.0));
          }
      return std::nan("");
    };
    const double lo = crossing(-1), hi = crossing(+1);
    if (std::isfinite(lo) && std::isfinite(hi))
      fit.exponent_error = (hi - lo) / 2;
    else if (std::isfinite(lo))
      fit.exponent_error = alpha - lo;
    else if (std::isfinite(hi))
      fit.exponent_error = hi - alpha;
    return fit;
  }

  std::vector<double> flatness_against_window(const std::vector<double> &x, const std::vector<int> &aggregation)
  {
    std::vector<double> out;
    for (int m : aggregation)
      {
        std::vector<double> y;
        for (std::size_t i = 0; m > 0 && i + m <= x.size(); i += m)
          {
            double a = 0;
            for (int k = 0; k < m; ++k)
              a += x[i + k] / m;
            y.push_back(a);
          }
        if (y.size() < 4)
          {
            out.push_back(std::nan(""));
            continue;
          }
        double mean = 0;
        for (double v : y)
          mean += v / y.size();
        double m2 = 0, m4 = 0;
        for (double v : y)
          {
            m2 += std::pow(v - mean, 2) / y.size();
            m4 += std::pow(v - mean, 4) / y.size();
          }
        out.push_back(m2 > 0 ? m4 / (m2 * m2) : std::nan(""));
      }
    return out;
  }

  std::vector<double> bath_tail_counts(const kinetic_theory::BathTail &law, double c_min, double c_max)
  {
    if (!(c_min >= 0.5))
      throw std::invalid_argument("bath tail counts: the law is one of the tail, |c| >= 1/2");
    const double scale = std::sqrt(2 * law.temperature);
    const auto bins = tail_bins(c_min, c_max);
    std::vector<double> v;
    for (const auto &bin : bins)
      v.push_back(bin.second * scale);
    std::vector<double> counts(component_histogram_bins, 0.0);
    if (v.empty())
      return counts;
    const std::vector<double> log_p = kinetic_theory::bath_tail_log_density(law, v);
    const double top = *std::max_element(log_p.begin(), log_p.end());
    for (std::size_t i = 0; i < bins.size(); ++i)
      counts[bins[i].first] = 1e12 * std::exp(log_p[i] - top); // precise counts: the fit sees the law's shape
    return counts;
  }
} // namespace granscale::coupling
