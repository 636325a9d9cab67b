// The zero-dimensional hydrodynamics of a homogeneous granular gas: free
// cooling and the Kramers bath, integrated with SUNDIALS ARKODE through
// deal.II.  It is the continuum partner of the particle scenes
// homogeneous_cooling and homogeneous_driven:
//   dT/dt = -zeta(n, T) T + g (T_b - T),
// g = 2/tau_b for a continuous bath or (1 - exp(-2 dt/tau_b))/dt for the
// particle scene's kicks every dt, g = 0 for free cooling.
// This header has no deal.II in it; homogeneous.cc does.
#pragma once

#include "common/json.h"
#include "continuum/closures.h"

#include <string>
#include <vector>

namespace granscale::continuum
{
  struct HomogeneousProblemSettings
  {
    ClosureSettings closure;
    double packing_fraction = 0.1;
    double initial_temperature = 1.0;
    bool bath = false;             ///< false: free cooling
    double bath_temperature = 1.0;
    double damping_time = 100.0;   ///< tau_b
    double kick_interval = 0.0;    ///< 0: continuous bath; > 0: the particle scene's kick interval
    double end_time = 100.0;
    double output_interval = 1.0;
    double relative_tolerance = 1e-8;
    double absolute_tolerance = 1e-12;
    bool quiet = true;
  };

  struct HomogeneousSolution
  {
    std::vector<double> time, temperature;
    double steady_temperature = 0;    ///< root of the energy balance (bath), 0 for free cooling
    double haff_max_deviation = 0;    ///< free cooling: max |T/T_Haff - 1| over the outputs
    unsigned long steps = 0;          ///< ARKODE time steps
    double wall_seconds = 0;
  };

  /// Integrate; throws std::invalid_argument for impossible settings.
  HomogeneousSolution solve_homogeneous(const HomogeneousProblemSettings &s);

  /// Solve and write summary.json and output.h5 into `output_dir` ("" : nothing written).
  JsonObject run_homogeneous_problem(const HomogeneousProblemSettings &s, const std::string &output_dir);
} // namespace granscale::continuum
