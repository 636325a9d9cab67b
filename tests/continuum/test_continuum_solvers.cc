// The continuum solvers: manufactured-solution convergence of the steady 1D
// finite-element discretisation, the exact Jacobian, the shipped scenes'
// steady states (mass, energy and momentum budgets, mesh convergence), and
// the homogeneous problem against Haff's law and the bath's energy balance.
#include "common/kinetic_theory.h"
#include "continuum/homogeneous.h"
#include "continuum/steady_1d.h"
#include "tests/continuum/scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace granscale;
using namespace granscale::continuum;
using namespace granscale::continuum::test_scenes;

namespace
{
  /// A case of the stress matrix: Sonine, restitution r, mean solid fraction nu; the bed driven at
  /// A w = drive, the channel inclined by drive degrees.
  Steady1dSettings stress_case(bool is_channel, double r, double nu, double drive)
  {
    Steady1dSettings s = is_channel ? channel() : bed();
    s.closure.kind = ClosureKind::sonine;
    s.closure.restitution = r;
    s.mass_per_width = nu * s.height / particle_volume(2, 1.0);
    if (is_channel)
      s.inclination_degrees = drive;
    else
      s.bottom.frequency = drive / s.bottom.amplitude;
    return s;
  }

  /// ln n, ln T, u: smooth, with gradients of every sign, dense at the bottom (nu about 0.4).
  std::array<Dual<1>, 3> exact(double y_value, double H)
  {
    const Dual<1> y = Dual<1>::variable(y_value, 0), x = y / H;
    const Dual<1> psi = std::log(0.5) - 1.5 * x + 0.3 * sin(3.0 * x);
    const Dual<1> theta = std::log(0.8) + 0.5 * cos(2.5 * x) - 0.4 * x;
    const Dual<1> u = 0.4 + 2.0 * x - 0.7 * x * x + 0.1 * sin(4.0 * x);
    return {{psi, theta, u}};
  }

  struct Row
  {
    unsigned int dofs;
    double error, seconds;
  };

  /// Convergence table of the manufactured solution; returns the observed order of the finest pair.
  double convergence(Steady1dSettings s, int degree, const char *what)
  {
    s.degree = degree;
    s.grading = 1;
    s.gravity = 1;
    s.manufactured = [H = s.height](double y) { return exact(y, H); };
    std::vector<Row> rows;
    std::printf("[ measured ] manufactured solution, %s, Q%d:\n  %6s %12s %7s %10s\n", what, degree, "dofs",
                "L2 error", "order", "seconds");
    double order = 0;
    for (int cells : {4, 8, 16, 32})
      {
        s.cells = cells;
        const Steady1dSolution r = solve_steady_1d(s);
        EXPECT_TRUE(r.converged) << r.message;
        const double e = std::sqrt(r.l2_error[0] * r.l2_error[0] + r.l2_error[1] * r.l2_error[1] +
                                   r.l2_error[2] * r.l2_error[2]);
        if (!rows.empty())
          order = std::log(rows.back().error / e) / std::log(2.0);
        rows.push_back({r.dofs, e, r.wall_seconds});
        std::printf("  %6u %12.4e %7.2f %10.4f\n", r.dofs, e, rows.size() > 1 ? order : 0.0, r.wall_seconds);
      }
    return order;
  }
} // namespace

TEST(SteadyOneD, JacobianMatchesFiniteDifferences)
{
  Steady1dSettings b = bed();
  b.cells = 8;
  EXPECT_LT(jacobian_error_against_finite_differences(b), 1e-5);
  b.closure.kind = ClosureKind::sonine;
  b.top.kind = WallModel::Kind::open;
  EXPECT_LT(jacobian_error_against_finite_differences(b), 1e-5);
  Steady1dSettings held = bed(); // temperatures held at both ends (Boundary data = layer_edges)
  held.cells = 8;
  held.bottom.prescribed_temperature = 3.0;
  held.top.prescribed_temperature = 0.5;
  EXPECT_LT(jacobian_error_against_finite_differences(held), 1e-5);
  Steady1dSettings c = channel();
  c.cells = 8;
  c.degree = 3;
  EXPECT_LT(jacobian_error_against_finite_differences(c), 1e-5);
}

