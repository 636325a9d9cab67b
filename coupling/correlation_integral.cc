// The correlation integral C(R) of the seed, whole or in a slab, and its slope d2; see statistics.h.
#include "coupling/statistics_detail.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  using namespace statistics_detail;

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
} // namespace granscale::coupling
