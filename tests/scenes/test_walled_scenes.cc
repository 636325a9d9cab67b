// The walled scenes: energy and momentum balance of a driven bed, and the
// Du-Li-Kadanoff energy concentration.
#include "common/hdf5_file.h"
#include "common/statistics.h"
#include "scenes/walled_scene.h"

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

using namespace granscale;
using namespace granscale::particles;
using namespace granscale::scenes;

namespace
{
  /// Output directory of one run; the pid keeps parallel ctest processes apart.
  std::string scratch(const std::string &name)
  {
    return granscale_test::scratch_root() + name;
  }

  WalledSceneSettings bed(Wall floor)
  {
    WalledSceneSettings s;
    s.scene = WalledScene::vibrated_bed;
    s.dimension = 2;
    s.n = 300;
    s.width = 30;
    s.height = 60;
    s.restitution = 0.9;
    s.collapse_time = 1e-4;
    s.gravity = 0.1;
    s.bottom = floor;
    s.top = FlatWall(0.9);
    s.end_time = 1500;
    s.transient = 300;
    s.sample_interval = 2;
    s.profile_bin = 2;
    s.quiet = true;
    return s;
  }
} // namespace

// Steady driven beds: the power the floor puts in equals the power
// dissipated in collisions and at the lid, and the walls carry the weight,
// each within three standard errors; for the zero-amplitude vibrating floor
// and for the stochastic floor (a thermal wall at T_w = (A w)^2 / 2).
TEST(VibratedBed, EnergyAndMomentumBalance)
{
  const double a = 0.1, w = 10.0;
  const Wall vibrating = VibratingWall(0.9, a, w);
  const Wall stochastic = ThermalWall(0.5 * (a * w) * (a * w));
  for (const Wall &floor : {vibrating, stochastic})
    {
      const JsonObject j = run_walled_scene(bed(floor), scratch("bed"));
      const double in = j.number("power_injected"), din = j.number("power_injected_error");
      const double out = j.number("power_dissipated"), dout = j.number("power_dissipated_error");
      const double force = j.number("wall_force"), dforce = j.number("wall_force_error");
      const double weight = j.number("weight");
      std::printf("[ measured ] %s floor: power in %.5g +- %.2g, out %.5g +- %.2g; wall force %.5g +- %.2g, "
                  "weight %.5g; T %.4g; steady %g\n",
                  std::holds_alternative<VibratingWall>(floor) ? "vibrating" : "stochastic", in, din, out, dout, force,
                  dforce, weight, j.number("granular_temperature"), j.number("steady"));
      ASSERT_TRUE(std::isfinite(din) && std::isfinite(dout));
      EXPECT_GT(in, 0.0);
      EXPECT_LT(std::abs(in - out), 3 * std::hypot(din, dout));
      EXPECT_LT(std::abs(force - weight), 3 * dforce);
    }
}

