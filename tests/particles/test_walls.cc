// Walls and gravity (WalledBox): elastic equilibrium in a gravitational field
// between a thermal floor and a specular ceiling, the event loop's robustness
// when particles come to rest on an inelastic floor, the wall kinds' rules, and
// what each kind carries as a type (its name, checks and set-up text).
#include "common/kinetic_theory.h"
#include "common/statistics.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

using namespace granscale;
using namespace granscale::particles;
namespace kt = granscale::kinetic_theory;

namespace
{
  constexpr double infinity = std::numeric_limits<double>::infinity();

  /// Excess chemical potential beta mu_ex of hard disks from Henderson's
  /// equation of state: int_0^nu (Z - 1)/nu' dnu' + Z - 1 (Simpson's rule).
  double excess_chemical_potential(double nu)
  {
    auto integrand = [](double x) { return x == 0.0 ? 2.0 : (kt::compressibility_factor(2, x) - 1.0) / x; };
    const int m = 200;
    double sum = integrand(0.0) + integrand(nu);
    for (int k = 1; k < m; ++k)
      sum += (k % 2 ? 4.0 : 2.0) * integrand(nu * k / m);
    return sum * nu / (3.0 * m) + kt::compressibility_factor(2, nu) - 1.0;
  }

  WalledBox<2> bed(double g, Wall floor, Wall ceiling)
  {
    WalledBox<2> geometry;
    geometry.gravity = Vec<2>{{0.0, -g}};
    geometry.is_periodic[1] = false;
    geometry.lower[1] = floor;
    geometry.upper[1] = ceiling;
    geometry.seed = 17;
    return geometry;
  }

  /// Random non-overlapping positions between the walls of a 2D bed: placed
  /// in a periodic box of height L_y - sigma (periodic distances never exceed
  /// real ones, so no pair overlaps), then lifted by sigma/2.
  std::vector<Vec<2>> place(int n, const Vec<2> &box, RandomStream &rng)
  {
    auto x = random_positions<2>(n, Vec<2>{{box[0], box[1] - 1.0}}, 1.0, rng);
    for (auto &p : x)
      p[1] += 0.5;
    return x;
  }
} // namespace

