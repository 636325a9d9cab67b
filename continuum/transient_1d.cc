// Transient 1D granular hydrodynamics with deal.II and IDA; see transient_1d.h.
#include "continuum/transient_1d.h"

#include "common/hdf5_file.h"
#include "continuum/ida_loop.h"

#include "continuum/line_mesh.h"
#include "continuum/profile_tools.h"

#include <deal.II/base/index_set.h>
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
#include <deal.II/sundials/ida.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <set>

namespace granscale::continuum
{
  namespace ida_loop
  {
    GRANSCALE_IDA_MEMORY_TAG(SerialVectorTag, dealii::Vector<double>);
  }
  namespace
  {
    using namespace detail;
    // local variables: psi, psi', theta, theta', v, v', u, u', then the time derivatives of psi, theta, v, u
    constexpr int n_local = 12;
    using D = Dual<n_local>;

    /// Fields in the FESystem: 0 = ln n, 1 = ln T, 2 = v (normal velocity), 3 = u (channel only).
    template <typename S>
    struct Terms
    {
      std::array<S, 4> G, F; // coefficient of phi' and of phi for each field
    };

    template <typename S>
    Terms<S> terms(const Steady1dSettings &s, const Gravity &g, const std::array<S, n_local> &w)
    {
      using std::exp;
      const S n = exp(w[0]), T = exp(w[2]);
      const S &dpsi = w[1], &dtheta = w[3], &v = w[4], &dv = w[5], &du = w[7];
      const S &psi_t = w[8], &theta_t = w[9], &v_t = w[10], &u_t = w[11];
      const Transport<S> t = transport(s.closure, n, T);
      const S p_yy = t.pressure - (t.viscosity + t.bulk_viscosity) * dv; // d = 2: eta (2 - 2/d) = eta
      Terms<S> r;
      // mass: n psi_t + (n v)' = 0, conservative: integral n psi_t phi - n v phi'
      r.F[0] = n * psi_t;
      r.G[0] = -n * v;
      // energy: (d/2) n (T_t + v T') + q' + P_yy v' - eta u'^2 + (d/2) n T zeta = 0
      r.F[1] = 0.5 * dim * n * T * (theta_t + v * dtheta) + p_yy * dv - t.viscosity * du * du +
               0.5 * dim * t.cooling_rate * n * T;
      r.G[1] = t.conductivity * T * dtheta + t.mu * n * dpsi;
      // y-momentum: n (v_t + v v') + P_yy' + g_y n = 0
      r.F[2] = n * (v_t + v * dv) + g.y * n;
      r.G[2] = -p_yy;
      // x-momentum: n (u_t + v u') - (eta u')' - g_x n = 0
      r.F[3] = n * (u_t + v * du) - g.x * n;
      r.G[3] = t.viscosity * du;
      return r;
    }

    class Problem : public LineMesh
    {
    public:
      explicit Problem(const Transient1dSettings &ts)
        : LineMesh(ts.problem, ts.problem.problem == Steady1dSettings::Problem::inclined_channel ? 4 : 3)
        , settings(ts.problem)
        , g(gravity_of(ts.problem))
        , quadrature(ts.problem.degree + 2)
      {
        dealii::DynamicSparsityPattern dsp(dof_handler.n_dofs());
        dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp);
        sparsity.copy_from(dsp);
        jacobian.reinit(sparsity);
      }

