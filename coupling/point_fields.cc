// Coarse-grained fields of point particles on a grid of cells; see point_fields.h.
#include "coupling/point_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granscale::coupling
{
  std::size_t PointGrid::size() const
  {
    std::size_t s = 1;
    for (int k = 0; k < dim; ++k)
      s *= std::size_t(cells[k]);
    return s;
  }

  std::array<double, 3> PointGrid::centre(std::size_t index) const
  {
    std::array<double, 3> x{};
    for (int k = 0; k < dim; ++k)
      {
        x[k] = (double(index % cells[k]) + 0.5) * spacing(k);
        index /= cells[k];
      }
    return x;
  }

  namespace
  {
    void check(const PointGrid &g)
    {
      if (g.dim < 1 || g.dim > 3)
        throw std::invalid_argument("point grid: dimension must be 1, 2 or 3");
      for (int k = 0; k < g.dim; ++k)
        if (g.cells[k] < 1 || !(g.box[k] > 0))
          throw std::invalid_argument("point grid: cells and box must be positive");
    }
  } // namespace

  PointFieldSums::PointFieldSums(const PointGrid &grid, const Kernel &kernel)
    : grid_(grid)
    , kernel_(kernel)
  {
    check(grid_);
    mass_.assign(grid_.size(), 0.0);
    momentum_.assign(grid_.size() * grid_.dim, 0.0);
    energy_.assign(grid_.size(), 0.0);
  }

  void PointFieldSums::add(const std::vector<double> &x, const std::vector<double> &v)
  {
    const PointGrid &g = grid_;
    const int d = g.dim;
    if (x.size() != v.size() || x.size() % d != 0)
      throw std::invalid_argument("particle fields: positions and velocities must both be N x dim");
    const std::size_t n_particles = x.size() / d;
    std::array<std::vector<int>, 3> index;
    std::array<std::vector<double>, 3> weight;
    for (std::size_t i = 0; i < n_particles; ++i)
      {
        // the cells within the support along each axis, with their kernel values (nearest image
        // along periodic axes; across a wall only the cells inside)
        for (int k = 0; k < d; ++k)
          {
            index[k].clear();
            weight[k].clear();
            const double h = g.spacing(k), L = g.box[k];
            const bool periodic = g.periodic(k);
            const double xi = periodic ? x[i * d + k] - L * std::floor(x[i * d + k] / L)
                                       : std::min(L, std::max(0.0, x[i * d + k]));
            int lo = int(std::floor((xi - kernel_.support()) / h - 0.5)),
                hi = int(std::ceil((xi + kernel_.support()) / h - 0.5));
            if (!periodic)
              {
                lo = std::max(lo, 0);
                hi = std::min(hi, g.cells[k] - 1);
              }
            for (int c = lo; c <= hi && c - lo < g.cells[k]; ++c)
              {
                double r = (c + 0.5) * h - xi;
                if (periodic)
                  r -= L * std::round(r / L);
                const double w = kernel_.value(r);
                if (w == 0.0)
                  continue;
                index[k].push_back(periodic ? ((c % g.cells[k]) + g.cells[k]) % g.cells[k] : c);
                weight[k].push_back(w);
              }
            // each particle's weights sum to 1 over the cells (times the spacing): the mass and
            // momentum sum rules hold to round-off whatever the kernel's discretisation error
            double sum = 0;
            for (double w : weight[k])
              sum += w * h;
            if (!(sum > 0))
              {
                // a kernel narrower than the cells that misses every centre: the particle's cell
                index[k].assign(1, std::min(g.cells[k] - 1, std::max(0, int(std::floor(xi / h)) % g.cells[k])));
                weight[k].assign(1, 1.0);
                sum = h;
              }
            for (double &w : weight[k])
              w /= sum;
          }
        double speed2 = 0;
        for (int k = 0; k < d; ++k)
          speed2 += v[i * d + k] * v[i * d + k];
        const std::size_t ny = d > 1 ? index[1].size() : 1, nz = d > 2 ? index[2].size() : 1;
        for (std::size_t c = 0; c < nz; ++c)
          for (std::size_t b = 0; b < ny; ++b)
            for (std::size_t a = 0; a < index[0].size(); ++a)
              {
                const double w = weight[0][a] * (d > 1 ? weight[1][b] : 1.0) * (d > 2 ? weight[2][c] : 1.0);
                std::size_t cell = index[0][a];
                if (d > 1)
                  cell += std::size_t(g.cells[0]) * index[1][b];
                if (d > 2)
                  cell += std::size_t(g.cells[0]) * g.cells[1] * index[2][c];
                mass_[cell] += w;
                for (int k = 0; k < d; ++k)
                  momentum_[cell * d + k] += w * v[i * d + k];
                energy_[cell] += w * speed2;
              }
      }
    ++snapshots_;
  }

  GridFlow PointFieldSums::fields() const
  {
    const int d = grid_.dim;
    const std::size_t cells = grid_.size();
    const double scale = snapshots_ > 0 ? 1.0 / snapshots_ : 0.0;
    GridFlow f;
    f.grid = grid_;
    f.n.resize(cells);
    f.u.assign(cells * d, 0.0);
    f.T.assign(cells, 0.0);
    for (std::size_t c = 0; c < cells; ++c)
      {
        f.n[c] = scale * mass_[c];
        if (!(mass_[c] > 0))
          continue;
        double u2 = 0;
        for (int k = 0; k < d; ++k)
          {
            f.u[c * d + k] = momentum_[c * d + k] / mass_[c];
            u2 += f.u[c * d + k] * f.u[c * d + k];
          }
        f.T[c] = std::max(0.0, (energy_[c] - mass_[c] * u2) / (d * mass_[c]));
      }
    return f;
  }

  GridFlow particle_fields(const PointGrid &g, const std::vector<double> &x, const std::vector<double> &v,
                           const Kernel &kernel)
  {
    PointFieldSums sums(g, kernel);
    sums.add(x, v);
    return sums.fields();
  }

  double interpolate(const PointGrid &g, const std::vector<double> &field, int components, int comp,
                     const std::array<double, 3> &x)
  {
    std::array<int, 3> i0{}, i1{};
    std::array<double, 3> t{};
    for (int k = 0; k < g.dim; ++k)
      {
        const double s = x[k] / g.spacing(k) - 0.5;
        if (g.periodic(k))
          {
            const double f = std::floor(s);
            t[k] = s - f;
            i0[k] = ((int(f) % g.cells[k]) + g.cells[k]) % g.cells[k];
            i1[k] = (i0[k] + 1) % g.cells[k];
          }
        else
          {
            const double c = std::min(double(g.cells[k] - 1), std::max(0.0, s));
            i0[k] = std::min(g.cells[k] - 1, int(std::floor(c)));
            i1[k] = std::min(g.cells[k] - 1, i0[k] + 1);
            t[k] = c - i0[k];
          }
      }
    double sum = 0;
    for (int corner = 0; corner < (1 << g.dim); ++corner)
      {
        double w = 1;
        std::size_t cell = 0, stride = 1;
        for (int k = 0; k < g.dim; ++k)
          {
            const bool up = (corner >> k) & 1;
            w *= up ? t[k] : 1.0 - t[k];
            cell += stride * std::size_t(up ? i1[k] : i0[k]);
            stride *= g.cells[k];
          }
        sum += w * field[cell * components + comp];
      }
    return sum;
  }

  FlowDifference rms_difference(const GridFlow &a, const GridFlow &b, const std::vector<bool> &use)
  {
    const int d = b.grid.dim;
    const std::size_t cells = b.grid.size();
    if (a.n.size() != cells || a.u.size() != cells * d || a.T.size() != cells)
      throw std::invalid_argument("rms difference: the two flows are on different grids");
    if (!use.empty() && use.size() != cells)
      throw std::invalid_argument("rms difference: the selection is not one flag per cell");
    double mass = 0, nT = 0;
    FlowDifference r;
    for (std::size_t c = 0; c < cells; ++c)
      if (use.empty() || use[c])
        {
          mass += b.n[c];
          nT += b.n[c] * b.T[c];
          ++r.cells;
          r.n += (a.n[c] - b.n[c]) * (a.n[c] - b.n[c]);
          r.T += (a.T[c] - b.T[c]) * (a.T[c] - b.T[c]);
          for (int k = 0; k < d; ++k)
            r.u += (a.u[c * d + k] - b.u[c * d + k]) * (a.u[c * d + k] - b.u[c * d + k]);
        }
    if (r.cells == 0 || !(mass > 0))
      {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        r.n = r.u = r.T = nan;
        return r;
      }
    const double count = double(r.cells), mean_n = mass / count, mean_T = nT / mass;
    r.n = std::sqrt(r.n / count) / mean_n;
    r.u = std::sqrt(r.u / count / mean_T);
    r.T = std::sqrt(r.T / count) / mean_T;
    return r;
  }
} // namespace granscale::coupling
