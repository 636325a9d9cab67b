// The discretised granular Navier-Stokes problem in 2D and 3D: the p4est mesh with its periodic
// faces and walls, the PETSc vectors, the weak form's residual and exact Jacobian
// (navier_stokes_problem.cc), and what is measured and written of a state: the records, the grid
// samples and the VTU series (navier_stokes_output.cc).  navier_stokes.cc drives it in time with
// IDA.  deal.II throughout: included by continuum/navier_stokes*.cc only.
#pragma once

#include "continuum/dual.h"
#include "continuum/flow_terms.h"
#include "continuum/navier_stokes.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace granscale::continuum::navier_stokes_detail
{
  using namespace flow_terms;

  /// A number in a message: six significant digits.
  inline std::string number_text(double x)
  {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", x);
    return text;
  }

  template <int dim>
  class Problem
  {
  public:
    static constexpr int components = dim + 2;
    static constexpr int n_vars = components * components;
    using D = Dual<n_vars>;
    using Vector = dealii::PETScWrappers::MPI::Vector;

    Problem(const NavierStokesSettings &s, MPI_Comm comm);

    /// Axes with periodic faces: all, or all but the last with walls.
    int periodic_axes() const { return settings.walls ? dim - 1 : dim; }

    /// The wall whose boundary id is `id` (nullptr for a periodic face).
    const WallModel *wall_of(dealii::types::boundary_id id) const
    {
      if (!settings.walls)
        return nullptr;
      return id == bottom_id ? &settings.bottom : id == top_id ? &settings.top : nullptr;
    }

    /// The initial state (or the checkpoint's) into y, with its constraints.
    void initial_values(Vector &y);

    /// The mesh and the state at time t into settings.checkpoint_directory (collective), then, on
    /// rank 0, checkpoint.json with the time and the discretisation a restart must match.
    void write_checkpoint(double t, const Vector &y);

    /// y and y' with their constraints applied, into the ghosted vectors the assembly reads.
    void ghost(const Vector &y, const Vector &y_dot);

    /// F(t, y, y') of IDA (constrained rows zero); with `alpha`, also dF/dy + alpha dF/dy'.
    /// False where a field is not finite or n leaves the closure's range (IDA then cuts the step).
    bool assemble(double t, const Vector &y, const Vector &y_dot, Vector &res, const double *alpha);

    /// The wall terms of a cell's faces on a wall into its residual (and Jacobian, with `alpha`);
    /// ghosted_y holds the state.  False where the law's terms are not finite.
    template <typename Cell>
    bool add_wall_terms(const Cell &cell, double t, const double *alpha, dealii::Vector<double> &cell_r,
                        dealii::FullMatrix<double> &cell_j, const std::vector<int> &comp);

    /// Energy into the gas through the bottom and the top wall (ghosted_y holds the state).
    std::array<double, 2> wall_power() const;

    /// The integrals and Fourier coefficients of a state.
    NavierStokesRecord record(double t, const Vector &y, const Vector &y_dot);

    /// n, u, T at the centres of the settings' grid (ghosted_y holds the state): each rank evaluates
    /// the points in its own cells (a point on a face belongs to the cell above it), then a sum.
    std::vector<double> sample_grid() const;

    /// The index of the mesh's cell layer along axis k that holds coordinate x (the upper one on a
    /// face between two), the same on every rank.
    long mesh_index(int k, double x) const
    {
      const auto &e = edges[k];
      const long i = long(std::upper_bound(e.begin(), e.end(), x) - e.begin()) - 1;
      return std::clamp(i, 0L, long(e.size()) - 2);
    }

    /// One VTU file per output (with its parallel record) and the PVD series.
    void write_vtu(double t, const Vector &y, unsigned int index);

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
} // namespace granscale::continuum::navier_stokes_detail
