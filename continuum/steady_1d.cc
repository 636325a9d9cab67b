// Steady 1D granular hydrodynamics with deal.II and KINSOL, in phases: settings checked, the state
// solved (Newton, then the continuations), its profiles, budgets and resolution; see steady_1d.h,
// steady_1d_problem.h (the discrete problem) and docs/models.md ("Continuum model").
#include "continuum/steady_1d.h"

#include "continuum/quiet_stderr.h"
#include "continuum/steady_1d_problem.h"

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
    using namespace steady_1d_detail;

    // ---------------------------------------------------------------- Newton through KINSOL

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
      // accepted steps in a row each shorter than a tenth of the first: a continuation creeping
      // toward a limit it does not pass (the stress matrix's failing cases crept 11-35 such steps; no
      // continuation that reached its target, in the suite or the shipped studies, made two in a row)
      int creeping = 0;
      constexpr int creeping_limit = 4;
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
              creeping = next - lambda < 0.01 ? creeping + 1 : 0;
              lambda = next;
              ++steps;
              step = std::min(0.5, step * 1.5);
              result = rn;
              if (creeping >= creeping_limit && lambda < 1.0)
                {
                  result.converged = false;
                  result.message = "continuation in " + parameter_name(p) + " stalled at " +
                                   std::to_string(value(lambda)) + " (" + std::to_string(creeping_limit) +
                                   " steps in a row each below 0.01 of the way)";
                }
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
