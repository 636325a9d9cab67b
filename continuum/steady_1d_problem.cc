// The steady 1D problem's weak form, its residual and Jacobian, and the initial guess; see
// steady_1d_problem.h and docs/models.md ("Continuum model").
#include "continuum/steady_1d_problem.h"

#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace granscale::continuum::steady_1d_detail
{
  namespace
  {
    using D6 = Dual<6>;

    /// The weak form is sum_c integral (G_c v_c' + F_c v_c) dy + boundary terms, with the local
    /// variables w = (ln n, (ln n)', ln T, (ln T)', u, u').
    template <typename S>
    struct Integrand
    {
      std::array<S, 3> G, F;
    };

    template <typename S>
    Integrand<S> integrand(const Steady1dSettings &s, const Gravity &g, const std::array<S, 6> &w)
    {
      using std::exp;
      using S2 = Dual<2, S>;
      const S2 psi2 = S2::variable(w[0], 0), theta2 = S2::variable(w[2], 1);
      S2 p2, zeta2;
      pressure_and_cooling(s.closure, S2(exp(psi2)), S2(exp(theta2)), p2, zeta2);
      const S dp = p2.d[0] * w[1] + p2.d[1] * w[3]; // dp/dy
      const S n = exp(w[0]), T = exp(w[2]);
      const Transport<S> t = transport(s.closure, n, T);
      Integrand<S> r;
      r.G[0] = dp + g.y * n; // hydrostatic balance, tested with v'
      r.F[0] = S(0.0);
      r.G[1] = t.conductivity * T * w[3] + t.mu * n * w[1]; // -q
      r.F[1] = 0.5 * dim * t.cooling_rate * n * T - t.viscosity * w[5] * w[5];
      r.G[2] = t.viscosity * w[5]; // shear stress
      r.F[2] = -g.x * n;
      return r;
    }

    /// Sum of the absolute values of the terms of each equation at one point (for scaling).
    Integrand<double> term_sizes(const Steady1dSettings &s, const Gravity &g, const dealii::Vector<double> &v,
                                 const std::vector<dealii::Tensor<1, 1>> &dv, int nc)
    {
      const double n = std::exp(v[0]), T = std::exp(v[1]), du = nc == 3 ? dv[2][0] : 0.0;
      const Transport<double> t = transport(s.closure, n, T);
      Integrand<double> r;
      r.G[0] = std::abs(g.y * n) + std::abs(t.pressure * dv[0][0]) + std::abs(t.pressure * dv[1][0]);
      r.F[0] = 0;
      r.G[1] = std::abs(t.conductivity * T * dv[1][0]) + std::abs(t.mu * n * dv[0][0]);
      r.F[1] = std::abs(0.5 * dim * t.cooling_rate * n * T) + std::abs(t.viscosity * du * du);
      r.G[2] = std::abs(t.viscosity * du);
      r.F[2] = std::abs(g.x * n);
      return r;
    }
  } // namespace

  Assembler::Assembler(const Discretisation &d, const Steady1dSettings &s)
    : disc(d), settings(s), g(gravity_of(s)), quadrature(s.degree + 2)
  {
    if (s.manufactured)
      {
        // Mass of the exact solution, by a quadrature finer than the residual's.
        dealii::QGauss<1> fine(s.degree + 4);
        dealii::FEValues<1> fv(d.fe, fine, dealii::update_quadrature_points | dealii::update_JxW_values);
        for (const auto &cell : d.dof_handler.active_cell_iterators())
          {
            fv.reinit(cell);
            for (unsigned int q = 0; q < fine.size(); ++q)
              exact_mass += std::exp(s.manufactured(fv.quadrature_point(q)[0])[0].v) * fv.JxW(q);
          }
      }
  }

  bool Assembler::assemble(const dealii::Vector<double> &U, dealii::Vector<double> &R,
                           dealii::SparseMatrix<double> *J, dealii::Vector<double> *magnitude, bool with_walls) const
  {
    const auto &fe = disc.fe;
    const unsigned int nd = fe.n_dofs_per_cell(), nq = quadrature.size();
    const int nc = disc.components;
    dealii::FEValues<1> fv(fe, quadrature,
                           dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                             dealii::update_JxW_values);
    std::vector<dealii::Vector<double>> values(nq, dealii::Vector<double>(nc));
    std::vector<std::vector<dealii::Tensor<1, 1>>> grads(nq, std::vector<dealii::Tensor<1, 1>>(nc));
    std::vector<dealii::types::global_dof_index> local(nd);
    dealii::Vector<double> cell_r(nd), cell_m(nd);
    dealii::FullMatrix<double> cell_j(nd, nd);
    std::vector<double> mass_jac(U.size(), 0.0);
    double mass = 0;
    R = 0;
    if (J)
      *J = 0;
    if (magnitude)
      *magnitude = 0;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        fv.reinit(cell);
        cell->get_dof_indices(local);
        fv.get_function_values(U, values);
        fv.get_function_gradients(U, grads);
        cell_r = 0;
        cell_m = 0;
        cell_j = 0;
        for (unsigned int q = 0; q < nq; ++q)
          {
            std::array<D6, 6> w;
            for (int c = 0; c < 3; ++c)
              {
                const double val = c < nc ? values[q][c] : 0.0, der = c < nc ? grads[q][c][0] : 0.0;
                w[2 * c] = D6::variable(val, 2 * c);
                w[2 * c + 1] = D6::variable(der, 2 * c + 1);
              }
            const double nu = std::exp(values[q][0]) * particle_volume(dim, settings.closure.diameter);
            if (!(nu < maximum_solid_fraction(settings.closure)))
              return false;
            Integrand<D6> f = integrand(settings, g, w);
            if (settings.manufactured)
              {
                const auto ex = settings.manufactured(fv.quadrature_point(q)[0]);
                const double u_ex = nc == 3 ? ex[2].v : 0.0, du_ex = nc == 3 ? ex[2].d[0] : 0.0;
                const std::array<double, 6> we{{ex[0].v, ex[0].d[0], ex[1].v, ex[1].d[0], u_ex, du_ex}};
                const Integrand<double> fe_exact = integrand(settings, g, we);
                for (int c = 0; c < 3; ++c)
                  {
                    f.G[c].v -= fe_exact.G[c];
                    f.F[c].v -= fe_exact.F[c];
                  }
              }
            for (int c = 0; c < nc; ++c)
              if (!finite(f.G[c]) || !finite(f.F[c]))
                return false;
            // Size of each equation: the sum of the absolute values of its terms.
            Integrand<double> scale;
            if (magnitude)
              scale = term_sizes(settings, g, values[q], grads[q], nc);
            const double jxw = fv.JxW(q);
            const double n = std::exp(values[q][0]);
            mass += n * jxw;
            for (unsigned int i = 0; i < nd; ++i)
              {
                const int ci = fe.system_to_component_index(i).first;
                const double phi = fv.shape_value(i, q), dphi = fv.shape_grad(i, q)[0];
                cell_r(i) += (f.G[ci].v * dphi + f.F[ci].v * phi) * jxw;
                if (ci == 0)
                  mass_jac[local[i]] += n * phi * jxw;
                if (magnitude)
                  cell_m(i) += (scale.G[ci] * std::abs(dphi) + scale.F[ci] * std::abs(phi)) * jxw;
                if (!J)
                  continue;
                for (unsigned int j = 0; j < nd; ++j)
                  {
                    const int cj = fe.system_to_component_index(j).first;
                    const double pj = fv.shape_value(j, q), dpj = fv.shape_grad(j, q)[0];
                    const double dG = f.G[ci].d[2 * cj] * pj + f.G[ci].d[2 * cj + 1] * dpj;
                    const double dF = f.F[ci].d[2 * cj] * pj + f.F[ci].d[2 * cj + 1] * dpj;
                    cell_j(i, j) += (dG * dphi + dF * phi) * jxw;
                  }
              }
          }
        for (unsigned int i = 0; i < nd; ++i)
          {
            R(local[i]) += cell_r(i);
            if (magnitude)
              (*magnitude)(local[i]) += cell_m(i);
            if (J)
              for (unsigned int j = 0; j < nd; ++j)
                J->add(local[i], local[j], cell_j(i, j));
          }
      }
    // Walls: energy flux and shear traction at y = 0 and y = H.
    for (int side = 0; side < 2 && with_walls; ++side)
      {
        const auto &dofs = side == 0 ? disc.bottom : disc.top;
        const WallModel &wall = side == 0 ? settings.bottom : settings.top;
        if (wall.holds_temperature())
          {
            // a temperature held at this end (the bed's problem only, check_settings): its energy
            // row becomes ln T - ln T_w, and no wall law is evaluated
            const unsigned int erow = dofs[1];
            R(erow) = U(erow) - std::log(wall.prescribed_temperature);
            if (magnitude)
              (*magnitude)(erow) = 1.0;
            if (J)
              {
                for (auto it = J->begin(erow); it != J->end(erow); ++it)
                  it->value() = 0.0;
                J->set(erow, erow, 1.0);
              }
            continue;
          }
        using D3 = Dual<3>;
        const D3 psi = D3::variable(U(dofs[0]), 0), theta = D3::variable(U(dofs[1]), 1);
        const D3 u = nc == 3 ? D3::variable(U(dofs[2]), 2) : D3(0.0);
        WallFluxes<D3> flux = boundary(settings, wall, psi, theta, u);
        if (settings.manufactured)
          {
            const auto ex = settings.manufactured(side == 0 ? 0.0 : settings.height);
            const WallFluxes<double> fx =
              boundary(settings, wall, ex[0].v, ex[1].v, nc == 3 ? ex[2].v : 0.0);
            flux.energy_into_gas.v -= fx.energy_into_gas;
            flux.traction.v -= fx.traction;
          }
        if (!finite(flux.energy_into_gas) || !finite(flux.traction))
          return false;
        // energy row: - q(0) v(0) + q(H) v(H), q(0) = into gas at the bottom, q(H) = -into gas at the top
        const unsigned int erow = dofs[1];
        R(erow) -= flux.energy_into_gas.v;
        if (magnitude)
          (*magnitude)(erow) += std::abs(flux.energy_into_gas.v);
        if (J)
          for (int k = 0; k < nc; ++k)
            J->add(erow, dofs[k], -flux.energy_into_gas.d[k]);
        if (nc == 3)
          {
            const unsigned int urow = dofs[2];
            R(urow) += flux.traction.v;
            if (magnitude)
              (*magnitude)(urow) += std::abs(flux.traction.v);
            if (J)
              for (int k = 0; k < nc; ++k)
                J->add(urow, dofs[k], flux.traction.d[k]);
          }
      }
    // The hydrostatic rows sum to zero identically (they are tested with v'): one of them
    // is replaced by the mass constraint.
    const unsigned int row = disc.mass_row;
    R(row) = mass - (settings.manufactured ? exact_mass : settings.mass_per_width);
    if (magnitude)
      (*magnitude)(row) = settings.mass_per_width;
    if (J)
      for (auto it = J->begin(row); it != J->end(row); ++it)
        it->value() = mass_jac[it->column()];
    return std::isfinite(R.l2_norm());
  }

  /// Isothermal guess whose temperature balances the total energy budget.
  bool initial_guess(const Discretisation &d, const Steady1dSettings &s, dealii::Vector<double> &U,
                     std::string &message)
  {
    const Gravity g = gravity_of(s);
    const int m = 400;
    std::vector<double> ys(m + 1);
    for (int k = 0; k <= m; ++k)
      ys[k] = s.height * k / m;
    const bool channel = d.components == 3;
    double phi_f = 0;
    if (channel)
      {
        phi_f = wall_friction_factor(s.bottom, s.closure.diameter);
        if (!(phi_f > 0))
          {
            message = "the channel's floor takes up no shear (it needs bumps, or a flat floor with tangential "
                      "restitution below 1)";
            return false;
          }
      }
    std::vector<double> psi, u(m + 1, 0.0);
    // Energy budget of the isothermal state at T (> 0 means net input).
    auto budget = [&](double T) {
      if (!isothermal_profile(s, T, ys, psi))
        return std::numeric_limits<double>::quiet_NaN();
      const double h = s.height / m;
      double sink = 0, heat = 0;
      std::vector<double> tau(m + 1, 0.0), eta(m + 1);
      for (int k = m - 1; k >= 0; --k)
        tau[k] = tau[k + 1] + 0.5 * h * g.x * (std::exp(psi[k]) + std::exp(psi[k + 1]));
      for (int k = 0; k <= m; ++k)
        {
          const Transport<double> t = transport(s.closure, std::exp(psi[k]), T);
          eta[k] = t.viscosity;
          const double wk = (k == 0 || k == m) ? 0.5 * h : h;
          sink += wk * 0.5 * dim * t.cooling_rate * std::exp(psi[k]) * T;
          heat += wk * tau[k] * tau[k] / t.viscosity;
        }
      double q_bottom, q_top;
      if (channel)
        {
          double p, z;
          pressure_and_cooling(s.closure, std::exp(psi[0]), T, p, z);
          const double rate = p / T * std::sqrt(T / (2 * M_PI));
          u[0] = tau[0] / (phi_f * rate);
          for (int k = 1; k <= m; ++k)
            u[k] = u[k - 1] + 0.5 * h * (tau[k - 1] / eta[k - 1] + tau[k] / eta[k]);
        }
      q_bottom = boundary(s, s.bottom, psi[0], std::log(T), u[0]).energy_into_gas;
      q_top = boundary(s, s.top, psi[m], std::log(T), u[m]).energy_into_gas;
      return q_bottom + q_top + heat - sink;
    };
    const bool held_bottom = s.bottom.holds_temperature(), held_top = s.top.holds_temperature();
    if (held_bottom || held_top)
      {
        // temperatures held at the ends: ln T linear between them (constant if one end only),
        // the isothermal hydrostatic density at their geometric mean
        const double t0 = std::log(held_bottom ? s.bottom.prescribed_temperature : s.top.prescribed_temperature),
                     t1 = std::log(held_top ? s.top.prescribed_temperature : s.bottom.prescribed_temperature);
        if (!isothermal_profile(s, std::exp(0.5 * (t0 + t1)), ys, psi))
          {
            message = "no isothermal hydrostatic state at the held temperatures lies below the closure's "
                      "maximum packing";
            return false;
          }
        U.reinit(d.dof_handler.n_dofs());
        for (unsigned int i = 0; i < U.size(); ++i)
          {
            const double x = std::clamp(d.dof_y[i] / s.height, 0.0, 1.0);
            const int k = std::min(int(x * m), m - 1);
            const double frac = x * m - k;
            U(i) = d.dof_component[i] == 0 ? psi[k] + frac * (psi[k + 1] - psi[k]) : t0 + x * (t1 - t0);
          }
        return true;
      }
    // Bracket in ln T, then bisect.
    double lo = std::log(1e-6), hi = std::log(1e6);
    double scale = wall_temperature_scale(s.bottom);
    if (!std::isfinite(scale))
      scale = channel ? s.gravity * s.height : 1.0;
    lo += std::log(scale);
    hi += std::log(scale);
    double b_lo = budget(std::exp(lo));
    while (!std::isfinite(b_lo) && lo < hi)
      b_lo = budget(std::exp(lo += 0.5));
    const double b_hi = budget(std::exp(hi));
    if (!(b_lo > 0) || !(b_hi < 0))
      {
        message = "no isothermal state balances the energy budget: the energy input cannot sustain this state "
                  "below the closure's maximum packing (net input " + std::to_string(b_lo) +
                  " at the lowest admissible T, " + std::to_string(b_hi) + " at the highest)";
        return false;
      }
    for (int it = 0; it < 100 && hi - lo > 1e-3; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        const double b = budget(std::exp(mid));
        (std::isfinite(b) && b > 0 ? lo : hi) = mid;
      }
    const double T = std::exp(lo);
    budget(T);
    U.reinit(d.dof_handler.n_dofs());
    for (unsigned int i = 0; i < U.size(); ++i)
      {
        const double x = std::clamp(d.dof_y[i] / s.height * m, 0.0, double(m));
        const int k = std::min(int(x), m - 1);
        const double frac = x - k;
        if (d.dof_component[i] == 0)
          U(i) = psi[k] + frac * (psi[k + 1] - psi[k]);
        else if (d.dof_component[i] == 1)
          U(i) = std::log(T);
        else
          U(i) = u[k] + frac * (u[k + 1] - u[k]);
      }
    return true;
  }
} // namespace granscale::continuum::steady_1d_detail
