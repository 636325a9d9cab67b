// The pointwise terms of the Navier-Stokes weak form (navier_stokes.cc): the volume integrand of
// each field's equation at a quadrature point, and the wall terms at a wall point, in any scalar type
// (double, or the dual numbers that give the exact Jacobian).  Free of deal.II.
#pragma once

#include "continuum/closures.h"
#include "continuum/dual.h"
#include "continuum/wall_laws.h"

#include <array>
#include <cmath>
#include <cstddef>

namespace granscale::continuum::flow_terms
{
  /// Index of field c's value, its gradient's j-th entry and its time derivative among the
  /// (dim + 2)^2 local variables of a quadrature point.
  template <int dim>
  constexpr int value_var(int c)
  {
    return c * (dim + 2);
  }
  template <int dim>
  constexpr int grad_var(int c, int j)
  {
    return c * (dim + 2) + 1 + j;
  }
  template <int dim>
  constexpr int rate_var(int c)
  {
    return c * (dim + 2) + dim + 1;
  }

  /// The value of a local variable (a dual number keeps its derivative seeds).
  inline void set_value(double &x, double v) { x = v; }
  template <int N>
  void set_value(Dual<N> &x, double v)
  {
    x.v = v;
  }

  /// The (dim + 2)^2 local variables of a quadrature point from the fields' values, gradients and
  /// time derivatives there.
  template <int dim, typename S, std::size_t N, typename Values, typename Gradients>
  void set_local_variables(std::array<S, N> &w, const Values &val, const Gradients &grad, const Values &rate)
  {
    for (int c = 0; c < dim + 2; ++c)
      {
        set_value(w[value_var<dim>(c)], val[c]);
        for (int j = 0; j < dim; ++j)
          set_value(w[grad_var<dim>(c, j)], grad[c][j]);
        set_value(w[rate_var<dim>(c)], rate[c]);
      }
  }

  /// The weak form at a point: residual of field c = F[c] phi + G[c] . grad phi.
  template <int dim, typename S>
  struct PointTerms
  {
    std::array<S, dim + 2> F;
    std::array<std::array<S, dim>, dim + 2> G;
    S dissipation;   ///< (d/2) n T zeta
    S bath_power;    ///< the bath's energy source
    S gravity_power; ///< n u . g
  };

  /// Fields: 0 = ln n, 1..dim = u, dim + 1 = ln T.  Conservation form:
  ///   mass:     d_t n + div(n u) = 0
  ///   momentum: d_t (n u) + div(n u u + P) = 0,  P = p I - eta (grad u + grad u^T - (2/d) div u I) - lambda div u I
  ///   energy:   d_t E + div((E I + P) u + q) + (d/2) n T zeta = 0,  E = n |u|^2/2 + (d/2) n T,
  ///             q = -kappa grad T - mu grad n.
  /// The bath of the driven gas (NavierStokesSettings::bath): friction 1/tau_b towards T_b; and
  /// the body force g per mass: momentum source n g, energy source n u . g.
  struct BodyForces
  {
    bool on = false;
    double temperature = 1, rate = 0; ///< T_b and 1/tau_b
    std::array<double, 3> gravity{};
  };

  /// The near-vacuum mass diffusivity D = L sqrt(T) x^4 / (1 + x^4), x = l / L, l the mean
  /// free path (1 / (sqrt(2) s_d n chi), s_2 = 2 sigma, s_3 = pi sigma^2) and L the vacuum
  /// length (NavierStokesSettings::vacuum_knudsen); 0 for L = 0.
  template <int dim, typename S>
  S vacuum_diffusivity(const ClosureSettings &cs, double length, const S &n, const S &T)
  {
    using std::sqrt;
    if (!(length > 0))
      return S(0.0);
    const double sigma = cs.diameter, cross = dim == 2 ? 2.0 * sigma : M_PI * sigma * sigma;
    const S chi = contact_value(cs, n * particle_volume(dim, sigma));
    const S inverse_x = std::sqrt(2.0) * cross * length * n * chi; // L / l
    const S y = inverse_x * inverse_x;
    return length * sqrt(T) / (1.0 + y * y);
  }

