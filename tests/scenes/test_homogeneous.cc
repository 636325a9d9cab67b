// Physics of the homogeneous scenes against kinetic theory (shared/reference/
// kinetic-theory.md sections 2-4).  Every tolerance is either the issue's
// stated bound or three standard errors measured in the same run; the
// measured numbers are printed so that docs/validation.md can quote them.
#include "common/bath_tail.h"
#include "common/statistics.h"
#include "coupling/statistics.h"
#include "common/hdf5_file.h"
#include "common/kinetic_theory.h"
#include "particles/engine.h"
#include "scenes/homogeneous_scene.h"
#include "scenes/sampling_loop.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

using namespace granscale;
using namespace granscale::particles;
using namespace granscale::scenes;
namespace kt = granscale::kinetic_theory;

namespace
{
  /// Output directory of one run; the pid keeps parallel ctest processes apart.
  std::string scratch(const std::string &name)
  {
    return granscale_test::scratch_root() + name;
  }

  HomogeneousSceneSettings elastic(int dim, int n, double nu, double end_time)
  {
    HomogeneousSceneSettings s;
    s.scene = HomogeneousScene::cooling;
    s.dimension = dim;
    s.n = n;
    s.packing_fraction = nu;
    s.restitution = 1.0;
    s.end_time = end_time;
    s.transient = 0.05 * end_time;
    s.sample_interval = end_time / 400;
    s.quiet = true;
    return s;
  }

  void report(const char *what, double measured, double error, double reference)
  {
    std::printf("[ measured ] %s: %.6g +- %.2g, reference %.6g, difference %+.3f %%\n", what, measured, error,
                reference, 100.0 * (measured / reference - 1.0));
  }
} // namespace

// Elastic hard disks at nu = 0.3: Z = p/(nT) against Henderson's 2.0638.
TEST(EquationOfState, HardDisksAgainstHenderson)
{
  const JsonObject j = run_homogeneous_scene(elastic(2, 2000, 0.3, 400), scratch("eos2"));
  const double z = j.number("compressibility_factor"), dz = j.number("compressibility_factor_error");
  const double ref = kt::compressibility_factor(2, 0.3);
  report("Z disks nu=0.3", z, dz, ref);
  ASSERT_TRUE(std::isfinite(dz));
  EXPECT_LT(std::abs(z - ref), 3 * dz);
  EXPECT_LT(std::abs(z / ref - 1), 0.01);
  // the exact kinetic + collisional split: kinetic part is n T
  EXPECT_NEAR(j.number("pressure_kinetic") / (j.number("number_density") * j.number("granular_temperature")), 1.0,
              1e-9);
}

// Elastic hard spheres at nu = 0.3: within 1 % of Carnahan-Starling, and
// within the statistical error of the more accurate Kolafa-Labik-Malijevsky
// value (CS itself is 0.26 % low here, which this run can resolve).
// N = 8000: at N = 1000 and 2000 three seeds each gave Z 0.1 % above KLM
// (3 standard errors), at N = 8000 not (docs/validation.md).
TEST(EquationOfState, HardSpheresAgainstCarnahanStarling)
{
  HomogeneousSceneSettings s = elastic(3, 8000, 0.3, 50);
  s.transient = 2;
  const JsonObject j = run_homogeneous_scene(s, scratch("eos3"));
  const double z = j.number("compressibility_factor"), dz = j.number("compressibility_factor_error");
  const double cs = kt::compressibility_factor(3, 0.3), klm = kt::compressibility_factor_klm(0.3);
  report("Z spheres nu=0.3 vs CS", z, dz, cs);
  report("Z spheres nu=0.3 vs KLM", z, dz, klm);
  ASSERT_TRUE(std::isfinite(dz));
  EXPECT_LT(std::abs(z / cs - 1), 0.01);
  EXPECT_LT(std::abs(z - klm), 3 * dz);
}

// Hard rods: Z = 1/(1 - nu) exactly.
TEST(EquationOfState, HardRodsExact)
{
  const JsonObject j = run_homogeneous_scene(elastic(1, 500, 0.5, 200), scratch("eos1"));
  const double z = j.number("compressibility_factor"), dz = j.number("compressibility_factor_error");
  report("Z rods nu=0.5", z, dz, 2.0);
  EXPECT_LT(std::abs(z - 2.0), 3 * dz);
  EXPECT_LT(std::abs(z / 2.0 - 1), 0.01);
}