// Observed order k + 1 in L2 for Q_k elements (within 0.3 on the finest pair).
TEST(SteadyOneD, ManufacturedSolutionConvergesAtTheExpectedOrder)
{
  for (int k : {1, 2, 3})
    {
      Steady1dSettings b = bed();
      b.height = 10;
      b.closure.kind = ClosureKind::sonine;
      EXPECT_NEAR(convergence(b, k, "vibrated bed (Sonine, mu term)"), k + 1.0, 0.3) << k;
      Steady1dSettings c = channel();
      c.height = 10;
      EXPECT_NEAR(convergence(c, k, "inclined channel (Sonine)"), k + 1.0, 0.3) << k;
    }
}

// The vibrated bed of scenes/prm/vibrated_bed_2d.prm: converges fast, keeps its mass, balances its
// energy (input at the floor = dissipation + loss at the lid), and its profile converges under refinement.
TEST(SteadyOneD, VibratedBedSteadyState)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    {
      Steady1dSettings s = bed();
      s.closure.kind = kind;
      double previous = 0, previous_change = 0;
      for (int cells : {16, 32, 64, 128})
        {
          s.cells = cells;
          const Steady1dSolution r = solve_steady_1d(s);
          ASSERT_TRUE(r.converged) << r.message;
          EXPECT_NEAR(r.mass, s.mass_per_width, 1e-8 * s.mass_per_width);
          EXPECT_NEAR(r.energy_in_bottom, r.dissipation + r.energy_out_top, 1e-8 * r.energy_in_bottom);
          // hydrostatic: the floor carries the weight of the bed plus the lid's pressure (the weak form
          // holds it up to the quadrature of p', so to discretisation accuracy)
          if (cells >= 64)
            {
              EXPECT_NEAR(r.p.front() - r.p.back(), s.gravity * s.mass_per_width, 1e-5 * s.gravity * s.mass_per_width);
            }
          const double t0 = r.T.front();
          const double change = std::abs(t0 - previous);
          std::printf("[ measured ] bed %s, %d cells Q2: T(0) = %.10f, change %.2e, %u Newton, %.3f s\n",
                      closure_names.name(kind), cells, t0, change, r.newton_iterations, r.wall_seconds);
          if (cells >= 64)
            {
              EXPECT_LT(change, 0.25 * previous_change); // at least second order in h
            }
          previous_change = change;
          previous = t0; // (run times are printed; a hang is ctest's timeout, not an assertion)
        }
    }
}

// The open dilute bed (studies/open_bed.prm, after Brey, Ruiz-Montero and Moreno 2001): with the mu
// grad n heat flux the temperature passes a minimum and rises above it; with Fourier's law alone
// (Jenkins-Richman, Sonine without mu) T' = -q / kappa and q >= 0 keep it falling all the way up.
// Over the points with solid fraction >= 1e-3, as a study compares them.
TEST(SteadyOneD, OpenBedTemperatureMinimumComesFromTheMuTerm)
{
  Steady1dSettings s = bed();
  s.closure.restitution = 0.95;
  s.mass_per_width = 4;
  s.height = 400;
  s.bottom.restitution = 1;
  s.top.restitution = 1;
  for (const auto &[kind, mu] : {std::pair{ClosureKind::sonine, HeatFluxMu::dilute},
                                 std::pair{ClosureKind::sonine, HeatFluxMu::dense},
                                 std::pair{ClosureKind::sonine, HeatFluxMu::none},
                                 std::pair{ClosureKind::jenkins_richman, HeatFluxMu::none}})
    {
      s.closure.kind = kind;
      s.closure.heat_flux_mu = mu;
      const Steady1dSolution r = solve_steady_1d(s);
      ASSERT_TRUE(r.converged) << r.message;
      EXPECT_FALSE(r.under_resolved()) << r.resolution_warning();
      std::size_t last = 0, lowest = 0;
      for (std::size_t i = 0; i < r.y.size(); ++i)
        if (r.nu[i] >= 1e-3)
          last = i;
      for (std::size_t i = 0; i <= last; ++i)
        if (r.T[i] < r.T[lowest])
          lowest = i;
      double highest_above = r.T[lowest];
      for (std::size_t i = lowest; i <= last; ++i)
        highest_above = std::max(highest_above, r.T[i]);
      std::printf("[ measured ] open bed r = 0.95, %s%s: T(0) = %.4f, lowest T %.4f at y = %.1f (compared to y = %.1f), "
                  "rise above it x%.4f\n",
                  closure_names.name(kind), mu == HeatFluxMu::none ? "" : (std::string(" with the ") + heat_flux_mu_names.name(mu) + " mu").c_str(), r.T.front(), r.T[lowest], r.y[lowest], r.y[last],
                  highest_above / r.T[lowest]);
      if (mu != HeatFluxMu::none)
        {
          EXPECT_GT(lowest, 0u);
          EXPECT_LT(lowest, last);
          EXPECT_GT(highest_above / r.T[lowest], 1.05);
        }
      else
        {
          EXPECT_EQ(lowest, last);
          for (std::size_t i = 1; i <= last; ++i)
            EXPECT_LE(r.T[i], r.T[i - 1] * (1 + 1e-12)) << "y = " << r.y[i];
        }
    }
}

