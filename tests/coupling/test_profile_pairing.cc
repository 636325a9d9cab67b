// The pairing of a walled particle scene with its continuum problem (coupling/profile_pairing.h):
// the geometry, the continuum profile on the particle data's points, the measured floor data, the
// bulk-mass rescaling and the local tests' verdicts.
#include "coupling/profile_pairing.h"

#include "common/kinetic_theory.h"
#include "coupling/kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace granscale;
using namespace granscale::coupling;
using continuum::WallModel;

namespace
{

  WallModel flat_wall(double r = 1.0)
  {
    WallModel w;
    w.kind = WallModel::Kind::flat;
    w.restitution = r;
    return w;
  }

  /// A continuum solution on [0, H] at `points` equidistant points.
  continuum::Steady1dSolution solution(double H, int points, double (*n)(double), double (*T)(double),
                                       double (*u)(double) = nullptr)
  {
    continuum::Steady1dSolution s;
    s.converged = true;
    for (int i = 0; i < points; ++i)
      {
        const double y = H * i / (points - 1);
        s.y.push_back(y);
        s.n.push_back(n(y));
        s.T.push_back(T(y));
        s.u.push_back(u ? u(y) : 0.0);
        s.p.push_back(n(y) * T(y)); // the dilute equation of state: enough for the geometry
      }
    return s;
  }

  double uniform_density(double) { return 0.2; }
  double unit_temperature(double) { return 1.0; }
  double linear_temperature(double y) { return 1.0 + 0.05 * y; }
} // namespace

TEST(ProfilePairing, FlatWallsReachHalfADiameterFromEachWall)
{
  WallModel floor;
  floor.kind = WallModel::Kind::thermal;
  floor.temperature = 2.0;
  const ProfilePairing p = profile_pairing(false, floor, flat_wall(0.5), 1.2, 30.0, 0.0, KernelKind::gaussian);
  EXPECT_DOUBLE_EQ(p.y_floor, 0.6);
  EXPECT_DOUBLE_EQ(p.floor_bond, 0.6);
  EXPECT_DOUBLE_EQ(p.y_top, 29.4);
  EXPECT_DOUBLE_EQ(p.height(), 28.8);
  EXPECT_TRUE(p.lid_contacts);
  EXPECT_DOUBLE_EQ(p.floor_wall_temperature, 2.0);

  WallModel open;
  open.kind = WallModel::Kind::open;
  WallModel stochastic;
  stochastic.kind = WallModel::Kind::stochastic;
  stochastic.amplitude = 0.1;
  stochastic.frequency = 20.0;
  const ProfilePairing q = profile_pairing(false, stochastic, open, 1.0, 60.0, 0.0, KernelKind::gaussian);
  EXPECT_FALSE(q.lid_contacts);
  EXPECT_DOUBLE_EQ(q.floor_wall_temperature, 2.0); // (A w)^2 / 2
  EXPECT_TRUE(std::isnan(profile_pairing(false, flat_wall(), open, 1.0, 60.0, 0.0, KernelKind::gaussian)
                           .floor_wall_temperature));
}

TEST(ProfilePairing, BumpyFloorIsTheMeanContactHeightOverUniformAngles)
{
  // the centre of a disk touching a bump at angle beta lies R cos(beta) above the bump centres,
  // R = (sigma + d_w) / 2; averaged over beta uniform in |beta| < beta_max by quadrature
  WallModel bumps;
  bumps.kind = WallModel::Kind::bumpy;
  bumps.bump_diameter = 1.0;
  bumps.bump_spacing = 1.5;
  const double sigma = 1.0, R = 0.5 * (sigma + bumps.bump_diameter);
  const double beta_max = std::asin(bumps.bump_spacing / (2.0 * R));
  const int steps = 20000;
  double height = 0, bond = 0;
  for (int k = 0; k < steps; ++k)
    {
      const double beta = beta_max * (k + 0.5) / steps;
      height += R * std::cos(beta) / steps;
      bond += 0.5 * sigma * std::cos(beta) / steps;
    }
  const ProfilePairing p = profile_pairing(true, bumps, flat_wall(), sigma, 30.0, 0.3, KernelKind::gaussian);
  EXPECT_NEAR(p.y_floor, height, 1e-8);
  EXPECT_NEAR(p.floor_bond, bond, 1e-8);
  EXPECT_DOUBLE_EQ(p.gravity_along, 0.3);
  // a flat floor under a channel is half a diameter, as in a bed
  EXPECT_DOUBLE_EQ(profile_pairing(true, flat_wall(0.8), flat_wall(), sigma, 30.0, 0.3, KernelKind::gaussian).y_floor,
                   0.5);
}