// A floor that really moves, A (1 + sin(w t)), at fixed A w = 1: as A -> 0
// (A = 0.03 and 0.003 sigma) the injected power and the bed temperature
// converge, and the moving floor keeps the energy balance.  Errors here come
// from 4 independent replicas per amplitude: the block errors of a single
// run underestimate the slow fluctuations of this bed by a factor of about
// 2.5 (seed-to-seed scatter of T 0.003 against block errors of 0.0011).
// The seed's zero-amplitude rule is NOT that limit: it samples the wall phase
// at arrival uniformly, while a moving wall is met more often on its
// upstroke (the collision rate goes with the relative velocity, which does
// not vanish as A -> 0 at fixed A w).  The test asserts that they differ, so
// that a change that makes them agree is noticed.  The `vibrating_limit`
// floor (the bounces on the moving floor resolved in units of A and 1/w, the
// arrival phase uniform) is the limit: it agrees with A = 0.003.
TEST(VibratedBed, FiniteAmplitudeFloorAsAmplitudeVanishes)
{
  const double aw = 1.0;
  const int replicas = 4;
  struct Mean
  {
    double power, power_error, temperature, temperature_error;
  };
  auto replicate = [&](auto kind, double a) {
    double p = 0, p2 = 0, t = 0, t2 = 0;
    for (int r = 0; r < replicas; ++r)
      {
        WalledSceneSettings s = bed(decltype(kind)(0.9, a, aw / a));
        s.end_time = 1200;
        s.seed = 1 + r;
        const JsonObject j = run_walled_scene(s, scratch("bed_amplitude"));
        const double pr = j.number("power_injected"), tr = j.number("granular_temperature");
        EXPECT_LT(std::abs(pr - j.number("power_dissipated")),
                  3 * std::hypot(j.number("power_injected_error"), j.number("power_dissipated_error")))
          << "energy balance, A = " << a;
        p += pr;
        p2 += pr * pr;
        t += tr;
        t2 += tr * tr;
      }
    auto se = [&](double sum, double sum2) {
      const double m = sum / replicas;
      return std::sqrt(std::max(0.0, sum2 / replicas - m * m) / (replicas - 1));
    };
    return Mean{p / replicas, se(p, p2), t / replicas, se(t, t2)};
  };
  const Mean zero = replicate(VibratingWall(), 0.01);
  const Mean limit = replicate(VibratingLimitFloor(), 0.01);
  const Mean coarse = replicate(SinusoidalFloor(), 0.03);
  const Mean fine = replicate(SinusoidalFloor(), 0.003);
  for (const auto &[name, m] : {std::pair<const char *, Mean>{"seed's zero-amplitude rule, A w = 1", zero},
                                {"the A -> 0 limit rule (vibrating_limit), A w = 1", limit},
                                {"moving floor A = 0.03, w = 33.3", coarse},
                                {"moving floor A = 0.003, w = 333", fine}})
    std::printf("[ measured ] %s (%d replicas): power in %.5g +- %.2g, T %.5g +- %.2g\n", name, replicas, m.power,
                m.power_error, m.temperature, m.temperature_error);
  EXPECT_LT(std::abs(coarse.power - fine.power), 3 * std::hypot(coarse.power_error, fine.power_error));
  EXPECT_LT(std::abs(coarse.temperature - fine.temperature),
            3 * std::hypot(coarse.temperature_error, fine.temperature_error));
  EXPECT_GT(std::abs(zero.power - fine.power), 5 * std::hypot(zero.power_error, fine.power_error));
  EXPECT_LT(std::abs(limit.power - fine.power), 3 * std::hypot(limit.power_error, fine.power_error));
  EXPECT_LT(std::abs(limit.temperature - fine.temperature),
            3 * std::hypot(limit.temperature_error, fine.temperature_error));
}

// The limit rule on its own: an elastic floor (r_w = 1) gives back, on average over the phase, at
// least the incoming speed (the floor only pushes); a particle much faster than the floor leaves
// with about its speed plus 2 V cos(phase) averaged with the flux weight (c + V cos)/c, i.e. its
// mean gain is V^2 / c to first order; a slow particle (c << V) is thrown at speeds of order V.
TEST(Walls, VibratingLimitBounceIsTheMovingFloorsLimit)
{
  RandomStream rng(5, 0, 0);
  for (double c : {0.05, 0.5, 5.0, 50.0})
    {
      double sum = 0, sum2 = 0;
      const int n = 20000;
      int most = 0;
      for (int i = 0; i < n; ++i)
        {
          int bounces = 0;
          const double u = vibrating_limit_bounce(c, 1.0, 2.0 * M_PI * rng.uniform(), bounces);
          EXPECT_GT(u, 0.0);
          most = std::max(most, bounces);
          sum += u;
          sum2 += u * u;
        }
      const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1));
      std::printf("[ measured ] vibrating_limit, r_w = 1, c = %g A w: mean outgoing speed %.4f +- %.4f, at most %d "
                  "bounces\n",
                  c, mean, se, most);
      if (c >= 5.0)
        EXPECT_NEAR(mean - c, 1.0 / c, 4 * se + 0.2 / (c * c)); // gain V^2/c (V = 1) to O(1/c^2)
      else
        EXPECT_GT(mean, 0.5); // thrown at the floor's speed scale
    }
}