  template <int dim, typename S>
  PointTerms<dim, S> point_terms(const ClosureSettings &cs, const BodyForces &bath, double vacuum_length,
                                 const std::array<S, (dim + 2) * (dim + 2)> &w)
  {
    using std::exp;
    const S n = exp(w[value_var<dim>(0)]), T = exp(w[value_var<dim>(dim + 1)]);
    const S n_t = n * w[rate_var<dim>(0)], T_t = T * w[rate_var<dim>(dim + 1)];
    std::array<S, dim> u, u_t, grad_n, grad_T;
    std::array<std::array<S, dim>, dim> grad_u; // grad_u[i][j] = d_j u_i
    S div_u(0.0), u2(0.0);
    for (int i = 0; i < dim; ++i)
      {
        u[i] = w[value_var<dim>(1 + i)];
        u_t[i] = w[rate_var<dim>(1 + i)];
        grad_n[i] = n * w[grad_var<dim>(0, i)];
        grad_T[i] = T * w[grad_var<dim>(dim + 1, i)];
        for (int j = 0; j < dim; ++j)
          grad_u[i][j] = w[grad_var<dim>(1 + i, j)];
        div_u += grad_u[i][i];
        u2 += u[i] * u[i];
      }
    const Transport<S> t = transport(cs, n, T);
    const double d = dim;
    std::array<std::array<S, dim>, dim> P;
    for (int i = 0; i < dim; ++i)
      for (int j = 0; j < dim; ++j)
        {
          P[i][j] = -t.viscosity * (grad_u[i][j] + grad_u[j][i]);
          if (i == j)
            P[i][j] += t.pressure + (2.0 / d * t.viscosity - t.bulk_viscosity) * div_u;
        }
    PointTerms<dim, S> r;
    r.dissipation = 0.5 * d * n * T * t.cooling_rate;
    r.F[0] = n_t;
    // the near vacuum's drift toward mechanical equilibrium, u_d = -D (grad(n T) - n g) / (n T),
    // advects mass, momentum and energy alike (docs/models.md)
    std::array<S, dim> drift{};
    if (vacuum_length > 0)
      {
        const S diffusivity = vacuum_diffusivity<dim>(cs, vacuum_length, n, T);
        for (int j = 0; j < dim; ++j)
          drift[j] = -diffusivity * (w[grad_var<dim>(0, j)] + w[grad_var<dim>(dim + 1, j)] - bath.gravity[j] / T);
      }
    const S E = n * (0.5 * u2 + 0.5 * d * T);
    S E_t = n_t * (0.5 * u2 + 0.5 * d * T) + 0.5 * d * n * T_t;
    for (int i = 0; i < dim; ++i)
      {
        E_t += n * u[i] * u_t[i];
        r.F[1 + i] = n_t * u[i] + n * u_t[i];
        r.G[0][i] = -n * u[i];
        for (int j = 0; j < dim; ++j)
          r.G[1 + i][j] = -(n * u[i] * u[j] + P[i][j]);
        if (vacuum_length > 0)
          {
            r.G[0][i] -= n * drift[i];
            for (int j = 0; j < dim; ++j)
              r.G[1 + i][j] -= n * u[i] * drift[j];
          }
      }
    r.bath_power = S(0.0);
    if (bath.on)
      {
        // Langevin friction and noise: d<v>/dt = -<v>/tau_b, d<v^2>/dt = -2 <v^2>/tau_b + 2 d T_b/tau_b
        for (int i = 0; i < dim; ++i)
          r.F[1 + i] += bath.rate * n * u[i];
        r.bath_power = bath.rate * (d * n * (bath.temperature - T) - n * u2);
      }
    r.gravity_power = S(0.0);
    for (int i = 0; i < dim; ++i)
      if (bath.gravity[i] != 0.0)
        {
          r.F[1 + i] -= bath.gravity[i] * n;
          r.gravity_power += bath.gravity[i] * n * u[i];
        }
    r.F[dim + 1] = E_t + r.dissipation - r.bath_power - r.gravity_power;
    for (int j = 0; j < dim; ++j)
      {
        S flux = E * u[j] - t.conductivity * grad_T[j] - t.mu * grad_n[j];
        if (vacuum_length > 0)
          flux += E * drift[j];
        for (int i = 0; i < dim; ++i)
          flux += P[j][i] * u[i];
        r.G[dim + 1][j] = -flux;
      }
    return r;
  }

  /// The wall terms at a point of a wall: the boundary integrand (flux . n_out) of each field's
  /// equation, from the wall law at the gas state there.  Local variables: 0 = ln n, 1 = ln T,
  /// 2 .. dim = the tangential velocity (axes 0 .. dim - 2; the normal one vanishes on the wall).
  /// Momentum: the traction, along the slip; energy: its work on the slip less the law's flux of
  /// fluctuation energy into the gas (that flux includes the work, docs/models.md).
  template <int dim, typename S>
  struct WallTerms
  {
    std::array<S, dim + 2> F;
    S power; ///< energy into the gas
  };

  template <int dim, typename S>
  WallTerms<dim, S> wall_terms(const ClosureSettings &cs, const WallModel &wall, const std::array<S, dim + 1> &w)
  {
    using std::exp;
    using std::sqrt;
    const S n = exp(w[0]), T = exp(w[1]);
    S p, zeta;
    pressure_and_cooling(cs, n, T, p, zeta);
    WallTerms<dim, S> r;
    for (auto &f : r.F)
      f = S(0.0);
    S work(0.0);
    if (dim == 2)
      {
        // one tangential axis: the law's slip is signed (every law is odd in the slip)
        const WallFluxes<S> f = wall_fluxes(wall, dim, cs.diameter, p, T, w[2]);
        r.F[1] = f.traction;
        work = f.traction * w[2];
        r.power = f.energy_into_gas - work;
      }
    else
      {
        // the slip's magnitude; the traction along it (finite as the slip vanishes: the laws
        // allowed in 3D are linear in the slip)
        S s2(1e-300);
        for (int i = 0; i + 1 < dim; ++i)
          s2 += w[2 + i] * w[2 + i];
        const S slip = sqrt(s2);
        const WallFluxes<S> f = wall_fluxes(wall, dim, cs.diameter, p, T, slip);
        for (int i = 0; i + 1 < dim; ++i)
          {
            r.F[1 + i] = f.traction * w[2 + i] / slip;
            work += r.F[1 + i] * w[2 + i];
          }
        r.power = f.energy_into_gas - work;
      }
    r.F[dim + 1] = -r.power;
    return r;
  }

  /// The wall-term variable of field c (-1 for the normal velocity, which is zero on a wall).
  template <int dim>
  constexpr int wall_var(int c)
  {
    return c == 0 ? 0 : c == dim + 1 ? 1 : c < dim ? 1 + c : -1;
  }
} // namespace granscale::continuum::flow_terms
