// Granular Navier-Stokes in 2D and 3D on p4est and PETSc, driven in time by IDA; see navier_stokes.h
// (the problem itself: navier_stokes_problem.h).
#include "continuum/navier_stokes.h"

#include "common/interrupt.h"
#include "common/json.h"
#include "continuum/ida_loop.h"
#include "continuum/navier_stokes_problem.h"

#include <deal.II/base/mpi.h>
#include <deal.II/sundials/ida.h>

#include <petscksp.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

namespace granscale::continuum
{
  namespace ida_loop
  {
    GRANSCALE_IDA_MEMORY_TAG(PetscVectorTag, dealii::PETScWrappers::MPI::Vector);
  }

  namespace
  {
    using namespace navier_stokes_detail;

    /// LU of the Jacobian by MUMPS through PETSc, factorised once per IDA Jacobian set-up and used
    /// for every Newton step until the next (deal.II 9.4's SparseDirectMUMPS factorises per solve).
    class DirectSolver
    {
    public:
      explicit DirectSolver(MPI_Comm comm)
      {
        KSPCreate(comm, &ksp_);
        KSPSetType(ksp_, KSPPREONLY);
        PC pc;
        KSPGetPC(ksp_, &pc);
        PCSetType(pc, PCLU);
        PCFactorSetMatSolverType(pc, MATSOLVERMUMPS);
      }
      ~DirectSolver() { KSPDestroy(&ksp_); }
      DirectSolver(const DirectSolver &) = delete;
      DirectSolver &operator=(const DirectSolver &) = delete;

      bool factorise(const dealii::PETScWrappers::MPI::SparseMatrix &a)
      {
        KSPSetOperators(ksp_, a, a);
        return KSPSetUp(ksp_) == 0;
      }
      bool solve(const dealii::PETScWrappers::MPI::Vector &b, dealii::PETScWrappers::MPI::Vector &x)
      {
        return KSPSolve(ksp_, b, x) == 0;
      }

    private:
      KSP ksp_;
    };


  } // namespace

  std::string discretisation_text(const NavierStokesSettings &s)
  {
    std::string text = std::to_string(s.dimension) + "D, Q" + std::to_string(s.degree) + ", cells";
    for (int i = 0; i < s.dimension; ++i)
      text += " " + std::to_string(s.cells[i]);
    text += ", box";
    for (int i = 0; i < s.dimension; ++i)
      text += " " + number_text(s.box[i]);
    if (s.walls)
      text += ", walls, grading " + number_text(s.grading);
    return text;
  }

  namespace
  {
    void check_settings(const NavierStokesSettings &s)
    {
      auto bad = [](const std::string &m) { throw std::invalid_argument("Navier-Stokes: " + m); };
      if (s.dimension != 2 && s.dimension != 3)
        bad("dimension must be 2 or 3");
      if (s.closure.dimension != s.dimension)
        bad("the closure's dimension differs from the problem's");
      for (int i = 0; i < s.dimension; ++i)
        {
          if (!(s.box[i] > 0) || !std::isfinite(s.box[i]))
            bad("box lengths must be positive and finite");
          if (s.cells[i] < 1)
            bad("at least one cell per direction");
        }
      if (s.degree < 1 || s.degree > 4)
        bad("element degree must be 1..4");
      if (!(s.end_time > 0) || !(s.output_interval > 0) || !std::isfinite(s.end_time))
        bad("end time and output interval must be positive");
      if (!(s.relative_tolerance > 0) || !(s.absolute_tolerance > 0))
        bad("tolerances must be positive");
      if (!s.initial_state)
        bad("no initial state");
      if (!(s.runaway_factor > 1))
        bad("the runaway factor must exceed 1");
      if (s.bath && (!(s.bath_temperature > 0) || !(s.damping_time > 0)))
        bad("the bath needs a positive temperature and damping time");
      for (int i = 0; i < s.dimension; ++i)
        if ((s.grid_cells[i] == 0) != (s.grid_cells[0] == 0))
          bad("grid cells must be given for every axis or for none");
      for (int i = 0; i < s.dimension; ++i)
        if (!std::isfinite(s.gravity[i]))
          bad("gravity must be finite");
      if (s.walls)
        {
          if (!(s.grading >= 1.0) || !std::isfinite(s.grading))
            bad("the grading must be at least 1");
          for (const WallModel *w : {&s.bottom, &s.top})
            {
              if (s.dimension == 3 && w->kind == WallModel::Kind::bumpy)
                bad("the bumpy wall law is built for disks: bumpy walls in 2D only");
              if (w->holds_temperature())
                bad("a temperature held at a wall is a condition of the steady 1D solver only");
            }
        }
    }

