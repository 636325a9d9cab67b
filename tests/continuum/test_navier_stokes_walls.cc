// The 2D Navier-Stokes solver between walls with gravity: the exact Jacobian
// of the wall terms, a manufactured solution with the wall laws at both walls,
// mass and the energy balance in a walled box, and the bed: a laterally
// uniform 2D bed stays at the 1D steady solver's profiles (the same closures
// and wall laws, two independent discretisations).
#include "continuum/navier_stokes.h"
#include "continuum/steady_1d.h"
#include "coupling/compare.h"
#include "tests/continuum/manufactured_flow.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace granscale::continuum;
using granscale::continuum::test_flows::disks;

namespace
{
  WallModel wall(WallModel::Kind kind, double restitution)
  {
    WallModel w;
    w.kind = kind;
    w.restitution = restitution;
    return w;
  }

  WallModel thermal(double temperature)
  {
    WallModel w = wall(WallModel::Kind::thermal, 1.0);
    w.temperature = temperature;
    return w;
  }

  WallModel vibrating(WallModel::Kind kind)
  {
    WallModel w = wall(kind, 0.9);
    w.amplitude = 0.1;
    w.frequency = 20;
    return w;
  }

  WallModel bumps()
  {
    WallModel w = wall(WallModel::Kind::bumpy, 0.8);
    w.bump_diameter = 1.0;
    w.bump_spacing = 1.2;
    return w;
  }

  test_flows::WalledManufactured flow(ClosureKind kind, const WallModel &bottom, const WallModel &top)
  {
    test_flows::WalledManufactured m;
    m.closure = disks(kind, 0.8);
    m.bottom = bottom;
    m.top = top;
    return m;
  }
} // namespace

// The assembled Jacobian of the walled problem (volume, gravity and every wall kind's terms) against
// central differences of the residual, Q1 and Q2, both wall-law levels.
TEST(NavierStokesWalls, ExactJacobianMatchesFiniteDifferences)
{
  WallModel flat_rough = wall(WallModel::Kind::flat, 0.8);
  flat_rough.tangential = 0.5;
  WallModel flat_smooth = wall(WallModel::Kind::flat, 0.7);
  WallModel hot_maxwellian = thermal(1.5);
  hot_maxwellian.level = WallModel::Level::maxwellian;
  const std::pair<WallModel, WallModel> pairs[] = {{bumps(), thermal(1.5)},
                                                   {vibrating(WallModel::Kind::vibrating), flat_smooth},
                                                   {vibrating(WallModel::Kind::vibrating_limit), flat_rough},
                                                   {hot_maxwellian, wall(WallModel::Kind::open, 1.0)},
                                                   {wall(WallModel::Kind::stochastic, 0.9), flat_rough}};
  for (const auto &[bottom, top] : pairs)
    for (unsigned int degree : {1u, 2u})
      for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
        {
          test_flows::WalledManufactured m = flow(kind, bottom, top);
          if (bottom.kind == WallModel::Kind::stochastic)
            {
              m.bottom.amplitude = 0.1;
              m.bottom.frequency = 15;
            }
          NavierStokesSettings s = test_flows::walled_manufactured_settings(m, 3, degree);
          s.grading = 2.0;
          const double error = navier_stokes_jacobian_error_against_finite_differences(s, 7.0);
          std::printf("%s floor, %s top, Q%u, %s: %.2e\n", wall_kind_names.name(bottom.kind),
                      wall_kind_names.name(top.kind), degree, closure_names.name(kind), error);
          EXPECT_LT(error, 1e-7);
        }
  // the near vacuum's drift, with L about the mean free path (x ~ 1, where its switch turns)
  for (unsigned int degree : {1u, 2u})
    for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
      {
        NavierStokesSettings s =
          test_flows::walled_manufactured_settings(flow(kind, vibrating(WallModel::Kind::vibrating), flat_smooth), 3, degree);
        s.vacuum_knudsen = 0.25;
        const double error = navier_stokes_jacobian_error_against_finite_differences(s, 7.0);
        std::printf("vacuum drift, Q%u, %s: %.2e\n", degree, closure_names.name(kind), error);
        EXPECT_LT(error, 1e-7);
      }
}

