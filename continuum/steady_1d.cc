// Steady 1D granular hydrodynamics with deal.II and KINSOL; see steady_1d.h
// and docs/models.md ("Continuum model") for the equations and weak forms.
#include "continuum/steady_1d.h"

#include "continuum/line_mesh.h"
#include "continuum/profile_tools.h"
#include "continuum/quiet_stderr.h"

#include "common/files.h"
#include "common/hdf5_file.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/sundials/kinsol.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>


namespace granscale::continuum
{
  namespace
  {

    using namespace detail;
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

    template <typename S>
    bool finite(const S &x)
    {
      return std::isfinite(value(x));
    }

    /// The discretisation: mesh, elements, dofs, sparsity.
    class Discretisation : public LineMesh
    {
    public:
      Discretisation(const Steady1dSettings &s)
        : LineMesh(s, s.problem == Steady1dSettings::Problem::inclined_channel ? 3 : 2), settings(s)
      {
        const unsigned int n = dof_handler.n_dofs();
        mass_row = bottom[0];
        dealii::DynamicSparsityPattern dsp(n);
        dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp);
        for (unsigned int j = 0; j < n; ++j)
          if (dof_component[j] == 0)
            dsp.add(mass_row, j);
        sparsity.copy_from(dsp);
      }

      const Steady1dSettings &settings;
      dealii::SparsityPattern sparsity;
      unsigned int mass_row = 0;
    };

    /// Residual (and optionally Jacobian and row magnitudes) of the discrete problem at U.
    /// Returns false if the state is outside the closure's range (nu >= nu_max, not finite).
    class Assembler
    {
    public:
      Assembler(const Discretisation &d, const Steady1dSettings &s)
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

      /// `with_walls` false: the cells' part alone (at a converged state its energy row at a wall
      /// is the flux that wall must carry, the consistent flux of a wall held at a temperature).
      bool assemble(const dealii::Vector<double> &U, dealii::Vector<double> &R, dealii::SparseMatrix<double> *J,
                    dealii::Vector<double> *magnitude = nullptr, bool with_walls = true) const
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

      const Discretisation &disc;
      const Steady1dSettings &settings;
      const Gravity g;
      const dealii::QGauss<1> quadrature;
      double exact_mass = 0;
    };

    // ---------------------------------------------------------------- initial guess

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
      double scale = 1.0;
      if (s.bottom.kind == WallModel::Kind::thermal)
        scale = s.bottom.temperature;
      else if (s.bottom.kind == WallModel::Kind::vibrating || s.bottom.kind == WallModel::Kind::vibrating_limit ||
               s.bottom.kind == WallModel::Kind::stochastic)
        scale = std::pow(s.bottom.amplitude * s.bottom.frequency, 2);
      else if (channel)
        scale = s.gravity * s.height;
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

    // ---------------------------------------------------------------- Newton through KINSOL

    struct NewtonResult
    {
      bool converged = false;
      unsigned int iterations = 0;
      double residual = 0;
      std::string message;
    };