// The inclined channel: the bumps carry the along-slope weight, energy balances with viscous heating.
TEST(SteadyOneD, InclinedChannelSteadyState)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    {
      Steady1dSettings s = channel();
      s.closure.kind = kind;
      s.cells = 64;
      const Steady1dSolution r = solve_steady_1d(s);
      ASSERT_TRUE(r.converged) << r.message;
      const double weight_x = s.gravity * std::sin(s.inclination_degrees * M_PI / 180) * s.mass_per_width;
      EXPECT_NEAR(r.shear_traction_bottom, weight_x, 1e-8 * weight_x);
      EXPECT_NEAR(r.energy_in_bottom + r.viscous_heating, r.dissipation + r.energy_out_top, 1e-8 * r.dissipation);
      EXPECT_GT(r.u.back(), r.u.front()); // faster at the free-slip lid than at the bumps
      std::printf("[ measured ] channel %s: slip %.4f, surface %.4f, T(0) %.4f, nu(0) %.4f, %u Newton, %.3f s\n",
                  closure_names.name(kind), r.u.front(), r.u.back(), r.T.front(), r.nu.front(), r.newton_iterations,
                  r.wall_seconds);
    }
}

// The seed's channel (studies/inclined_channel_flat.prm: flat floor r_w = 0.8, r_t = 0.5) with the
// particles' floor data prescribed (fluctuation flux -7.54, friction 0.81, as measured in that study):
// no isothermal state balances that flux, so the solver starts from the wall law's solution and walks
// the boundary data over to the prescribed ones. The solution carries them exactly: the floor takes
// -7.54 of fluctuation energy and slips by shear / friction.
TEST(SteadyOneD, PrescribedWallDataReachedFromTheWallLaw)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    {
      Steady1dSettings s = channel(); // phi = 20, H = 30, M = 10, r = 0.9, flat lid 0.9
      s.closure.kind = kind;
      s.gravity = 1;
      s.bottom = WallModel{};
      s.bottom.restitution = 0.8; // flat
      s.bottom.tangential = 0.5;
      s.bottom.prescribed_energy_flux = -7.54;
      s.bottom.prescribed_friction = 0.81;
      const Steady1dSolution r = solve_steady_1d(s);
      ASSERT_TRUE(r.converged) << r.message;
      const double weight_x = s.gravity * std::sin(s.inclination_degrees * M_PI / 180) * s.mass_per_width;
      EXPECT_NEAR(r.shear_traction_bottom, weight_x, 1e-8 * weight_x);
      EXPECT_NEAR(r.energy_in_bottom, -7.54, 1e-8 * 7.54);
      EXPECT_NEAR(r.u.front(), weight_x / 0.81, 1e-6 * weight_x / 0.81);
      EXPECT_NEAR(r.energy_in_bottom + r.viscous_heating, r.dissipation + r.energy_out_top, 1e-8 * r.dissipation);
      EXPECT_GT(r.continuation_steps, 0u);
      std::printf("[ measured ] flat channel, %s, measured floor data: slip %.4f, T(0) %.4f, surface u %.4f, "
                  "%u continuation steps, %u Newton, %.3f s\n",
                  closure_names.name(kind), r.u.front(), r.T.front(), r.u.back(), r.continuation_steps, r.newton_iterations,
                  r.wall_seconds);
    }
}