// In 3D the slip is a vector: the traction along it (thermal floor, rough flat lid, gravity).
TEST(NavierStokesWalls, ExactJacobianMatchesFiniteDifferencesIn3d)
{
  NavierStokesSettings s;
  s.dimension = 3;
  s.closure = disks(ClosureKind::jenkins_richman, 0.8);
  s.closure.dimension = 3;
  s.box = {{6, 5, 4}};
  s.cells = {{2, 2, 2}};
  s.degree = 1;
  s.walls = true;
  s.bottom = thermal(2.0);
  s.top = wall(WallModel::Kind::flat, 0.9);
  s.top.tangential = 0.4;
  s.gravity = {{0.01, 0.0, -0.1}};
  s.grading = 1.5;
  s.initial_state = [](const std::array<double, 3> &x) {
    FlowState f;
    f.n = 0.15 * (1.0 + 0.2 * std::sin(x[0]) * std::cos(0.7 * x[2]));
    f.u = {{0.2 + 0.1 * std::cos(x[1]), -0.1 + 0.05 * x[2], 0.1 * std::sin(x[0])}};
    f.T = 1.0 + 0.3 * std::sin(0.5 * x[2] + x[1]);
    return f;
  };
  const double error = navier_stokes_jacobian_error_against_finite_differences(s, 5.0);
  std::printf("3D walls: %.2e\n", error);
  EXPECT_LT(error, 1e-7);
}

namespace
{
  /// L2 errors of n, u, T at t = 0.5 of the walled manufactured flow on cells x cells.
  std::array<double, 5> walled_errors(const test_flows::WalledManufactured &m, unsigned int cells, unsigned int degree)
  {
    const NavierStokesSolution sol = solve_navier_stokes(test_flows::walled_manufactured_settings(m, cells, degree));
    EXPECT_TRUE(sol.completed) << sol.message;
    const auto &e = sol.records.back().l2_error;
    std::printf("walls, %u x %u cells, Q%u: L2 errors n %.3e u %.3e %.3e T %.3e (%lu dofs, %.1f s)\n", cells, cells,
                degree, e[0], e[1], e[2], e[4], sol.dofs, sol.wall_seconds);
    return e;
  }
} // namespace

// The manufactured flow between a bumpy floor and a thermal lid (two-stream level), under gravity,
// converges at the design order of the periodic box: degree + 1 for u and T, at least degree for n.
TEST(NavierStokesWalls, ManufacturedSolutionConvergesAtTheDesignOrder)
{
  const test_flows::WalledManufactured m = flow(ClosureKind::sonine, bumps(), thermal(1.5));
  for (unsigned int degree : {1u, 2u})
    {
      const auto coarse = walled_errors(m, 8, degree), fine = walled_errors(m, 16, degree);
      for (int k : {0, 1, 2, 4})
        {
          const double order = std::log2(coarse[k] / fine[k]);
          std::printf("  Q%u field %d: order %.2f\n", degree, k, order);
          EXPECT_GT(order, (k == 0 ? degree : degree + 1) - 0.2) << "field " << k;
        }
    }
}

namespace
{
  /// A strongly perturbed gas between a vibrating floor and an inelastic lid under gravity.
  NavierStokesSettings perturbed_bed(double relative_tolerance)
  {
    NavierStokesSettings s;
    s.dimension = 2;
    s.closure = disks(ClosureKind::sonine, 0.9);
    s.box = {{20, 30, 0}};
    s.cells = {{6, 8, 1}};
    s.grading = 2.0;
    s.walls = true;
    s.bottom = vibrating(WallModel::Kind::vibrating);
    s.top = wall(WallModel::Kind::flat, 0.9);
    s.gravity = {{0.0, -0.1, 0.0}};
    s.relative_tolerance = relative_tolerance;
    s.absolute_tolerance = 1e-2 * relative_tolerance;
    const double k = 2 * M_PI / 20.0;
    s.initial_state = [k](const std::array<double, 3> &x) {
      FlowState f;
      f.n = 0.3 * std::exp(-0.05 * x[1]) * (1.0 + 0.3 * std::cos(k * x[0]) * std::sin(0.2 * x[1]));
      f.u[0] = 0.3 * std::sin(0.1 * x[1]) + 0.1;
      f.u[1] = 0.2 * std::cos(k * x[0]) * std::sin(M_PI * x[1] / 30.0);
      f.T = 1.5 + 0.3 * std::sin(k * x[0] + 0.1 * x[1]);
      return f;
    };
    s.end_time = 40.0;
    s.output_interval = 2.0;
    return s;
  }
} // namespace

