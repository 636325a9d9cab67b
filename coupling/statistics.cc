// The seed's statistics; see statistics.h.
#include "coupling/statistics.h"

#include "common/statistics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  namespace
  {
    /// Box coordinate of point i along axis k (wrapped where periodic, clamped at walls).
    int box_coordinate(const PointSet &p, std::size_t i, int k, int cells)
    {
      double u = p.x[i * p.dim + k] / p.box[k];
      if (p.periodic[k])
        u -= std::floor(u);
      return std::clamp(int(u * cells), 0, cells - 1);
    }

    /// Linear box index, axis 0 fastest.
    int box_of(const PointSet &p, std::size_t i, const std::array<int, 3> &cells)
    {
      int index = 0;
      for (int k = p.dim - 1; k >= 0; --k)
        index = index * cells[k] + box_coordinate(p, i, k, cells[k]);
      return index;
    }

    int cell_of(const PointSet &p, std::size_t i, int per_side)
    {
      return box_of(p, i, {{per_side, per_side, per_side}});
    }

    int power(int b, int e)
    {
      int r = 1;
      for (int k = 0; k < e; ++k)
        r *= b;
      return r;
    }

    /// Least squares slope and its standard error (common/statistics.h).
    std::array<double, 2> line_fit(const std::vector<double> &x, const std::vector<double> &y)
    {
      if (x.size() < 3)
        return {std::nan(""), std::nan("")};
      const Estimate e = fit_slope(x, y);
      return {e.mean, e.error};
    }
  } // namespace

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
    std::vector<double> cnt(n_boxes, 0), s1(std::size_t(n_boxes) * d, 0), s2(n_boxes, 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int b = box_of(p, i, out.cells);
        cnt[b] += 1;
        for (int k = 0; k < d; ++k)
          {
            s1[std::size_t(b) * d + k] += v[i * d + k];
            s2[b] += v[i * d + k] * v[i * d + k];
          }
      }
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

  CorrelationIntegral make_correlation_integral(double r_min, double r_max, int count)
  {
    if (!(r_min > 0) || !(r_max > r_min) || count < 2)
      throw std::invalid_argument("correlation integral: 0 < r_min < r_max and at least two radii");
    CorrelationIntegral c;
    for (int k = 0; k < count; ++k)
      c.radii.push_back(r_min * std::pow(r_max / r_min, double(k) / (count - 1)));
    c.pairs.assign(count, 0.0);
    return c;
  }

  std::vector<double> CorrelationIntegral::C() const
  {
    std::vector<double> out(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k)
      out[k] = normalisation > 0 ? pairs[k] / normalisation : 0.0;
    return out;
  }

  namespace
  {
    /// Pairs within r_max among the points selected by `keep`, binned into c.pairs (cumulative).
    template <class Keep>
    void count_pairs(const PointSet &p, CorrelationIntegral &c, Keep keep)
    {
      const double r_max = c.radii.back(), r2max = r_max * r_max;
      const int d = p.dim;
      int per[3] = {1, 1, 1};
      int reach[3] = {0, 0, 0}; // neighbour offsets -reach..reach per axis
      for (int k = 0; k < d; ++k)
        {
          per[k] = std::max(1, int(p.box[k] / r_max));
          if (p.periodic[k] && per[k] < 3)
            per[k] = 1; // one cell along this axis holds every image: no neighbours needed
          reach[k] = per[k] > 1 ? 1 : 0;
        }
      const int n_cells = per[0] * per[1] * per[2];
      std::vector<int> head(n_cells, -1), next(p.size(), -1);
      std::size_t kept = 0;
      auto coord = [&](std::size_t i, int k) {
        return box_coordinate(p, i, k, per[k]);
      };
      for (std::size_t i = 0; i < p.size(); ++i)
        if (keep(i))
          {
            const int cell = coord(i, 0) + per[0] * ((d > 1 ? coord(i, 1) : 0) + per[1] * (d > 2 ? coord(i, 2) : 0));
            next[i] = head[cell];
            head[cell] = int(i);
            ++kept;
          }
      std::vector<double> hist(c.radii.size(), 0.0);
      const double log_r0 = std::log(c.radii.front()), dlog = std::log(c.radii[1] / c.radii[0]);
      for (int cz = 0; cz < per[2]; ++cz)
        for (int cy = 0; cy < per[1]; ++cy)
          for (int cx = 0; cx < per[0]; ++cx)
            {
              const int cell = cx + per[0] * (cy + per[1] * cz);
              for (int oz = -reach[2]; oz <= reach[2]; ++oz)
                for (int oy = -reach[1]; oy <= reach[1]; ++oy)
                  for (int ox = -reach[0]; ox <= reach[0]; ++ox)
                    {
                      int nc[3] = {cx + ox, cy + oy, cz + oz};
                      bool skip = false;
                      for (int k = 0; k < 3; ++k)
                        if (nc[k] < 0 || nc[k] >= per[k])
                          {
                            if (!p.periodic[k])
                              skip = true;
                            nc[k] = (nc[k] + per[k]) % per[k];
                          }
                      if (skip)
                        continue;
                      const int other = nc[0] + per[0] * (nc[1] + per[1] * nc[2]);
                      // each unordered pair once (neighbour cells are distinct and symmetric: per >= 3
                      // along wrapped axes, or one cell), counted twice below
                      if (other < cell)
                        continue;
                      for (int i = head[cell]; i >= 0; i = next[i])
                        for (int j = head[other]; j >= 0; j = next[j])
                          {
                            if (other == cell && j <= i)
                              continue;
                            double r2 = 0;
                            for (int k = 0; k < d; ++k)
                              {
                                double dx = p.x[std::size_t(i) * d + k] - p.x[std::size_t(j) * d + k];
                                if (p.periodic[k])
                                  dx -= p.box[k] * std::round(dx / p.box[k]);
                                r2 += dx * dx;
                              }
                            if (r2 >= r2max)
                              continue;
                            // first radius above r: bin index
                            const double lr = 0.5 * std::log(r2);
                            int b = lr <= log_r0 ? 0 : int(std::floor((lr - log_r0) / dlog)) + 1;
                            if (b < int(hist.size()))
                              hist[b] += 2.0; // the ordered pairs (i, j) and (j, i)
                          }
                    }
            }
      double cumulative = 0;
      for (std::size_t k = 0; k < hist.size(); ++k)
        {
          cumulative += hist[k];
          c.pairs[k] += cumulative;
        }
      c.normalisation += double(kept) * (double(kept) - 1.0);
    }
  } // namespace

  void add_pairs(const PointSet &points, CorrelationIntegral &c)
  {
    count_pairs(points, c, [](std::size_t) { return true; });
  }

  void add_pairs_in_slab(const PointSet &points, int axis, double y, double dy, CorrelationIntegral &c)
  {
    count_pairs(points, c, [&](std::size_t i) { return std::abs(points.x[i * points.dim + axis] - y) < 0.5 * dy; });
  }

  std::array<double, 2> correlation_dimension(const CorrelationIntegral &c, double r_lo, double r_hi)
  {
    std::vector<double> x, y;
    const auto C = c.C();
    for (std::size_t k = 0; k < c.radii.size(); ++k)
      if (c.radii[k] >= r_lo * (1 - 1e-12) && c.radii[k] <= r_hi * (1 + 1e-12) && C[k] > 0)
        {
          x.push_back(std::log(c.radii[k]));
          y.push_back(std::log(C[k]));
        }
    return line_fit(x, y);
  }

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
    const auto mean = t.mean();
    std::vector<double> x, y;
    for (int m = std::max(2, m_min); m <= m_max && m < int(mean.size()); ++m)
      if (mean[m] > 0)
        {
          x.push_back(std::log(double(m)));
          y.push_back(std::log(mean[m]));
        }
    const auto line = line_fit(x, y);
    return {-line[0], line[1]};
  }
} // namespace granscale::coupling
