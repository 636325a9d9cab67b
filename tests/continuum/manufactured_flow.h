// Manufactured solutions of the 2D/3D granular Navier-Stokes equations, in a
// periodic box and between walls with gravity, and their forcing, shared by
// tests/continuum/test_navier_stokes*.cc and benchmarks/navier_stokes_work_precision.cc.
#pragma once

#include "continuum/closures.h"
#include "continuum/dual.h"
#include "continuum/navier_stokes.h"

#include <array>
#include <cmath>

namespace granscale::continuum::test_flows
{
  /// The closure of disks of `kind` and restitution `restitution` (the other settings default).
  inline ClosureSettings disks(ClosureKind kind, double restitution)
  {
    ClosureSettings c;
    c.kind = kind;
    c.dimension = 2;
    c.restitution = restitution;
    return c;
  }

  /// The settings every manufactured run shares: FE_Q(degree), t = 0 .. 0.5 at rtol 1e-9, the exact
  /// state as initial state, exact solution and forcing of `m`.
  template <typename M>
  NavierStokesSettings manufactured_run(const M &m, int dim, unsigned int degree)
  {
    NavierStokesSettings s;
    s.dimension = dim;
    s.closure = m.closure;
    s.degree = degree;
    s.relative_tolerance = 1e-9;
    s.absolute_tolerance = 1e-11;
    s.end_time = 0.5;
    s.output_interval = 0.5;
    s.initial_state = [m](const std::array<double, 3> &x) { return m.exact(x, 0.0); };
    s.exact = [m](const std::array<double, 3> &x, double t) { return m.exact(x, t); };
    s.source = [m](const std::array<double, 3> &x, double t) { return m.source(x, t); };
    return s;
  }

  /// The strong form of the equations (docs/models.md) at (p, t) for the fields of `m` (a type with
  /// `closure`, `gravity` and a template `fields(x, n, u, T)` of (x, t)), written out with dual
  /// numbers: second derivatives of the fields, then the divergence of the fluxes with the closures.
  /// `source`: what the exact fields leave over (mass, momentum x, y, z, energy), the forcing that
  /// makes them a solution; `flux[c][j]`: the flux of equation c along axis j.
  template <int dim, typename M>
  void strong_form(const M &m, const std::array<double, 3> &p, double t, std::array<double, 5> &s,
                   std::array<std::array<double, 3>, 5> &flux)
  {
    using D1 = Dual<dim + 1>;
    using D2 = Dual<dim + 1, D1>;
    std::array<D2, dim + 1> x;
    for (int k = 0; k <= dim; ++k)
      {
        x[k].v = D1::variable(k < dim ? p[k] : t, k);
        x[k].d[k] = D1(1.0);
      }
    D2 n2, T2;
    std::array<D2, dim> u2;
    m.fields(x, n2, u2, T2);
    // d_k f as a function of (x, t): value f.v.d[k], derivatives f.d[j].d[k]
    auto gradient = [](const D2 &f, int k) {
      D1 g(f.v.d[k]);
      for (int j = 0; j <= dim; ++j)
        g.d[j] = f.d[j].d[k];
      return g;
    };
    const D1 n = n2.v, T = T2.v;
    std::array<D1, dim> u;
    for (int i = 0; i < dim; ++i)
      u[i] = u2[i].v;
    const Transport<D1> c = transport(m.closure, n, T);
    D1 div_u(0.0), u_sq(0.0);
    for (int i = 0; i < dim; ++i)
      {
        div_u += gradient(u2[i], i);
        u_sq += u[i] * u[i];
      }
    const double d = dim;
    std::array<std::array<D1, dim>, dim> P;
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j)
        {
          P[i][j] = -c.viscosity * (gradient(u2[i], j) + gradient(u2[j], i));
          if (i == j)
            P[i][j] += c.pressure + (2.0 / d * c.viscosity - c.bulk_viscosity) * div_u;
        }
    const D1 E = n * (0.5 * u_sq + 0.5 * d * T);
    s = {};
    flux = {};
    s[0] = n.d[dim];
    s[4] = E.d[dim] + 0.5 * d * (n * T * c.cooling_rate).v;
    for (int j = 0; j < dim; ++j)
      {
        s[0] += (n * u[j]).d[j];
        flux[0][j] = (n * u[j]).v;
        D1 q = -c.conductivity * gradient(T2, j) - c.mu * gradient(n2, j);
        D1 energy_flux = E * u[j] + q;
        for (int i = 0; i < dim; ++i)
          energy_flux += P[j][i] * u[i];
        s[4] += energy_flux.d[j];
        flux[4][j] = energy_flux.v;
        s[4] -= m.gravity[j] * (n * u[j]).v;
      }
    for (int i = 0; i < dim; ++i)
      {
        s[1 + i] = (n * u[i]).d[dim] - m.gravity[i] * n.v;
        for (int j = 0; j < dim; ++j)
          {
            s[1 + i] += (n * u[i] * u[j] + P[i][j]).d[j];
            flux[1 + i][j] = (n * u[i] * u[j] + P[i][j]).v;
          }
      }
  }

  /// A manufactured solution in a periodic box of side L (every field varies in space and time) and its
  /// forcing, from the strong form of the equations (docs/models.md) written out here with dual
  /// numbers: second derivatives of the fields, then the divergence of the fluxes with the closures.
  template <int dim>
  struct Manufactured
  {
    ClosureSettings closure;
    double L = 10.0, n0 = 0.1 / (M_PI / 4.0);
    std::array<double, 3> gravity{};

    template <typename S>
    void fields(const std::array<S, dim + 1> &x, S &n, std::array<S, dim> &u, S &T) const
    {
      using std::cos;
      using std::sin;
      const double k = 2 * M_PI / L;
      const S &t = x[dim];
      n = n0 * (1.0 + 0.2 * sin(k * x[0] + t) * cos(k * x[1]));
      T = 1.0 + 0.25 * cos(k * x[0]) * sin(k * x[1] - t);
      for (int i = 0; i < dim; ++i)
        u[i] = 0.2 * sin(k * x[(i + 1) % dim] + 0.5 * t) + 0.05 * i;
      if (dim == 3)
        {
          n = n * (1.0 + 0.1 * cos(k * x[2]));
          T = T + 0.1 * sin(k * x[2] + t);
        }
    }

    FlowState exact(const std::array<double, 3> &p, double t) const
    {
      std::array<double, dim + 1> x{};
      for (int i = 0; i < dim; ++i)
        x[i] = p[i];
      x[dim] = t;
      FlowState f;
      std::array<double, dim> u;
      fields(x, f.n, u, f.T);
      for (int i = 0; i < dim; ++i)
        f.u[i] = u[i];
      return f;
    }

    std::array<double, 5> source(const std::array<double, 3> &p, double t) const
    {
      std::array<double, 5> s;
      std::array<std::array<double, 3>, 5> flux;
      strong_form<dim>(*this, p, t, s, flux);
      return s;
    }
  };

  /// The periodic box of `m` on `cells` cells per side of FE_Q(degree), from the exact state at t = 0
  /// to t = 0.5 with its forcing and the L2 errors recorded (rtol 1e-9).
  template <int dim>
  NavierStokesSettings manufactured_settings(const Manufactured<dim> &m, unsigned int cells, unsigned int degree)
  {
    NavierStokesSettings s = manufactured_run(m, dim, degree);
    s.box = {{m.L, m.L, m.L}};
    s.cells = {{cells, cells, cells}};
    return s;
  }
} // namespace granscale::continuum::test_flows