// Between walls mass is conserved to the integrator's tolerance, and the energy changes at the rate
// of the gravity's work, the walls' fluxes and the dissipation (the identity of the energy equation
// tested with 1, to the nonlinear solver's tolerance).
TEST(NavierStokesWalls, MassIsConservedAndTheEnergyBalanceHolds)
{
  double mass[2], balance[2];
  const double tolerances[2] = {1e-5, 1e-8};
  for (int i = 0; i < 2; ++i)
    {
      const NavierStokesSolution sol = solve_navier_stokes(perturbed_bed(tolerances[i]));
      ASSERT_TRUE(sol.completed) << sol.message;
      const auto &first = sol.records.front();
      mass[i] = balance[i] = 0;
      for (const auto &r : sol.records)
        {
          mass[i] = std::max(mass[i], std::abs(r.mass / first.mass - 1.0));
          const double inputs = r.gravity_power + r.wall_power[0] + r.wall_power[1] - r.dissipation;
          const double scale = std::abs(r.wall_power[0]) + std::abs(r.wall_power[1]) + r.dissipation +
                               std::abs(r.gravity_power);
          balance[i] = std::max(balance[i], std::abs(r.energy_rate - inputs) / scale);
        }
      const auto &last = sol.records.back();
      std::printf("rtol %.0e: mass %.2e energy balance %.2e; floor %.4f lid %.4f gravity %.4f dissipation %.4f at t "
                  "= %.0f (%lu residuals, %.1f s)\n",
                  tolerances[i], mass[i], balance[i], last.wall_power[0], last.wall_power[1], last.gravity_power,
                  last.dissipation, last.time, sol.residual_evaluations, sol.wall_seconds);
      EXPECT_GT(last.wall_power[0], 0.0); // the vibrating floor feeds the gas
      EXPECT_LT(last.wall_power[1], 0.0); // the inelastic lid takes energy out
    }
  EXPECT_LT(mass[1], 1e-7);
  EXPECT_LT(balance[1], 1e-5);
  EXPECT_LT(mass[1], 0.05 * mass[0]);
  EXPECT_LT(balance[1], 0.05 * balance[0]);
}

namespace
{
  struct BedDifference
  {
    double n = 0, T = 0, u = 0; ///< largest relative differences (u: of the velocity, over sqrt(T))
    double floor = 0, lid = 0;  ///< energy into the gas through the floor, out through the lid, per width
    std::vector<double> grid;   ///< the last record's fields on the grid
  };

  /// The 2D bed or channel on 1 x `cells` cells (graded as the 1D mesh), started laterally uniform at
  /// the 1D steady profile and run for 300 time units: its fields at 240 heights against the profile.
  BedDifference against_1d(const Steady1dSettings &bed, const Steady1dSolution &steady, unsigned int cells,
                            double vacuum_knudsen = 0)
  {
    NavierStokesSettings s;
    s.dimension = 2;
    s.closure = bed.closure;
    s.box = {{4, bed.height, 0}};
    s.cells = {{1, cells, 1}};
    s.grading = bed.grading;
    s.walls = true;
    s.bottom = bed.bottom;
    s.top = bed.top;
    const double tilt = bed.inclination_degrees * M_PI / 180.0;
    if (bed.problem == Steady1dSettings::Problem::vibrated_bed)
      s.gravity = {{0.0, -bed.gravity * std::sin(tilt), 0.0}};
    else
      s.gravity = {{bed.gravity * std::sin(tilt), -bed.gravity * std::cos(tilt), 0.0}};
    s.relative_tolerance = 1e-8;
    s.absolute_tolerance = 1e-10;
    s.end_time = 300;
    s.output_interval = 100;
    s.vacuum_knudsen = vacuum_knudsen;
    const unsigned int m = 240;
    s.grid_cells = {{1, m, 1}};
    const bool channel = !steady.u.empty();
    std::vector<double> ln_n(steady.n.size()), ln_T(steady.T.size());
    for (std::size_t i = 0; i < ln_n.size(); ++i)
      {
        ln_n[i] = std::log(steady.n[i]);
        ln_T[i] = std::log(steady.T[i]);
      }
    s.initial_state = [&](const std::array<double, 3> &x) {
      FlowState f;
      f.n = std::exp(granscale::coupling::interpolate(steady.y, ln_n, {x[1]})[0]);
      f.T = std::exp(granscale::coupling::interpolate(steady.y, ln_T, {x[1]})[0]);
      if (channel)
        f.u[0] = granscale::coupling::interpolate(steady.y, steady.u, {x[1]})[0];
      return f;
    };
    const NavierStokesSolution sol = solve_navier_stokes(s);
    EXPECT_TRUE(sol.completed) << sol.message;
    const auto &last = sol.records.back();
    std::vector<double> y(m);
    for (unsigned int j = 0; j < m; ++j)
      y[j] = (j + 0.5) * bed.height / m;
    const std::vector<double> n1 = granscale::coupling::interpolate(steady.y, steady.n, y),
                              T1 = granscale::coupling::interpolate(steady.y, steady.T, y),
                              u1 = channel ? granscale::coupling::interpolate(steady.y, steady.u, y)
                                           : std::vector<double>(m, 0.0);
    BedDifference d;
    for (unsigned int j = 0; j < m; ++j)
      {
        const double *f = &last.grid[4 * j];
        d.n = std::max(d.n, std::abs(f[0] / n1[j] - 1.0));
        d.T = std::max(d.T, std::abs(f[3] / T1[j] - 1.0));
        d.u = std::max(d.u, std::hypot(f[1] - u1[j], f[2]) / std::sqrt(T1[j]));
      }
    d.floor = last.wall_power[0] / s.box[0];
    d.lid = -last.wall_power[1] / s.box[0];
    d.grid = last.grid;
    std::printf("2D on %u cells against 1D after t = %.0f: n %.2e T %.2e, |u|/sqrt(T) %.2e; floor input %.6f (1D "
                "%.6f), lid loss %.3e (1D %.3e); %lu dofs, %.1f s\n",
                cells, last.time, d.n, d.T, d.u, d.floor, steady.energy_in_bottom, d.lid, steady.energy_out_top,
                sol.dofs, sol.wall_seconds);
    return d;
  }
} // namespace