namespace
{
  /// Linear interpolation of a profile sampled at increasing y.
  double at_y(const std::vector<double> &y, const std::vector<double> &v, double x)
  {
    const auto it = std::upper_bound(y.begin(), y.end(), x);
    const std::size_t k = std::clamp<std::size_t>(it - y.begin(), 1, y.size() - 1);
    const double f = (x - y[k - 1]) / (y[k] - y[k - 1]);
    return v[k - 1] + f * (v[k] - v[k - 1]);
  }
} // namespace

// A bulk problem posed between two heights of a solved bed, with the bed's temperatures held there
// and its mass between, is that bed's solution restricted to them: the held-temperature (Dirichlet)
// condition of Boundary data = layer_edges, and the flux it reports is the bed's heat flux there.
TEST(SteadyOneD, BulkBetweenHeldTemperaturesIsTheWholeBedsBulk)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    {
      Steady1dSettings s = bed();
      s.closure.kind = kind;
      s.cells = 512;
      s.output_points_per_cell = 16;
      const Steady1dSolution whole = solve_steady_1d(s);
      ASSERT_TRUE(whole.converged) << whole.message;
      const double ya = 5, yb = 20;
      double mass = 0;
      for (std::size_t i = 0; i + 1 < whole.y.size(); ++i)
        {
          const double lo = std::max(ya, whole.y[i]), hi = std::min(yb, whole.y[i + 1]);
          if (hi > lo)
            mass += (hi - lo) * 0.5 * (at_y(whole.y, whole.n, lo) + at_y(whole.y, whole.n, hi));
        }
      Steady1dSettings b = s;
      b.height = yb - ya;
      b.mass_per_width = mass;
      b.grading = 1;
      b.cells = 64;
      b.bottom.prescribed_temperature = at_y(whole.y, whole.T, ya);
      b.top.prescribed_temperature = at_y(whole.y, whole.T, yb);
      const Steady1dSolution bulk = solve_steady_1d(b);
      ASSERT_TRUE(bulk.converged) << bulk.message;
      EXPECT_NEAR(bulk.T.front(), b.bottom.prescribed_temperature, 1e-9 * b.bottom.prescribed_temperature);
      EXPECT_NEAR(bulk.T.back(), b.top.prescribed_temperature, 1e-9 * b.top.prescribed_temperature);
      double worst_n = 0, worst_t = 0;
      for (std::size_t i = 0; i < bulk.y.size(); ++i)
        {
          const double y = ya + bulk.y[i];
          worst_n = std::max(worst_n, std::abs(bulk.n[i] / at_y(whole.y, whole.n, y) - 1));
          worst_t = std::max(worst_t, std::abs(bulk.T[i] / at_y(whole.y, whole.T, y) - 1));
        }
      const double q_whole_a = at_y(whole.y, whole.q, ya), q_whole_b = at_y(whole.y, whole.q, yb);
      std::printf("[ measured ] %s: bulk [5, 20] of the bed: n within %.2e, T within %.2e; flux in %.6f "
                  "(bed %.6f), out %.6f (bed %.6f)\n",
                  closure_names.name(kind), worst_n, worst_t, bulk.energy_in_bottom, q_whole_a, bulk.energy_out_top,
                  q_whole_b);
      // what is left is the whole bed's discretisation error: 2.5e-4 / 5.9e-4 in n on 128 cells, 7.9e-6 /
      // 1.4e-5 on 512 (a lost Dirichlet condition is off by O(1), a lost mass by its share)
      EXPECT_LT(worst_n, 1e-4);
      EXPECT_LT(worst_t, 1e-4);
      EXPECT_NEAR(bulk.energy_in_bottom, q_whole_a, 1e-4 * std::abs(q_whole_a));
      EXPECT_NEAR(bulk.energy_out_top, q_whole_b, 1e-4 * std::abs(q_whole_a));
      EXPECT_NEAR(bulk.energy_in_bottom, bulk.dissipation + bulk.energy_out_top, 1e-8 * std::abs(bulk.energy_in_bottom));
    }
  Steady1dSettings c = channel();
  c.bottom.prescribed_temperature = 2.0;
  EXPECT_THROW(solve_steady_1d(c), std::invalid_argument);
  Steady1dSettings z = bed();
  z.top.prescribed_temperature = -1.0;
  EXPECT_THROW(solve_steady_1d(z), std::invalid_argument);
}

