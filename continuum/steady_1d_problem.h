// The discretised steady 1D problem, private to the steady solver: the mesh and dofs
// (Discretisation), the residual and exact Jacobian of the weak form with the wall terms
// (Assembler) and the isothermal initial guess, in steady_1d_problem.cc; Newton through KINSOL and
// the continuations in steady_1d.cc; the profiles, budgets and errors of a converged state in
// steady_1d_profiles.cc.  deal.II throughout: included by continuum/steady_1d*.cc only.
#pragma once

#include "continuum/line_mesh.h"
#include "continuum/profile_tools.h"
#include "continuum/steady_1d.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <string>

namespace granscale::continuum::steady_1d_detail
{
  using namespace detail;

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
    Assembler(const Discretisation &d, const Steady1dSettings &s);

    /// `with_walls` false: the cells' part alone (at a converged state its energy row at a wall
    /// is the flux that wall must carry, the consistent flux of a wall held at a temperature).
    bool assemble(const dealii::Vector<double> &U, dealii::Vector<double> &R, dealii::SparseMatrix<double> *J,
                  dealii::Vector<double> *magnitude = nullptr, bool with_walls = true) const;

    const Discretisation &disc;
    const Steady1dSettings &settings;
    const Gravity g;
    const dealii::QGauss<1> quadrature;
    double exact_mass = 0;
  };

  /// The isothermal state whose temperature balances the total energy budget, into U (false, with
  /// the reason in `message`, if there is none).
  bool initial_guess(const Discretisation &d, const Steady1dSettings &s, dealii::Vector<double> &U,
                     std::string &message);

  struct NewtonResult
  {
    bool converged = false;
    unsigned int iterations = 0;
    double residual = 0;
    std::string message;
  };

  /// The profiles at the output points (and the top end), and the resolution check.
  void sample_profiles(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                       Steady1dSolution &out);
  /// The integrals (mass, dissipation, viscous heating) and the wall fluxes at the converged state.
  void integrate_budgets(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                         Steady1dSolution &out);
  /// Manufactured-solution runs: the L2 errors of ln n, ln T and u against the exact solution.
  void manufactured_errors(const Discretisation &d, const Steady1dSettings &s, const dealii::Vector<double> &U,
                           Steady1dSolution &out);
} // namespace granscale::continuum::steady_1d_detail
