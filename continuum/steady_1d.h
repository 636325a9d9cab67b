// Steady one-dimensional granular hydrodynamics of disks: the vibrated bed
// (hydrostatic and energy balance, u = 0) and the fully developed flow down
// an inclined channel (both momentum balances and the energy balance).
// Finite elements of deal.II in y, Newton's method through SUNDIALS KINSOL
// with the exact Jacobian (continuum/dual.h), unknowns ln n, ln T (and u)
// so that n and T stay positive.  Equations, weak forms and boundary
// conditions: docs/models.md, "Continuum model".
//
// This header has no deal.II in it; steady_1d.cc does.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
#include "continuum/closures.h"
#include "continuum/dual.h"
#include "continuum/wall_laws.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granscale::continuum
{
  /// A manufactured solution for the convergence test: ln n, ln T, u and their
  /// y-derivatives at y (as Dual<1> numbers in y).
  using ManufacturedSolution = std::function<std::array<Dual<1>, 3>(double y)>;

  /// How the steady solver reaches a state it cannot solve for directly: automatic (a direct
  /// Newton first, then continuation in the boundary data, the mass and the restitution), none
  /// (the direct Newton only), or continuation in one parameter from Steady1dSettings::continuation_start.
  enum class Continuation
  {
    automatic,
    none,
    mass,
    restitution,
    boundary
  };
  inline const NameTable<Continuation, 5> continuation_names{"continuation",
                                                              {{{Continuation::automatic, "auto"},
                                                                {Continuation::none, "none"},
                                                                {Continuation::mass, "mass"},
                                                                {Continuation::restitution, "restitution"},
                                                                {Continuation::boundary, "boundary"}}}};

  struct Steady1dSettings
  {
    enum class Problem
    {
      vibrated_bed,
      inclined_channel
    };
    Problem problem = Problem::vibrated_bed;
    ClosureSettings closure;
    double gravity = 1.0;
    /// Bed: angle of the tilted plane, g_y = g sin(theta) (90: vertical).
    /// Channel: inclination phi, g_x = g sin(phi), g_y = g cos(phi).
    double inclination_degrees = 90.0;
    double height = 50.0;          ///< domain [0, H]
    double mass_per_width = 20.0;  ///< integral of n over y (particles per unit width)
    WallModel bottom, top;

    // numerics
    int degree = 2;
    int cells = 64;
    double grading = 1.0; ///< ratio of the largest to the smallest cell (refined toward the walls)
    double tolerance = 1e-10; ///< scaled residual (each row over its magnitude)
    int max_newton_iterations = 60;
    Continuation continuation = Continuation::automatic;
    double continuation_start = 0.0;   ///< start value (0: a dilute mass, r = 0.99, or weight 0)
    int max_continuation_steps = 100;
    int output_points_per_cell = 4;
    bool quiet = true;

    /// Tests only: solve the problem whose exact solution this is (manufactured solutions).
    ManufacturedSolution manufactured;
  };

  struct Steady1dSolution
  {
    bool converged = false;
    std::string message;
    // profiles at output points
    std::vector<double> y, n, nu, T, u, p, q, eta, kappa, mu;
    unsigned int dofs = 0, cells = 0;
    unsigned int newton_iterations = 0;    ///< summed over all solves
    unsigned int continuation_steps = 0;   ///< successful continuation steps (0: solved directly)
    double residual = 0;                   ///< final scaled max-norm residual
    double wall_seconds = 0;
    double mass = 0;
    double energy_in_bottom = 0, energy_out_top = 0, dissipation = 0, viscous_heating = 0;
    double shear_traction_bottom = 0;
    /// Resolution check: the largest amount by which ln n or ln T at an output point leaves the
    /// range of its cell's end values, and where (0 for profiles monotone within each cell; above
    /// ln 10 the state is under-resolved there: more cells).
    double log_overshoot = 0, log_overshoot_y = 0;
    /// A converged state whose log_overshoot exceeds ln 10 (a decade).
    bool under_resolved() const { return converged && log_overshoot > std::log(10.0); }
    /// "under-resolved near y = ... (...)" for the report lines, empty if it is not.
    std::string resolution_warning() const
    {
      return under_resolved() ? "under-resolved near y = " + std::to_string(log_overshoot_y) +
                                  " (ln n or ln T leaves its cell's range by " + std::to_string(log_overshoot) + ")"
                              : std::string();
    }
    /// Manufactured-solution runs: L2 errors of ln n, ln T and u.
    std::array<double, 3> l2_error{{0, 0, 0}};
  };

  /// Solve; never throws for a non-converging solve (converged = false, message says why),
  /// throws std::invalid_argument for impossible settings.
  Steady1dSolution solve_steady_1d(const Steady1dSettings &s);

  /// Largest difference between the exact (automatic) Jacobian and central finite differences
  /// at a perturbed initial state, relative to the largest entry of its column (a test of the Jacobian).
  double jacobian_error_against_finite_differences(const Steady1dSettings &s);

  /// Solve and write summary.json, profiles.h5 and profiles.vtu into `output_dir` ("" : nothing).
  JsonObject run_steady_1d(const Steady1dSettings &s, const std::string &output_dir);
  /// Write a solution as run_steady_1d does; returns the summary.
  JsonObject write_steady_1d(const Steady1dSettings &s, const Steady1dSolution &sol, const std::string &output_dir);
} // namespace granscale::continuum