    template <int dim>
    NavierStokesSolution solve(const NavierStokesSettings &s)
    {
      using Vector = dealii::PETScWrappers::MPI::Vector;
      const auto start = std::chrono::steady_clock::now();
      MPI_Comm comm = MPI_COMM_WORLD;
      NavierStokesSolution out;
      out.ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
      if (!s.restart_from.empty())
        {
          boost::property_tree::ptree checkpoint;
          try
            {
              boost::property_tree::read_json(s.restart_from + "/checkpoint.json", checkpoint);
            }
          catch (const std::exception &)
            {
              throw std::invalid_argument("restart: " + s.restart_from + " holds no readable checkpoint.json");
            }
          const std::string mine = discretisation_text(s), theirs = checkpoint.get<std::string>("discretisation", "");
          if (theirs != mine)
            throw std::invalid_argument("restart: the checkpoint in " + s.restart_from + " is of another discretisation (" +
                                        theirs + ") than this run's (" + mine + ")");
          out.start_time = checkpoint.get<double>("time");
          if (!(out.start_time < s.end_time))
            throw std::invalid_argument("restart: the checkpoint's time " + number_text(out.start_time) +
                                        " is not before the end time " + number_text(s.end_time));
        }
      Problem<dim> problem(s, comm);
      out.dofs = problem.dof_handler.n_dofs();
      if (!s.vtu_directory.empty() && dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        std::filesystem::create_directories(s.vtu_directory);
      Vector y, y_dot;
      problem.initial_values(y);
      y_dot.reinit(problem.owned, comm);

      using Ida = dealii::SUNDIALS::IDA<Vector>;
      Ida::AdditionalData data(out.start_time, s.end_time, 1e-4, s.output_interval, 1e-14, 5, 10, 0.0, s.absolute_tolerance,
                               s.relative_tolerance, false, Ida::AdditionalData::use_y_diff,
                               Ida::AdditionalData::none, 10);
      Ida ida(data, comm);
      DirectSolver lu(comm);
      bool failed = false;
      // ln T beyond which a residual's state counts as a runaway (set from the initial state)
      double runaway_ln_T = std::numeric_limits<double>::infinity();
      ida.reinit_vector = [&](Vector &v) { v.reinit(problem.owned, comm); };
      ida.differential_components = [&]() { return dealii::complete_index_set(problem.dof_handler.n_dofs()); };
      ida.residual = [&](const double t, const Vector &yy, const Vector &yd, Vector &r) {
        ++out.residual_evaluations;
        if (!failed && out.residual_evaluations > s.maximum_residual_evaluations)
          {
            out.message = "IDA used up its budget of " + std::to_string(s.maximum_residual_evaluations) +
                          " residual evaluations at t = " + number_text(t);
            failed = true;
          }
        if (failed)
          {
            // deal.II 9.4's IDA loop cannot be left from a callback: freeze the state (F = y') so
            // that IDA reaches the final time at once; the failure is reported afterwards.
            r = yd;
            return 0;
          }
        const bool ok = problem.assemble(t, yy, yd, r, nullptr);
        // a hot spot running away (collective: every rank takes the same decision)
        const double highest = dealii::Utilities::MPI::max(problem.highest_ln_T, comm);
        if (ok && std::isfinite(runaway_ln_T) && highest > runaway_ln_T)
          {
            // where: the rank that holds the hottest point reports it
            const bool mine = problem.highest_ln_T == highest;
            std::vector<double> where(dim + 1, 0.0);
            if (mine)
              {
                where[0] = problem.hottest_ln_n;
                for (int i = 0; i < dim; ++i)
                  where[1 + i] = problem.hottest[i];
              }
            const unsigned int holders = dealii::Utilities::MPI::sum(mine ? 1u : 0u, comm);
            dealii::Utilities::MPI::sum(where, comm, where);
            for (double &w : where)
              w /= holders;
            std::string at = "(";
            for (int i = 0; i < dim; ++i)
              at += (i ? ", " : "") + number_text(where[1 + i]);
            out.message = "the temperature ran away at t = " + number_text(t) + ": T = " + number_text(std::exp(highest)) +
                          " at " + at + "), " + number_text(s.runaway_factor) +
                          " times the initial state's highest, where n = " + number_text(std::exp(where[0])) +
                          " (in a near vacuum such a runaway means that the continuum has left the range of its closures)";
            failed = true;
            r = yd;
          }
        return ok ? 0 : 1;
      };
      ida.setup_jacobian = [&](const double t, const Vector &yy, const Vector &yd, const double alpha) {
        ++out.jacobian_setups;
        Vector r(problem.owned, comm);
        if (failed)
          {
            // the frozen system F = y': its Jacobian is alpha I
            problem.jacobian = 0;
            for (const auto i : problem.owned)
              problem.jacobian.set(i, i, alpha);
            problem.jacobian.compress(dealii::VectorOperation::insert);
          }
        else if (!problem.assemble(t, yy, yd, r, &alpha))
          return 1;
        return lu.factorise(problem.jacobian) ? 0 : 1;
      };
      ida.solve_with_jacobian = [&](const Vector &rhs, Vector &dst, const double) {
        if (!lu.solve(rhs, dst))
          return 1;
        problem.constraints.distribute(dst);
        return 0;
      };
      unsigned int vtu_index = 0;
      ida.output_step = [&](const double t_reported, const Vector &sol, const Vector &sol_dot, const unsigned int) {
        if (failed)
          return;
        // deal.II 9.4 reports the initial state at t = 0 whatever the initial time
        const double t = out.records.empty() ? out.start_time : t_reported;
        if (out.records.empty())
          ida_loop::raise_step_limit<ida_loop::PetscVectorTag>(ida);
        // deal.II 9.4 calls this also after an IDASolve that failed short of its output time, and its
        // loop then goes on from the failed state: an output off the schedule is IDA's failure
        const std::size_t k = out.records.size();
        if (ida_loop::off_schedule(t, k, out.start_time, s.output_interval, s.end_time))
          {
            out.message = "IDA failed near t = " + number_text(t) + ", short of the output at " +
                          number_text(ida_loop::scheduled_time(k, out.start_time, s.output_interval, s.end_time)) +
                          " (the last recorded state: n " +
                          number_text(out.records.back().min_n) + ".." + number_text(out.records.back().max_n) +
                          ", min T / <T> = " +
                          number_text(out.records.back().min_T / out.records.back().mean_temperature) +
                          "; residuals refused: " + std::to_string(problem.refused_dense) +
                          " at the closure's maximum solid fraction, " + std::to_string(problem.refused_nonfinite) +
                          " not finite)";
            failed = true;
            return;
          }
        NavierStokesRecord r = problem.record(t, sol, sol_dot);
        if (out.records.empty())
          runaway_ln_T = std::log(s.runaway_factor) + std::log(r.max_T);
        if (!std::isfinite(r.mean_temperature) || !std::isfinite(r.energy) || !(r.min_T > 0) ||
            r.min_T < temperature_collapse * r.mean_temperature)
          {
            out.message = "the temperature collapsed at t = " + number_text(t) + ": min T / <T> = " +
                          number_text(r.min_T / r.mean_temperature) + " (below " +
                          number_text(temperature_collapse) +
                          "): the continuum has left the range of its closures (a cluster cooling without end)";
            failed = true;
            return;
          }
        out.records.push_back(std::move(r));
        if (!s.vtu_directory.empty())
          problem.write_vtu(t, sol, vtu_index++);
        if (!s.checkpoint_directory.empty())
          problem.write_checkpoint(t, sol);
        // a signal stops every rank at the same output (the decision is collective)
        if (dealii::Utilities::MPI::max(interrupt_signal(), comm) != 0 && t < s.end_time)
          {
            out.interrupted = true;
            out.message = "interrupted by a signal at t = " + number_text(t) +
                          (s.checkpoint_directory.empty() ? std::string()
                                                          : ", checkpoint written to " + s.checkpoint_directory);
            failed = true;
          }
      };
      ida_loop::solve_quietly(ida, y, y_dot, failed, out.message);
      out.completed = !failed;
      out.refused_dense = problem.refused_dense;
      out.refused_nonfinite = problem.refused_nonfinite;
      out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return out;
    }
  } // namespace