namespace
{
  /// The DLK gas: n rods on [0, 200], a thermal wall at 0 and an elastic one at 200, 1e5 time units.
  WalledSceneSettings dlk_settings(int n, double restitution, const Wall &thermal)
  {
    WalledSceneSettings s;
    s.scene = WalledScene::dlk_thermal_wall;
    s.dimension = 1;
    s.n = n;
    s.height = 200;
    s.restitution = restitution;
    s.collapse_time = 1e-6;
    s.bottom = thermal;
    s.top = FlatWall(1.0);
    s.end_time = 100000;
    s.transient = 5000;
    s.sample_interval = 2;
    s.profile_bin = 5;
    s.quiet = true;
    return s;
  }
} // namespace

// Du-Li-Kadanoff: N rods between a thermal wall and a reflecting wall.  In
// the elastic gas the rod next to the thermal wall carries 1/N of the
// kinetic energy (equipartition); with dissipation the energy concentrates
// on it, the more so the larger N (1 - r), in the seed's regime N (1 - r) of
// order 1 (checked at 0, 0.5 and 2).  Beyond it, at r = 0.8 and 0.6 (N (1 - r)
// = 4 and 8 for N = 20), the fraction falls again; those runs are printed for
// docs/validation.md but not asserted.
TEST(DuLiKadanoff, EnergyConcentratesNextToTheThermalWall)
{
  const int n = 20;
  double previous = 0.0, previous_error = 0.0;
  for (const double q : {0.0, 0.5, 1.0, 2.0, 4.0, 8.0}) // N (1 - r)
    {
      const JsonObject j = run_walled_scene(dlk_settings(n, 1.0 - q / n, ThermalWall(1.0)), scratch("dlk"));
      const double f = j.number("leftmost_energy_fraction"), df = j.number("leftmost_energy_fraction_error");
      std::printf("[ measured ] DLK N = %d, N(1-r) = %g: leftmost energy fraction %.4g +- %.2g (%g collisions)\n", n,
                  q, f, df, j.number("collisions"));
      ASSERT_TRUE(std::isfinite(df));
      // energy balance of the steady state: the thermal wall's net power is what the collisions dissipate
      const double in = j.number("power_injected"), din = j.number("power_injected_error");
      const double out = j.number("power_dissipated"), dout = j.number("power_dissipated_error");
      std::printf("[ measured ]   power in %.5g +- %.2g, dissipated %.5g +- %.2g\n", in, din, out, dout);
      if (din == 0.0 && dout == 0.0)
        {
          // Nothing exchanged in the window. At r = 0.6 the rods collapse into one cold cluster that drifts back from the reflecting
          // wall at ~1e-5 (within ~1000 time units in 12 of 12 seeds, with the cell engine as with
          // the ordered one; docs/validation.md, note 6): a window without any wall hit or
          // collision, whose balance is exact, not statistical.
          std::printf("[ measured ]   collapsed: no energy exchanged in the production window\n");
          EXPECT_EQ(in, 0.0);
          EXPECT_EQ(out, 0.0);
        }
      else
        EXPECT_LT(std::abs(in - out), 3 * std::hypot(din, dout)) << "N(1-r) = " << q;
      if (q == 0.0)
        {
          EXPECT_LT(std::abs(f - 1.0 / n), 3 * df);
        }
      else if (q == 0.5 || q == 2.0)
        {
          EXPECT_GT(f - previous, 3 * std::hypot(df, previous_error)) << "N(1-r) = " << q;
        }
      if (q == 0.0 || q == 0.5 || q == 2.0)
        {
          previous = f;
          previous_error = df;
        }
    }
}