// r = 1 disks under gravity g, periodic in x, thermal floor at T_w = 1 and a
// specular ceiling.  Equilibrium: T = T_w everywhere, and the density obeys
// hydrostatic balance with the Henderson equation of state, which in local
// form says ln n(y) + beta mu_ex(nu(y)) + beta m g y is constant.  The test
// fits the slope of ln n + beta mu_ex against y in the bulk (3 to 25 sigma
// above the floor, away from the wall layering) in each of 20 time blocks;
// their mean must be -beta m g within three standard errors and 3 %.  Read
// with the ideal-gas law instead (mu_ex = 0) the same profile fails.
TEST(Walls, ElasticEquilibriumUnderGravity)
{
  const int n = 600;
  const double g = 0.1, t_wall = 1.0;
  const Vec<2> box{{30.0, 80.0}};
  RandomStream rng(4);
  const Wall floor = ThermalWall(t_wall);
  const Wall ceiling = FlatWall(1.0);
  EngineSettings settings;
  settings.n = n;
  Engine<2, NoForcing, WalledBox<2>> engine(settings, box, NoForcing(), bed(g, floor, ceiling));
  engine.set_state(place(n, box, rng), maxwellian_velocities<2>(n, t_wall, rng));
  engine.run(200.0); // equilibrate: a few thermal times of the column
  engine.synchronize();
  ASSERT_EQ(engine.check_invariants(), "");

  const double bin = 1.0;
  const int bins = static_cast<int>(box[1] / bin);
  const int blocks = 20, samples_per_block = 200;
  const double interval = 0.5;
  std::vector<double> slopes, ideal_slopes;
  std::vector<double> temperatures;
  for (int b = 0; b < blocks; ++b)
    {
      std::vector<double> count(bins, 0.0);
      double kinetic = 0.0;
      for (int s = 0; s < samples_per_block; ++s)
        {
          engine.run(interval);
          engine.synchronize();
          for (int i = 0; i < n; ++i)
            {
              const int k = std::min(bins - 1, static_cast<int>(engine.position(i)[1] / bin));
              count[k] += 1.0;
              kinetic += norm_square(engine.velocity(i));
            }
        }
      temperatures.push_back(kinetic / (2.0 * n * samples_per_block));
      std::vector<double> y, c, c_ideal;
      for (int k = 3; k < 25; ++k)
        {
          const double density = count[k] / (samples_per_block * box[0] * bin);
          if (density <= 0)
            continue;
          y.push_back((k + 0.5) * bin);
          c.push_back(std::log(density) + excess_chemical_potential(density * M_PI / 4.0));
          c_ideal.push_back(std::log(density));
        }
      slopes.push_back(fit_slope(y, c).mean);
      ideal_slopes.push_back(fit_slope(y, c_ideal).mean);
    }
  ASSERT_EQ(engine.check_invariants(), "");
  const Estimate slope = block_average(slopes, blocks);
  const Estimate temperature = block_average(temperatures, blocks);
  const double expected = -g / t_wall;
  std::printf("[ measured ] hydrostatic slope %.5g +- %.2g, expected %.5g (%+.2f %%); T %.5g +- %.2g, T_w %.3g; "
              "%llu collisions, %llu wall hits\n",
              slope.mean, slope.error, expected, 100 * (slope.mean / expected - 1), temperature.mean,
              temperature.error, t_wall, (unsigned long long)engine.counts().collisions,
              (unsigned long long)engine.counts().wall_hits);
  // the test can tell equations of state apart: the ideal gas fails it
  const Estimate ideal = block_average(ideal_slopes, blocks);
  std::printf("[ measured ] same profile read with the ideal-gas law: slope %.5g (%+.1f %%)\n", ideal.mean,
              100 * (ideal.mean / expected - 1));
  EXPECT_GT(std::abs(ideal.mean - expected), 10 * slope.error);
  EXPECT_LT(std::abs(slope.mean - expected), 3 * slope.error);
  EXPECT_LT(std::abs(slope.mean / expected - 1), 0.03);
  EXPECT_LT(std::abs(temperature.mean - t_wall), 3 * temperature.error);
  EXPECT_LT(std::abs(temperature.mean - t_wall), 0.01);
}

// One inelastic disk dropped on an inelastic floor (r_w = 0.5) would bounce
// infinitely often before t = 2 v0 / (g (1 - r_w)) (a Zeno sequence).  With
// the resting-particle rule it bounces at the rest speed from then on, about
// sqrt(g / (8 h_rest)) = 354 times per unit time for h_rest = 1e-6, g = 1.
TEST(Walls, ParticleComingToRestOnAFloorDoesNotStall)
{
  EngineSettings settings;
  settings.n = 1;
  Engine<2, NoForcing, WalledBox<2>> engine(settings, Vec<2>{{4.0, 10.0}}, NoForcing(),
                                           bed(1.0, FlatWall(0.5), FlatWall(1.0)));
  engine.set_state({Vec<2>{{2.0, 5.0}}}, {Vec<2>{{0.3, 0.0}}});
  engine.run(100.0, 1000000);
  engine.synchronize();
  EXPECT_NEAR(engine.time(), 100.0, 1e-9);
  const double expected_rate = std::sqrt(1.0 / (8.0 * settings.rest_height));
  const double hits = double(engine.counts().wall_hits);
  std::printf("[ measured ] resting disk: %.0f wall hits to t = 100 (%.0f per unit time at rest, rule: %.0f), "
              "%llu rule applications, height %.3g\n",
              hits, hits / 100.0, expected_rate, (unsigned long long)engine.counts().resting, engine.position(0)[1]);
  EXPECT_GT(engine.counts().resting, 0u);
  EXPECT_LT(hits, 1.2 * expected_rate * 100.0);
  EXPECT_LT(engine.position(0)[1] - 0.5, 1e-5);
  EXPECT_EQ(engine.check_invariants(), "");
}