TEST(ProfilePairing, ContinuumProblemTakesTheParticlesGeometryAndMass)
{
  const ProfilePairing p = profile_pairing(true, flat_wall(0.8), flat_wall(), 1.0, 30.0, 0.3, KernelKind::gaussian);
  continuum::Steady1dSettings base;
  base.cells = 17;
  const auto s = continuum_problem(p, base, 0.9, 1.0, 20.0, 10.0);
  EXPECT_EQ(s.problem, continuum::Steady1dSettings::Problem::inclined_channel);
  EXPECT_DOUBLE_EQ(s.height, 29.0);
  EXPECT_DOUBLE_EQ(s.mass_per_width, 10.0);
  EXPECT_DOUBLE_EQ(s.closure.restitution, 0.9);
  EXPECT_DOUBLE_EQ(s.closure.diameter, 1.0);
  EXPECT_EQ(s.closure.dimension, 2);
  EXPECT_DOUBLE_EQ(s.inclination_degrees, 20.0);
  EXPECT_EQ(s.cells, 17); // the rest of the base is kept
}

TEST(ProfilePairing, SmoothedModelIsExactInTheBulkAndCarriesTheWallBonds)
{
  const double H = 20.0, sigma = 1.0;
  const ProfilePairing p = profile_pairing(false, flat_wall(), flat_wall(), sigma, H + sigma, 0.0, KernelKind::gaussian);
  const auto sol = solution(H, 2001, uniform_density, linear_temperature);
  const double w = 0.15; // 3 w inside the bond of sigma / 2
  // a bulk point, and the two planes the centres reach
  const std::vector<double> at{10.5, p.y_floor, p.y_top};
  const ModelOnParticles m = smooth_model(p, sol, at, w);
  const double y = at[0] - p.y_floor;
  EXPECT_NEAR(m.density[0], 0.2, 1e-9);
  // a linear T under a symmetric kernel is unchanged, and so is the linear n T
  EXPECT_NEAR(m.temperature[0], linear_temperature(y), 1e-6);
  EXPECT_NEAR(m.pressure_yy[0], 0.2 * linear_temperature(y), 1e-6);
  EXPECT_NEAR(m.pressure[0], 0.2 * linear_temperature(y), 1e-6);
  // at the planes the centres reach, half the kernel lies beyond them: the density falls to about
  // one half, but the bonds carry the normal stress on to the wall (a bond of sigma / 2 is longer
  // than the kernel's reach 3 w): p_yy is the wall's p there up to the slope of p over the half
  // kernel inside (0.01 x 0.06); the mean normal stress takes only half of p beyond the plane
  EXPECT_NEAR(m.density[1], 0.1, 0.01);
  EXPECT_NEAR(m.pressure_yy[1], 0.2 * linear_temperature(0.0), 0.01 * 0.2);
  EXPECT_NEAR(m.pressure_yy[2], 0.2 * linear_temperature(H), 0.01 * 0.2);
  EXPECT_LT(m.pressure[1], 0.8 * m.pressure_yy[1]);
  // no channel: no flow
  EXPECT_DOUBLE_EQ(m.velocity[0], 0.0);
  EXPECT_TRUE(m.shear_stress.empty());

  // an open top has no contacts: no bond there, the normal stress falls with the density
  WallModel open;
  open.kind = WallModel::Kind::open;
  const ProfilePairing q = profile_pairing(false, flat_wall(), open, sigma, H + sigma, 0.0, KernelKind::gaussian);
  const ModelOnParticles o = smooth_model(q, sol, at, w);
  EXPECT_NEAR(o.pressure_yy[2] / o.density[2], linear_temperature(H), 0.01);
  EXPECT_NEAR(o.pressure_yy[2], 0.5 * 0.2 * linear_temperature(H), 0.01 * 0.2);
}

