// The box and fit helpers the seed's statistics share (statistics.cc, correlation_integral.cc,
// velocity_statistics.cc); private to those files.
#pragma once

#include "common/statistics.h"
#include "coupling/statistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace granscale::coupling::statistics_detail
{
  /// Box coordinate of point i along axis k (wrapped where periodic, clamped at walls).
  inline int box_coordinate(const PointSet &p, std::size_t i, int k, int cells)
  {
    double u = p.x[i * p.dim + k] / p.box[k];
    if (p.periodic[k])
      u -= std::floor(u);
    return std::clamp(int(u * cells), 0, cells - 1);
  }

  /// Linear box index, axis 0 fastest.
  inline int box_of(const PointSet &p, std::size_t i, const std::array<int, 3> &cells)
  {
    int index = 0;
    for (int k = p.dim - 1; k >= 0; --k)
      index = index * cells[k] + box_coordinate(p, i, k, cells[k]);
    return index;
  }

  inline int cell_of(const PointSet &p, std::size_t i, int per_side)
  {
    return box_of(p, i, {{per_side, per_side, per_side}});
  }

  inline int power(int b, int e)
  {
    int r = 1;
    for (int k = 0; k < e; ++k)
      r *= b;
    return r;
  }

  /// Per box of a `cells` grid: the particles, their velocity sums per axis and their summed v^2,
  /// and (if `box` is given) each particle's box.
  struct BoxSums
  {
    std::vector<double> count, s1, s2; ///< boxes; boxes x d; boxes
  };
  inline BoxSums box_sums(const PointSet &p, const std::vector<double> &v, const std::array<int, 3> &cells,
                          std::vector<int> *box = nullptr)
  {
    const int d = p.dim;
    int n_boxes = 1;
    for (int k = 0; k < d; ++k)
      n_boxes *= cells[k];
    BoxSums b{std::vector<double>(n_boxes, 0.0), std::vector<double>(std::size_t(n_boxes) * d, 0.0),
              std::vector<double>(n_boxes, 0.0)};
    if (box)
      box->resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      {
        const int q = box_of(p, i, cells);
        if (box)
          (*box)[i] = q;
        b.count[q] += 1;
        for (int k = 0; k < d; ++k)
          {
            b.s1[std::size_t(q) * d + k] += v[i * d + k];
            b.s2[q] += v[i * d + k] * v[i * d + k];
          }
      }
    return b;
  }

  /// Least squares slope and its standard error (common/statistics.h).
  inline std::array<double, 2> line_fit(const std::vector<double> &x, const std::vector<double> &y)
  {
    if (x.size() < 3)
      return {std::nan(""), std::nan("")};
    const Estimate e = fit_slope(x, y);
    return {e.mean, e.error};
  }
} // namespace granscale::coupling::statistics_detail