// The Du-Li-Kadanoff paper's thermal wall (a Gaussian of variance T_w for the leaving speed)
// against the flux-weighted one, N = 20 rods on [0, 200]. Elastic rods only exchange velocities,
// so the gas keeps the speeds the wall sends out, weighted by how seldom each returns: the density
// P(u) / u. For the flux-weighted wall that is the Maxwellian at T_w; for the Gaussian one it is
// exp(-u^2 / 2 T_w) / u, which cannot be normalised: slow rods pile up and the gas cools far below
// T_w (0.17 T_w after 1e5 time units; the flux-weighted gas 1.01 T_w). With dissipation (N (1 - r)
// = 2) the energy concentrates on the rod next to the wall under either rule (0.91 and 0.95).
TEST(DuLiKadanoff, GaussianWallOfThePaperAgainstTheFluxWeightedOne)
{
  for (const auto rule : {ThermalRule::flux_weighted, ThermalRule::gaussian})
    for (const double r : {1.0, 0.9})
      {
        const int n = 20;
        const JsonObject j = run_walled_scene(dlk_settings(n, r, ThermalWall(1.0, rule)), scratch("dlk_rule"));
        const double t = j.number("granular_temperature"), dt = j.number("granular_temperature_error");
        const double f = j.number("leftmost_energy_fraction"), df = j.number("leftmost_energy_fraction_error");
        std::printf("[ measured ] DLK %s wall, r = %g: T %.4g +- %.2g, leftmost energy fraction %.4g +- %.2g\n",
                    particles::thermal_rule_names.name(rule), r, t, dt, f, df);
        const bool flux = rule == ThermalRule::flux_weighted;
        if (r == 1.0 && flux)
          {
            EXPECT_LT(std::abs(t - 1.0), 3 * dt);
          }
        if (r == 1.0 && !flux)
          {
            EXPECT_LT(t + 3 * dt, 0.5) << "the Gaussian wall's elastic gas stays far below T_w";
          }
        if (r < 1.0)
          {
            EXPECT_GT(f - 1.0 / n, 10 * df) << "the energy concentrates next to the wall";
          }
      }
}

namespace
{
  /// 200 disks (r = 0.9) in a channel 20 long with a flat lid (r_w = 0.9) 30 above the floor, tilted
  /// by 20 degrees under gravity g, on the given floor.
  WalledSceneSettings channel(double g, const Wall &floor)
  {
    const double phi = 20.0 * M_PI / 180.0;
    WalledSceneSettings s;
    s.scene = WalledScene::inclined_channel;
    s.dimension = 2;
    s.n = 200;
    s.width = 20;
    s.height = 30;
    s.restitution = 0.9;
    s.collapse_time = 1e-4;
    s.gravity = g * std::cos(phi);
    s.gravity_along = g * std::sin(phi);
    s.bottom = floor;
    s.top = FlatWall(0.9);
    s.profile_bin = 1;
    s.quiet = true;
    return s;
  }

  /// A steady channel flow: it flows, its halves agree, the walls' shear force is the driving force
  /// and gravity's power is dissipated (each within 3 standard errors).
  void expect_steady_balanced_flow(const JsonObject &j, const char *name)
  {
    const double u = j.number("flow_velocity"), du = j.number("flow_velocity_error");
    const double shear = j.number("wall_shear_force"), dshear = j.number("wall_shear_force_error");
    const double power = j.number("gravity_power"), dpower = j.number("gravity_power_error");
    const double out = j.number("power_dissipated"), dout = j.number("power_dissipated_error");
    std::printf("[ measured ] %s: flow velocity %.4g +- %.2g (halves %.4g, %.4g), wall shear %.4g +- %.2g against "
                "%.4g, gravity power %.5g +- %.2g, dissipated %.5g +- %.2g, T %.4g\n",
                name, u, du, j.number("flow_velocity_first_half"), j.number("flow_velocity_second_half"), shear,
                dshear, -j.number("driving_force"), power, dpower, out, dout, j.number("granular_temperature"));
    EXPECT_GT(u, 5 * du) << "the channel flows";
    EXPECT_EQ(j.number("flow_steady"), 1.0);
    EXPECT_LT(std::abs(shear + j.number("driving_force")), 3 * dshear);
    EXPECT_LT(std::abs(power - out), 3 * std::hypot(dpower, dout));
  }
} // namespace