    NewtonResult newton(const Discretisation &d, const Steady1dSettings &s, dealii::Vector<double> &U)
    {
      NewtonResult result;
      const Assembler assembler(d, s);
      const unsigned int n = d.dof_handler.n_dofs();
      dealii::Vector<double> R(n), magnitude(n), f_scale(n), u_scale(n);
      if (!assembler.assemble(U, R, nullptr, &magnitude))
        {
          result.message = "the initial state lies outside the closure's range";
          return result;
        }
      // Each equation is measured against the largest magnitude of its kind (momentum, energy,
      // shear): a row of a nearly empty region is then judged by the fluxes of the whole column.
      std::array<double, 3> largest{{0, 0, 0}};
      // A row that holds a temperature (ln T - ln T_w) is measured as it stands.
      std::vector<bool> held(n, false);
      if (s.bottom.holds_temperature())
        held[d.bottom[1]] = true;
      if (s.top.holds_temperature())
        held[d.top[1]] = true;
      for (unsigned int i = 0; i < n; ++i)
        if (i != d.mass_row && !held[i])
          largest[d.dof_component[i]] = std::max(largest[d.dof_component[i]], magnitude(i));
      for (unsigned int i = 0; i < n; ++i)
        f_scale(i) = held[i] ? 1.0
                             : 1.0 / std::max(i == d.mass_row ? magnitude(i) : largest[d.dof_component[i]], 1e-300);
      u_scale = 1.0;
      dealii::SparseMatrix<double> J(d.sparsity);
      dealii::SparseDirectUMFPACK lu;
      using Kinsol = dealii::SUNDIALS::KINSOL<dealii::Vector<double>>;
      Kinsol::AdditionalData data(Kinsol::AdditionalData::linesearch, s.max_newton_iterations, s.tolerance, 1e-14,
                                  false, 1, 0.0, 0.0, 0, 0);
      Kinsol kinsol(data);
      unsigned int residual_calls = 0;
      kinsol.reinit_vector = [n](dealii::Vector<double> &v) { v.reinit(n); };
      kinsol.residual = [&](const dealii::Vector<double> &x, dealii::Vector<double> &f) {
        ++residual_calls;
        const bool ok = assembler.assemble(x, f, nullptr);
        return ok ? 0 : 1;
      };
      kinsol.setup_jacobian = [&](const dealii::Vector<double> &x, const dealii::Vector<double> &) {
        dealii::Vector<double> f(n);
        if (!assembler.assemble(x, f, &J))
          return 1;
        lu.initialize(J);
        return 0;
      };
      kinsol.solve_with_jacobian = [&](const dealii::Vector<double> &rhs, dealii::Vector<double> &dst, const double) {
        lu.vmult(dst, rhs);
        return 0;
      };
      kinsol.get_function_scaling = [&]() -> dealii::Vector<double> & { return f_scale; };
      kinsol.get_solution_scaling = [&]() -> dealii::Vector<double> & { return u_scale; };
      dealii::Vector<double> trial = U;
      try
        {
          const QuietStderr quiet;
          result.iterations = kinsol.solve(trial);
        }
      catch (const std::exception &e)
        {
          std::string what = e.what();
          const auto pos = what.find("KINSOL");
          result.message = "KINSOL did not converge" + (pos != std::string::npos ? std::string("") : ": " + what);
          result.iterations = s.max_newton_iterations;
          return result;
        }
      if (!assembler.assemble(trial, R, nullptr))
        {
          result.message = "KINSOL returned a state outside the closure's range";
          return result;
        }
      double res = 0;
      for (unsigned int i = 0; i < n; ++i)
        res = std::max(res, std::abs(R(i)) * f_scale(i));
      result.residual = res;
      result.converged = res <= 10 * s.tolerance;
      if (!result.converged)
        result.message = "KINSOL stopped at scaled residual " + std::to_string(res);
      else
        U = trial;
      return result;
    }

    /// One solve of `s` from U (the initial guess if `fresh`).
    NewtonResult solve_from(const Discretisation &d, const Steady1dSettings &s, dealii::Vector<double> &U,
                            bool fresh)
    {
      if (fresh)
        {
          NewtonResult r;
          if (!initial_guess(d, s, U, r.message))
            return r;
        }
      return newton(d, s, U);
    }

    /// std::invalid_argument for settings that pose no problem this solver can solve.
    void check_settings(const Steady1dSettings &s)
    {
      if (s.closure.dimension != 2)
        throw std::invalid_argument("the 1D continuum problems are implemented for disks (Dimension = 2)");
      if (!(s.height > 0) || !(s.mass_per_width > 0) || !(s.gravity > 0))
        throw std::invalid_argument("height, mass per width and gravity must be positive");
      if (s.degree < 1 || s.degree > 4 || s.cells < 2)
        throw std::invalid_argument("element degree must be 1 to 4 and the mesh at least 2 cells");
      if (s.bottom.kind == WallModel::Kind::open)
        throw std::invalid_argument("the bottom must be a wall");
      for (const WallModel *w : {&s.bottom, &s.top})
        if (w->holds_temperature())
          {
            if (!(w->prescribed_temperature > 0) || !std::isfinite(w->prescribed_temperature))
              throw std::invalid_argument("a temperature held at a wall must be positive and finite");
            if (s.problem != Steady1dSettings::Problem::vibrated_bed || s.manufactured || w->kind == WallModel::Kind::open)
              throw std::invalid_argument("a temperature held at a wall is implemented for the bed's problem "
                                          "between walls only");
          }
      const double numax = maximum_solid_fraction(s.closure);
      const double mean_fraction = s.mass_per_width / s.height * particle_volume(dim, s.closure.diameter);
      if (!(mean_fraction < numax))
        throw std::invalid_argument("the mean solid fraction " + std::to_string(mean_fraction) +
                                    " is not below the closure's maximum " + std::to_string(numax));

    }

