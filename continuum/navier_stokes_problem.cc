// The Navier-Stokes problem's mesh, initial state, checkpoint and weak form; see
// navier_stokes_problem.h.
#include "continuum/navier_stokes_problem.h"

#include "common/json.h"
#include "continuum/profile_tools.h"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace granscale::continuum::navier_stokes_detail
{
  namespace
  {
    template <int dim>
    class InitialFields : public dealii::Function<dim>
    {
    public:
      explicit InitialFields(const std::function<FlowState(const std::array<double, 3> &)> &f)
        : dealii::Function<dim>(dim + 2), f_(f)
      {}
      double value(const dealii::Point<dim> &p, const unsigned int c) const override
      {
        std::array<double, 3> x{};
        for (int i = 0; i < dim; ++i)
          x[i] = p[i];
        const FlowState s = f_(x);
        if (c == 0)
          return std::log(s.n);
        if (c == dim + 1)
          return std::log(s.T);
        return s.u[c - 1];
      }

    private:
      std::function<FlowState(const std::array<double, 3> &)> f_;
    };

    /// A source callback's (mass, momentum x, y, z, energy) at point p and time t, per field of the
    /// weak form (0 = mass, 1..dim = momentum, dim + 1 = energy).
    template <int dim>
    std::array<double, dim + 2> per_field(const std::function<std::array<double, 5>(const std::array<double, 3> &, double)> &f,
                                          const dealii::Point<dim> &p, double t)
    {
      std::array<double, 3> x{};
      for (int i = 0; i < dim; ++i)
        x[i] = p[i];
      const auto all = f(x, t);
      std::array<double, dim + 2> out{};
      for (int c = 0; c <= dim; ++c)
        out[c] = all[c];
      out[dim + 1] = all[4];
      return out;
    }
  } // namespace

  template <int dim>
  Problem<dim>::Problem(const NavierStokesSettings &s, MPI_Comm comm)
    : settings(s)
    , comm(comm)
    , triangulation(comm)
    , fe(dealii::FE_Q<dim>(s.degree), components)
    , dof_handler(triangulation)
    , quadrature(s.degree + 2)
    , face_quadrature(s.degree + 2)
  {
    bath.on = s.bath;
    bath.temperature = s.bath_temperature;
    bath.rate = s.bath ? 1.0 / s.damping_time : 0.0;
    bath.gravity = s.gravity;
    vacuum_length = s.vacuum_knudsen * (s.walls ? s.box[dim - 1] : *std::max_element(s.box.begin(), s.box.begin() + dim));
    std::vector<std::vector<double>> steps(dim);
    dealii::Point<dim> corner;
    for (int i = 0; i < dim; ++i)
      {
        corner[i] = s.box[i];
        if (s.walls && i == dim - 1)
          steps[i] = detail::graded_cell_sizes(s.box[i], s.cells[i], s.grading,
                                               s.top.kind != WallModel::Kind::open);
        else
          steps[i].assign(s.cells[i], s.box[i] / s.cells[i]);
        edges[i].assign(1, 0.0);
        for (double h : steps[i])
          edges[i].push_back(edges[i].back() + h);
        edges[i].back() = s.box[i];
      }
    dealii::GridGenerator::subdivided_hyper_rectangle(triangulation, steps, dealii::Point<dim>(), corner, true);
    std::vector<dealii::GridTools::PeriodicFacePair<typename dealii::parallel::distributed::Triangulation<dim>::cell_iterator>>
      pairs;
    for (int i = 0; i < periodic_axes(); ++i)
      dealii::GridTools::collect_periodic_faces(triangulation, 2 * i, 2 * i + 1, i, pairs);
    triangulation.add_periodicity(pairs);
    if (!s.restart_from.empty())
      triangulation.load(s.restart_from + "/mesh", false);
    dof_handler.distribute_dofs(fe);
    owned = dof_handler.locally_owned_dofs();
    dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    constraints.reinit(relevant);
    for (int i = 0; i < periodic_axes(); ++i)
      dealii::DoFTools::make_periodicity_constraints(dof_handler, 2 * i, 2 * i + 1, i, constraints);
    if (s.walls)
      {
        // impermeable walls: the normal velocity (field dim) vanishes on them
        std::vector<bool> normal(components, false);
        normal[dim] = true;
        for (const unsigned int id : {bottom_id, top_id})
          dealii::VectorTools::interpolate_boundary_values(dof_handler, id,
                                                           dealii::Functions::ZeroFunction<dim>(components),
                                                           constraints, dealii::ComponentMask(normal));
      }
    constraints.close();
    dealii::DynamicSparsityPattern dsp(relevant);
    dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    dealii::SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    jacobian.reinit(owned, owned, dsp, comm);
    ghosted_y.reinit(owned, relevant, comm);
    ghosted_y_dot.reinit(owned, relevant, comm);
    scratch.reinit(owned, comm);
  }

  template <int dim>
  void Problem<dim>::initial_values(Vector &y)
  {
    y.reinit(owned, comm);
    if (!settings.restart_from.empty())
      {
        dealii::parallel::distributed::SolutionTransfer<dim, Vector> transfer(dof_handler);
        transfer.deserialize(y);
      }
    else
      dealii::VectorTools::interpolate(dof_handler, InitialFields<dim>(settings.initial_state), y);
    constraints.distribute(y);
  }

  /// The mesh and the state at time t into settings.checkpoint_directory (collective), then, on
  /// rank 0, checkpoint.json with the time and the discretisation a restart must match.
  template <int dim>
  void Problem<dim>::write_checkpoint(double t, const Vector &y)
  {
    const std::string dir = settings.checkpoint_directory;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::filesystem::create_directories(dir);
    dealii::Utilities::MPI::sum(0, comm); // the directory exists for every rank
    scratch = y;
    constraints.distribute(scratch);
    ghosted_y = scratch;
    dealii::parallel::distributed::SolutionTransfer<dim, Vector> transfer(dof_handler);
    transfer.prepare_for_serialization(ghosted_y);
    triangulation.save(dir + "/mesh");
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        JsonObject j;
        j.set("time", t);
        j.set("discretisation", discretisation_text(settings));
        j.write(dir + "/checkpoint.json");
      }
  }

  /// y and y' with their constraints applied, into the ghosted vectors the assembly reads.
  template <int dim>
  void Problem<dim>::ghost(const Vector &y, const Vector &y_dot)
  {
    scratch = y;
    constraints.distribute(scratch);
    ghosted_y = scratch;
    scratch = y_dot;
    constraints.distribute(scratch);
    ghosted_y_dot = scratch;
  }

  /// F(t, y, y') of IDA (constrained rows zero); with `alpha`, also dF/dy + alpha dF/dy'.
  /// False where a field is not finite or n leaves the closure's range (IDA then cuts the step).
  template <int dim>
  bool Problem<dim>::assemble(double t, const Vector &y, const Vector &y_dot, Vector &res, const double *alpha)
  {
    ghost(y, y_dot);
    res = 0;
    if (alpha)
      jacobian = 0;
    const unsigned int nd = fe.n_dofs_per_cell(), nq = quadrature.size();
    const bool sourced = static_cast<bool>(settings.source);
    dealii::FEValues<dim> fv(fe, quadrature,
                             dealii::update_values | dealii::update_gradients | dealii::update_JxW_values |
                               dealii::update_quadrature_points);
    highest_ln_T = -std::numeric_limits<double>::infinity();
    std::vector<dealii::Vector<double>> val(nq, dealii::Vector<double>(components)),
      rate(nq, dealii::Vector<double>(components));
    std::vector<std::vector<dealii::Tensor<1, dim>>> grad(nq, std::vector<dealii::Tensor<1, dim>>(components));
    std::vector<dealii::types::global_dof_index> local(nd);
    std::array<double, components> source{};
    dealii::Vector<double> cell_r(nd);
    dealii::FullMatrix<double> cell_j(nd, nd);
    std::vector<int> comp(nd);
    for (unsigned int i = 0; i < nd; ++i)
      comp[i] = fe.system_to_component_index(i).first;
    const double max_nu = maximum_solid_fraction(settings.closure);
    const double v_particle = particle_volume(dim, settings.closure.diameter);
    bool ok = true;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fv.reinit(cell);
        cell->get_dof_indices(local);
        fv.get_function_values(ghosted_y, val);
        fv.get_function_values(ghosted_y_dot, rate);
        fv.get_function_gradients(ghosted_y, grad);
        cell_r = 0;
        if (alpha)
          cell_j = 0;
        for (unsigned int q = 0; q < nq && ok; ++q)
          {
            if (val[q][dim + 1] > highest_ln_T)
              {
                highest_ln_T = val[q][dim + 1];
                hottest_ln_n = val[q][0];
                for (int i = 0; i < dim; ++i)
                  hottest[i] = fv.quadrature_point(q)[i];
              }
            if (!(std::exp(val[q][0]) * v_particle < max_nu) || !std::isfinite(val[q][dim + 1]))
              {
                ++refused_dense;
                ok = false;
                break;
              }
            const double jxw = fv.JxW(q);
            if (sourced)
              source = per_field(settings.source, fv.quadrature_point(q), t);
            if (!alpha)
              {
                std::array<double, n_vars> w{};
                set_local_variables<dim>(w, val[q], grad[q], rate[q]);
                const PointTerms<dim, double> f = point_terms<dim>(settings.closure, bath, vacuum_length, w);
                if (!std::isfinite(f.dissipation) || !std::isfinite(f.F[dim + 1]) || !std::isfinite(f.G[dim + 1][0]))
                  {
                    ++refused_nonfinite;
                    ok = false;
                    break;
                  }
                for (unsigned int i = 0; i < nd; ++i)
                  {
                    const int ci = comp[i];
                    double r = (f.F[ci] - source[ci]) * fv.shape_value(i, q);
                    const auto dphi = fv.shape_grad(i, q);
                    for (int j = 0; j < dim; ++j)
                      r += f.G[ci][j] * dphi[j];
                    cell_r(i) += r * jxw;
                  }
                continue;
              }
            std::array<D, n_vars> w;
            for (int k = 0; k < n_vars; ++k)
              w[k] = D::variable(0.0, k);
            set_local_variables<dim>(w, val[q], grad[q], rate[q]);
            const PointTerms<dim, D> f = point_terms<dim>(settings.closure, bath, vacuum_length, w);
            if (!std::isfinite(f.dissipation.v) || !std::isfinite(f.F[dim + 1].v) || !std::isfinite(f.G[dim + 1][0].v))
              {
                ++refused_nonfinite;
                ok = false;
                break;
              }
            // per test function i: W[v] = d(its integrand)/d(local variable v); then the entry of
            // trial function j is W . (phi_j, grad phi_j, alpha phi_j) on the block of j's field
            std::array<double, n_vars> W;
            for (unsigned int i = 0; i < nd; ++i)
              {
                const int ci = comp[i];
                const double phi_i = fv.shape_value(i, q);
                const auto dphi_i = fv.shape_grad(i, q);
                double r = (f.F[ci].v - source[ci]) * phi_i;
                for (int l = 0; l < dim; ++l)
                  r += f.G[ci][l].v * dphi_i[l];
                cell_r(i) += r * jxw;
                for (int v = 0; v < n_vars; ++v)
                  {
                    double x = f.F[ci].d[v] * phi_i;
                    for (int l = 0; l < dim; ++l)
                      x += f.G[ci][l].d[v] * dphi_i[l];
                    W[v] = x * jxw;
                  }
                for (unsigned int j = 0; j < nd; ++j)
                  {
                    const int cj = comp[j];
                    const auto dphi_j = fv.shape_grad(j, q);
                    double e = (W[value_var<dim>(cj)] + *alpha * W[rate_var<dim>(cj)]) * fv.shape_value(j, q);
                    for (int k = 0; k < dim; ++k)
                      e += W[grad_var<dim>(cj, k)] * dphi_j[k];
                    cell_j(i, j) += e;
                  }
              }
          }
        if (!ok)
          break;
        if (settings.walls && cell->at_boundary())
          ok = add_wall_terms(cell, t, alpha, cell_r, cell_j, comp);
        if (!ok)
          break;
        if (alpha)
          constraints.distribute_local_to_global(cell_j, cell_r, local, jacobian, res);
        else
          constraints.distribute_local_to_global(cell_r, local, res);
      }
    ok = dealii::Utilities::MPI::min(ok ? 1 : 0, comm) == 1;
    res.compress(dealii::VectorOperation::add);
    if (alpha)
      jacobian.compress(dealii::VectorOperation::add);
    return ok;
  }

  /// The wall terms of a cell's faces on a wall into its residual (and Jacobian, with `alpha`);
  /// ghosted_y holds the state.  False where the law's terms are not finite.
  template <int dim>
  template <typename Cell>
  bool Problem<dim>::add_wall_terms(const Cell &cell, double t, const double *alpha, dealii::Vector<double> &cell_r,
                      dealii::FullMatrix<double> &cell_j, const std::vector<int> &comp)
  {
    using DW = Dual<dim + 1>;
    const bool sourced = static_cast<bool>(settings.boundary_source);
    dealii::FEFaceValues<dim> ffv(fe, face_quadrature,
                                  dealii::update_values | dealii::update_JxW_values |
                                    (sourced ? dealii::update_quadrature_points : dealii::update_default));
    const unsigned int nd = fe.n_dofs_per_cell(), nq = face_quadrature.size();
    std::vector<dealii::Vector<double>> val(nq, dealii::Vector<double>(components));
    for (const unsigned int face : cell->face_indices())
      {
        if (!cell->face(face)->at_boundary())
          continue;
        const WallModel *wall = wall_of(cell->face(face)->boundary_id());
        if (!wall)
          continue;
        ffv.reinit(cell, face);
        ffv.get_function_values(ghosted_y, val);
        for (unsigned int q = 0; q < nq; ++q)
          {
            std::array<double, components> b{};
            if (sourced)
              b = per_field(settings.boundary_source, ffv.quadrature_point(q), t);
            std::array<DW, dim + 1> w;
            w[0] = DW::variable(val[q][0], 0);
            w[1] = DW::variable(val[q][dim + 1], 1);
            for (int i = 0; i + 1 < dim; ++i)
              w[2 + i] = DW::variable(val[q][1 + i], 2 + i);
            const WallTerms<dim, DW> f = wall_terms<dim>(settings.closure, *wall, w);
            for (int c = 0; c < components; ++c)
              if (!std::isfinite(f.F[c].v))
                {
                  ++refused_nonfinite;
                  return false;
                }
            const double jxw = ffv.JxW(q);
            for (unsigned int i = 0; i < nd; ++i)
              {
                const int ci = comp[i];
                const double phi_i = ffv.shape_value(i, q);
                cell_r(i) += (f.F[ci].v - b[ci]) * phi_i * jxw;
                if (!alpha)
                  continue;
                for (unsigned int j = 0; j < nd; ++j)
                  {
                    const int v = wall_var<dim>(comp[j]);
                    if (v >= 0)
                      cell_j(i, j) += f.F[ci].d[v] * ffv.shape_value(j, q) * phi_i * jxw;
                  }
              }
          }
      }
    return true;
  }

  /// Energy into the gas through the bottom and the top wall (ghosted_y holds the state).
  template <int dim>
  std::array<double, 2> Problem<dim>::wall_power() const
  {
    std::vector<double> power(2, 0.0);
    if (!settings.walls)
      return {{0.0, 0.0}};
    dealii::FEFaceValues<dim> ffv(fe, face_quadrature, dealii::update_values | dealii::update_JxW_values);
    std::vector<dealii::Vector<double>> val(face_quadrature.size(), dealii::Vector<double>(components));
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !cell->at_boundary())
          continue;
        for (const unsigned int face : cell->face_indices())
          {
            if (!cell->face(face)->at_boundary())
              continue;
            const auto id = cell->face(face)->boundary_id();
            const WallModel *wall = wall_of(id);
            if (!wall)
              continue;
            ffv.reinit(cell, face);
            ffv.get_function_values(ghosted_y, val);
            for (unsigned int q = 0; q < face_quadrature.size(); ++q)
              {
                std::array<double, dim + 1> w{};
                w[0] = val[q][0];
                w[1] = val[q][dim + 1];
                for (int i = 0; i + 1 < dim; ++i)
                  w[2 + i] = val[q][1 + i];
                power[id == bottom_id ? 0 : 1] += wall_terms<dim>(settings.closure, *wall, w).power * ffv.JxW(q);
              }
          }
      }
    dealii::Utilities::MPI::sum(power, comm, power);
    return {{power[0], power[1]}};
  }

  template class Problem<2>;
  template class Problem<3>;
} // namespace granscale::continuum::navier_stokes_detail