// The bed of continuum/prm/vibrated_bed_1d.prm: the 1D steady solver's profile (96 Q2 cells), put
// laterally uniform into the 2D solver, stays there up to the two discretisations' difference, which
// falls at the design order as the 2D mesh is refined (measured 48 -> 96 cells: n 2.5e-2 -> 3.5e-3,
// T 4.8e-3 -> 5.2e-4, the floor's input 1.4e-3 -> 1.4e-4 of the 1D solution's).  The two solvers share
// the closures and the wall laws but not their discretisation or the form of the energy equation
// (internal energy in 1D, total energy here).
TEST(NavierStokesWalls, UniformBedStaysAtTheSteadyProfileOfThe1dSolver)
{
  Steady1dSettings bed;
  bed.closure = disks(ClosureKind::sonine, 0.9);
  bed.height = 60;
  bed.mass_per_width = 8;
  bed.gravity = 0.1;
  bed.bottom = vibrating(WallModel::Kind::vibrating);
  bed.top = wall(WallModel::Kind::flat, 0.9);
  bed.cells = 96;
  bed.grading = 4;
  bed.output_points_per_cell = 8;
  const Steady1dSolution steady = solve_steady_1d(bed);
  ASSERT_TRUE(steady.converged) << steady.message;
  const BedDifference coarse = against_1d(bed, steady, 48), fine = against_1d(bed, steady, 96);
  const double floor_coarse = std::abs(coarse.floor / steady.energy_in_bottom - 1.0),
               floor_fine = std::abs(fine.floor / steady.energy_in_bottom - 1.0);
  EXPECT_GT(std::log2(coarse.n / fine.n), 2.0);
  EXPECT_GT(std::log2(coarse.T / fine.T), 2.0);
  EXPECT_GT(std::log2(floor_coarse / floor_fine), 2.0);
  EXPECT_LT(fine.n, 1e-2);
  EXPECT_LT(fine.T, 2e-3);
  EXPECT_LT(floor_fine, 5e-4);
  EXPECT_LT(fine.u, 1e-3);
  EXPECT_NEAR(fine.lid / steady.energy_out_top, 1.0, 1e-2);

  // The near vacuum's drift at the scenes' default (mean free path beyond 100 box heights) moves the bed
  // 300 times less than the mesh's own error where a continuum can hold (n > 1e-2: y < 21, mean free
  // paths below 35; measured n 1.0e-5, T 2.4e-6) and by 2.8e-3 of n above, where the 1D profile is
  // not hydrostatic in p = n T alone.
  const BedDifference drift = against_1d(bed, steady, 96, 100);
  double dense_n = 0, dense_T = 0, all_n = 0;
  for (std::size_t j = 0; 4 * j < fine.grid.size(); ++j)
    {
      const double *a = &fine.grid[4 * j], *b = &drift.grid[4 * j];
      const double dn = std::abs(b[0] / a[0] - 1.0), dT = std::abs(b[3] / a[3] - 1.0);
      all_n = std::max(all_n, dn);
      if (a[0] > 1e-2)
        {
          dense_n = std::max(dense_n, dn);
          dense_T = std::max(dense_T, dT);
        }
    }
  std::printf("the vacuum drift: n %.2e, T %.2e where n > 1e-2; n %.2e everywhere\n", dense_n, dense_T, all_n);
  EXPECT_LT(dense_n, 3e-5);
  EXPECT_LT(dense_T, 1e-5);
  EXPECT_LT(all_n, 1e-2);
}