// A flat wall with tangential restitution r_t: v_n' = -r_w v_n and v_t' = r_t v_t (each tangential
// component), both for a lower and an upper wall; r_t = 1 is the smooth wall, and the TC model's
// elastic bounce leaves the tangential velocity alone.
TEST(Walls, FlatWallWithTangentialRestitution)
{
  FlatWall wall(0.8, 0.5);
  const auto bounce = [&](int inward, const Vec<3> &v, bool elastic) {
    return plane_bounce<3>(Wall(wall), 2, inward, v, WallDraw{}, elastic, 0.0);
  };
  const Vec<3> v{{1.0, -2.0, -3.0}};
  const Vec<3> w = bounce(+1, v, false);
  EXPECT_DOUBLE_EQ(w[0], 0.5);
  EXPECT_DOUBLE_EQ(w[1], -1.0);
  EXPECT_DOUBLE_EQ(w[2], 2.4);
  const Vec<3> up{{1.0, -2.0, 3.0}};
  const Vec<3> wu = bounce(-1, up, false);
  EXPECT_DOUBLE_EQ(wu[0], 0.5);
  EXPECT_DOUBLE_EQ(wu[2], -2.4);
  const Vec<3> we = bounce(+1, v, true);
  EXPECT_DOUBLE_EQ(we[0], 1.0);
  EXPECT_DOUBLE_EQ(we[1], -2.0);
  EXPECT_DOUBLE_EQ(we[2], 3.0);
  wall.tangential = 1.0;
  const Vec<3> ws = bounce(+1, v, false);
  EXPECT_DOUBLE_EQ(ws[0], 1.0);
  EXPECT_DOUBLE_EQ(ws[2], 2.4);
}

// The thermal wall's two rules, drawn through the engine's own bounce: the flux-weighted one sends
// out <u> = sqrt(pi T / 2), <u^2> = 2 T (the flux of a Maxwellian at T); the Gaussian one (the
// Du-Li-Kadanoff paper's) <u> = sqrt(2 T / pi), <u^2> = T; tangential parts of variance T both.
// 2e5 draws each: tolerances of 5 standard errors.
TEST(Walls, ThermalWallRules)
{
  const double t = 2.0;
  const int draws = 200000;
  for (const auto rule : {ThermalRule::flux_weighted, ThermalRule::gaussian})
    {
      const Wall wall = ThermalWall(t, rule);
      double u1 = 0, u2 = 0, u4 = 0, tangential = 0;
      for (int k = 0; k < draws; ++k)
        {
          const Vec<2> w = plane_bounce<2>(wall, 1, +1, Vec<2>{{0.3, -1.0}}, WallDraw{7, 3, std::uint64_t(k)}, false, 0.0);
          ASSERT_GT(w[1], 0.0);
          u1 += w[1] / draws;
          u2 += w[1] * w[1] / draws;
          u4 += std::pow(w[1], 4) / draws;
          tangential += w[0] * w[0] / draws;
        }
      const bool flux = rule == ThermalRule::flux_weighted;
      const double mean = flux ? std::sqrt(M_PI * t / 2) : std::sqrt(2 * t / M_PI), square = flux ? 2 * t : t;
      std::printf("[ measured ] %s wall at T = %g: <u> %.4f (%.4f), <u^2> %.4f (%.4f), <v_t^2> %.4f\n",
                  thermal_rule_names.name(rule), t, u1, mean, u2, square, tangential);
      EXPECT_NEAR(u1, mean, 5 * std::sqrt((u2 - u1 * u1) / draws));
      EXPECT_NEAR(u2, square, 5 * std::sqrt((u4 - u2 * u2) / draws));
      EXPECT_NEAR(tangential, t, 5 * t * std::sqrt(2.0 / draws));
    }
  EXPECT_EQ(thermal_rule_names.value("gaussian"), ThermalRule::gaussian);
}