  namespace
  {
    template <int dim>
    double jacobian_error(const NavierStokesSettings &s, double alpha)
    {
      using Vector = dealii::PETScWrappers::MPI::Vector;
      MPI_Comm comm = MPI_COMM_WORLD;
      if (dealii::Utilities::MPI::n_mpi_processes(comm) != 1)
        throw std::invalid_argument("the Jacobian test runs on one rank");
      Problem<dim> problem(s, comm);
      Vector y, y_dot(problem.owned, comm), r(problem.owned, comm), plus(problem.owned, comm),
        minus(problem.owned, comm);
      problem.initial_values(y);
      y_dot = y;
      y_dot *= 0.1;
      if (!problem.assemble(0.0, y, y_dot, r, &alpha))
        throw std::runtime_error("the Jacobian test's state is outside the closures' range");
      const unsigned int n = problem.dof_handler.n_dofs();
      double worst = 0;
      for (unsigned int j = 0; j < n; ++j)
        {
          if (problem.constraints.is_constrained(j))
            continue;
          const double h = 1e-6 * std::max(1.0, std::abs(y(j)));
          Vector yp = y, yn = y, dp = y_dot, dn = y_dot;
          yp(j) += h;
          yn(j) -= h;
          dp(j) += alpha * h;
          dn(j) -= alpha * h;
          yp.compress(dealii::VectorOperation::add);
          yn.compress(dealii::VectorOperation::add);
          dp.compress(dealii::VectorOperation::add);
          dn.compress(dealii::VectorOperation::add);
          problem.assemble(0.0, yp, dp, plus, nullptr);
          problem.assemble(0.0, yn, dn, minus, nullptr);
          double scale = 0, difference = 0;
          for (unsigned int i = 0; i < n; ++i)
            if (!problem.constraints.is_constrained(i))
              scale = std::max(scale, std::abs(problem.jacobian.el(i, j)));
          for (unsigned int i = 0; i < n; ++i)
            if (!problem.constraints.is_constrained(i))
              difference =
                std::max(difference, std::abs((plus(i) - minus(i)) / (2 * h) - problem.jacobian.el(i, j)));
          if (scale > 0)
            worst = std::max(worst, difference / scale);
        }
      return worst;
    }
  } // namespace

  double navier_stokes_jacobian_error_against_finite_differences(const NavierStokesSettings &s, double alpha)
  {
    check_settings(s);
    return s.dimension == 2 ? jacobian_error<2>(s, alpha) : jacobian_error<3>(s, alpha);
  }

  NavierStokesSolution solve_navier_stokes(const NavierStokesSettings &s)
  {
    check_settings(s);
    return s.dimension == 2 ? solve<2>(s) : solve<3>(s);
  }
} // namespace granscale::continuum