// The channel of continuum/prm/inclined_channel_1d.prm (bumpy floor, smooth inelastic lid, 20 degrees):
// the fully developed 1D flow, laterally uniform in 2D, stays, with the bump law's traction balancing
// the weight along the slope (measured 48 -> 96 cells: n 8.5e-5 -> 1.3e-5, T 6.4e-5 -> 1.0e-5, u
// 3.1e-4 -> 1.4e-5 of sqrt(T)), and the floor's total energy input is the 1D solution's.
TEST(NavierStokesWalls, UniformChannelStaysAtTheSteadyFlowOfThe1dSolver)
{
  Steady1dSettings channel;
  channel.problem = Steady1dSettings::Problem::inclined_channel;
  channel.closure = disks(ClosureKind::sonine, 0.9);
  channel.height = 30;
  channel.mass_per_width = 10;
  channel.gravity = 0.1;
  channel.inclination_degrees = 20;
  channel.bottom = bumps();
  channel.bottom.bump_spacing = 1.0;
  channel.top = wall(WallModel::Kind::flat, 0.9);
  channel.cells = 96;
  channel.grading = 4;
  channel.output_points_per_cell = 8;
  const Steady1dSolution steady = solve_steady_1d(channel);
  ASSERT_TRUE(steady.converged) << steady.message;
  const BedDifference coarse = against_1d(channel, steady, 48), fine = against_1d(channel, steady, 96);
  EXPECT_GT(std::log2(coarse.n / fine.n), 2.0);
  EXPECT_GT(std::log2(coarse.T / fine.T), 2.0);
  EXPECT_GT(std::log2(coarse.u / fine.u), 2.0);
  EXPECT_LT(fine.n, 1e-2);
  EXPECT_LT(fine.T, 2e-3);
  EXPECT_LT(fine.u, 2e-3);
  // the 2D wall power is the total energy into the gas: the law's fluctuation input less the
  // traction's work on the slip
  const double total = steady.energy_in_bottom - steady.shear_traction_bottom * steady.u.front();
  std::printf("floor: total energy input %.6f, 1D %.6f (fluctuations %.6f, traction %.6f x slip %.4f)\n", fine.floor,
              total, steady.energy_in_bottom, steady.shear_traction_bottom, steady.u.front());
  EXPECT_NEAR(fine.floor, total, 1e-3 * std::abs(total));
  EXPECT_NEAR(fine.lid / steady.energy_out_top, 1.0, 1e-3);
}

// A temperature that leaves the initial state's range by the runaway factor stops the run with a
// message naming the time, the temperature, the place and the density there (here a cold gas heated
// by a hot floor, with the factor lowered to 3 so that the heating trips it; the default 1e6 catches
// the hot spots of near-vacuum regions, docs/models.md).
TEST(NavierStokesWalls, RunawayTemperatureStopsWithAMessage)
{
  NavierStokesSettings s = perturbed_bed(1e-6);
  s.bottom = thermal(20.0);
  s.runaway_factor = 3.0;
  s.end_time = 200;
  const NavierStokesSolution sol = solve_navier_stokes(s);
  EXPECT_FALSE(sol.completed);
  std::printf("%s\n", sol.message.c_str());
  EXPECT_NE(sol.message.find("the temperature ran away at t = "), std::string::npos) << sol.message;
  EXPECT_NE(sol.message.find("where n = "), std::string::npos) << sol.message;
  ASSERT_FALSE(sol.records.empty());
  for (const auto &r : sol.records)
    EXPECT_TRUE(std::isfinite(r.energy) && r.max_T < 3.0 * sol.records.front().max_T * 1.01);
}

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
