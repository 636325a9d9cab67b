// Coarse-grained fields of point particles on a periodic grid; see point_fields.h.
#include "coupling/point_fields.h"

#include <cmath>
#include <stdexcept>

namespace granscale::coupling
{
  std::size_t PeriodicGrid::size() const
  {
    std::size_t s = 1;
    for (int k = 0; k < dim; ++k)
      s *= std::size_t(cells[k]);
    return s;
  }

  std::array<double, 3> PeriodicGrid::centre(std::size_t index) const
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
    void check(const PeriodicGrid &g)
    {
      if (g.dim < 1 || g.dim > 3)
        throw std::invalid_argument("periodic grid: dimension must be 1, 2 or 3");
      for (int k = 0; k < g.dim; ++k)
        if (g.cells[k] < 1 || !(g.box[k] > 0))
          throw std::invalid_argument("periodic grid: cells and box must be positive");
    }

  } // namespace

  GridFlow particle_fields(const PeriodicGrid &g, const std::vector<double> &x, const std::vector<double> &v,
                           const Kernel &kernel)
  {
    check(g);
    const int d = g.dim;
    if (x.size() != v.size() || x.size() % d != 0)
      throw std::invalid_argument("particle fields: positions and velocities must both be N x dim");
    const std::size_t n_particles = x.size() / d, cells = g.size();
    std::vector<double> mass(cells, 0.0), momentum(cells * d, 0.0), energy(cells, 0.0);
    std::array<std::vector<int>, 3> index;
    std::array<std::vector<double>, 3> weight;
    for (std::size_t i = 0; i < n_particles; ++i)
      {
        // the cells within the support along each axis, with their kernel values (nearest image)
        for (int k = 0; k < d; ++k)
          {
            index[k].clear();
            weight[k].clear();
            const double h = g.spacing(k), L = g.box[k];
            const double xi = x[i * d + k] - L * std::floor(x[i * d + k] / L);
            const int lo = int(std::floor((xi - kernel.support()) / h - 0.5)),
                      hi = int(std::ceil((xi + kernel.support()) / h - 0.5));
            for (int c = lo; c <= hi && c - lo < g.cells[k]; ++c)
              {
                double r = (c + 0.5) * h - xi;
                r -= L * std::round(r / L);
                const double w = kernel.value(r);
                if (w == 0.0)
                  continue;
                index[k].push_back(((c % g.cells[k]) + g.cells[k]) % g.cells[k]);
                weight[k].push_back(w);
              }
            // each particle's weights sum to 1 over the cells (times the spacing): the mass and
            // momentum sum rules hold to round-off whatever the kernel's discretisation error
            double sum = 0;
            for (double w : weight[k])
              sum += w * h;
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
                mass[cell] += w;
                for (int k = 0; k < d; ++k)
                  momentum[cell * d + k] += w * v[i * d + k];
                energy[cell] += w * speed2;
              }
      }
    GridFlow f;
    f.grid = g;
    f.n = mass;
    f.u.assign(cells * d, 0.0);
    f.T.assign(cells, 0.0);
    for (std::size_t c = 0; c < cells; ++c)
      if (mass[c] > 0)
        {
          double u2 = 0;
          for (int k = 0; k < d; ++k)
            {
              f.u[c * d + k] = momentum[c * d + k] / mass[c];
              u2 += f.u[c * d + k] * f.u[c * d + k];
            }
          f.T[c] = std::max(0.0, (energy[c] - mass[c] * u2) / (d * mass[c]));
        }
    return f;
  }

  double interpolate(const PeriodicGrid &g, const std::vector<double> &field, int components, int comp,
                     const std::array<double, 3> &x)
  {
    std::array<int, 3> i0{}, i1{};
    std::array<double, 3> t{};
    for (int k = 0; k < g.dim; ++k)
      {
        const double s = x[k] / g.spacing(k) - 0.5, f = std::floor(s);
        t[k] = s - f;
        i0[k] = ((int(f) % g.cells[k]) + g.cells[k]) % g.cells[k];
        i1[k] = (i0[k] + 1) % g.cells[k];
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

  FlowDifference rms_difference(const GridFlow &a, const GridFlow &b)
  {
    const int d = b.grid.dim;
    const std::size_t cells = b.grid.size();
    if (a.n.size() != cells || a.u.size() != cells * d || a.T.size() != cells)
      throw std::invalid_argument("rms difference: the two flows are on different grids");
    double mass = 0, nT = 0;
    for (std::size_t c = 0; c < cells; ++c)
      {
        mass += b.n[c];
        nT += b.n[c] * b.T[c];
      }
    const double mean_n = mass / cells, mean_T = nT / mass;
    FlowDifference r;
    for (std::size_t c = 0; c < cells; ++c)
      {
        r.n += (a.n[c] - b.n[c]) * (a.n[c] - b.n[c]);
        r.T += (a.T[c] - b.T[c]) * (a.T[c] - b.T[c]);
        for (int k = 0; k < d; ++k)
          r.u += (a.u[c * d + k] - b.u[c * d + k]) * (a.u[c * d + k] - b.u[c * d + k]);
      }
    r.n = std::sqrt(r.n / cells) / mean_n;
    r.u = std::sqrt(r.u / cells / mean_T);
    r.T = std::sqrt(r.T / cells) / mean_T;
    return r;
  }
} // namespace granscale::coupling