// The inclined channel: 2D, tilt 20 degrees, bumpy floor of fixed disks,
// flat inelastic lid.  It reaches a steady flow (the mean flow velocity of
// the two halves of the production agrees), the walls take up the
// along-flow momentum gravity puts in (shear force = -N g sin(phi)), and
// the power gravity does on the flow, N g sin(phi) <u>, is dissipated.
TEST(InclinedChannel, ReachesSteadyFlowWithBalances)
{
  const BumpyFloor bumps(0.8, 1.0, 1.0);
  WalledSceneSettings s = channel(0.1, bumps);
  s.end_time = 5000;
  s.transient = 2000; // the flow velocity levels off at about t = 2000 (13.0 from 0)
  s.sample_interval = 2;
  expect_steady_balanced_flow(run_walled_scene(s, scratch("channel")), "inclined channel");
}

// The seed's channel: flat inelastic floor and lid, periodic along the flow, tilted by 20 degrees.
// A smooth flat floor cannot take up the along-flow momentum; with tangential restitution
// r_t = 0.5 (v_t' = r_t v_t) it does, and the flow is steady: the mean flow velocity levels off at
// about 24 after t = 750 (24.0 and 24.1 in the halves of 1000-5000, scenes/prm/inclined_channel_flat.prm),
// the floor's shear force is the driving force and gravity's power is dissipated.  Here production
// 1000-2500.
TEST(InclinedChannel, FlatFloorWithTangentialRestitutionReachesSteadyFlow)
{
  const FlatWall floor(0.8, 0.5);
  WalledSceneSettings s = channel(1.0, floor);
  s.end_time = 2500;
  s.transient = 1000;
  s.sample_interval = 1;
  expect_steady_balanced_flow(run_walled_scene(s, scratch("channel_flat")), "flat-floor channel");
}

// A 3D bed (spheres, 8 x 8 floor, stochastic floor at T_w = 0.5, lid at 40):
// the same energy and momentum balances as in 2D.
TEST(VibratedBed, ThreeDimensionalBedBalances)
{
  WalledSceneSettings s = bed(ThermalWall(0.5));
  s.dimension = 3;
  s.width = 8;
  s.height = 40;
  s.end_time = 800;
  s.transient = 200;
  const JsonObject j = run_walled_scene(s, scratch("bed3d"));
  const double in = j.number("power_injected"), din = j.number("power_injected_error");
  const double out = j.number("power_dissipated"), dout = j.number("power_dissipated_error");
  const double force = j.number("wall_force"), dforce = j.number("wall_force_error");
  std::printf("[ measured ] 3D bed: power in %.5g +- %.2g, out %.5g +- %.2g; wall force %.5g +- %.2g, weight %.5g; "
              "T %.4g; %g collisions/s\n",
              in, din, out, dout, force, dforce, j.number("weight"), j.number("granular_temperature"),
              j.number("collisions_per_second"));
  EXPECT_LT(std::abs(in - out), 3 * std::hypot(din, dout));
  EXPECT_LT(std::abs(force - j.number("weight")), 3 * dforce);
}