// Collision frequency of a dilute elastic gas against Enskog, within 2 %.
TEST(CollisionFrequency, DiluteGasAgainstEnskog)
{
  struct Case
  {
    int dim;
    int n;
    double nu;
    double end;
  };
  for (const Case c : {Case{2, 2000, 0.01, 2000}, Case{3, 2000, 0.01, 600}, Case{1, 500, 0.1, 2000}})
    {
      const JsonObject j =
        run_homogeneous_scene(elastic(c.dim, c.n, c.nu, c.end), scratch("omega" + std::to_string(c.dim)));
      const double w = j.number("collision_frequency"), dw = j.number("collision_frequency_error");
      const double ref = j.number("collision_frequency_enskog");
      char label[64];
      std::snprintf(label, sizeof label, "collision frequency d=%d nu=%g", c.dim, c.nu);
      report(label, w, dw, ref);
      ASSERT_TRUE(std::isfinite(dw));
      EXPECT_LT(std::abs(w / ref - 1), 0.02) << label;
      EXPECT_LT(std::abs(w - ref), 3 * dw) << label;
      EXPECT_LT(dw / ref, 0.005) << "too noisy to test 2 %";
    }
}

// Haff's law in collisions per particle, dilute 2D gas.  System size: N =
// 2000 at nu = 0.05 gives L = 177 sigma = 35 mean free paths; the shear mode
// is unstable above L_c = 2 pi / (n sigma sqrt(pi (1 - r^2) / eta*)), 82 sigma
// at r = 0.7, but it grows from thermal noise by less than a factor 2 over
// the window tau in [1, 5] measured here (the first collision per particle
// is left out while a2 develops from the Maxwellian start).  24 independent
// runs give the slope to about 0.3 %.  At r = 0.9 it is the Sonine slope
// within four errors (measured +0.38 % +- 0.27 %).  At r = 0.7 it is not: the
// gas dissipates less per collision than the molecular-chaos Sonine state,
// by 1.6 % +- 0.26 % over tau 1-5 and more later (3.6 % over tau 5-10, 6.3 %
// over 10-15; in a box below the shear mode's L_c, N = 300: 1.3, 1.7 and
// 3.2 %), so that check asks for the sign of the departure (less dissipation,
// as precollisional velocity correlations give) and its size in this window
// below 3 %: a bound on an effect, not an error bar.
TEST(HaffLaw, DiluteDisksSlopePerCollision)
{
  const int n = 2000, runs = 24;
  const double nu = 0.05;
  const double side = std::sqrt(n * particle_volume(2, 1.0) / nu);
  for (const double r : {0.9, 0.7})
    {
      double sum = 0, sum2 = 0;
      for (int run = 0; run < runs; ++run)
        {
          RandomStream rng(1000 + run);
          EngineSettings settings;
          settings.n = n;
          Engine<2> engine(settings, Vec<2>{{side, side}});
          engine.set_state(random_positions<2>(n, engine.box(), 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
          engine.run(std::numeric_limits<double>::infinity(), 5 * n); // elastic melting
          engine.set_velocities(maxwellian_velocities<2>(n, 1.0, rng));
          engine.set_restitution(r);
          engine.restart_clock();
          engine.run(std::numeric_limits<double>::infinity(), n / 2); // tau = 1
          engine.synchronize();
          const double t1 = engine.temperature(), tau1 = 2.0 * engine.counts().collisions / n;
          engine.run(std::numeric_limits<double>::infinity(), 5 * n / 2); // tau = 5
          engine.synchronize();
          const double t2 = engine.temperature(), tau2 = 2.0 * engine.counts().collisions / n;
          const double slope = std::log(t2 / t1) / (tau2 - tau1);
          sum += slope;
          sum2 += slope * slope;
        }
      const double mean = sum / runs;
      const double error = std::sqrt((sum2 / runs - mean * mean) / (runs - 1));
      const double theory = kt::haff_slope_per_collision(2, r, kt::sonine_a2_cooling(2, r));
      char label[64];
      std::snprintf(label, sizeof label, "Haff slope r=%g", r);
      report(label, mean, error, theory);
      EXPECT_LT(error / std::abs(theory), 0.01) << "the test is too noisy to mean anything";
      if (r == 0.9)
        EXPECT_LT(std::abs(mean - theory), 4 * error) << label;
      else
        {
          EXPECT_GT(mean, theory) << label; // both negative: less cooling per collision
          EXPECT_LT(std::abs(mean / theory - 1), 0.03) << label;
        }
    }
}

// Kramers bath, dilute 2D gas: T_g / T_b against the energy balance (the
// discrete-kick form, Maxwellian cooling rate) within four of the run's own
// errors (measured at r = 0.8: -0.28 % +- 0.31 %; the Maxwellian cooling
// rate leaves out (1 + 3 a2/16) with the white-noise a2 of -0.013, a cooling
// rate 0.25 % lower, well inside the 1.2 %); at r = 1 the bath temperature
// exactly, within three.
TEST(KramersBath, SteadyTemperatureAgainstEnergyBalance)
{
  for (const double r : {0.8, 1.0})
    {
      HomogeneousSceneSettings s;
      s.scene = HomogeneousScene::driven;
      s.dimension = 2;
      s.n = 2000;
      s.packing_fraction = 0.02;
      s.restitution = r;
      s.bath_temperature = 1.0;
      s.damping_time = 10.0;
      s.end_time = 400;
      s.transient = 60;
      s.sample_interval = 1;
      s.quiet = true;
      const JsonObject j = run_homogeneous_scene(s, scratch("bath"));
      const double ratio = j.number("temperature_ratio"), error = j.number("temperature_ratio_error");
      const double theory = j.number("temperature_ratio_theory");
      char label[64];
      std::snprintf(label, sizeof label, "T_g/T_b r=%g", r);
      report(label, ratio, error, theory);
      ASSERT_TRUE(std::isfinite(error));
      EXPECT_LT(std::abs(ratio - theory), 4 * error) << label;
      if (r == 1.0)
        {
          EXPECT_DOUBLE_EQ(theory, 1.0);
          EXPECT_LT(std::abs(ratio - 1.0), 3 * error);
        }
      // energy balance of the steady state: what the bath put in minus what the
      // collisions took out is the change of the kinetic energy over the
      // production, whose standard deviation is sqrt(d N / 2) T: five of them
      const double in = j.number("energy_injected"), out = j.number("energy_dissipated");
      if (r < 1)
        {
          EXPECT_LT(std::abs(in - out), 5.0 * std::sqrt(2.0 * s.n / 2.0) * j.number("granular_temperature"));
        }
    }
}

// The seed's strongly inelastic driven 2D gas, r = 0.1, tau_b = 100, mean
// free time about 0.5 (nu = 0.3), with the TC model at t_c = 1e-3: 1e7
// collisions without inelastic collapse.  A collapse shows up as a collision
// rate orders of magnitude above the Enskog rate at T_b; the bound below is
// 20 times that rate.  (Without the TC model, 2e6 collisions take 0.5 time
// units of this gas at nu = 0.05: docs/design.md.)
//
// The same run's far velocity tail (|c| = 2.5-6, sampled every 0.25 from t = 150) against the
// stationary tail law of the bath (common/bath_tail.h): the exponent the law shows over that range
// at the measured T_g, within the two-sided 99.73 % quantile of Student's t with 7 degrees of
// freedom (4.53) times the standard error from the scatter of eight blocks of the run; and, by the
// same margin, neither the Gaussian nor the exponential law the seed names for this regime.
TEST(InelasticCollapse, SeedDrivenGasRunsTenMillionCollisions)
{
  const int n = 5000;
  const double nu = 0.3;
  const double side = std::sqrt(n * particle_volume(2, 1.0) / nu);
  const double omega_bath = kt::collision_frequency(2, n / (side * side), nu, 1.0);
  RandomStream rng(5);
  EngineSettings settings;
  settings.n = n;
  settings.restitution = 0.1;
  settings.collapse_time = 1e-3;
  const double dt_kick = 0.5 / omega_bath;
  Engine<2, KramersBath<2>> engine(settings, Vec<2>{{side, side}}, KramersBath<2>(1.0, 100.0, dt_kick, 5));
  engine.set_state(lattice_positions<2>(n, engine.box(), 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
  const std::uint64_t chunk = 1000000;
  const double transient = 150, sample_interval = 0.25;
  const int blocks = 8;
  std::vector<std::vector<double>> histograms;
  std::vector<double> sampled(2 * n);
  double next_sample = transient, temperature = 0;
  int samples = 0;
  for (int c = 1; c <= 10; ++c)
    {
      const double t0 = engine.time();
      while (engine.run(next_sample - (engine.time() - engine.clock()), chunk * c) == StopReason::time_reached)
        {
          for (int i = 0; i < n; ++i)
            for (int k = 0; k < 2; ++k)
              sampled[2 * i + k] = engine.velocity(i)[k];
          // a new block every 1000 samples (250 time units): the last ends with the run
          if (samples % 1000 == 0 && int(histograms.size()) < blocks)
            histograms.emplace_back(coupling::component_histogram_bins, 0.0);
          coupling::add_component_histogram(sampled, 2, histograms.back());
          temperature += engine.temperature();
          ++samples;
          next_sample += sample_interval;
        }
      engine.synchronize();
      const double rate = 2.0 * chunk / (n * (engine.time() - t0));
      EXPECT_LT(rate, 20 * omega_bath) << "collapse in chunk " << c;
      if (c % 5 == 0)
        {
          ASSERT_EQ(engine.check_invariants(), "");
        }
    }
  EXPECT_EQ(engine.counts().collisions, 10 * chunk);
  std::printf("[ measured ] seed gas: %.4g time units for 1e7 collisions, mean free time %.3g, T_g/T_b %.3g\n",
              engine.time(), n * engine.time() / (2.0 * 10 * chunk), engine.temperature());

  ASSERT_EQ(int(histograms.size()), blocks);
  const coupling::TailRange far{2.5, 6.0};
  std::vector<double> pooled(coupling::component_histogram_bins, 0.0), per_block;
  for (const auto &h : histograms)
    {
      for (std::size_t b = 0; b < h.size(); ++b)
        pooled[b] += h[b];
      per_block.push_back(coupling::fit_tails(h, far).exponent);
    }
  const Estimate spread = mean_of_independent(per_block);
  const double measured = coupling::fit_tails(pooled, far).exponent;
  kt::BathTail law;
  law.dim = 2;
  law.temperature = temperature / samples;
  law.damping_time = 100.0;
  law.collision_frequency = kt::collision_frequency(2, n / (side * side), nu, law.temperature);
  const double balance = coupling::fit_tails(coupling::bath_tail_counts(law, far.min, far.max), far).exponent;
  std::printf("[ measured ] seed gas's far tail (|c| = 2.5-6, %d samples): exponent %.3f +- %.3f (blocks", samples,
              measured, spread.error);
  for (double b : per_block)
    std::printf(" %.2f", b);
  std::printf("), the bath balance %.3f at T_g %.4f, crossover c %.0f\n", balance, law.temperature,
              kt::bath_tail_crossover(law));
  ASSERT_TRUE(std::isfinite(measured) && std::isfinite(spread.error));
  const double margin = 4.53 * spread.error;
  EXPECT_LT(std::abs(measured - balance), margin);
  EXPECT_GT(2.0 - measured, margin); // not the Gaussian
  EXPECT_GT(measured - 1.0, margin); // not the exponential of the cooling state
}

// A run continued from a checkpoint reaches bitwise the same state as the
// uninterrupted run (the noise is a function of (seed, particle, kick), the
// checkpoint holds the whole event calendar); disks re-sorted on the way, rods
// in their order.
namespace
{
  template <int dim>
  void check_restart(int n, double packing, double step)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    auto make = [&]() {
      EngineSettings settings;
      settings.n = n;
      settings.restitution = 0.8;
      settings.collapse_time = 1e-4;
      return Engine<dim, KramersBath<dim>>(settings, box, KramersBath<dim>(1.0, 5.0, 0.05, 9));
    };
    RandomStream rng(3);
    const auto x = random_positions<dim>(n, box, 1.0, rng);
    const auto v = maxwellian_velocities<dim>(n, 1.0, rng);
    auto advance = [&](auto &engine, int from, int to) {
      for (int k = from; k < to; ++k)
        {
          engine.run(step);
          engine.synchronize();
          if (k % 7 == 6)
            engine.sort_spatially();
        }
    };
    auto a = make();
    a.set_state(x, v);
    auto b = make();
    b.set_state(x, v);
    advance(a, 0, 20);
    advance(b, 0, 10);
    std::stringstream checkpoint;
    b.save(checkpoint);
    auto c = make();
    c.load(checkpoint);
    advance(c, 10, 20);
    ASSERT_GT(a.counts().collisions, 10000u);
    EXPECT_EQ(a.counts().collisions, c.counts().collisions);
    EXPECT_EQ(a.counts().kicks, c.counts().kicks);
    EXPECT_EQ(a.time(), c.time());
    ASSERT_EQ(c.check_invariants(), "");
    for (int i = 0; i < n; ++i)
      {
        ASSERT_EQ(a.id(i), c.id(i));
        for (int k = 0; k < dim; ++k)
          {
            ASSERT_EQ(a.position(i)[k], c.position(i)[k]) << "particle " << i;
            ASSERT_EQ(a.velocity(i)[k], c.velocity(i)[k]) << "particle " << i;
          }
      }
  }
} // namespace

TEST(Restart, CheckpointGivesBitwiseIdenticalContinuation) { check_restart<2>(400, 0.2, 5.0); }
TEST(Restart, RodsCheckpointGivesBitwiseIdenticalContinuation) { check_restart<1>(300, 0.3, 10.0); }

// The Fourier modes the cooling scene records (the input of the linear-mode studies): in an elastic gas
// every momentum component of the lowest modes carries N T on average (equipartition; velocities are
// independent of the positions), for both axes, transverse and longitudinal alike.  Tolerances: four
// standard errors of the mean over 10 blocks, for each of the four and for their pool (500 disks at
// nu = 0.2, 12000 time units; the shear modes decorrelate over about 100).  The energy modes
// e_k = sum |v|^2 exp(-i k.x) carry the temperature's fluctuation: with Maxwellian velocities independent
// of the positions, <|e_k|^2> = N <v^4> + <v^2>^2 (N S(k) - N) and <|n_k|^2> = N S(k), so
// (<|e_k|^2> - 4 T^2 <|n_k|^2>) / (N T^2) = 8 - 4 = 4 in 2D, whatever S(k).
TEST(FourierModes, ElasticGasMomentumModesCarryNT)
{
  HomogeneousSceneSettings s = elastic(2, 500, 0.2, 12000);
  s.sample_interval = 4;
  s.transient = 0;
  s.fourier_modes = true;
  const std::string dir = scratch("modes");
  run_homogeneous_scene(s, dir);
  Hdf5Reader h5(dir + "/output.h5");
  const std::vector<double> modes = h5.read("/timeseries/fourier_modes"), T = h5.read("/timeseries/temperature");
  const std::size_t row = 16;
  ASSERT_EQ(modes.size(), T.size() * row);
  const int blocks = 10;
  const std::size_t per = T.size() / blocks;
  auto mean_and_error = [](const std::vector<double> &means) {
    const Estimate e = mean_of_independent(means);
    return std::make_pair(e.mean, e.error);
  };
  std::vector<double> pooled(blocks, 0.0);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      {
        std::vector<double> means(blocks, 0.0);
        for (int k = 0; k < blocks; ++k)
          for (std::size_t i = k * per; i < (k + 1) * per; ++i)
            {
              const double re = modes[i * row + a * 6 + 2 + 2 * b], im = modes[i * row + a * 6 + 3 + 2 * b];
              means[k] += (re * re + im * im) / (s.n * T[i]) / per;
            }
        for (int k = 0; k < blocks; ++k)
          pooled[k] += means[k] / 4;
        const auto [mean, error] = mean_and_error(means);
        report(a == b ? "longitudinal momentum mode / N T" : "transverse momentum mode / N T", mean, error, 1.0);
        EXPECT_LT(std::abs(mean - 1.0), 4 * error);
      }
  const auto [mean, error] = mean_and_error(pooled);
  report("pooled momentum modes / N T", mean, error, 1.0);
  EXPECT_LT(error, 0.05);
  EXPECT_LT(std::abs(mean - 1.0), 4 * error);
  for (int a = 0; a < 2; ++a)
    {
      std::vector<double> means(blocks, 0.0);
      for (int k = 0; k < blocks; ++k)
        for (std::size_t i = k * per; i < (k + 1) * per; ++i)
          {
            const double *n = &modes[i * row + a * 6], *e = &modes[i * row + 12 + 2 * a];
            means[k] += ((e[0] * e[0] + e[1] * e[1]) - 4 * T[i] * T[i] * (n[0] * n[0] + n[1] * n[1])) /
                        (s.n * T[i] * T[i]) / per;
          }
      const auto [m, err] = mean_and_error(means);
      report("energy mode less 4 T^2 density mode / N T^2", m, err, 4.0);
      EXPECT_LT(std::abs(m - 4.0), 4 * err);
    }
}

// The work watchdog's rule (scenes::watch_work): the events done plus the window's rate times the
// time left, against scenes::event_budget. Below it, with a collision limit that ends the run first,
// or after a window without events, the run goes on (no reason); beyond it, the reason to stop holds
// the projection.
TEST(WorkWatchdog, StopsWhenTheWindowsRateProjectsBeyondTheBudget)
{
  using granscale::scenes::event_budget;
  using granscale::scenes::watch_work;
  constexpr std::uint64_t no_limit = std::numeric_limits<std::uint64_t>::max();
  // 1e3 events per time unit: 1e5 done + 1e3 x (1e9 - 1e3 - 100), just inside the budget
  EXPECT_EQ(watch_work(100, 1e9 - 1e3, 100, 1e5, 1e5, no_limit), "");
  EXPECT_EQ(watch_work(100, 1e10, 100, 1e5, 1e5, std::uint64_t(event_budget)), ""); // the limit ends it first
  EXPECT_EQ(watch_work(100, 1e10, 100, 0, 1e5, no_limit), "");                      // nothing happened
  const std::string why = watch_work(100, 2e9 + 100, 100, 1e5, 1e5, no_limit); // 1e5 + 1e3 x 2e9 = 2e12
  EXPECT_NE(why.find("the work watchdog: at t = 100 the gas did 1e+03 collisions and kicks per time unit, so that "
                     "Run/End time = 2e+09 would take about 2e+12 events"),
            std::string::npos)
    << why;
  EXPECT_FALSE(granscale::stop_requested()); // the rule only says why; the loop asks the run to stop
}

// The DSMC gas whose partners come from the whole box (Dynamics/DSMC cell = 0) is the spatially
// homogeneous kinetic equation: its positions stream without any structure, so the seed's statistics
// must find none in it, through the whole scene (sampling, boxes, C(R), the fits): P(m) Poisson,
// d2 = d (no excluded area), beta = 0 (the weighted fit; the unweighted line gave -0.03 to -0.09 on
// this gas at the seed's parameters), each within four of its block errors; and T_g is the energy
// balance's with the measured a2 (the step error of 25 steps per free time at T_b: 0.4 %, tests/
// particles/test_dsmc.cc), in a strongly inelastic gas far from the bath (r = 0.1, tau_b = 5).
TEST(Dsmc, SeedsStatisticsFindNoStructureInTheHomogeneousKineticEquation)
{
  HomogeneousSceneSettings s;
  s.scene = HomogeneousScene::driven;
  s.dynamics = Dynamics::dsmc;
  s.dimension = 2;
  s.n = 2000;
  s.packing_fraction = 0.3;
  s.restitution = 0.1;
  s.bath_temperature = 1.0;
  s.damping_time = 5.0;
  s.end_time = 150;
  s.transient = 30;
  s.sample_interval = 1;
  s.cluster_cells = 10;
  s.correlation.r_max = 16; // d2 fitted over R = 4-8
  s.quiet = true;
  const JsonObject j = run_homogeneous_scene(s, scratch("dsmc_null"));
  const double beta = j.number("beta"), beta_error = j.number("beta_error");
  const double d2 = j.number("d2"), d2_error = j.number("d2_error");
  const double mean = j.number("cluster_mass_mean"), variance = j.number("cluster_mass_variance");
  const double ratio = j.number("temperature_ratio"), ratio_error = j.number("temperature_ratio_error");
  const double theory = j.number("temperature_ratio_theory_sonine");
  std::printf("[ measured ] DSMC, whole box: beta %.4f +- %.4f, d2 %.4f +- %.4f, P(m) variance / mean %.3f, T_g / "
              "T_b %.5f +- %.5f against %.5f\n",
              beta, beta_error, d2, d2_error, variance / mean, ratio, ratio_error, theory);
  EXPECT_EQ(j.text("dynamics"), "dsmc");
  EXPECT_NEAR(beta, 0.0, 4 * beta_error);
  EXPECT_NEAR(d2, 2.0, 4 * d2_error);
  // P(m) Poisson: var / mean within 4 sqrt(2 / (M K)) of 1 for M = 100 boxes and K independent
  // samples, the production time over the time a particle takes to cross a box (its side 7.2 over
  // the thermal speed sqrt(T_g) = 0.6: K = 10)
  EXPECT_NEAR(variance / mean, 1.0, 4 * std::sqrt(2.0 / (100 * 10)));
  EXPECT_NEAR(ratio, theory, 4 * ratio_error + 0.004 * theory);
}