TEST(ProfilePairing, ChannelShearStressIsTheWeightAlongTheSlopeAbove)
{
  const double H = 20.0, sigma = 1.0, gx = 0.3;
  const ProfilePairing p = profile_pairing(true, flat_wall(0.8), flat_wall(), sigma, H + sigma, gx, KernelKind::lucy);
  const auto sol = solution(H, 2001, uniform_density, unit_temperature, linear_temperature);
  const std::vector<double> at{5.0, 12.0};
  const ModelOnParticles m = smooth_model(p, sol, at, 0.5);
  for (std::size_t k = 0; k < at.size(); ++k)
    {
      // compressive-positive: -(n g_x) times the height of gas above
      EXPECT_NEAR(m.shear_stress[k], -0.2 * gx * (p.y_top - at[k]), 1e-6);
      EXPECT_NEAR(m.velocity[k], linear_temperature(at[k] - p.y_floor), 1e-6); // u carried as n u / n
    }
}

TEST(ProfilePairing, MeasuredFloorAddsTheSlipWorkAtTheFirstComparedPoint)
{
  const ProfilePairing bed = profile_pairing(false, flat_wall(), flat_wall(), 1.0, 30.0, 0.0, KernelKind::gaussian);
  const std::vector<double> u{9.0, 2.0, 3.0};
  const std::vector<bool> use{false, true, true};
  const MeasuredFloor b = measured_floor(bed, 0.7, 0.0, u, use);
  EXPECT_DOUBLE_EQ(b.fluctuation_energy_flux, 0.7);
  EXPECT_TRUE(std::isnan(b.friction));

  const ProfilePairing channel = profile_pairing(true, flat_wall(0.8), flat_wall(), 1.0, 30.0, 0.3, KernelKind::gaussian);
  const MeasuredFloor c = measured_floor(channel, 0.7, 0.5, u, use);
  EXPECT_DOUBLE_EQ(c.fluctuation_energy_flux, 0.7 + 2.0 * 0.5); // the slip of the first compared point
  EXPECT_DOUBLE_EQ(c.friction, 0.25);
}

TEST(ProfilePairing, WallLawsAtTheParticleStateOfAThermalWallInEquilibrium)
{
  // a gas at the floor's own temperature takes no energy from a thermal floor, at either level
  WallModel floor;
  floor.kind = WallModel::Kind::thermal;
  floor.temperature = 2.0;
  WallModel open;
  open.kind = WallModel::Kind::open;
  const ProfilePairing p = profile_pairing(false, floor, open, 1.0, 30.0, 0.0, KernelKind::gaussian);
  for (const auto level : {WallModel::Level::maxwellian, WallModel::Level::two_stream})
    {
      const auto w = wall_laws_at_particle_state(p, floor, open, level, 0.3, 0.0, 2.0, 0.0, 1.0, 0.0);
      EXPECT_NEAR(w.floor_fluctuation_energy_flux, 0.0, 1e-12);
      EXPECT_TRUE(std::isnan(w.lid_energy_flux)); // an open top has no lid law
    }
  // a colder gas takes energy, a hotter one gives it
  EXPECT_GT(wall_laws_at_particle_state(p, floor, open, WallModel::Level::maxwellian, 0.3, 0, 1.5, 0, 1, 0)
              .floor_fluctuation_energy_flux,
            0.0);
  EXPECT_LT(wall_laws_at_particle_state(p, floor, open, WallModel::Level::maxwellian, 0.3, 0, 2.5, 0, 1, 0)
              .floor_fluctuation_energy_flux,
            0.0);
  // an inelastic lid takes energy out of the gas
  const ProfilePairing q = profile_pairing(false, floor, flat_wall(0.5), 1.0, 30.0, 0.0, KernelKind::gaussian);
  EXPECT_GT(wall_laws_at_particle_state(q, floor, flat_wall(0.5), WallModel::Level::maxwellian, 0.3, 0.2, 2, 0, 1, 0)
              .lid_energy_flux,
            0.0);
}