// An elastic gas between two walls at one temperature (thermal floor, elastic lid, no gravity) is in
// equilibrium: the velocities about their slabs' means are Maxwellian, a2 = 0 within 4 block errors.
TEST(WalledProfiles, EquilibriumGasIsMaxwellianPerSlab)
{
  WalledSceneSettings s;
  s.scene = WalledScene::vibrated_bed;
  s.dimension = 2;
  s.n = 400;
  s.width = 40;
  s.height = 40;
  s.restitution = 1.0;
  s.gravity = 0.0;
  s.bottom = ThermalWall(1.0);
  s.top = FlatWall(1.0);
  s.end_time = 1500;
  s.transient = 300;
  s.sample_interval = 2;
  s.profile_bin = 4;
  s.quiet = true;
  const JsonObject j = run_walled_scene(s, scratch("equilibrium_slabs"));
  const double a2 = j.number("slab_sonine_a2"), error = j.number("slab_sonine_a2_error");
  std::printf("[ measured ] elastic gas between walls at T = 1: slab a2 = %.4f +- %.4f\n", a2, error);
  EXPECT_LT(error, 0.02);
  EXPECT_NEAR(a2, 0.0, 4 * error);
}

// The intermittency measurement on the engine's own equilibrium: an elastic bed on a thermal floor
// under an elastic lid has positions independent of velocities, so the within-row correlation of a
// cell's count with its mean vertical velocity, the mean velocity over the occupied cells and the
// centre of mass's excess flatness vanish; each within 4 standard errors of 6 replicas (measured:
// 0.00006 +- 0.00028, -0.00025 +- 0.00030, 3.004 +- 0.049).  The same bed, inelastic, on the seed's
// vibrating floor at g = 1 has dense cells rising (one run: 0.0083; studies/seed_bed_intermittency.prm,
// 3 replicas twice as long: 0.0120 +- 0.0008), beyond 4 times the scatter of one equilibrium run:
// the measurement is not blind on a real bed.
TEST(VibratedBed, IntermittencyVanishesInEquilibriumAndNotOnAVibratingFloor)
{
  auto settings = [](int seed) {
    WalledSceneSettings s;
    s.scene = WalledScene::vibrated_bed;
    s.dimension = 2;
    s.n = 200;
    s.width = 25;
    s.height = 60;
    s.restitution = 1.0;
    s.gravity = 0.1;
    s.bottom = ThermalWall(1.0);
    s.top = FlatWall(1.0);
    s.end_time = 2500;
    s.transient = 300;
    s.sample_interval = 1;
    s.intermittency_cell = 2;
    s.seed = seed;
    s.quiet = true;
    return s;
  };
  auto mean_and_error = [](const std::vector<double> &x) {
    const Estimate e = mean_of_independent(x);
    return std::pair{e.mean, e.error};
  };
  std::vector<double> correlation, velocity, flatness;
  for (int seed = 1; seed <= 6; ++seed)
    {
      const JsonObject j = run_walled_scene(settings(seed), scratch("intermittency"));
      correlation.push_back(j.number("intermittency_density_velocity_correlation"));
      velocity.push_back(j.number("intermittency_cell_velocity"));
      flatness.push_back(j.number("intermittency_increment_flatness"));
    }
  const auto [c, dc] = mean_and_error(correlation);
  const auto [u, du] = mean_and_error(velocity);
  const auto [f, df] = mean_and_error(flatness);
  std::printf("[ measured ] elastic bed in equilibrium: correlation %.5f +- %.5f, cell velocity %.5f +- %.5f, "
              "increment flatness %.3f +- %.3f\n",
              c, dc, u, du, f, df);
  EXPECT_LT(std::abs(c), 4 * dc);
  EXPECT_LT(std::abs(u), 4 * du);
  EXPECT_LT(std::abs(f - 3), 4 * df);

  WalledSceneSettings driven = settings(1);
  driven.restitution = 0.9;
  driven.gravity = 1.0;
  driven.bottom = VibratingWall(0.9, 0.1, 20.0);
  driven.end_time = 1500;
  driven.sample_interval = 0.25;
  const JsonObject j = run_walled_scene(driven, scratch("intermittency_driven"));
  const double driven_correlation = j.number("intermittency_density_velocity_correlation");
  std::printf("[ measured ] the vibrating floor at g = 1: correlation %.5f\n", driven_correlation);
  EXPECT_GT(driven_correlation, 4 * dc * std::sqrt(double(correlation.size())));
}