namespace granscale::continuum::test_flows
{
  /// A manufactured solution in 2D between walls at y = 0 and y = H, periodic in x over L, under
  /// gravity: every field varies in x, y and t, the normal velocity vanishes on the walls and the
  /// tangential one slips there; the wall laws act at the exact state and the boundary data make up
  /// the difference to the exact flux.
  struct WalledManufactured
  {
    ClosureSettings closure;
    double L = 10.0, H = 10.0, n0 = 0.1 / (M_PI / 4.0);
    std::array<double, 3> gravity{{0.0, -0.05, 0.0}};
    WallModel bottom, top;

    template <typename S>
    void fields(const std::array<S, 3> &x, S &n, std::array<S, 2> &u, S &T) const
    {
      using std::cos;
      using std::sin;
      const double k = 2 * M_PI / L, K = M_PI / H;
      const S &t = x[2];
      n = n0 * (1.0 + 0.2 * sin(k * x[0] + t) * cos(K * x[1])) * (1.0 - 0.02 * x[1]);
      T = 1.0 + 0.25 * cos(k * x[0]) * sin(K * x[1] - t) + 0.02 * x[1];
      u[0] = 0.2 * sin(K * x[1] + 0.5 * t) + 0.05 * cos(k * x[0]);
      u[1] = 0.2 * sin(k * x[0] + 0.5 * t) * sin(K * x[1]);
    }

    FlowState exact(const std::array<double, 3> &p, double t) const
    {
      const std::array<double, 3> x{{p[0], p[1], t}};
      FlowState f;
      std::array<double, 2> u;
      fields(x, f.n, u, f.T);
      f.u = {{u[0], u[1], 0.0}};
      return f;
    }

    std::array<double, 5> source(const std::array<double, 3> &p, double t) const
    {
      std::array<double, 5> s;
      std::array<std::array<double, 3>, 5> flux;
      strong_form<2>(*this, p, t, s, flux);
      return s;
    }

    /// The wall terms of the law at the exact state (traction; its work less the energy into the
    /// gas) less the exact flux through the wall (flux . n_out), at a point of either wall.
    std::array<double, 5> boundary_source(const std::array<double, 3> &p, double t) const
    {
      std::array<double, 5> s;
      std::array<std::array<double, 3>, 5> flux;
      strong_form<2>(*this, p, t, s, flux);
      const bool on_top = p[1] > 0.5 * H;
      const double normal = on_top ? 1.0 : -1.0;
      const FlowState e = exact(p, t);
      double pressure, zeta;
      pressure_and_cooling(closure, e.n, e.T, pressure, zeta);
      const WallFluxes<double> law = wall_fluxes(on_top ? top : bottom, 2, closure.diameter, pressure, e.T, e.u[0]);
      std::array<double, 5> b{};
      b[1] = law.traction - flux[1][1] * normal;
      b[4] = law.traction * e.u[0] - law.energy_into_gas - flux[4][1] * normal;
      return b;
    }
  };

  /// The walled manufactured flow on cells x cells of FE_Q(degree), t = 0 .. 0.5 (rtol 1e-9).
  inline NavierStokesSettings walled_manufactured_settings(const WalledManufactured &m, unsigned int cells,
                                                           unsigned int degree)
  {
    NavierStokesSettings s = manufactured_run(m, 2, degree);
    s.box = {{m.L, m.H, 0.0}};
    s.cells = {{cells, cells, 1}};
    s.walls = true;
    s.bottom = m.bottom;
    s.top = m.top;
    s.gravity = m.gravity;
    s.boundary_source = [m](const std::array<double, 3> &x, double t) { return m.boundary_source(x, t); };
    return s;
  }
} // namespace granscale::continuum::test_flows