    /// Continuation in one parameter (the mass from a dilute bed, the restitution from near 1, or
    /// the weight of the prescribed boundary data from the wall law's problem) to `s`, from a
    /// fresh initial guess; the steps and Newton iterations are counted into `out`.
    NewtonResult continue_in(Continuation p, const Discretisation &d, const Steady1dSettings &s,
                             dealii::Vector<double> &U, Steady1dSolution &out)
    {
      using Parameter = Continuation;
      const auto parameter_name = [](Parameter q) {
        return std::string(q == Parameter::mass ? "mass" : q == Parameter::restitution ? "restitution" : "boundary data");
      };
      NewtonResult result;
      const bool by_mass = p == Parameter::mass;
      const double target = by_mass ? s.mass_per_width : p == Parameter::restitution ? s.closure.restitution : 1.0;
      double first = s.continuation == Continuation::automatic ? 0.0 : s.continuation_start;
      if (p == Parameter::boundary)
        first = s.continuation == Continuation::automatic ? 0.0 : std::clamp(first, 0.0, 1.0);
      else if (!(first > 0))
        first = by_mass ? std::min(0.05 * s.mass_per_width, 0.05 * s.height / s.closure.diameter) : 0.99;
      // the parameter at lambda in [0, 1]: geometric steps in the mass, linear in the others
      const auto value = [&](double lambda) {
        return by_mass ? first * std::pow(target / first, lambda) : first + lambda * (target - first);
      };
      auto at = [&](double lambda) {
        Steady1dSettings t = s;
        const double v = value(lambda);
        if (by_mass)
          t.mass_per_width = v;
        else if (p == Parameter::restitution)
          t.closure.restitution = v;
        else
          t.bottom.prescribed_weight = t.top.prescribed_weight = v;
        t.manufactured = nullptr;
        return t;
      };
      const unsigned int newton_at_start = out.newton_iterations;
      int steps = 0;
      result = solve_from(d, at(0.0), U, true);
      out.newton_iterations += result.iterations;
      if (!result.converged)
        result.message = "continuation in " + parameter_name(p) + " could not start (" + result.message + ")";
      double lambda = 0, step = 0.1;
      while (result.converged && lambda < 1.0)
        {
          const double next = std::min(1.0, lambda + step);
          // a step from a converged neighbour converges in a few iterations or not at all: 20 at most,
          // then the step is halved (the shipped profile studies and the bed's and the channel's regime
          // maps give the same summaries; the stress matrix's failing cases fail in 47 s instead of 64)
          Steady1dSettings t = at(next);
          t.max_newton_iterations = std::min(t.max_newton_iterations, 20);
          dealii::Vector<double> trial = U;
          if (by_mass)
            for (unsigned int i = 0; i < trial.size(); ++i)
              if (d.dof_component[i] == 0)
                trial(i) += std::log(t.mass_per_width / value(lambda));
          NewtonResult rn = newton(d, t, trial);
          out.newton_iterations += rn.iterations;
          if (rn.converged)
            {
              U = trial;
              lambda = next;
              ++steps;
              step = std::min(0.5, step * 1.5);
              result = rn;
            }
          else
            {
              step *= 0.5;
              // give up when the step has shrunk 100-fold or this continuation's Newton budget is spent
              if (step < 1e-3 || steps >= s.max_continuation_steps ||
                  int(out.newton_iterations - newton_at_start) > 10 * s.max_newton_iterations)
                {
                  result.converged = false;
                  result.message = "continuation in " + parameter_name(p) + " stalled at " +
                                   std::to_string(value(lambda)) + " (" + rn.message + ")";
                }
            }
        }
      if (result.converged)
        out.continuation_steps += steps;
      return result;
    }