// The DSMC gas in the walled box (Dynamics/Method = dsmc): flights under gravity, the walls' own
// bounces, partners within cells.  An elastic gas on a thermal floor under an elastic lid is the
// ideal isothermal atmosphere exactly (no excluded volume: n ~ exp(-g y / T_w), where the hard disks
// need Henderson's equation of state), and carries its weight; the seed's vibrated bed, inelastic,
// balances the power its floor puts in against what its collisions and lid take out and carries its
// weight, each within four of its errors.
TEST(Dsmc, WalledGasIsTheIdealAtmosphereAndItsDrivenBedBalances)
{
  WalledSceneSettings s;
  s.scene = WalledScene::vibrated_bed;
  s.dynamics = Dynamics::dsmc;
  s.dsmc_cell = 2;
  s.dsmc_time_step = 0.01;
  s.dimension = 2;
  s.n = 200;
  s.width = 20;
  s.height = 60;
  s.restitution = 1.0;
  s.gravity = 0.1;
  s.bottom = ThermalWall(1.0);
  s.top = FlatWall(1.0);
  s.end_time = 1000;
  s.transient = 200;
  s.sample_interval = 2;
  s.profile_bin = 2;
  s.quiet = true;
  const std::string dir = scratch("dsmc_atmosphere");
  const JsonObject j = run_walled_scene(s, dir);
  EXPECT_EQ(j.text("dynamics"), "dsmc");
  Hdf5Reader h5(dir + "/output.h5");
  const auto y = h5.read("/profiles/position"), n = h5.read("/profiles/density"), dn = h5.read("/profiles/density_error");
  const auto t = h5.read("/profiles/temperature"), dt = h5.read("/profiles/temperature_error");
  std::vector<double> x, ln_n, w;
  double t_sum = 0, t_weight = 0;
  for (std::size_t b = 0; b < y.size(); ++b)
    if (n[b] > 0 && dn[b] > 0 && y[b] > 2 && y[b] < 40) // off the walls' own bins, where counts are ample
      {
        x.push_back(y[b]);
        ln_n.push_back(std::log(n[b]));
        w.push_back(n[b] * n[b] / (dn[b] * dn[b]));
        t_sum += t[b] / (dt[b] * dt[b]);
        t_weight += 1.0 / (dt[b] * dt[b]);
      }
  const Estimate slope = fit_slope_weighted(x, ln_n, w);
  const double t_mean = t_sum / t_weight, t_error = 1.0 / std::sqrt(t_weight);
  const double force = j.number("wall_force"), dforce = j.number("wall_force_error"), weight = j.number("weight");
  std::printf("[ measured ] DSMC atmosphere: d ln n / dy = %.5f +- %.5f (-g / T_w = -0.1), T = %.4f +- %.4f, wall "
              "force %.4f +- %.4f against the weight %.4f\n",
              slope.mean, slope.error, t_mean, t_error, force, dforce, weight);
  EXPECT_NEAR(slope.mean, -0.1, 4 * slope.error);
  EXPECT_NEAR(t_mean, 1.0, 4 * t_error);
  EXPECT_NEAR(force, weight, 4 * dforce);

  s.restitution = 0.9;
  s.bottom = VibratingWall(0.9, 0.1, 20);
  s.top = FlatWall(0.9);
  const JsonObject b = run_walled_scene(s, scratch("dsmc_bed"));
  const double in = b.number("power_injected"), din = b.number("power_injected_error");
  const double out = b.number("power_dissipated"), dout = b.number("power_dissipated_error");
  std::printf("[ measured ] DSMC bed: power in %.5g +- %.2g, out %.5g +- %.2g; wall force %.5g +- %.2g, weight %.5g\n",
              in, din, out, dout, b.number("wall_force"), b.number("wall_force_error"), b.number("weight"));
  EXPECT_GT(in, 0.0);
  EXPECT_NEAR(in, out, 4 * std::hypot(din, dout));
  EXPECT_NEAR(b.number("wall_force"), b.number("weight"), 4 * b.number("wall_force_error"));
}
