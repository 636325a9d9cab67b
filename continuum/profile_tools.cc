// The isothermal hydrostatic profile; see profile_tools.h.
#include "continuum/profile_tools.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granscale::continuum::detail
{
  std::vector<double> graded_cell_sizes(double length, int cells, double grading, bool both_ends)
  {
    const int nc = cells;
    std::vector<double> sizes(nc);
    const double ratio = grading;
    if (both_ends)
      {
        const int half = (nc + 1) / 2;
        const double q = half > 1 ? std::pow(ratio, 1.0 / (half - 1)) : 1.0;
        for (int i = 0; i < nc; ++i)
          sizes[i] = std::pow(q, std::min(i, nc - 1 - i));
      }
    else
      {
        const double q = nc > 1 ? std::pow(ratio, 1.0 / (nc - 1)) : 1.0;
        for (int i = 0; i < nc; ++i)
          sizes[i] = std::pow(q, i);
      }
    double sum = 0;
    for (double h : sizes)
      sum += h;
    for (double &h : sizes)
      h *= length / sum;
    return sizes;
  }

  std::vector<double> cell_sizes(const Steady1dSettings &s)
  {
    return graded_cell_sizes(s.height, s.cells, s.grading, s.top.kind != WallModel::Kind::open);
  }

  bool isothermal_profile(const Steady1dSettings &s, double T, const std::vector<double> &ys,
                          std::vector<double> &psi)
  {
    const Gravity g = gravity_of(s);
    const double numax = maximum_solid_fraction(s.closure), v1 = particle_volume(dim, s.closure.diameter);
    // d psi / dy = -g_y / (dp/dn) at fixed T, integrated downward from psi_top.
    auto slope = [&](double ps) {
      using D1 = Dual<1>;
      D1 p, z;
      pressure_and_cooling(s.closure, exp(D1::variable(ps, 0)), D1(T), p, z);
      return -g.y * std::exp(ps) / p.d[0];
    };
    const int steps = 200;
    const double h = s.height / steps;
    auto integrate = [&](double psi_top, std::vector<double> &grid) {
      grid.assign(steps + 1, 0.0);
      grid[steps] = psi_top;
      double ps = psi_top;
      for (int k = steps; k > 0; --k)
        {
          const double k1 = slope(ps), k2 = slope(ps - 0.5 * h * k1), k3 = slope(ps - 0.5 * h * k2),
                       k4 = slope(ps - h * k3);
          ps -= h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
          if (!std::isfinite(ps) || std::exp(ps) * v1 >= numax)
            return std::numeric_limits<double>::infinity();
          grid[k - 1] = ps;
        }
      double m = 0;
      for (int k = 0; k < steps; ++k)
        m += 0.5 * h * (std::exp(grid[k]) + std::exp(grid[k + 1]));
      return m;
    };
    std::vector<double> grid;
    // Root of ln M(psi_top) = ln M_target: Illinois regula falsi in psi_top, which is nearly
    // linear (exactly so for a dilute top), safeguarded by the bracket.
    const double target = std::log(s.mass_per_width);
    double lo = -200.0, hi = std::log(numax / v1) - 1e-9;
    double f_lo = std::log(integrate(lo, grid)) - target;
    if (!(f_lo < 0))
      return false;
    double f_hi = std::log(integrate(hi, grid)) - target;
    if (!std::isfinite(f_hi))
      f_hi = 50.0;
    int side = 0;
    double x = lo;
    for (int it = 0; it < 100 && hi - lo > 1e-10; ++it)
      {
        x = f_hi > 0 && f_hi < 50.0 ? lo - f_lo * (hi - lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
        if (!(x > lo && x < hi))
          x = 0.5 * (lo + hi);
        double f = std::log(integrate(x, grid)) - target;
        if (!std::isfinite(f))
          f = 50.0;
        if (std::abs(f) < 1e-12)
          break;
        if (f > 0)
          {
            hi = x;
            f_hi = f;
            if (side == 1)
              f_lo *= 0.5;
            side = 1;
          }
        else
          {
            lo = x;
            f_lo = f;
            if (side == -1 && f_hi < 50.0)
              f_hi *= 0.5;
            side = -1;
          }
      }
    if (!std::isfinite(integrate(x, grid)))
      return false;
    psi.resize(ys.size());
    for (std::size_t k = 0; k < ys.size(); ++k)
      {
        const double x = std::clamp(ys[k] / h, 0.0, double(steps));
        const int i = std::min(int(x), steps - 1);
        psi[k] = grid[i] + (x - i) * (grid[i + 1] - grid[i]);
      }
    return true;
  }

} // namespace granscale::continuum::detail