    /// The converged state of `s` in U: from the interpolant of a manufactured solution, or a
    /// direct Newton (at most 25 iterations in automatic mode), then the continuations the settings
    /// allow (automatic: the boundary data if prescribed, the mass, the restitution below 0.99).
    NewtonResult solve_state(const Discretisation &d, const Steady1dSettings &s, dealii::Vector<double> &U,
                             Steady1dSolution &out)
    {
      NewtonResult r;
      std::string direct_message;
      const bool manufactured = static_cast<bool>(s.manufactured);
      if (manufactured)
        {
          // Start from the interpolant of the exact solution, perturbed.
          U.reinit(d.dof_handler.n_dofs());
          for (unsigned int i = 0; i < U.size(); ++i)
            U(i) = s.manufactured(d.dof_y[i])[d.dof_component[i]].v * 1.01 + 0.01;
          r = newton(d, s, U);
          out.newton_iterations += r.iterations;
        }
      else if (s.continuation == Continuation::automatic || s.continuation == Continuation::none)
        {
          // In auto mode a direct Newton that has not converged in 25 iterations hands over to continuation.
          Steady1dSettings direct = s;
          if (s.continuation == Continuation::automatic)
            direct.max_newton_iterations = std::min(s.max_newton_iterations, 25);
          r = solve_from(d, direct, U, true);
          out.newton_iterations += r.iterations;
          direct_message = r.message;
        }
      if (!manufactured && !r.converged && s.continuation != Continuation::none)
        {
          // auto: with prescribed wall data, from the wall law's problem first; then mass continuation,
          // then restitution continuation (from 0.99)
          const auto prescribes = [](const WallModel &w) {
            return std::isfinite(w.prescribed_energy_flux) || std::isfinite(w.prescribed_friction);
          };
          std::vector<Continuation> plans;
          if (s.continuation == Continuation::automatic)
            {
              if (prescribes(s.bottom) || prescribes(s.top))
                plans.push_back(Continuation::boundary);
              plans.push_back(Continuation::mass);
              if (s.closure.restitution < 0.99)
                plans.push_back(Continuation::restitution);
            }
          else
            plans.push_back(s.continuation);
          std::string failures = direct_message.empty() ? "" : "direct Newton: " + direct_message;
          for (Continuation p : plans)
            {
              r = continue_in(p, d, s, U, out);
              if (r.converged)
                break;
              failures += (failures.empty() ? "" : "; ") + r.message;
            }
          if (!r.converged)
            r.message = failures;
        }
      return r;
    }

    /// The profiles at the output points (and the top end), and the resolution check.
    void sample_profiles(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                         Steady1dSolution &out)
    {
      const int nc = d.components;
      const int P = std::max(1, s.output_points_per_cell);
      // Profiles at output points.
      std::vector<dealii::Point<1>> pts;
      for (int k = 0; k < P; ++k)
        pts.emplace_back(double(k) / P);
      dealii::Quadrature<1> sample(pts);
      dealii::FEValues<1> fv(d.fe, sample,
                             dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points);
      std::vector<dealii::Vector<double>> vals(P, dealii::Vector<double>(nc));
      std::vector<std::vector<dealii::Tensor<1, 1>>> grads(P, std::vector<dealii::Tensor<1, 1>>(nc));
      auto push = [&](double y, const double *v, const double *dv) {
        const double n = std::exp(v[0]), T = std::exp(v[1]);
        const Transport<double> t = transport(s.closure, n, T);
        out.y.push_back(y);
        out.n.push_back(n);
        out.nu.push_back(n * particle_volume(dim, s.closure.diameter));
        out.T.push_back(T);
        out.u.push_back(nc == 3 ? v[2] : 0.0);
        out.p.push_back(t.pressure);
        out.q.push_back(-t.conductivity * T * dv[1] - t.mu * n * dv[0]);
        out.eta.push_back(t.viscosity);
        out.kappa.push_back(t.conductivity);
        out.mu.push_back(t.mu);
      };
      // Resolution: within a cell, ln n and ln T between the ends should not leave the range of
      // their end values by much (a steep bed surface on a coarse cell makes the interpolant dip
      // by decades between sound nodal values).
      dealii::Quadrature<1> ends(std::vector<dealii::Point<1>>{dealii::Point<1>(0.0), dealii::Point<1>(1.0)});
      dealii::FEValues<1> fe_ends(d.fe, ends, dealii::update_values | dealii::update_quadrature_points);
      std::vector<dealii::Vector<double>> end_vals(2, dealii::Vector<double>(nc));
      for (const auto &cell : d.dof_handler.active_cell_iterators())
        {
          fv.reinit(cell);
          fv.get_function_values(U, vals);
          fv.get_function_gradients(U, grads);
          fe_ends.reinit(cell);
          fe_ends.get_function_values(U, end_vals);
          for (int k = 0; k < P; ++k)
            {
              const double v[3] = {vals[k][0], vals[k][1], nc == 3 ? vals[k][2] : 0.0};
              const double dv[3] = {grads[k][0][0], grads[k][1][0], nc == 3 ? grads[k][2][0] : 0.0};
              push(fv.quadrature_point(k)[0], v, dv);
              for (int c = 0; c < 2; ++c)
                {
                  const double lo = std::min(end_vals[0][c], end_vals[1][c]),
                               hi = std::max(end_vals[0][c], end_vals[1][c]);
                  const double overshoot = std::max(lo - v[c], v[c] - hi);
                  if (overshoot > out.log_overshoot)
                    {
                      out.log_overshoot = overshoot;
                      out.log_overshoot_y = fv.quadrature_point(k)[0];
                    }
                }
            }
        }
      {
        // the top end point
        dealii::Quadrature<1> end(std::vector<dealii::Point<1>>{dealii::Point<1>(1.0)});
        dealii::FEValues<1> fe_end(d.fe, end, dealii::update_values | dealii::update_gradients);
        auto last = d.dof_handler.begin_active();
        for (auto c = d.dof_handler.begin_active(); c != d.dof_handler.end(); ++c)
          if (c->vertex(1)[0] > last->vertex(1)[0])
            last = c;
        fe_end.reinit(last);
        std::vector<dealii::Vector<double>> v1(1, dealii::Vector<double>(nc));
        std::vector<std::vector<dealii::Tensor<1, 1>>> g1(1, std::vector<dealii::Tensor<1, 1>>(nc));
        fe_end.get_function_values(U, v1);
        fe_end.get_function_gradients(U, g1);
        const double v[3] = {v1[0][0], v1[0][1], nc == 3 ? v1[0][2] : 0.0};
        const double dv[3] = {g1[0][0][0], g1[0][1][0], nc == 3 ? g1[0][2][0] : 0.0};
        push(s.height, v, dv);
      }
    }

