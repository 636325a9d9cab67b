// Granular Navier-Stokes in 2D and 3D on p4est and PETSc; see navier_stokes.h.
#include "continuum/navier_stokes.h"

#include "common/interrupt.h"
#include "common/json.h"
#include "continuum/dual.h"
#include "continuum/flow_terms.h"
#include "continuum/ida_loop.h"
#include "continuum/profile_tools.h"

#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>
#include <deal.II/sundials/ida.h>

#include <petscksp.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace granscale::continuum
{
  namespace ida_loop
  {
    GRANSCALE_IDA_MEMORY_TAG(PetscVectorTag, dealii::PETScWrappers::MPI::Vector);
  }

  namespace
  {
    /// A number in a message: six significant digits.
    std::string number_text(double x)
    {
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", x);
      return text;
    }


    using namespace flow_terms;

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

    template <int dim>
    class Problem
    {
    public:
      static constexpr int components = dim + 2;
      static constexpr int n_vars = components * components;
      using D = Dual<n_vars>;
      using Vector = dealii::PETScWrappers::MPI::Vector;

      Problem(const NavierStokesSettings &s, MPI_Comm comm)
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

      /// Axes with periodic faces: all, or all but the last with walls.
      int periodic_axes() const { return settings.walls ? dim - 1 : dim; }

      /// The wall whose boundary id is `id` (nullptr for a periodic face).
      const WallModel *wall_of(dealii::types::boundary_id id) const
      {
        if (!settings.walls)
          return nullptr;
        return id == bottom_id ? &settings.bottom : id == top_id ? &settings.top : nullptr;
      }

      void initial_values(Vector &y)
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
      void write_checkpoint(double t, const Vector &y)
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
      void ghost(const Vector &y, const Vector &y_dot)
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
      bool assemble(double t, const Vector &y, const Vector &y_dot, Vector &res, const double *alpha)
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
      template <typename Cell>
      bool add_wall_terms(const Cell &cell, double t, const double *alpha, dealii::Vector<double> &cell_r,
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
      std::array<double, 2> wall_power() const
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

      /// The integrals and Fourier coefficients of a state.
      NavierStokesRecord record(double t, const Vector &y, const Vector &y_dot)
      {
        ghost(y, y_dot);
        const unsigned int nq = quadrature.size();
        dealii::FEValues<dim> fv(fe, quadrature,
                                 dealii::update_values | dealii::update_gradients | dealii::update_quadrature_points |
                                   dealii::update_JxW_values);
        std::vector<dealii::Vector<double>> val(nq, dealii::Vector<double>(components)),
          rate(nq, dealii::Vector<double>(components));
        std::vector<std::vector<dealii::Tensor<1, dim>>> grad(nq, std::vector<dealii::Tensor<1, dim>>(components));
        const std::size_t nk = settings.wavevectors.size();
        // sums: mass, momentum (3), energy, energy rate, dissipation, n T, squared errors (5), bath
        // power, gravity power, then 10 per wavevector
        const int e0 = 8, b0 = 13, g0 = 14, m0 = 15;
        std::vector<double> sums(m0 + 10 * nk, 0.0);
        double min_n = 1e300, max_n = 0, min_T = 1e300, max_T = 0;
        const double d = dim;
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            fv.reinit(cell);
            fv.get_function_values(ghosted_y, val);
            fv.get_function_values(ghosted_y_dot, rate);
            fv.get_function_gradients(ghosted_y, grad);
            for (unsigned int q = 0; q < nq; ++q)
              {
                std::array<double, n_vars> w{};
                set_local_variables<dim>(w, val[q], grad[q], rate[q]);
                const PointTerms<dim, double> f = point_terms<dim>(settings.closure, bath, vacuum_length, w);
                const double jxw = fv.JxW(q), n = std::exp(val[q][0]), T = std::exp(val[q][dim + 1]);
                double u2 = 0;
                for (int i = 0; i < dim; ++i)
                  {
                    sums[1 + i] += n * val[q][1 + i] * jxw;
                    u2 += val[q][1 + i] * val[q][1 + i];
                  }
                sums[0] += n * jxw;
                sums[4] += n * (0.5 * u2 + 0.5 * d * T) * jxw;
                sums[5] += (f.F[dim + 1] - f.dissipation + f.bath_power + f.gravity_power) * jxw;
                sums[b0] += f.bath_power * jxw;
                sums[g0] += f.gravity_power * jxw;
                sums[6] += f.dissipation * jxw;
                sums[7] += n * T * jxw;
                min_n = std::min(min_n, n);
                max_n = std::max(max_n, n);
                min_T = std::min(min_T, T);
                max_T = std::max(max_T, T);
                const auto &x = fv.quadrature_point(q);
                if (settings.exact)
                  {
                    std::array<double, 3> p{};
                    for (int i = 0; i < dim; ++i)
                      p[i] = x[i];
                    const FlowState e = settings.exact(p, t);
                    double d2[5] = {n - e.n, 0, 0, 0, T - e.T};
                    for (int i = 0; i < dim; ++i)
                      d2[1 + i] = val[q][1 + i] - e.u[i];
                    for (int k = 0; k < 5; ++k)
                      sums[e0 + k] += d2[k] * d2[k] * jxw;
                  }
                for (std::size_t m = 0; m < nk; ++m)
                  {
                    double phase = 0;
                    for (int i = 0; i < dim; ++i)
                      phase += settings.wavevectors[m][i] * x[i];
                    const double c = std::cos(phase) * jxw, s = -std::sin(phase) * jxw;
                    double fields[5] = {n, 0.0, 0.0, 0.0, T};
                    for (int i = 0; i < dim; ++i)
                      fields[1 + i] = val[q][1 + i];
                    for (int k = 0; k < 5; ++k)
                      {
                        sums[m0 + 10 * m + 2 * k] += fields[k] * c;
                        sums[m0 + 10 * m + 2 * k + 1] += fields[k] * s;
                      }
                  }
              }
          }
        dealii::Utilities::MPI::sum(sums, comm, sums);
        NavierStokesRecord r;
        r.time = t;
        r.mass = sums[0];
        for (int i = 0; i < dim; ++i)
          r.momentum[i] = sums[1 + i];
        r.energy = sums[4];
        r.energy_rate = sums[5];
        r.dissipation = sums[6];
        r.bath_power = sums[b0];
        r.gravity_power = sums[g0];
        r.wall_power = wall_power();
        r.mean_temperature = sums[7] / sums[0];
        r.min_n = dealii::Utilities::MPI::min(min_n, comm);
        r.max_n = dealii::Utilities::MPI::max(max_n, comm);
        r.min_T = dealii::Utilities::MPI::min(min_T, comm);
        r.max_T = dealii::Utilities::MPI::max(max_T, comm);
        for (int k = 0; k < 5; ++k)
          r.l2_error[k] = std::sqrt(sums[e0 + k]);
        if (settings.grid_cells[0] > 0)
          r.grid = sample_grid();
        double volume = 1;
        for (int i = 0; i < dim; ++i)
          volume *= settings.box[i];
        r.modes.resize(nk);
        for (std::size_t m = 0; m < nk; ++m)
          for (int k = 0; k < 5; ++k)
            r.modes[m][k] = {sums[m0 + 10 * m + 2 * k] / volume, sums[m0 + 10 * m + 2 * k + 1] / volume};
        return r;
      }

      /// n, u, T at the centres of the settings' grid (ghosted_y holds the state): each rank evaluates
      /// the points in its own cells (a point on a face belongs to the cell above it), then a sum.
      std::vector<double> sample_grid() const
      {
        std::array<unsigned int, 3> m{{1, 1, 1}};
        std::size_t points = 1;
        for (int k = 0; k < dim; ++k)
          {
            m[k] = settings.grid_cells[k];
            points *= m[k];
          }
        std::vector<double> out(points * components, 0.0);
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            const dealii::Point<dim> lo = cell->vertex(0), hi = cell->vertex(dealii::GeometryInfo<dim>::vertices_per_cell - 1);
            // the grid indices along each axis whose centres fall in this cell, by the mesh cell index
            // floor(x / H) that every rank computes alike (so that each point has one owner)
            std::array<std::vector<unsigned int>, 3> along;
            for (int k = 0; k < 3; ++k)
              {
                if (k >= dim)
                  {
                    along[k] = {0};
                    continue;
                  }
                const double h = settings.box[k] / m[k];
                const long mine = mesh_index(k, 0.5 * (lo[k] + hi[k]));
                for (unsigned int i = 0; i < m[k]; ++i)
                  if (mesh_index(k, (i + 0.5) * h) == mine)
                    along[k].push_back(i);
              }
            std::vector<dealii::Point<dim>> reference;
            std::vector<std::size_t> index;
            for (unsigned int c : along[2])
              for (unsigned int b : along[1])
                for (unsigned int a : along[0])
                  {
                    const unsigned int idx[3] = {a, b, c};
                    dealii::Point<dim> p;
                    std::size_t flat = 0, stride = 1;
                    for (int k = 0; k < dim; ++k)
                      {
                        const double x = (idx[k] + 0.5) * settings.box[k] / m[k];
                        p[k] = (x - lo[k]) / (hi[k] - lo[k]);
                        flat += stride * idx[k];
                        stride *= m[k];
                      }
                    reference.push_back(p);
                    index.push_back(flat);
                  }
            if (reference.empty())
              continue;
            dealii::FEValues<dim> fv(fe, dealii::Quadrature<dim>(reference), dealii::update_values);
            fv.reinit(cell);
            std::vector<dealii::Vector<double>> val(reference.size(), dealii::Vector<double>(components));
            fv.get_function_values(ghosted_y, val);
            for (std::size_t q = 0; q < reference.size(); ++q)
              {
                double *o = &out[index[q] * components];
                o[0] = std::exp(val[q][0]);
                for (int k = 0; k < dim; ++k)
                  o[1 + k] = val[q][1 + k];
                o[dim + 1] = std::exp(val[q][dim + 1]);
              }
          }
        dealii::Utilities::MPI::sum(out, comm, out);
        return out;
      }

      /// The index of the mesh's cell layer along axis k that holds coordinate x (the upper one on a
      /// face between two), the same on every rank.
      long mesh_index(int k, double x) const
      {
        const auto &e = edges[k];
        const long i = long(std::upper_bound(e.begin(), e.end(), x) - e.begin()) - 1;
        return std::clamp(i, 0L, long(e.size()) - 2);
      }

      /// One VTU file per output (with its parallel record) and the PVD series.
      void write_vtu(double t, const Vector &y, unsigned int index)
      {
        scratch = y;
        constraints.distribute(scratch);
        // nodal values of n and T (the interpolant of exp of the nodal ln n, ln T)
        std::vector<dealii::types::global_dof_index> local(fe.n_dofs_per_cell());
        Vector fields(owned, comm);
        fields = scratch;
        for (const auto &cell : dof_handler.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            cell->get_dof_indices(local);
            for (unsigned int i = 0; i < local.size(); ++i)
              {
                const int c = fe.system_to_component_index(i).first;
                if ((c == 0 || c == dim + 1) && owned.is_element(local[i]))
                  fields(local[i]) = std::exp(scratch(local[i]));
              }
          }
        fields.compress(dealii::VectorOperation::insert);
        ghosted_y = fields;
        dealii::DataOut<dim> out;
        out.attach_dof_handler(dof_handler);
        std::vector<std::string> names(components, "velocity");
        names[0] = "density";
        names[dim + 1] = "temperature";
        std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> kinds(
          components, dealii::DataComponentInterpretation::component_is_part_of_vector);
        kinds[0] = kinds[dim + 1] = dealii::DataComponentInterpretation::component_is_scalar;
        out.add_data_vector(ghosted_y, names, dealii::DataOut<dim>::type_dof_data, kinds);
        out.build_patches(settings.degree);
        const std::string pvtu = out.write_vtu_with_pvtu_record(settings.vtu_directory + "/", "fields", index, comm, 4);
        series.emplace_back(t, pvtu);
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          {
            std::ofstream pvd(settings.vtu_directory + "/fields.pvd");
            dealii::DataOutBase::write_pvd_record(pvd, series);
          }
      }

      const NavierStokesSettings &settings;
      BodyForces bath;
      double vacuum_length = 0; ///< L of the near vacuum's drift (0: none)
      MPI_Comm comm;
      dealii::parallel::distributed::Triangulation<dim> triangulation;
      dealii::FESystem<dim> fe;
      dealii::DoFHandler<dim> dof_handler;
      dealii::QGauss<dim> quadrature;
      dealii::QGauss<dim - 1> face_quadrature;
      /// Boundary ids of the walls (the faces of the last axis; subdivided_hyper_rectangle's colours).
      static constexpr dealii::types::boundary_id bottom_id = 2 * (dim - 1), top_id = 2 * (dim - 1) + 1;
      /// Vertex coordinates of the mesh along each axis.
      std::array<std::vector<double>, dim> edges;
      dealii::IndexSet owned, relevant;
      dealii::AffineConstraints<double> constraints;
      dealii::PETScWrappers::MPI::SparseMatrix jacobian;
      Vector ghosted_y, ghosted_y_dot, scratch;
      std::vector<std::pair<double, std::string>> series;
      /// Residuals refused (IDA then cuts its step): a solid fraction at or above the closure's
      /// maximum at a quadrature point, or terms that are not finite.
      unsigned long refused_dense = 0, refused_nonfinite = 0;
      /// The highest ln T over this rank's quadrature points in the last assembly, and ln n and the
      /// position there.
      double highest_ln_T = 0, hottest_ln_n = 0;
      std::array<double, 3> hottest{};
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
