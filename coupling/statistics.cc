// The seed's statistics: P(m) and its power-law fit, the boxes of a walled domain, T_g(m) and beta;
// the correlation integral is correlation_integral.cc, the velocity statistics velocity_statistics.cc;
// see statistics.h.
#include "coupling/statistics.h"

#include "coupling/statistics_detail.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  using namespace statistics_detail;

  void cluster_masses(const PointSet &p, int per_side, ClusterMasses &out)
  {
    if (per_side < 1)
      throw std::invalid_argument("cluster masses: at least one cell per side");
    out.cells_per_side = per_side;
    std::vector<int> count(power(per_side, p.dim), 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      ++count[cell_of(p, i, per_side)];
    for (int c : count)
      {
        if (c >= int(out.histogram.size()))
          out.histogram.resize(c + 1, 0.0);
        out.histogram[c] += 1.0;
      }
  }

  namespace
  {
    /// Mean and variance of the occupation from the histogram; returns the number of boxes.
    double moments(ClusterMasses &c)
    {
      double total = 0, s1 = 0, s2 = 0;
      for (std::size_t m = 0; m < c.histogram.size(); ++m)
        {
          total += c.histogram[m];
          s1 += m * c.histogram[m];
          s2 += double(m) * m * c.histogram[m];
        }
      c.mean = s1 / total;
      c.variance = s2 / total - c.mean * c.mean;
      return total;
    }

    /// Add `boxes` times the Poisson law of mean mu to `out` (resized as needed).
    void add_poisson(double boxes, double mu, std::vector<double> &out)
    {
      const std::size_t size = std::size_t(mu * 3 + 10);
      if (out.size() < size)
        out.resize(size, 0.0);
      double log_p = -mu; // log of e^-mu mu^m / m!
      for (std::size_t m = 0; m < out.size(); ++m)
        {
          if (m > 0)
            log_p += (mu > 0 ? std::log(mu) : -INFINITY) - std::log(double(m));
          out[m] += boxes * std::exp(log_p);
        }
    }

    /// chi^2 of the histogram against c.poisson over the bins expecting >= 5 boxes.
    void chi2_against_reference(ClusterMasses &c)
    {
      c.poisson.resize(std::max(c.poisson.size(), c.histogram.size()), 0.0);
      c.chi2 = 0;
      c.chi2_bins = 0;
      for (std::size_t m = 0; m < c.poisson.size(); ++m)
        {
          const double observed = m < c.histogram.size() ? c.histogram[m] : 0.0;
          if (c.poisson[m] >= 5)
            {
              c.chi2 += std::pow(observed - c.poisson[m], 2) / c.poisson[m];
              ++c.chi2_bins;
            }
        }
    }
  } // namespace

  void add_poisson_reference(double boxes, double mean, ClusterMasses &c) { add_poisson(boxes, mean, c.poisson); }

  void chi2_against_poisson(ClusterMasses &c) { chi2_against_reference(c); }

  void finish(ClusterMasses &c)
  {
    const double total = moments(c);
    c.poisson.assign(std::max<std::size_t>(c.histogram.size(), std::size_t(c.mean * 3 + 10)), 0.0);
    add_poisson(total, c.mean, c.poisson);
    chi2_against_reference(c);
  }

  PowerLawFit fit_power_law_cutoff(const ClusterMasses &c, double min_count)
  {
    int last = 0;
    for (int m = 1; m < int(c.histogram.size()); ++m)
      if (c.histogram[m] >= min_count)
        last = m;
    return fit_power_law_cutoff(c, 1, last);
  }

  void BoxStatistics::reset(const std::array<int, 3> &cells_, int axis_, int cap_, int dim)
  {
    cells = cells_;
    axis = axis_;
    cap = cap_;
    rows = axis >= 0 && axis < dim ? cells[axis] : 1;
    boxes.assign(std::size_t(rows) * (cap + 1), 0.0);
    sum_t = boxes;
    sum_t_relative = boxes;
    dropped = 0;
  }

  double BoxStatistics::boxes_per_row(int dim) const
  {
    double b = 1;
    for (int k = 0; k < dim; ++k)
      b *= cells[k];
    return b / rows;
  }

  ClusterMasses BoxStatistics::pooled_masses(int dim) const
  {
    (void)dim;
    ClusterMasses c;
    c.cells_per_side = cells[0];
    c.histogram.assign(cap + 1, 0.0);
    for (int r = 0; r < rows; ++r)
      for (int m = 0; m <= cap; ++m)
        c.histogram[m] += boxes[std::size_t(r) * (cap + 1) + m];
    moments(c);
    for (int r = 0; r < rows; ++r)
      {
        double n = 0, s1 = 0;
        for (int m = 0; m <= cap; ++m)
          {
            n += boxes[std::size_t(r) * (cap + 1) + m];
            s1 += m * boxes[std::size_t(r) * (cap + 1) + m];
          }
        if (n > 0)
          add_poisson(n, s1 / n, c.poisson);
      }
    chi2_against_reference(c);
    return c;
  }

  TemperatureByMass BoxStatistics::pooled_temperature(bool relative) const
  {
    TemperatureByMass t;
    t.sum_t.assign(cap + 1, 0.0);
    t.count.assign(cap + 1, 0.0);
    const auto &sums = relative ? sum_t_relative : sum_t;
    for (int r = 0; r < rows; ++r)
      for (int m = 2; m <= cap; ++m)
        {
          t.sum_t[m] += sums[std::size_t(r) * (cap + 1) + m];
          t.count[m] += boxes[std::size_t(r) * (cap + 1) + m];
        }
    return t;
  }

  void add_box_statistics(const PointSet &p, const std::vector<double> &v, BoxStatistics &out)
  {
    const int d = p.dim;
    int n_boxes = 1, stride = 1;
    for (int k = 0; k < d; ++k)
      {
        if (k < out.axis)
          stride *= out.cells[k];
        n_boxes *= out.cells[k];
      }
    const int rows = out.rows, width = out.cap + 1;
    auto row_of_box = [&](int b) { return out.axis >= 0 ? (b / stride) % out.cells[out.axis] : 0; };
    const BoxSums sums = box_sums(p, v, out.cells);
    const std::vector<double> &cnt = sums.count, &s1 = sums.s1, &s2 = sums.s2;
    // the rows' own temperatures in this snapshot (unbiased, about the row's mean velocity)
    std::vector<double> rn(rows, 0), r1(std::size_t(rows) * d, 0), r2(rows, 0), row_t(rows, 0);
    for (int b = 0; b < n_boxes; ++b)
      {
        const int r = row_of_box(b);
        rn[r] += cnt[b];
        r2[r] += s2[b];
        for (int k = 0; k < d; ++k)
          r1[std::size_t(r) * d + k] += s1[std::size_t(b) * d + k];
      }
    for (int r = 0; r < rows; ++r)
      if (rn[r] >= 2)
        {
          double u2 = 0;
          for (int k = 0; k < d; ++k)
            u2 += std::pow(r1[std::size_t(r) * d + k] / rn[r], 2);
          row_t[r] = (r2[r] - rn[r] * u2) / (d * (rn[r] - 1.0));
        }
    for (int b = 0; b < n_boxes; ++b)
      {
        const int m = int(cnt[b]), r = row_of_box(b);
        if (m > out.cap)
          {
            out.dropped += 1;
            continue;
          }
        const std::size_t at = std::size_t(r) * width + m;
        out.boxes[at] += 1;
        if (m < 2)
          continue;
        double u2 = 0;
        for (int k = 0; k < d; ++k)
          u2 += std::pow(s1[std::size_t(b) * d + k] / m, 2);
        const double t = (s2[b] - m * u2) / (d * (m - 1.0));
        out.sum_t[at] += t;
        if (row_t[r] > 0)
          out.sum_t_relative[at] += t / row_t[r];
      }
  }

  PowerLawFit fit_power_law_cutoff(const ClusterMasses &c, int m_min, int m_max)
  {
    std::vector<int> ms;
    for (int m = std::max(1, m_min); m <= m_max && m < int(c.histogram.size()); ++m)
      if (c.histogram[m] > 0)
        ms.push_back(m);
    PowerLawFit fit;
    const int n = int(ms.size());
    if (n < 4)
      return fit;
    // rows scaled by sqrt(w), w = n_m: columns (1, -log m, -m)
    Eigen::MatrixXd x(n, 3);
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k)
      {
        const double m = ms[k], count = c.histogram[ms[k]], root = std::sqrt(count);
        x(k, 0) = root;
        x(k, 1) = -root * std::log(m);
        x(k, 2) = -root * m;
        y(k) = root * std::log(count);
      }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
    if (qr.rank() < 3)
      return fit;
    const Eigen::Vector3d b = qr.solve(y);
    fit.alpha = b(1);
    fit.cutoff = b(2);
    fit.dof = n - 3;
    fit.chi2 = (x * b - y).squaredNorm();
    const Eigen::Matrix3d covariance = (x.transpose() * x).inverse();
    const double scale = std::max(1.0, fit.chi2 / fit.dof);
    fit.alpha_error = std::sqrt(covariance(1, 1) * scale);
    fit.cutoff_error = std::sqrt(covariance(2, 2) * scale);
    return fit;
  }

  void add_temperature_by_mass(const PointSet &p, const std::vector<double> &v, int per_side, TemperatureByMass &out)
  {
    const int d = p.dim, cells = power(per_side, d);
    std::vector<double> cnt(cells, 0), s1(std::size_t(cells) * d, 0), s2(cells, 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int c = cell_of(p, i, per_side);
        cnt[c] += 1;
        for (int k = 0; k < d; ++k)
          {
            s1[std::size_t(c) * d + k] += v[i * d + k];
            s2[c] += v[i * d + k] * v[i * d + k];
          }
      }
    for (int c = 0; c < cells; ++c)
      {
        const int m = int(cnt[c]);
        if (m < 2)
          continue;
        double u2 = 0;
        for (int k = 0; k < d; ++k)
          u2 += std::pow(s1[std::size_t(c) * d + k] / m, 2);
        // unbiased local temperature: sum |v - u_cell|^2 / (d (m - 1))
        const double t = (s2[c] - m * u2) / (d * (m - 1.0));
        if (m >= int(out.sum_t.size()))
          {
            out.sum_t.resize(m + 1, 0.0);
            out.count.resize(m + 1, 0.0);
          }
        out.sum_t[m] += t;
        out.count[m] += 1;
      }
  }

  std::vector<double> TemperatureByMass::mean() const
  {
    std::vector<double> out(sum_t.size(), std::nan(""));
    for (std::size_t m = 0; m < sum_t.size(); ++m)
      if (count[m] > 0)
        out[m] = sum_t[m] / count[m];
    return out;
  }

  std::array<double, 2> fit_beta(const TemperatureByMass &t, int m_min, int m_max)
  {
    // ln T_g(m) is the log of the mean of count_m box temperatures, each from m - 1 degrees of
    // freedom per component: its variance is about 2 / (d (m - 1) count_m), so each occupation weighs
    // count_m (m - 1) (an unweighted line let the few boxes at the ends of the range set the slope:
    // beta -0.08 in a gas without any structure, docs/models.md)
    const auto mean = t.mean();
    std::vector<double> x, y, w;
    for (int m = std::max(2, m_min); m <= m_max && m < int(mean.size()); ++m)
      if (mean[m] > 0 && t.count[m] > 0)
        {
          x.push_back(std::log(double(m)));
          y.push_back(std::log(mean[m]));
          w.push_back(t.count[m] * (m - 1.0));
        }
    if (x.size() < 3)
      return {std::nan(""), std::nan("")};
    const Estimate line = fit_slope_weighted(x, y, w);
    return {-line.mean, line.error};
  }
} // namespace granscale::coupling