    /// The integrals (mass, dissipation, viscous heating) and the wall fluxes at the converged state.
    void integrate_budgets(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                           Steady1dSolution &out)
    {
      const int nc = d.components;
      // the residual's quadrature, so that the budgets hold to the solver's tolerance
      dealii::QGauss<1> quad(s.degree + 2);
      dealii::FEValues<1> fq(d.fe, quad,
                             dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                               dealii::update_JxW_values);
      std::vector<dealii::Vector<double>> qv(quad.size(), dealii::Vector<double>(nc));
      std::vector<std::vector<dealii::Tensor<1, 1>>> qg(quad.size(), std::vector<dealii::Tensor<1, 1>>(nc));
      for (const auto &cell : d.dof_handler.active_cell_iterators())
        {
          fq.reinit(cell);
          fq.get_function_values(U, qv);
          fq.get_function_gradients(U, qg);
          for (unsigned int q = 0; q < quad.size(); ++q)
            {
              const double n = std::exp(qv[q][0]), T = std::exp(qv[q][1]);
              const Transport<double> t = transport(s.closure, n, T);
              const double du = nc == 3 ? qg[q][2][0] : 0.0;
              out.mass += n * fq.JxW(q);
              out.dissipation += 0.5 * dim * t.cooling_rate * n * T * fq.JxW(q);
              out.viscous_heating += t.viscosity * du * du * fq.JxW(q);
            }
        }
      const auto &bd = d.bottom, &td = d.top;
      const WallFluxes<double> fb = boundary(s, s.bottom, U(bd[0]), U(bd[1]), nc == 3 ? U(bd[2]) : 0.0);
      const WallFluxes<double> ft = boundary(s, s.top, U(td[0]), U(td[1]), nc == 3 ? U(td[2]) : 0.0);
      out.energy_in_bottom = fb.energy_into_gas;
      out.energy_out_top = -ft.energy_into_gas;
      out.shear_traction_bottom = fb.traction;
      if (s.bottom.holds_temperature() || s.top.holds_temperature())
        {
          // a wall held at a temperature carries the flux its energy row needs (the consistent flux)
          dealii::Vector<double> cells(U.size());
          Assembler(d, s).assemble(U, cells, nullptr, nullptr, false);
          if (s.bottom.holds_temperature())
            out.energy_in_bottom = cells(bd[1]);
          if (s.top.holds_temperature())
            out.energy_out_top = -cells(td[1]);
        }
    }