// The wall kinds are types held in one variant: the scene files' names, the default wall of each name,
// the checks and the set-up text all come from the types, so that a new kind cannot be half
// registered.  Every name maps to its own kind and back; an unknown name lists the kinds; each kind's
// checks reject what it cannot be; the text carries every parameter exactly.
TEST(Walls, EachKindCarriesItsNameChecksAndText)
{
  for (std::size_t i = 0; i < std::variant_size_v<Wall>; ++i)
    {
      const char *name = wall_kind_names.name(i);
      const Wall w = wall_named(name);
      EXPECT_EQ(w.index(), i) << name;
      EXPECT_STREQ(wall_name(w), name);
    }
  EXPECT_EQ(wall_kind_names.pattern(), "flat|thermal|vibrating|sinusoidal|bumpy|vibrating_limit");
  try
    {
      wall_named("wobbly");
      ADD_FAILURE() << "an unknown kind was accepted";
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("allowed: flat|thermal|"), std::string::npos) << e.what();
    }
  EXPECT_EQ(wall_kind<BumpyFloor>, 4u);
  EXPECT_EQ(floor_motion(Wall(FlatWall(0.9))), nullptr);
  ASSERT_NE(floor_motion(Wall(SinusoidalFloor(0.9, 0.1, 20.0))), nullptr);
  EXPECT_DOUBLE_EQ(floor_motion(Wall(SinusoidalFloor(0.9, 0.1, 20.0)))->speed(), 2.0);

  // the checks: floors only below, bumps only across a periodic axis whose length they divide, and
  // close enough that a unit disk cannot fall between them (widest spacing 2 sqrt(1 - 1/4) = 1.732)
  EXPECT_EQ(wall_problem(SinusoidalFloor(0.9, 0.1, 20.0), false, 2, 1, 1.0, 20.0, true),
            "a sinusoidal wall can only be a lower wall");
  EXPECT_EQ(wall_problem(SinusoidalFloor(0.9, 0.1, 20.0), true, 2, 1, 1.0, 20.0, true), "");
  EXPECT_EQ(wall_problem(VibratingWall(0.9, 0.1, 20.0), false, 2, 1, 1.0, 20.0, true), "");
  EXPECT_EQ(wall_problem(BumpyFloor(0.8, 1.0, 1.0), true, 2, 1, 1.0, 20.0, false),
            "a bumpy wall needs a periodic axis 0 along it");
  EXPECT_EQ(wall_problem(BumpyFloor(0.8, 1.0, 1.5), true, 2, 1, 1.0, 20.0, true),
            "the bump spacing must divide the box side along the wall");
  EXPECT_EQ(wall_problem(BumpyFloor(0.8, 1.0, 1.6), true, 2, 1, 1.0, 16.0, true), "");
  EXPECT_EQ(wall_problem(BumpyFloor(0.8, 1.0, 2.0), true, 2, 1, 1.0, 20.0, true),
            "the bumps are too far apart: particles would fall between them");
  EXPECT_NEAR(BumpyFloor(0.8, 1.0, 1.0).widest_spacing(1.0), std::sqrt(3.0), 1e-15);

  EXPECT_EQ(wall_text(FlatWall(0.9)), "flat restitution=0.9 tangential restitution=1");
  EXPECT_EQ(wall_text(ThermalWall(2.0, ThermalRule::gaussian)), "thermal temperature=2 gaussian rule=1");
  EXPECT_EQ(wall_text(BumpyFloor(0.5, 1.0, 0.75)), "bumpy restitution=0.5 bump diameter=1 bump spacing=0.75");
}

// The plane through a bumpy floor's bump centres is a safety net the checks keep out of reach; should
// a particle reach it, it reflects as a flat wall of the bumps' r_w, v' = (v_x, -r_w v_y), and gives
// the same velocity for every draw (it is not a thermal wall).
TEST(Walls, BumpyFloorsSafetyNetReflectsAsAFlatWall)
{
  const Wall bumps = BumpyFloor(0.8, 1.0, 1.0);
  for (std::uint64_t hits = 0; hits < 3; ++hits)
    {
      const Vec<2> w = plane_bounce<2>(bumps, 1, +1, Vec<2>{{0.3, -2.0}}, WallDraw{5, 7, hits}, false, 0.0);
      EXPECT_EQ(w[0], 0.3);
      EXPECT_DOUBLE_EQ(w[1], 1.6);
    }
}
