// The time-dependent 1D granular hydrodynamics of the bed and the channel:
// mass, y-momentum (with the normal velocity v), x-momentum (channel) and
// energy, by the method of lines (deal.II FE_Q in y) and SUNDIALS IDA
// (variable-order BDF with the exact Jacobian), from an isothermal state at
// rest to the steady state.  It cross-checks the steady solver
// (steady_1d.h), whose boundary conditions and closures it shares, and
// tests the stability of the steady state.  Equations: docs/models.md,
// "Transient 1D problems".  No deal.II in this header.
#pragma once

#include "common/json.h"
#include "continuum/steady_1d.h"

#include <string>
#include <vector>

namespace granscale::continuum
{
  /// The stall guard (docs/models.md): progress is measured over windows of this many residual
  /// evaluations, and the run has stalled when a window advances less than this fraction of the
  /// fastest window so far.
  constexpr unsigned long transient_stall_window = 1000;
  constexpr double transient_stall_collapse = 1e-3;

  struct Transient1dSettings
  {
    Steady1dSettings problem;          ///< problem, closure, walls, mesh, element degree
    double initial_temperature = 1.0;  ///< the run starts at rest, isothermal and hydrostatic at this T
    double end_time = 5000.0;
    double output_interval = 50.0;
    double relative_tolerance = 1e-6;
    double absolute_tolerance = 1e-8;
    /// The integration stops with a message once IDA has asked for this many residuals.
    unsigned long maximum_residual_evaluations = 400000;
  };

  struct Transient1dSolution
  {
    bool completed = false;
    std::string message;
    std::vector<double> times;              ///< output times
    std::vector<double> temperature_bottom; ///< T(0, t)
    std::vector<double> max_speed;          ///< max |v(y, t)| over the mesh nodes
    std::vector<double> mass;               ///< integral of n at each output
    // final profiles at the mesh nodes
    std::vector<double> y, n, T, u, v;
    unsigned long steps = 0;
    unsigned long residual_evaluations = 0;
    /// The lowest rate of progress of a window (transient_stall_window evaluations) against the
    /// best one up to it (1 if the run was shorter); the run stops as stalled below
    /// transient_stall_collapse.
    double lowest_rate_ratio = 1.0;
    unsigned int dofs = 0;
    double wall_seconds = 0;
  };

  /// Integrate; never throws for a failing integration (completed = false, message says why),
  /// throws std::invalid_argument for impossible settings.
  Transient1dSolution solve_transient_1d(const Transient1dSettings &s);

  /// The transient's figures added to a steady run's `summary` (the transient_* keys, with the
  /// largest |T / T_steady - 1| over the nodes when both ended well), its series and final state in
  /// output_dir/transient.h5, and summary.json written again (docs/outputs.md).
  void write_transient_1d(const Transient1dSolution &r, const Steady1dSolution &steady, JsonObject &summary,
                          const std::string &output_dir);

  /// Largest column-relative difference between IDA's Jacobian dF/dy + alpha dF/dy' and
  /// central differences, at a smooth test state (a test of the Jacobian).
  double transient_jacobian_error_against_finite_differences(const Transient1dSettings &s, double alpha);
} // namespace granscale::continuum