    /// Manufactured-solution runs: the L2 errors of ln n, ln T and u against the exact solution.
    void manufactured_errors(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                             Steady1dSolution &out)
    {
      const int nc = d.components;
      std::array<double, 3> err{{0, 0, 0}};
      dealii::QGauss<1> fine(s.degree + 3);
      dealii::FEValues<1> fe_fine(d.fe, fine,
                                  dealii::update_values | dealii::update_quadrature_points |
                                    dealii::update_JxW_values);
      std::vector<dealii::Vector<double>> fvv(fine.size(), dealii::Vector<double>(nc));
      for (const auto &cell : d.dof_handler.active_cell_iterators())
        {
          fe_fine.reinit(cell);
          fe_fine.get_function_values(U, fvv);
          for (unsigned int q = 0; q < fine.size(); ++q)
            {
              const auto ex = s.manufactured(fe_fine.quadrature_point(q)[0]);
              for (int c = 0; c < nc; ++c)
                err[c] += std::pow(fvv[q][c] - ex[c].v, 2) * fe_fine.JxW(q);
            }
        }
      for (int c = 0; c < 3; ++c)
        out.l2_error[c] = std::sqrt(err[c]);
    }
  } // namespace

  double jacobian_error_against_finite_differences(const Steady1dSettings &s)
  {
    Discretisation d(s);
    dealii::Vector<double> U;
    if (s.manufactured)
      {
        U.reinit(d.dof_handler.n_dofs());
        for (unsigned int i = 0; i < U.size(); ++i)
          U(i) = s.manufactured(d.dof_y[i])[d.dof_component[i]].v * 1.01 + 0.01;
      }
    else
      {
        std::string message;
        if (!initial_guess(d, s, U, message))
          throw std::invalid_argument(message);
        // move away from the isothermal guess so that every term contributes
        for (unsigned int i = 0; i < U.size(); ++i)
          U(i) += 0.05 * std::sin(0.37 * i + d.dof_component[i]);
      }
    const Assembler a(d, s);
    const unsigned int n = U.size();
    dealii::SparseMatrix<double> J(d.sparsity);
    dealii::Vector<double> R(n), Rp(n), Rm(n);
    if (!a.assemble(U, R, &J))
      throw std::runtime_error("state outside the closure's range");
    double worst = 0, jmax = 0;
    for (auto it = J.begin(); it != J.end(); ++it)
      jmax = std::max(jmax, std::abs(it->value()));
    for (unsigned int j = 0; j < n; ++j)
      {
        const double h = 1e-6 * std::max(1.0, std::abs(U(j)));
        dealii::Vector<double> V = U;
        V(j) += h;
        a.assemble(V, Rp, nullptr);
        V(j) -= 2 * h;
        a.assemble(V, Rm, nullptr);
        double col = 0;
        for (unsigned int i = 0; i < n; ++i)
          col = std::max(col, std::abs(Rp(i) - Rm(i)) / (2 * h));
        for (unsigned int i = 0; i < n; ++i)
          {
            const double fd = (Rp(i) - Rm(i)) / (2 * h);
            const double ad = J.el(i, j);
            // relative to the column; columns of a nearly empty region (n ~ 1e-20) relative to 1e-9 max|J|
            const double e = std::abs(fd - ad) / (col + 1e-9 * jmax);
            worst = std::max(worst, e);
          }
      }
    return worst;
  }

  Steady1dSolution solve_steady_1d(const Steady1dSettings &s)
  {
    const auto start = std::chrono::steady_clock::now();
    check_settings(s);
    Steady1dSolution out;
    Discretisation d(s);
    dealii::Vector<double> U;
    const NewtonResult r = solve_state(d, s, U, out);
    out.converged = r.converged;
    out.message = r.converged ? "converged" : r.message;
    out.residual = r.residual;
    out.dofs = d.dof_handler.n_dofs();
    out.cells = d.triangulation.n_active_cells();
    if (out.converged)
      {
        sample_profiles(d, s, U, out);
        integrate_budgets(d, s, U, out);
        if (s.manufactured)
          manufactured_errors(d, s, U, out);
      }
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!s.quiet)
      std::cerr << "granscale: steady 1D solve " << (out.converged ? "converged" : "FAILED: " + out.message)
                << " (" << out.newton_iterations << " Newton iterations, " << out.continuation_steps
                << " continuation steps, " << out.dofs << " dofs, " << out.wall_seconds << " s)"
                << (out.under_resolved() ? "; " + out.resolution_warning() : std::string())
                << "\n";
    return out;
  }
} // namespace granscale::continuum
