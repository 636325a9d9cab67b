// What is measured and written of a Navier-Stokes state: the records (integrals, extremes, errors
// against a manufactured solution, Fourier modes), the samples on the settings' grid and the VTU
// series; see navier_stokes_problem.h.
#include "continuum/navier_stokes_problem.h"

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace granscale::continuum::navier_stokes_detail
{
  /// The integrals and Fourier coefficients of a state.
  template <int dim>
  NavierStokesRecord Problem<dim>::record(double t, const Vector &y, const Vector &y_dot)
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
  template <int dim>
  std::vector<double> Problem<dim>::sample_grid() const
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

  /// One VTU file per output (with its parallel record) and the PVD series.
  template <int dim>
  void Problem<dim>::write_vtu(double t, const Vector &y, unsigned int index)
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

#define GRANSCALE_NAVIER_STOKES_OUTPUT(dim)                                                                          \
  template NavierStokesRecord Problem<dim>::record(double, const Problem<dim>::Vector &, const Problem<dim>::Vector &); \
  template std::vector<double> Problem<dim>::sample_grid() const;                                                    \
  template void Problem<dim>::write_vtu(double, const Problem<dim>::Vector &, unsigned int);
  GRANSCALE_NAVIER_STOKES_OUTPUT(2)
  GRANSCALE_NAVIER_STOKES_OUTPUT(3)
#undef GRANSCALE_NAVIER_STOKES_OUTPUT
} // namespace granscale::continuum::navier_stokes_detail
