// The transient 1D solver (IDA) relaxes an isothermal state at rest to the
// steady state of the steady solver (KINSOL), conserving mass exactly.
#include "continuum/steady_1d.h"
#include "continuum/transient_1d.h"
#include "tests/continuum/scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace granscale::continuum;

namespace
{
  /// The bed of the steady tests on 32 cells, Sonine closure.
  Steady1dSettings bed()
  {
    Steady1dSettings s = test_scenes::bed();
    s.closure.kind = ClosureKind::sonine;
    s.cells = 32;
    return s;
  }
} // namespace

// From an isothermal bed at rest (T = 1) under a lid at 25 (the bed of scenes/prm/vibrated_bed_2d.prm with a
// lower lid: the near-vacuum above a bed under a lid at 60 is not integrable, see docs/models.md), IDA
// relaxes to a steady state whose floor temperature agrees with the steady solver's on the same mesh,
// the difference shrinking under refinement (the two discretise the hydrostatic balance differently);
// the motion decays and the mass stays at M to the integrator's tolerance; the outputs keep their times.
TEST(Transient, BedRelaxesToTheSteadyState)
{
  double previous_difference = 0;
  for (int cells : {32, 64})
    {
      Transient1dSettings t;
      t.problem = bed();
      t.problem.height = 25;
      t.problem.cells = cells;
      t.initial_temperature = 1.0;
      t.end_time = 3000;
      t.output_interval = 100;
      t.relative_tolerance = 1e-7;
      const Transient1dSolution r = solve_transient_1d(t);
      ASSERT_TRUE(r.completed) << r.message;
      // every output on its schedule (SUNDIALS' 500 steps per output once cut the run at t = 152 and
      // deal.II then skipped the outputs up to 400)
      ASSERT_EQ(r.times.size(), 31u);
      for (std::size_t k = 0; k < r.times.size(); ++k)
        EXPECT_NEAR(r.times[k], 100.0 * k, 1e-9) << k;
      const Steady1dSolution s = solve_steady_1d(t.problem);
      ASSERT_TRUE(s.converged) << s.message;
      const double difference = std::abs(r.T.front() / s.T.front() - 1.0);
      double drift = 0;
      for (double m : r.mass)
        drift = std::max(drift, std::abs(m / t.problem.mass_per_width - 1.0));
      std::printf("[ measured ] transient bed, %d cells Q2: T(0) %.6f (steady solver %.6f, difference %.2e), "
                  "max|v| %.2e at t = 300 and %.2e at t = 3000, mass drift %.1e, %lu steps, %.2f s\n",
                  cells, r.T.front(), s.T.front(), difference, r.max_speed[3], r.max_speed.back(), drift, r.steps,
                  r.wall_seconds);
      EXPECT_LT(difference, 5e-3);
      if (previous_difference > 0)
        {
          EXPECT_LT(difference, 0.75 * previous_difference);
        }
      previous_difference = difference;
      EXPECT_LT(r.max_speed.back(), 0.02 * r.max_speed[3]); // the motion decays: a stable steady state
      for (std::size_t k = 4; k < r.max_speed.size(); ++k)
        EXPECT_LT(r.max_speed[k], r.max_speed[k - 1] * 1.05) << k;
      EXPECT_LT(drift, 1e-5);
    }
}

// A bed under a high lid leaves a near-vacuum where falling material heats a gas of no heat capacity;
// the integration must then stop with a message, not hang.
TEST(Transient, NearVacuumStopsWithAMessage)
{
  Transient1dSettings t;
  t.problem = bed();
  t.end_time = 600;
  t.output_interval = 100;
  const Transient1dSolution r = solve_transient_1d(t);
  EXPECT_FALSE(r.completed);
  EXPECT_NE(r.message.find("collapsed"), std::string::npos) << r.message;
  std::printf("[ measured ] transient bed under a lid at 60: %s after %.2f s\n", r.message.c_str(), r.wall_seconds);
  // the stall guard must stop it: a hang is caught by ctest's timeout, never by a wall-clock assertion
}

TEST(Transient, JacobianMatchesFiniteDifferences)
{
  Transient1dSettings t;
  t.problem = bed();
  t.problem.cells = 6;
  EXPECT_LT(transient_jacobian_error_against_finite_differences(t, 3.7), 1e-5);
  t.problem.problem = Steady1dSettings::Problem::inclined_channel;
  t.problem.bottom.kind = WallModel::Kind::bumpy;
  t.problem.bottom.restitution = 0.8;
  t.problem.inclination_degrees = 20;
  EXPECT_LT(transient_jacobian_error_against_finite_differences(t, 0.5), 1e-5);
}

// The integration's stall guard must not depend on round-off. The bed on 64 cells needs 1800-5900
// residual evaluations for the whole run as the height moves by 1e-14 (docs/models.md); under the
// former guard (5000 evaluations without reaching the next output) the height 25 (1 + 1e-14) stopped
// near t = 33 as "no progress".
TEST(Transient, StallGuardIgnoresRoundOff)
{
  for (int k : {-1, 1})
    {
      Transient1dSettings t;
      t.problem = bed();
      t.problem.height = 25 * (1 + k * 1e-14);
      t.problem.cells = 64;
      t.initial_temperature = 1.0;
      t.end_time = 3000;
      t.output_interval = 100;
      t.relative_tolerance = 1e-7;
      const Transient1dSolution r = solve_transient_1d(t);
      std::printf("[ measured ] height 25 (1 %+d e-14): %s, %lu residual evaluations, slowest window %.3g of the "
                  "fastest, T(0) %.8f\n",
                  k, r.message.c_str(), r.residual_evaluations, r.lowest_rate_ratio, r.T.empty() ? 0.0 : r.T.front());
      ASSERT_TRUE(r.completed) << r.message;
      // the runs' 2.0002518 (Sonine closure, mu of docs/models.md); runs with k = -3..3 on
      // 32 and 64 cells spread by 1e-7 on 64 cells, the integrator's relative tolerance
      EXPECT_NEAR(r.T.front(), 2.0002518, 1e-6);
      EXPECT_GT(r.lowest_rate_ratio, 0.1);
    }
}
