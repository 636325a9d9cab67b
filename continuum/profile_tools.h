// Pieces shared by the steady and the transient 1D solvers, without deal.II:
// gravity components, wall fluxes at the state of the boundary unknowns, and
// the isothermal hydrostatic profile used for initial states.
#pragma once

#include "continuum/steady_1d.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace granscale::continuum::detail
{
  constexpr int dim = 2; // the 1D problems are for disks

  /// Linear interpolation of f(x) (x increasing), constant beyond the ends.
  inline double interpolate_linear(const std::vector<double> &x, const std::vector<double> &f, double at)
  {
    if (at <= x.front())
      return f.front();
    if (at >= x.back())
      return f.back();
    const std::size_t i = std::upper_bound(x.begin(), x.end(), at) - x.begin();
    const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
    return (1.0 - w) * f[i - 1] + w * f[i];
  }

  struct Gravity
  {
    double x, y; // body force per mass: +x along the flow, -y (toward the bottom) has magnitude y
  };

  inline Gravity gravity_of(const Steady1dSettings &s)
  {
    const double a = s.inclination_degrees * M_PI / 180.0;
    if (s.problem == Steady1dSettings::Problem::vibrated_bed)
      return {0.0, s.gravity * std::sin(a)};
    return {s.gravity * std::sin(a), s.gravity * std::cos(a)};
  }

  template <typename S>
  WallFluxes<S> boundary(const Steady1dSettings &s, const WallModel &wall, const S &psi, const S &theta,
                         const S &u)
  {
    using std::exp;
    S p, zeta;
    const S T = exp(theta);
    pressure_and_cooling(s.closure, S(exp(psi)), T, p, zeta);
    return wall_fluxes(wall, dim, s.closure.diameter, p, T, u);
  }

  /// Cell sizes along a wall-normal axis of `length`: geometric grading toward both ends (toward the
  /// start only unless `both_ends`), the largest cell `grading` times the smallest.  The 1D meshes
  /// and the walled axis of the 2D/3D Navier-Stokes mesh.
  std::vector<double> graded_cell_sizes(double length, int cells, double grading, bool both_ends);

  /// Cell sizes of the 1D mesh: graded toward the walls (toward the floor only for an open top).
  std::vector<double> cell_sizes(const Steady1dSettings &s);

  /// Isothermal hydrostatic profile ln n(y) on `ys` (increasing) with mass M, at temperature T.
  /// Returns false if no such profile exists below the closure's maximum packing.
  bool isothermal_profile(const Steady1dSettings &s, double T, const std::vector<double> &ys,
                          std::vector<double> &psi);
} // namespace granscale::continuum::detail
