// Grid coarse-graining; see grid_fields.h.
#include "coupling/grid_fields.h"

#include "coupling/derive.h"
#include "coupling/flight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granscale::coupling
{
  GridBins::GridBins(const GridGeometry &g) : g_(g)
  {
    if (g.dim < 2 || g.dim > 3)
      throw std::invalid_argument("grid coarse-graining: dimension 2 or 3");
    for (int k = 0; k < g.dim; ++k)
      {
        if (g.cells[k] < 1 || !(g.box[k] > 0))
          throw std::invalid_argument("grid coarse-graining: positive box and at least one cell per axis");
        h_[k] = g.box[k] / g.cells[k];
        cells_ *= g.cells[k];
      }
    data_.assign(cells_ * components(), 0.0);
  }

  double GridBins::cell_volume() const
  {
    double v = 1;
    for (int k = 0; k < g_.dim; ++k)
      v *= h_[k];
    return v;
  }

  std::size_t GridBins::index(const long *c) const
  {
    std::size_t i = 0;
    for (int k = g_.dim - 1; k >= 0; --k)
      {
        long ck = c[k];
        if (g_.periodic[k])
          {
            ck %= g_.cells[k];
            if (ck < 0)
              ck += g_.cells[k];
          }
        else
          ck = std::clamp<long>(ck, 0, g_.cells[k] - 1);
        i = i * g_.cells[k] + std::size_t(ck);
      }
    return i;
  }

  /// Walk the segment x0 + s direction, s in [0, length], through the cells (unwrapped indices,
  /// periodic lookup), calling deposit(cell, s1, s2) for each piece.
  template <class F>
  void GridBins::traverse(const double *x0, const double *d, double length, F &&deposit) const
  {
    const int dim = g_.dim;
    long c[3] = {0, 0, 0};
    double next[3], step[3];
    for (int k = 0; k < dim; ++k)
      {
        const double u = x0[k] - g_.lower[k];
        c[k] = long(std::floor(u / h_[k]));
        if (d[k] > 0)
          {
            next[k] = ((c[k] + 1) * h_[k] - u) / d[k];
            step[k] = h_[k] / d[k];
          }
        else if (d[k] < 0)
          {
            next[k] = (c[k] * h_[k] - u) / d[k];
            step[k] = -h_[k] / d[k];
          }
        else
          {
            next[k] = std::numeric_limits<double>::infinity();
            step[k] = std::numeric_limits<double>::infinity();
          }
      }
    double s = 0;
    while (s < length)
      {
        int axis = 0;
        for (int k = 1; k < dim; ++k)
          if (next[k] < next[axis])
            axis = k;
        const double s_end = std::min(length, next[axis]);
        if (s_end > s)
          deposit(index(c), s, s_end);
        s = s_end;
        if (s >= length)
          break;
        c[axis] += d[axis] > 0 ? 1 : -1;
        next[axis] += step[axis];
      }
  }

  void GridBins::add_flight(const double *x0, const double *v, double dt)
  {
    if (!(dt > 0))
      return;
    const int d = g_.dim, nc = components();
    traverse(x0, v, dt, [&](std::size_t cell, double t1, double t2) {
      const double t = t2 - t1;
      double *b = &data_[cell * nc];
      b[0] += t;
      for (int a = 0; a < d; ++a)
        {
          b[1 + a] += v[a] * t;
          for (int e = 0; e < d; ++e)
            b[1 + d + a * d + e] += v[a] * v[e] * t;
        }
    });
  }

  void GridBins::add_flight(const double *x0, const double *v, const double *a, double dt)
  {
    if (!(dt > 0))
      return;
    const int d = g_.dim, nc = components();
    // the times at which the flight crosses a cell face, per axis
    std::vector<double> times = {0.0, dt};
    for (int k = 0; k < d; ++k)
      {
        const double u0 = x0[k] - g_.lower[k], vk = v[k], ak = a[k], h = h_[k];
        auto position = [&](double t) { return u0 + vk * t + 0.5 * ak * t * t; };
        double cuts[3];
        const int pieces = detail::monotone_pieces(vk, ak, dt, cuts);
        if (pieces == 2)
          times.push_back(cuts[1]); // the apex
        for (int piece = 0; piece < pieces; ++piece)
          {
            const double ta = cuts[piece], tb = cuts[piece + 1];
            const double ua = position(ta), ub = position(tb);
            const double lo = std::min(ua, ub), hi = std::max(ua, ub);
            for (long m = long(std::floor(lo / h)) + 1; m * h < hi; ++m)
              times.push_back(detail::time_at_level(u0, vk, ak, m * h, ta, tb));
          }
      }
    std::sort(times.begin(), times.end());
    for (std::size_t p = 0; p + 1 < times.size(); ++p)
      {
        const double t1 = times[p], t2 = times[p + 1];
        if (!(t2 > t1))
          continue;
        const double tm = 0.5 * (t1 + t2);
        long c[3] = {0, 0, 0};
        for (int k = 0; k < d; ++k)
          c[k] = long(std::floor((x0[k] - g_.lower[k] + v[k] * tm + 0.5 * a[k] * tm * tm) / h_[k]));
        double *b = &data_[index(c) * nc];
        const double i0 = t2 - t1, i1 = 0.5 * (t2 * t2 - t1 * t1), i2 = (t2 * t2 * t2 - t1 * t1 * t1) / 3.0;
        b[0] += i0;
        for (int e = 0; e < d; ++e)
          {
            b[1 + e] += v[e] * i0 + a[e] * i1;
            for (int f = 0; f < d; ++f)
              b[1 + d + e * d + f] += v[e] * v[f] * i0 + (v[e] * a[f] + a[e] * v[f]) * i1 + a[e] * a[f] * i2;
          }
      }
  }

  void GridBins::add_wall_hit(const double *x_c, const double *dp)
  {
    if (!g_.walls())
      throw std::invalid_argument("GridBins::add_wall_hit: a grid without walls");
    const int d = g_.dim, nc = components(), off = 1 + d + 2 * d * d;
    long c[3] = {0, 0, 0};
    for (int k = 0; k < d; ++k)
      c[k] = long(std::floor((x_c[k] - g_.lower[k]) / h_[k]));
    double *b = &data_[index(c) * nc + off];
    for (int k = 0; k < d; ++k)
      b[k] += dp[k];
  }

  void GridBins::add_collision(const double *x_i, const double *r_ij, const double *dp)
  {
    const int d = g_.dim, nc = components(), off = 1 + d + d * d;
    double x_j[3];
    for (int k = 0; k < d; ++k)
      x_j[k] = x_i[k] - r_ij[k];
    // the bond from x_j to x_i, parametrised by its fraction
    traverse(x_j, r_ij, 1.0, [&](std::size_t cell, double s1, double s2) {
      double *b = &data_[cell * nc + off];
      for (int a = 0; a < d; ++a)
        for (int e = 0; e < d; ++e)
          b[a * d + e] += (s2 - s1) * dp[a] * r_ij[e];
    });
  }

  void GridBins::accumulate(const GridBins &other)
  {
    if (other.data_.size() != data_.size())
      throw std::invalid_argument("GridBins::accumulate: different geometry");
    for (std::size_t i = 0; i < data_.size(); ++i)
      data_[i] += other.data_[i];
    weight_ += other.weight_;
  }

  void GridBins::restore(const std::vector<double> &data, double weight)
  {
    if (data.size() != data_.size())
      throw std::invalid_argument("GridBins::restore: " + std::to_string(data.size()) + " values for a grid of " +
                                  std::to_string(data_.size()));
    data_ = data;
    weight_ = weight;
  }

  void GridBins::clear()
  {
    std::fill(data_.begin(), data_.end(), 0.0);
    weight_ = 0;
  }

  GridBins GridBins::coarsened(const std::array<int, 3> &factor) const
  {
    GridGeometry g = g_;
    for (int k = 0; k < g.dim; ++k)
      g.cells[k] /= factor[k];
    GridBins out(g);
    const int nc = components();
    for (std::size_t cell = 0; cell < cells_; ++cell)
      {
        std::size_t rest = cell, target = 0, stride = 1;
        for (int k = 0; k < g_.dim; ++k)
          {
            const std::size_t ck = rest % g_.cells[k];
            rest /= g_.cells[k];
            target += (ck / factor[k]) * stride;
            stride *= g.cells[k];
          }
        for (int c = 0; c < nc; ++c)
          out.data_[target * nc + c] += data_[cell * nc + c];
      }
    out.weight_ = weight_;
    return out;
  }


  namespace
  {
    /// Merge factors for a kernel of width w: cells no larger than w/4 (the largest divisor of the
    /// cell count that allows it), so that the cost per width stays about cells x 30 taps.
    std::array<int, 3> merge_factor(const GridGeometry &g, double w, bool &merge)
    {
      std::array<int, 3> factor{{1, 1, 1}};
      merge = false;
      for (int k = 0; k < g.dim; ++k)
        {
          const int n = g.cells[k];
          const double h = g.box[k] / n;
          for (int f = std::max(1, int(0.25 * w / h)); f > 1; --f)
            if (n % f == 0)
              {
                factor[k] = f;
                merge = true;
                break;
              }
        }
      return factor;
    }

    /// The kernel's weights of the cells at offsets -reach..reach along `axis` (cell integrals of the
    /// kernel centred on a cell centre).
    std::vector<double> axis_weights(const GridGeometry &g, int axis, const Kernel &kernel)
    {
      const int n = g.cells[axis];
      const double h = g.box[axis] / n;
      if (g.periodic[axis] && kernel.support() > 0.5 * g.box[axis])
        throw std::invalid_argument("kernel support exceeds half the box: use a smaller width");
      const int reach = int(std::ceil(kernel.support() / h + 0.5));
      std::vector<double> weight(2 * reach + 1);
      for (int j = -reach; j <= reach; ++j)
        weight[j + reach] = kernel.cdf((j + 0.5) * h) - kernel.cdf((j - 0.5) * h);
      return weight;
    }

    /// Separable periodic smoothing of `field` (cells x nc, cells of g) in place, one axis after the
    /// other.  Each grid line is scattered into a padded buffer (empty cells, common in the first pass
    /// at low density, cost nothing; no index arithmetic per tap), whose ends are then folded back
    /// periodically.
    template <int fixed>
    void convolve_components(std::vector<double> &field, int nc_runtime, const GridGeometry &g, const Kernel &kernel)
    {
      // `fixed` > 0: the component count known at compile time (the inner loops unroll and vectorise)
      const int nc = fixed > 0 ? fixed : nc_runtime;
      std::size_t cells = 1;
      for (int k = 0; k < g.dim; ++k)
        cells *= g.cells[k];
      std::size_t stride = 1;
      std::vector<double> padded;
      for (int axis = 0; axis < g.dim; ++axis)
        {
          const int n = g.cells[axis];
          const std::vector<double> weight = axis_weights(g, axis, kernel);
          const int reach = int(weight.size() / 2), taps = int(weight.size());
          padded.assign(std::size_t(n + 2 * reach) * nc, 0.0);
          const std::size_t lines = cells / n;
          for (std::size_t l = 0; l < lines; ++l)
            {
              const std::size_t base = (l % stride) + (l / stride) * stride * n;
              bool any = false;
              for (int q = 0; q < n; ++q)
                {
                  double *src = &field[(base + std::size_t(q) * stride) * nc];
                  bool empty = true;
                  for (int c = 0; c < nc; ++c)
                    empty &= src[c] == 0.0;
                  if (empty)
                    continue;
                  any = true;
                  // input cell q feeds outputs q - reach .. q + reach: padded positions q .. q + 2 reach
                  double *dst = &padded[std::size_t(q) * nc];
                  for (int j = 0; j < taps; ++j)
                    {
                      const double wj = weight[j];
                      double *t = dst + std::size_t(j) * nc;
                      for (int c = 0; c < nc; ++c)
                        t[c] += wj * src[c];
                    }
                  for (int c = 0; c < nc; ++c)
                    src[c] = 0.0;
                }
              if (!any)
                continue;
              // padded position p is output cell p - reach (mod n on periodic axes; beyond a walled
              // grid's ends nothing is kept: its padding must hold the kernels' reach)
              const bool periodic = g.periodic[axis];
              for (int p = 0; p < n + 2 * reach; ++p)
                {
                  int q = p - reach;
                  if (periodic)
                    q = (q % n + n) % n;
                  else if (q < 0 || q >= n)
                    {
                      for (int c = 0; c < nc; ++c)
                        padded[std::size_t(p) * nc + c] = 0.0;
                      continue;
                    }
                  double *out = &field[(base + std::size_t(q) * stride) * nc];
                  double *from = &padded[std::size_t(p) * nc];
                  for (int c = 0; c < nc; ++c)
                    {
                      out[c] += from[c];
                      from[c] = 0.0;
                    }
                }
            }
          stride *= n;
        }
    }

    void convolve(std::vector<double> &field, int nc, const GridGeometry &g, const Kernel &kernel)
    {
      switch (nc)
        {
          case 5: // 2D traces
            return convolve_components<5>(field, nc, g, kernel);
          case 6: // 3D traces
            return convolve_components<6>(field, nc, g, kernel);
          case 11: // 2D, all components
            return convolve_components<11>(field, nc, g, kernel);
          case 13: // 2D with walls
            return convolve_components<13>(field, nc, g, kernel);
          case 22: // 3D, all components
            return convolve_components<22>(field, nc, g, kernel);
          case 25: // 3D with walls
            return convolve_components<25>(field, nc, g, kernel);
          default:
            return convolve_components<0>(field, nc, g, kernel);
        }
    }
  } // namespace

  GridFields smooth_grid(const GridBins &fine, KernelKind kind, double w)
  {
    bool merge = false;
    const std::array<int, 3> factor = merge_factor(fine.geometry(), w, merge);
    if (merge)
      return smooth_grid(fine.coarsened(factor), kind, w);
    const GridBins &bins = fine;
    const GridGeometry &g = bins.geometry();
    const int d = g.dim, nc = bins.components();
    std::vector<double> field = bins.data();
    convolve(field, nc, g, Kernel(kind, w));
    GridFields f;
    f.width = w;
    f.cells = g.cells;
    const std::size_t cells = bins.size();
    const double norm = 1.0 / (bins.weight() * bins.cell_volume());
    f.density.assign(cells, 0.0);
    f.velocity.assign(cells * d, 0.0);
    f.kinetic.assign(cells * d * d, 0.0);
    f.collisional.assign(cells * d * d, 0.0);
    f.pressure.assign(cells, 0.0);
    f.temperature.assign(cells, 0.0);
    const bool walls = g.walls();
    if (walls)
      f.traction.assign(cells * d, 0.0);
    for (std::size_t k = 0; k < cells; ++k)
      {
        const double *s = &field[k * nc];
        double rho, tk, tc;
        detail::derive_point(s, norm, d, rho, &f.velocity[k * d], &f.kinetic[k * d * d], &f.collisional[k * d * d], tk,
                             tc);
        f.density[k] = rho;
        f.pressure[k] = (tk + tc) / d;
        f.temperature[k] = rho > 0 ? tk / (d * rho) : 0.0;
        if (walls)
          for (int a = 0; a < d; ++a)
            f.traction[k * d + a] = s[1 + d + 2 * d * d + a] * norm;
      }
    return f;
  }

  namespace
  {
    /// Mass, momentum, tr sum v v, tr collisional per cell: all that the p(w) scalars need.
    std::vector<double> trace_field(const GridBins &bins)
    {
      const int d = bins.geometry().dim, nc = bins.components(), nr = d + 3;
      const std::size_t cells = bins.size();
      std::vector<double> field(cells * nr);
      for (std::size_t k = 0; k < cells; ++k)
        {
          const double *s = &bins.data()[k * nc];
          double *r = &field[k * nr];
          for (int a = 0; a <= d; ++a)
            r[a] = s[a];
          r[d + 1] = r[d + 2] = 0;
          for (int a = 0; a < d; ++a)
            {
              r[d + 1] += s[1 + d + a * d + a];
              r[d + 2] += s[1 + d + d * d + a * d + a];
            }
        }
      return field;
    }

    /// The scalars of one width on the grid of `bins` (already merged for it), with `traces` its
    /// trace_field.
    GridScalars scalars_on(const GridBins &bins, const std::vector<double> &traces, KernelKind kind, double w,
                           const std::vector<std::array<double, 3>> &probes)
    {
      const GridGeometry &g = bins.geometry();
      const int d = g.dim, nc = bins.components(), nr = d + 3;
      const std::size_t cells = bins.size();
      const Kernel kernel(kind, w);
      std::vector<double> field = traces;
      convolve(field, nr, g, kernel);
      const double norm = 1.0 / (bins.weight() * bins.cell_volume());
      double mass = 0, p_v = 0, p_m = 0, pk_m = 0, pc_m = 0, t_m = 0, n_m = 0;
      for (std::size_t k = 0; k < cells; ++k)
        {
          const double *r = &field[k * nr];
          const double rho = r[0] * norm;
          double u2 = 0;
          if (rho > 0)
            for (int a = 0; a < d; ++a)
              u2 += (r[1 + a] * norm) * (r[1 + a] * norm) / rho;
          const double tk = r[d + 1] * norm - u2, tc = r[d + 2] * norm;
          mass += rho;
          p_v += (tk + tc) / d;
          p_m += rho * (tk + tc) / d;
          pk_m += rho * tk / d;
          pc_m += rho * tc / d;
          t_m += rho > 0 ? tk / d : 0.0; // rho T
          n_m += rho * rho;
        }
      GridScalars out;
      out.pressure_volume = p_v / double(cells);
      out.pressure_mass = p_m / mass;
      out.pressure_kinetic_mass = pk_m / mass;
      out.pressure_collisional_mass = pc_m / mass;
      out.temperature_mass = t_m / mass;
      out.density_mass = n_m / mass;
      // the full stress tensor at the probes: the smoothed sums of their cells by direct summation
      std::vector<std::vector<double>> weight(d);
      for (int a = 0; a < d; ++a)
        weight[a] = axis_weights(g, a, kernel);
      for (const auto &fraction : probes)
        {
          long centre[3] = {0, 0, 0};
          for (int a = 0; a < d; ++a)
            centre[a] = long(fraction[a] * g.cells[a]);
          std::vector<double> sum(nc, 0.0);
          const int reach[3] = {int(weight[0].size() / 2), int(weight[1].size() / 2),
                                d > 2 ? int(weight[2].size() / 2) : 0};
          for (int jz = -reach[2]; jz <= reach[2]; ++jz)
            for (int jy = -reach[1]; jy <= reach[1]; ++jy)
              for (int jx = -reach[0]; jx <= reach[0]; ++jx)
                {
                  const int j[3] = {jx, jy, jz};
                  double wt = 1;
                  std::size_t cell = 0;
                  for (int a = d - 1; a >= 0; --a)
                    {
                      long q = (centre[a] + j[a]) % g.cells[a];
                      if (q < 0)
                        q += g.cells[a];
                      cell = cell * g.cells[a] + std::size_t(q);
                      wt *= weight[a][j[a] + reach[a]];
                    }
                  const double *src = &bins.data()[cell * nc];
                  for (int c = 0; c < nc; ++c)
                    sum[c] += wt * src[c];
                }
          double rho, tk, tc;
          std::vector<double> u(d), kin(d * d), col(d * d);
          detail::derive_point(sum.data(), norm, d, rho, u.data(), kin.data(), col.data(), tk, tc);
          std::vector<double> tensor(d * d);
          for (int a = 0; a < d * d; ++a)
            tensor[a] = kin[a] + col[a];
          out.probe_tensors.push_back(std::move(tensor));
        }
      return out;
    }
  } // namespace

  std::vector<GridScalars> grid_scalars(const GridBins &fine, KernelKind kind, const std::vector<double> &widths,
                                        const std::vector<std::array<double, 3>> &probes)
  {
    // the merged grids and their trace fields are shared by the widths that use them
    std::vector<std::array<int, 3>> factors;
    std::vector<GridBins> merged;
    std::vector<std::vector<double>> traces;
    std::vector<GridScalars> out;
    for (double w : widths)
      {
        bool merge = false;
        const std::array<int, 3> factor = merge_factor(fine.geometry(), w, merge);
        std::size_t m = 0;
        while (m < factors.size() && factors[m] != factor)
          ++m;
        if (m == factors.size())
          {
            factors.push_back(factor);
            merged.push_back(merge ? fine.coarsened(factor) : fine);
            traces.push_back(trace_field(merged.back()));
          }
        out.push_back(scalars_on(merged[m], traces[m], kind, w, probes));
      }
    return out;
  }

  GridScalars grid_scalars(const GridBins &bins, KernelKind kind, double w, const std::vector<std::array<double, 3>> &probes)
  {
    return grid_scalars(bins, kind, std::vector<double>{w}, probes).front();
  }
} // namespace granscale::coupling