TEST(ProfilePairing, BulkMassMatchesTheParticlesOutsideTheWallLayers)
{
  // a stand-in solver whose gas is uniform: n = mass / H; the particles hold 0.3 per unit length
  // between the wall layers, so the rescaled mass is 0.3 H (to the smoothing's accuracy), and
  // every solve's time is counted
  const double H = 20.0;
  const ProfilePairing p = profile_pairing(false, flat_wall(), flat_wall(), 1.0, H + 1.0, 0.0, KernelKind::gaussian);
  int solves = 0;
  const auto solve = [&](const continuum::Steady1dSettings &s) {
    ++solves;
    continuum::Steady1dSolution sol;
    sol.converged = true;
    sol.wall_seconds = 1.0;
    for (int i = 0; i <= 400; ++i)
      {
        sol.y.push_back(H * i / 400);
        sol.n.push_back(s.mass_per_width / H);
        sol.T.push_back(1.0);
        sol.u.push_back(0.0);
        sol.p.push_back(s.mass_per_width / H);
      }
    return sol;
  };
  std::vector<double> y, density;
  std::vector<bool> inside;
  for (int i = 0; i <= 210; ++i)
    {
      y.push_back(0.1 * i);
      density.push_back(0.3);
      inside.push_back(y.back() > 3.0 && y.back() < 18.0);
    }
  continuum::Steady1dSettings s;
  s.height = H;
  s.mass_per_width = 8.0;
  const auto sol = solve_with_bulk_mass(s, solve, p, y, density, inside, 0.25);
  EXPECT_NEAR(s.mass_per_width, 0.3 * H, 1e-6);
  EXPECT_NEAR(sol.n[200], 0.3, 1e-7);
  EXPECT_GE(solves, 2);
  EXPECT_DOUBLE_EQ(sol.wall_seconds, solves);

  std::vector<bool> none(y.size(), false);
  EXPECT_THROW(solve_with_bulk_mass(s, solve, p, y, density, none, 0.25), std::runtime_error);
}

