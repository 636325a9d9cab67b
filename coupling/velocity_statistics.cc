// Velocity moments, component histograms, tail fits and flatness; see statistics.h.
#include "coupling/statistics_detail.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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

  TailFit fit_tails(const std::vector<double> &counts, double c_min, double c_max)
  {
    const double width = 2 * component_histogram_limit / component_histogram_bins;
    std::vector<double> c, logp;
    const int half = component_histogram_bins / 2;
    for (int b = half; b < component_histogram_bins && b < int(counts.size()); ++b)
      {
        const double centre = (b - half + 0.5) * width;
        const double pooled = counts[b] + counts[component_histogram_bins - 1 - b];
        if (centre >= c_min && centre <= c_max && pooled >= 10)
          {
            c.push_back(centre);
            logp.push_back(std::log(pooled));
          }
      }
    TailFit fit;
    fit.points = int(c.size());
    if (c.size() < 4)
      return fit;
    auto rms = [&](double alpha) {
      std::vector<double> x;
      for (double ci : c)
        x.push_back(std::pow(ci, alpha));
      const auto line = line_fit(x, logp);
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          mx += x[i] / x.size();
          my += logp[i] / x.size();
        }
      double r = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        r += std::pow(logp[i] - (my + line[0] * (x[i] - mx)), 2);
      return std::sqrt(r / x.size());
    };
    fit.residual_gaussian = rms(2.0);
    fit.residual_stretched = rms(1.5);
    fit.residual_exponential = rms(1.0);
    double best = 1e300;
    int best_step = 0;
    constexpr int steps = 390; // alpha = 0.1 + 0.01 k, k = 0 .. steps
    for (int k = 0; k <= steps; ++k)
      {
        const double alpha = 0.1 + 0.01 * k, r = rms(alpha);
        if (r < best)
          {
            best = r;
            best_step = k;
          }
      }
    fit.exponent = best_step == 0 || best_step == steps ? std::nan("") : 0.1 + 0.01 * best_step;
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
} // namespace granscale::coupling