// Haff's law: T(t) = T0 / (1 + zeta0 t / 2)^2, to the integrator's tolerance.
TEST(Homogeneous, FreeCoolingFollowsHaff)
{
  HomogeneousProblemSettings s;
  s.closure.restitution = 0.8;
  s.packing_fraction = 0.2;
  s.end_time = 500;
  const HomogeneousSolution r = solve_homogeneous(s);
  EXPECT_LT(r.haff_max_deviation, 1e-6);
  EXPECT_LT(r.temperature.back(), 0.01 * s.initial_temperature);
  // a tighter tolerance gives a smaller error: the integrator, not a formula, produced T(t)
  s.relative_tolerance = 1e-4;
  const double loose = solve_homogeneous(s).haff_max_deviation;
  std::printf("[ measured ] Haff: max deviation %.2e at tolerance 1e-8, %.2e at 1e-4\n", r.haff_max_deviation, loose);
  EXPECT_GT(loose, 10 * r.haff_max_deviation);
}

// The Kramers bath: T relaxes to the root of 2/tau_b (T_b - T) = zeta T, which common/kinetic_theory.h
// solves independently (also with the particle scene's discrete kicks).
TEST(Homogeneous, BathSteadyState)
{
  for (double kick : {0.0, 0.5})
    for (int d : {2, 3})
      {
        HomogeneousProblemSettings s;
        s.closure.dimension = d;
        s.closure.radial_distribution = d == 2 ? RadialDistribution::henderson : RadialDistribution::carnahan_starling;
        s.closure.restitution = 0.7;
        s.packing_fraction = 0.25;
        s.bath = true;
        s.bath_temperature = 2.0;
        s.damping_time = 10.0;
        s.kick_interval = kick;
        s.end_time = 400;
        const HomogeneousSolution r = solve_homogeneous(s);
        const double n = s.packing_fraction / particle_volume(d, 1.0);
        const double expected =
          kinetic_theory::kramers_steady_temperature(d, n, s.packing_fraction, 0.7, 2.0, 10.0, kick);
        EXPECT_NEAR(r.steady_temperature, expected, 1e-9 * expected);
        EXPECT_NEAR(r.temperature.back(), expected, 1e-6 * expected);
        EXPECT_LT(expected, s.bath_temperature);
      }
}