      /// F(t, y, y') of IDA; with `alpha`, also its Jacobian dF/dy + alpha dF/dy'.
      bool assemble(const dealii::Vector<double> &y, const dealii::Vector<double> &y_dot, dealii::Vector<double> &res,
                    const double *alpha)
      {
        const unsigned int nd = fe.n_dofs_per_cell(), nq = quadrature.size();
        dealii::FEValues<1> fv(fe, quadrature,
                               dealii::update_values | dealii::update_gradients | dealii::update_JxW_values);
        std::vector<dealii::Vector<double>> val(nq, dealii::Vector<double>(components)),
          rate(nq, dealii::Vector<double>(components));
        std::vector<std::vector<dealii::Tensor<1, 1>>> grad(nq, std::vector<dealii::Tensor<1, 1>>(components));
        std::vector<dealii::types::global_dof_index> local(nd);
        dealii::Vector<double> cell_r(nd);
        dealii::FullMatrix<double> cell_j(nd, nd);
        res = 0;
        if (alpha)
          jacobian = 0;
        // variable index of field c's value, derivative and time derivative
        const int value_index[4] = {0, 2, 4, 6}, rate_index[4] = {8, 9, 10, 11};
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            fv.reinit(cell);
            cell->get_dof_indices(local);
            fv.get_function_values(y, val);
            fv.get_function_values(y_dot, rate);
            fv.get_function_gradients(y, grad);
            cell_r = 0;
            cell_j = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                if (!(std::exp(val[q][0]) * particle_volume(dim, settings.closure.diameter) <
                      maximum_solid_fraction(settings.closure)))
                  return false;
                const double jxw = fv.JxW(q);
                if (!alpha)
                  {
                    // the residual alone (most of IDA's calls): the same terms in plain doubles,
                    // 4-6 times faster than with the 12 derivatives; equal to the dual numbers' values
                    // up to rounding (a dual divides by multiplying with the reciprocal)
                    std::array<double, n_local> w{};
                    for (int c = 0; c < components; ++c)
                      {
                        w[value_index[c]] = val[q][c];
                        w[value_index[c] + 1] = grad[q][c][0];
                        w[rate_index[c]] = rate[q][c];
                      }
                    const Terms<double> f = terms(settings, g, w);
                    for (unsigned int i = 0; i < nd; ++i)
                      {
                        const int ci = fe.system_to_component_index(i).first;
                        if (!std::isfinite(f.G[ci]) || !std::isfinite(f.F[ci]))
                          return false;
                        cell_r(i) += (f.G[ci] * fv.shape_grad(i, q)[0] + f.F[ci] * fv.shape_value(i, q)) * jxw;
                      }
                    continue;
                  }
                std::array<D, n_local> w;
                for (int k = 0; k < n_local; ++k)
                  w[k] = D::variable(0.0, k);
                for (int c = 0; c < components; ++c)
                  {
                    w[value_index[c]].v = val[q][c];
                    w[value_index[c] + 1].v = grad[q][c][0];
                    w[rate_index[c]].v = rate[q][c];
                  }
                const Terms<D> f = terms(settings, g, w);
                for (unsigned int i = 0; i < nd; ++i)
                  {
                    const int ci = fe.system_to_component_index(i).first;
                    const double phi = fv.shape_value(i, q), dphi = fv.shape_grad(i, q)[0];
                    if (!std::isfinite(f.G[ci].v) || !std::isfinite(f.F[ci].v))
                      return false;
                    cell_r(i) += (f.G[ci].v * dphi + f.F[ci].v * phi) * jxw;
                    if (!alpha)
                      continue;
                    for (unsigned int j = 0; j < nd; ++j)
                      {
                        const int cj = fe.system_to_component_index(j).first;
                        const double pj = fv.shape_value(j, q), dpj = fv.shape_grad(j, q)[0];
                        const int a = value_index[cj], b = rate_index[cj];
                        const double dG = f.G[ci].d[a] * pj + f.G[ci].d[a + 1] * dpj + *alpha * f.G[ci].d[b] * pj;
                        const double dF = f.F[ci].d[a] * pj + f.F[ci].d[a + 1] * dpj + *alpha * f.F[ci].d[b] * pj;
                        cell_j(i, j) += (dG * dphi + dF * phi) * jxw;
                      }
                  }
              }
            for (unsigned int i = 0; i < nd; ++i)
              {
                res(local[i]) += cell_r(i);
                if (alpha)
                  for (unsigned int j = 0; j < nd; ++j)
                    jacobian.add(local[i], local[j], cell_j(i, j));
              }
          }
        // walls: energy flux and shear traction; v = 0 (impermeable) replaces the v rows there
        for (int side = 0; side < 2; ++side)
          {
            const auto &dofs = side == 0 ? bottom : top;
            const WallModel &wall = side == 0 ? settings.bottom : settings.top;
            using D3 = Dual<3>;
            const D3 psi = D3::variable(y(dofs[0]), 0), theta = D3::variable(y(dofs[1]), 1);
            const D3 u = components == 4 ? D3::variable(y(dofs[3]), 2) : D3(0.0);
            const WallFluxes<D3> flux = boundary(settings, wall, psi, theta, u);
            if (!std::isfinite(flux.energy_into_gas.v) || !std::isfinite(flux.traction.v))
              return false;
            const unsigned int cols[3] = {dofs[0], dofs[1], components == 4 ? dofs[3] : dofs[0]};
            const int nvars = components == 4 ? 3 : 2;
            res(dofs[1]) -= flux.energy_into_gas.v;
            if (alpha)
              for (int k = 0; k < nvars; ++k)
                jacobian.add(dofs[1], cols[k], -flux.energy_into_gas.d[k]);
            if (components == 4)
              {
                res(dofs[3]) += flux.traction.v;
                if (alpha)
                  for (int k = 0; k < nvars; ++k)
                    jacobian.add(dofs[3], cols[k], flux.traction.d[k]);
              }
            const unsigned int row = dofs[2];
            res(row) = y(row);
            if (alpha)
              for (auto it = jacobian.begin(row); it != jacobian.end(row); ++it)
                it->value() = it->column() == row ? 1.0 : 0.0;
          }
        return std::isfinite(res.l2_norm());
      }

      double mass(const dealii::Vector<double> &y) const
      {
        dealii::FEValues<1> fv(fe, quadrature, dealii::update_values | dealii::update_JxW_values);
        std::vector<dealii::Vector<double>> val(quadrature.size(), dealii::Vector<double>(components));
        double m = 0;
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            fv.reinit(cell);
            fv.get_function_values(y, val);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              m += std::exp(val[q][0]) * fv.JxW(q);
          }
        return m;
      }

      const Steady1dSettings &settings;
      const Gravity g;
      dealii::QGauss<1> quadrature;
      dealii::SparsityPattern sparsity;
      dealii::SparseMatrix<double> jacobian;
    };
  } // namespace

  double transient_jacobian_error_against_finite_differences(const Transient1dSettings &ts, double alpha)
  {
    Problem problem(ts);
    const unsigned int nd = problem.dof_handler.n_dofs();
    dealii::Vector<double> y(nd), y_dot(nd), r(nd), rp(nd), rm(nd);
    for (unsigned int i = 0; i < nd; ++i)
      {
        const double x = problem.dof_y[i] / ts.problem.height;
        switch (problem.dof_component[i])
          {
            case 0:
              y(i) = std::log(0.3) - 2 * x + 0.1 * std::sin(7 * x);
              break;
            case 1:
              y(i) = 0.3 * std::cos(3 * x);
              break;
            default:
              y(i) = 0.2 * std::sin(5 * x + problem.dof_component[i]);
          }
        y_dot(i) = 0.1 * std::cos(2 * x + i);
      }
    if (!problem.assemble(y, y_dot, r, &alpha))
      throw std::runtime_error("state outside the closure's range");
    double jmax = 0, worst = 0;
    for (auto it = problem.jacobian.begin(); it != problem.jacobian.end(); ++it)
      jmax = std::max(jmax, std::abs(it->value()));
    for (unsigned int j = 0; j < nd; ++j)
      {
        const double h = 1e-6;
        dealii::Vector<double> yp = y, ym = y, dp = y_dot, dm = y_dot;
        yp(j) += h;
        ym(j) -= h;
        dp(j) += alpha * h;
        dm(j) -= alpha * h;
        // F(y + h e_j, y' + alpha h e_j): the derivative is dF/dy + alpha dF/dy'
        problem.assemble(yp, dp, rp, nullptr);
        problem.assemble(ym, dm, rm, nullptr);
        double col = 0;
        for (unsigned int i = 0; i < nd; ++i)
          col = std::max(col, std::abs(rp(i) - rm(i)) / (2 * h));
        for (unsigned int i = 0; i < nd; ++i)
          worst = std::max(worst, std::abs((rp(i) - rm(i)) / (2 * h) - problem.jacobian.el(i, j)) / (col + 1e-9 * jmax));
      }
    return worst;
  }

  Transient1dSolution solve_transient_1d(const Transient1dSettings &ts)
  {
    const auto start = std::chrono::steady_clock::now();
    const Steady1dSettings &s = ts.problem;
    if (s.closure.dimension != 2)
      throw std::invalid_argument("the 1D continuum problems are implemented for disks (Dimension = 2)");
    if (!(ts.initial_temperature > 0) || !(ts.end_time > 0) || !(ts.output_interval > 0))
      throw std::invalid_argument("initial temperature, end time and output interval must be positive");
    if (s.bottom.holds_temperature() || s.top.holds_temperature())
      throw std::invalid_argument("a temperature held at a wall is a condition of the steady 1D solver only");
    Problem problem(ts);
    Transient1dSolution out;
    const unsigned int nd = problem.dof_handler.n_dofs();
    out.dofs = nd;

    // Initial state: at rest, isothermal, hydrostatic (so it starts near mechanical balance).
    std::vector<double> ys(nd), psi;
    for (unsigned int i = 0; i < nd; ++i)
      ys[i] = problem.dof_y[i];
    std::vector<double> sorted = ys;
    std::sort(sorted.begin(), sorted.end());
    if (!isothermal_profile(s, ts.initial_temperature, sorted, psi))
      {
        out.message = "no isothermal initial state below close packing at the initial temperature";
        return out;
      }
    dealii::Vector<double> y(nd), y_dot(nd);
    for (unsigned int i = 0; i < nd; ++i)
      {
        const auto k = std::lower_bound(sorted.begin(), sorted.end(), ys[i]) - sorted.begin();
        switch (problem.dof_component[i])
          {
            case 0:
              y(i) = psi[k];
              break;
            case 1:
              y(i) = std::log(ts.initial_temperature);
              break;
            default:
              y(i) = 0.0;
          }
      }
    // the FE mass of the interpolated profile differs from M by the interpolation error: rescale
    const double shift = std::log(s.mass_per_width / problem.mass(y));
    for (unsigned int i = 0; i < nd; ++i)
      if (problem.dof_component[i] == 0)
        y(i) += shift;

    using Ida = dealii::SUNDIALS::IDA<dealii::Vector<double>>;
    Ida::AdditionalData data(0.0, ts.end_time, 1e-4, ts.output_interval, 1e-14, 5, 10, 0.0, ts.absolute_tolerance,
                             ts.relative_tolerance, true, Ida::AdditionalData::use_y_diff,
                             Ida::AdditionalData::use_y_diff, 10);
    Ida ida(data);
    dealii::SparseDirectUMFPACK lu;
    bool failed = false;
    ida.reinit_vector = [nd](dealii::Vector<double> &v) { v.reinit(nd); };
    // Two guards, since deal.II 9.4's IDA loop retries a failing step without end (its error checks
    // are assertions, gone in Release): a budget of residual evaluations, and a collapse of the
    // step. The rate of progress is measured in windows of `window` evaluations as the advance of
    // the furthest time IDA has tried; the integration has stalled when a window's rate falls below
    // `collapse` times the best window's. A rate alone cannot tell a stiff start from a stall (the
    // bed of the tests starts at about 1e-3 time units per evaluation, as slow as the near-vacuum of
    // docs/models.md after 465 time units); a collapse against the run's own best can (the lowest
    // ratio of the healthy runs measured is 0.39, the near-vacuum's falls through 1e-3; docs/models.md).
    unsigned long calls = 0;
    const unsigned long window = transient_stall_window;
    const double collapse = transient_stall_collapse;
    double t_reached = 0, t_window_start = 0, best_rate = 0;
    ida.residual = [&](const double t, const dealii::Vector<double> &yy, const dealii::Vector<double> &yd,
                       dealii::Vector<double> &r) {
      t_reached = std::max(t_reached, t);
      if (!failed && ++calls % window == 0)
        {
          const double rate = (t_reached - t_window_start) / window;
          best_rate = std::max(best_rate, rate);
          t_window_start = t_reached;
          if (best_rate > 0)
            out.lowest_rate_ratio = std::min(out.lowest_rate_ratio, rate / best_rate);
          if (rate < collapse * best_rate)
            {
              out.message = "IDA's steps collapsed near t = " + std::to_string(t) + ": " +
                            std::to_string(rate) + " time units per residual evaluation over the last " +
                            std::to_string(window) + ", against " + std::to_string(best_rate) + " at best";
              failed = true;
            }
        }
      if (!failed && calls > ts.maximum_residual_evaluations)
        {
          out.message = "IDA used up its budget of " + std::to_string(ts.maximum_residual_evaluations) +
                        " residual evaluations at t = " + std::to_string(t) +
                        " (Transient/Maximum residual evaluations)";
          failed = true;
        }
      if (failed)
        {
          // deal.II 9.4's IDA loop cannot be left from a callback: freeze the state (F = y') so that
          // IDA reaches the final time at once; the failure is reported after solve_dae returns.
          r = yd;
          return 0;
        }
      return problem.assemble(yy, yd, r, nullptr) ? 0 : 1;
    };
    ida.setup_jacobian = [&](const double, const dealii::Vector<double> &yy, const dealii::Vector<double> &yd,
                             const double alpha) {
      dealii::Vector<double> r(nd);
      if (failed)
        {
          for (auto it = problem.jacobian.begin(); it != problem.jacobian.end(); ++it)
            it->value() = it->row() == it->column() ? alpha : 0.0;
        }
      else if (!problem.assemble(yy, yd, r, &alpha))
        return 1;
      lu.initialize(problem.jacobian);
      return 0;
    };
    ida.solve_with_jacobian = [&](const dealii::Vector<double> &rhs, dealii::Vector<double> &dst, const double) {
      lu.vmult(dst, rhs);
      return 0;
    };
    ida.differential_components = [&]() {
      dealii::IndexSet set(nd);
      set.add_range(0, nd);
      std::set<unsigned int> algebraic = {problem.bottom[2], problem.top[2]};
      for (unsigned int i : algebraic)
        set.subtract_set([&] {
          dealii::IndexSet one(nd);
          one.add_index(i);
          return one;
        }());
      return set;
    };
    ida.output_step = [&](const double t, const dealii::Vector<double> &sol, const dealii::Vector<double> &,
                          const unsigned int) {
      if (failed)
        return;
      if (out.times.empty())
        ida_loop::raise_step_limit<ida_loop::SerialVectorTag>(ida);
      // deal.II 9.4 calls this also after an IDASolve that failed short of its output time, and goes
      // on from there: an output off its schedule is IDA's failure
      const std::size_t k = out.times.size();
      if (ida_loop::off_schedule(t, k, 0.0, ts.output_interval, ts.end_time))
        {
          out.message = "IDA failed near t = " + std::to_string(t) + ", short of the output at " +
                        std::to_string(ida_loop::scheduled_time(k, 0.0, ts.output_interval, ts.end_time));
          failed = true;
          return;
        }
      out.times.push_back(t);
      out.temperature_bottom.push_back(std::exp(sol(problem.bottom[1])));
      double vmax = 0;
      for (unsigned int i = 0; i < nd; ++i)
        if (problem.dof_component[i] == 2)
          vmax = std::max(vmax, std::abs(sol(i)));
      out.max_speed.push_back(vmax);
      out.mass.push_back(problem.mass(sol));
    };
    out.steps = ida_loop::solve_quietly(ida, y, y_dot, failed, out.message);
    out.completed = !failed;
    if (!failed)
      {
        std::vector<unsigned int> order(nd);
        for (unsigned int i = 0; i < nd; ++i)
          order[i] = i;
        std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return problem.dof_y[a] < problem.dof_y[b]; });
        for (unsigned int i : order)
          {
            if (problem.dof_component[i] != 0)
              continue;
            out.y.push_back(problem.dof_y[i]);
            out.n.push_back(std::exp(y(i)));
          }
        for (unsigned int i : order)
          {
            const int c = problem.dof_component[i];
            if (c == 1)
              out.T.push_back(std::exp(y(i)));
            else if (c == 2)
              out.v.push_back(y(i));
            else if (c == 3)
              out.u.push_back(y(i));
          }
        if (out.u.empty())
          out.u.assign(out.y.size(), 0.0);
      }
    out.residual_evaluations = calls;
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  void write_transient_1d(const Transient1dSolution &r, const Steady1dSolution &steady, JsonObject &summary,
                          const std::string &output_dir)
  {
    summary.set("transient_completed", r.completed);
    summary.set("transient_message", r.message);
    summary.set("transient_steps", std::int64_t(r.steps));
    summary.set("transient_residual_evaluations", std::int64_t(r.residual_evaluations));
    summary.set("transient_lowest_rate_ratio", r.lowest_rate_ratio);
    summary.set("transient_wall_seconds", r.wall_seconds);
    if (!r.times.empty())
      {
        summary.set("transient_final_time", r.times.back());
        summary.set("transient_final_max_speed", r.max_speed.back());
        summary.set("transient_temperature_bottom", r.temperature_bottom.back());
      }
    if (r.completed && steady.converged && !r.y.empty())
      {
        // largest relative difference of T between the relaxed and the steady state
        double worst = 0;
        for (std::size_t i = 0; i < r.y.size(); ++i)
          worst = std::max(worst, std::abs(r.T[i] / detail::interpolate_linear(steady.y, steady.T, r.y[i]) - 1.0));
        summary.set("transient_steady_max_relative_difference_T", worst);
      }
    Hdf5File h5(output_dir + "/transient.h5");
    h5.write("/transient/time", r.times);
    h5.write("/transient/temperature_bottom", r.temperature_bottom);
    h5.write("/transient/max_speed", r.max_speed);
    h5.write("/transient/mass", r.mass);
    // the final state named as every profile file names its fields (/profiles/position, ...)
    h5.write("/transient/final/position", r.y);
    h5.write("/transient/final/density", r.n);
    h5.write("/transient/final/temperature", r.T);
    h5.write("/transient/final/velocity", r.u);
    h5.write("/transient/final/vertical_velocity", r.v);
    h5.close();
    summary.write(output_dir + "/summary.json");
  }
} // namespace granscale::continuum