// Boundary data = layer_edges: the edges lie the distance inside the pairing's ends, or where the
// particles' hydrodynamic band ends below them (a dilute top); the temperatures held there are the
// particles', the compared points lie a kernel support inside, and no wall law or bond is left.
TEST(ProfilePairing, LayerEdgesHoldTheParticlesTemperatureInsideTheHydrodynamicBand)
{
  const ProfilePairing p = profile_pairing(false, flat_wall(0.5), flat_wall(0.5), 1.0, 30.0, 0.0, KernelKind::gaussian);
  std::vector<double> y, density, temperature, knudsen;
  std::vector<bool> use;
  for (int i = 0; i <= 300; ++i)
    {
      y.push_back(0.1 * i);
      density.push_back(0.3);
      temperature.push_back(2.0 - 0.05 * y.back());
      knudsen.push_back(0.02);
      use.push_back(y.back() >= p.y_floor && y.back() <= p.y_top);
    }
  continuum::Steady1dSettings base = continuum_problem(p, {}, 1.0, 0.02, 90, 7.5);
  base.top.prescribed_energy_flux = 1.0; // whatever the walls carried, the bulk problem has no wall law
  const double width = 1.0, support = Kernel(KernelKind::gaussian, width).support();
  const LayerEdgeProblem b = layer_edge_problem(p, base, 6.0, y, density, temperature, knudsen, use, width);
  EXPECT_DOUBLE_EQ(b.pairing.y_floor, 6.5);
  EXPECT_DOUBLE_EQ(b.pairing.y_top, 23.5);
  EXPECT_FALSE(b.bottom_by_knudsen || b.top_by_knudsen);
  EXPECT_DOUBLE_EQ(b.pairing.floor_bond, 0.0);
  EXPECT_FALSE(b.pairing.lid_contacts);
  EXPECT_DOUBLE_EQ(b.settings.height, 17.0);
  EXPECT_NEAR(b.settings.bottom.prescribed_temperature, 2.0 - 0.05 * 6.5, 1e-12);
  EXPECT_NEAR(b.settings.top.prescribed_temperature, 2.0 - 0.05 * 23.5, 1e-12);
  EXPECT_TRUE(std::isnan(b.settings.top.prescribed_energy_flux));
  EXPECT_NEAR(b.settings.mass_per_width, 0.3 * 17.0, 1e-9);
  for (std::size_t i = 0; i < y.size(); ++i)
    EXPECT_EQ(b.inside[i], y[i] >= 6.5 + support && y[i] <= 23.5 - support) << y[i];

  // a dilute top: the particles' Kn passes 0.1 at y = 15, and the top edge comes down to the last
  // hydrodynamic point below it
  for (std::size_t i = 0; i < y.size(); ++i)
    knudsen[i] = 0.02 * std::exp((y[i] - 15.0) / 3.0 + std::log(5.0));
  const LayerEdgeProblem d = layer_edge_problem(p, base, 6.0, y, density, temperature, knudsen, use, width);
  EXPECT_TRUE(d.top_by_knudsen);
  EXPECT_FALSE(d.bottom_by_knudsen);
  EXPECT_LE(d.pairing.y_top, 15.0);
  EXPECT_GT(d.pairing.y_top, 14.8);
  EXPECT_NEAR(d.settings.top.prescribed_temperature, 2.0 - 0.05 * d.pairing.y_top, 1e-12);

  // no bulk left, no temperature there, a channel: refused
  EXPECT_THROW(layer_edge_problem(p, base, 14.4, y, density, temperature, knudsen, use, width), std::invalid_argument);
  std::vector<double> cold(temperature.size(), std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(layer_edge_problem(p, base, 6.0, y, density, cold, knudsen, use, width), std::invalid_argument);
  ProfilePairing channel = p;
  channel.channel = true;
  EXPECT_THROW(layer_edge_problem(channel, base, 6.0, y, density, temperature, knudsen, use, width),
               std::invalid_argument);
}

TEST(ProfilePairing, LocalTestVerdicts)
{
  // three replicas with particle = 1.1 x closure exactly: the factor is 1.1 with no scatter
  const std::vector<std::vector<double>> model{{1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
  std::vector<std::vector<double>> particle = model;
  for (auto &r : particle)
    for (double &x : r)
      x *= 1.1;
  const std::vector<bool> all{true, true, true}, none{false, false, false};
  const LocalTestFigures f = local_test_figures(particle, model, all, 3.0);
  EXPECT_EQ(f.compared_points, 3);
  EXPECT_NEAR(f.factor.value, 1.1, 1e-12);
  EXPECT_STREQ(f.verdict, "fails");
  EXPECT_STREQ(local_test_figures(model, model, all, 3.0).verdict, "agrees");
  EXPECT_STREQ(local_test_figures(particle, model, none, 3.0).verdict, "not compared");

  // replicas scattered about 1.1: within 9.22 errors (Student, 2 degrees of freedom are wider) it agrees
  particle[0] = {0.8, 1.6, 2.4};
  particle[2] = {1.5, 3.0, 4.5};
  const LocalTestFigures g = local_test_figures(particle, model, all, student_threshold(3.0, 2));
  EXPECT_STREQ(g.verdict, "agrees");
  EXPECT_GT(g.factor.error, 0.0);

  LocalTermSets sets;
  EXPECT_EQ(sets.sides("fourier")[0], &sets.heat_flux);
  EXPECT_EQ(sets.sides("newton")[1], &sets.newton);
  EXPECT_THROW(sets.sides("nonsense"), std::invalid_argument);
}

TEST(ProfilePairing, VerdictOfADiscrepancy)
{
  Discrepancy d;
  EXPECT_STREQ(verdict(d, 0.01), "not compared");
  d.compared = 100;
  d.failing_fraction = 0.01;
  EXPECT_STREQ(verdict(d, 0.01), "agrees");
  d.failing_fraction = 0.02;
  EXPECT_STREQ(verdict(d, 0.01), "fails");
}