// Stress matrix: restitution x mean solid fraction x forcing (bed) or inclination (channel).
// Every case converges or fails with a message; a converged state is finite and positive with its
// mass; no case takes long (no hang).  The matrix is printed (docs/validation.md summarises it).
TEST(SteadyOneD, StressMatrix)
{
  int converged = 0, failed = 0, under_resolved = 0;
  std::vector<std::string> messages;
  for (int problem = 0; problem < 2; ++problem)
    {
      const bool is_channel = problem == 1;
      const std::vector<double> fractions = {1e-3, 1e-2, 0.05, 0.2, 0.5};
      const std::vector<double> drive = is_channel ? std::vector<double>{10, 30} : std::vector<double>{1, 4};
      std::printf("[ measured ] stress matrix, %s (%s): converged cases show Newton iterations (* under-resolved), failed 'F'\n",
                  is_channel ? "inclined channel, Sonine" : "vibrated bed, Sonine",
                  is_channel ? "inclination 10 | 30 degrees" : "A w = 1 | 4");
      std::printf("  %6s", "r \\ nu");
      for (double f : fractions)
        std::printf(" %13g", f);
      std::printf("\n");
      for (double r : {0.99, 0.9, 0.7, 0.5})
        {
          std::printf("  %6.2f", r);
          for (double nu : fractions)
            {
              std::string cell;
              for (double v : drive)
                {
                  Steady1dSettings s = stress_case(is_channel, r, nu, v);
                  const Steady1dSolution sol = solve_steady_1d(s);
                  if (sol.converged)
                    {
                      ++converged;
                      EXPECT_NEAR(sol.mass, s.mass_per_width, 1e-7 * s.mass_per_width);
                      for (std::size_t k = 0; k < sol.T.size(); ++k)
                        {
                          ASSERT_TRUE(std::isfinite(sol.T[k]) && sol.T[k] > 0 && std::isfinite(sol.n[k]) &&
                                      sol.n[k] > 0 && std::isfinite(sol.u[k]))
                            << r << " " << nu << " " << v;
                        }
                      under_resolved += sol.under_resolved();
                      cell += (cell.empty() ? "" : "|") + std::to_string(sol.newton_iterations) +
                              (sol.under_resolved() ? "*" : "");
                    }
                  else
                    {
                      ++failed;
                      messages.push_back((is_channel ? "channel" : "bed") + std::string(" r = ") + std::to_string(r) +
                                         " nu = " + std::to_string(nu) + " drive " + std::to_string(v) + ": " +
                                         sol.message);
                      EXPECT_FALSE(sol.message.empty());
                      EXPECT_EQ(sol.message.find("nan"), std::string::npos) << sol.message;
                      cell += (cell.empty() ? "" : "|") + std::string("F");
                    }
                }
              std::printf(" %13s", cell.c_str());
            }
          std::printf("\n");
        }
    }
  std::printf("[ measured ] stress matrix: %d converged (%d of them under-resolved, marked *), %d failed with a "
              "message\n",
              converged, under_resolved, failed);
  for (const std::string &m : messages)
    std::printf("[ measured ]   %s\n", m.c_str());
  // 58 of 80 converge with the bump law derived from the engine's rule (docs/validation.md: the
  // other 22 have no energy-balanced state, the channel's at 10 degrees and r <= 0.9 among them):
  // fewer is a regression
  EXPECT_GE(converged, 58);
}

// The resolution check: a bed whose dense layer ends in a steep surface on a coarse cell (the stress
// matrix's bed at nu = 0.2, A w = 1, reached by restitution continuation to r = 0.93) converges with
// ln n dipping by decades between sound nodal values inside one cell; the solution says so
// (log_overshoot, where). The shipped-like bed of VibratedBedSteadyState is monotone within its cells.
TEST(SteadyOneD, UnderResolvedSurfaceIsReported)
{
  Steady1dSettings s = stress_case(false, 0.93, 0.2, 1.0);
  s.top.level = WallModel::Level::maxwellian; // the case was found with the Maxwellian-level lid
  s.continuation = Continuation::restitution;
  const Steady1dSolution coarse = solve_steady_1d(s);
  ASSERT_TRUE(coarse.converged) << coarse.message;
  s.cells = 256;
  const Steady1dSolution fine = solve_steady_1d(s);
  ASSERT_TRUE(fine.converged) << fine.message;
  const Steady1dSolution healthy = solve_steady_1d(bed());
  ASSERT_TRUE(healthy.converged) << healthy.message;
  std::printf("[ measured ] log overshoot: r = 0.93 bed, 64 cells %.3g at y = %.2f, 256 cells %.3g at y = %.2f; "
              "the test bed %.3g\n",
              coarse.log_overshoot, coarse.log_overshoot_y, fine.log_overshoot, fine.log_overshoot_y,
              healthy.log_overshoot);
  EXPECT_TRUE(coarse.under_resolved());
  EXPECT_GT(coarse.log_overshoot, std::log(10.0));
  // the dense layer's surface, at y = 20.06 with the Sonine mu of docs/models.md
  EXPECT_GT(coarse.log_overshoot_y, 17.0);
  EXPECT_LT(coarse.log_overshoot_y, 21.0);
  EXPECT_LT(fine.log_overshoot, 0.1); // resolved on a finer mesh
  EXPECT_LT(healthy.log_overshoot, 0.1);
}
