// The DSMC gas (particles/dsmc.h) against the kinetic theory it solves: the Enskog collision rate
// and pressure in 1, 2 and 3D, in the whole box and in cells; relaxation to a Maxwellian; Haff's
// cooling per collision with the measured a2; the bath's steady temperature; exact conservation in
// elastic collisions; a checkpoint that continues bit for bit.  Tolerances are four standard errors
// of the measured scatter (blocks of the run), plus the first-order step error where one is named.
#include "common/kinetic_theory.h"
#include "common/statistics.h"
#include "particles/dsmc.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  template <int dim>
  std::vector<Vec<dim>> uniform_positions(int n, const Vec<dim> &box, RandomStream &rng)
  {
    std::vector<Vec<dim>> x(n);
    for (auto &xi : x)
      for (int k = 0; k < dim; ++k)
        xi[k] = rng.uniform() * box[k];
    return x;
  }

  template <int dim, class Forcing = NoForcing>
  Dsmc<dim, Forcing> make_gas(int n, double nu, double r, double cell, double steps_per_free_time,
                              Forcing forcing = Forcing(), double temperature = 1.0, std::uint64_t seed = 7)
  {
    const Vec<dim> box = periodic_cube<dim>(n, nu);
    double volume = 1;
    for (int k = 0; k < dim; ++k)
      volume *= box[k];
    const double omega = kinetic_theory::collision_frequency(dim, n / volume, nu, temperature);
    EngineSettings e = engine_settings(n, 1.0, r, 0.0);
    DsmcSettings d;
    d.time_step = 1.0 / (steps_per_free_time * omega);
    d.cell = cell;
    d.contact_value = kinetic_theory::contact_value(dim, nu);
    d.seed = seed;
    Dsmc<dim, Forcing> gas(e, box, std::move(forcing), d);
    RandomStream rng(seed, 3);
    gas.set_state(uniform_positions<dim>(n, box, rng), maxwellian_velocities<dim>(n, temperature, rng));
    return gas;
  }

  struct Scatter
  {
    std::vector<double> values;
    double mean() const { return mean_of_independent(values).mean; }
    double error() const { return mean_of_independent(values).error; }
  };

  /// The elastic gas's collision rate per particle and compressibility factor over `blocks` windows
  /// of `free_times` mean free times each, against Enskog's.
  template <int dim>
  void expect_enskog(double nu, double cell, int n = 2000, int blocks = 20, double free_times = 5)
  {
    auto gas = make_gas<dim>(n, nu, 1.0, cell, 50);
    const double volume = gas.volume(), density = n / volume;
    const double omega = kinetic_theory::collision_frequency(dim, density, nu, 1.0);
    const double energy = gas.kinetic_energy();
    const Vec<dim> momentum = gas.momentum();
    Scatter rate, z;
    for (int b = 0; b < blocks; ++b)
      {
        gas.reset_window();
        gas.run(free_times / omega);
        gas.synchronize();
        const auto &w = gas.window();
        rate.values.push_back(2.0 * w.collisions / (n * w.duration));
        const double p = (w.kinetic_integral.trace() + w.collisional_virial.trace()) / (dim * volume * w.duration);
        z.values.push_back(p / (density * gas.temperature()));
      }
    const char *where = cell > 0 ? "in cells" : "in the whole box";
    EXPECT_NEAR(rate.mean(), omega, 4 * rate.error()) << dim << "D " << where << ": rate " << rate.mean() << " ± "
                                                      << rate.error() << " against Enskog's " << omega;
    const double z_enskog = kinetic_theory::compressibility_factor(dim, nu);
    EXPECT_NEAR(z.mean(), z_enskog, 4 * z.error())
      << dim << "D " << where << ": p / (n T) " << z.mean() << " ± " << z.error() << " against Enskog's " << z_enskog;
    // elastic collisions conserve energy and momentum exactly, up to round-off
    EXPECT_NEAR(gas.kinetic_energy(), energy, 1e-10 * energy);
    for (int k = 0; k < dim; ++k)
      EXPECT_NEAR(gas.momentum()[k], momentum[k], 1e-9 * std::sqrt(2 * energy));
  }

  /// a2 = d / (d + 2) <w^4> / <w^2>^2 - 1 of the gas's velocities about their mean.
  template <int dim, class G>
  double sonine_a2(const G &gas)
  {
    const Vec<dim> u = (1.0 / gas.size()) * gas.momentum();
    double s2 = 0, s4 = 0;
    for (int i = 0; i < gas.size(); ++i)
      {
        const double w2 = norm_square(gas.velocity(i) - u);
        s2 += w2;
        s4 += w2 * w2;
      }
    s2 /= gas.size();
    s4 /= gas.size();
    return double(dim) / (dim + 2) * s4 / (s2 * s2) - 1.0;
  }
} // namespace

TEST(Dsmc, CollisionRateAndPressureAreEnskogsInOneTwoAndThreeDimensions)
{
  expect_enskog<1>(0.5, 0.0);
  expect_enskog<2>(0.3, 0.0);
  expect_enskog<3>(0.2, 0.0);
}

TEST(Dsmc, CellsOfAUniformGasCollideAtTheSameRate)
{
  // <N_c (N_c - 1)> = <N_c>^2 for Poisson counts: cells of a few particles keep the rate
  expect_enskog<2>(0.3, 2.0);
  expect_enskog<3>(0.2, 3.0);
}

TEST(Dsmc, ElasticGasRelaxesToAMaxwellian)
{
  // every speed equal at first (a2 = -1/2 in 2D); after 10 collisions per particle a2 scatters
  // about 0 (the -1/N of a fixed energy is far below the error), sampled every 5 collisions per
  // particle (at 2 the samples are correlated: 0.0038 ± 0.0012 over 400 of them, where every 10 gave
  // 0.0002 ± 0.0013)
  const int n = 2000;
  auto gas = make_gas<2>(n, 0.3, 1.0, 0.0, 50);
  RandomStream rng(11);
  std::vector<Vec<2>> v(n);
  for (auto &vi : v)
    {
      const double phi = 2 * M_PI * rng.uniform();
      vi = Vec<2>{{std::sqrt(2.0) * std::cos(phi), std::sqrt(2.0) * std::sin(phi)}};
    }
  gas.set_velocities(v);
  ASSERT_NEAR(sonine_a2<2>(gas), -0.5, 0.01);
  const double omega = kinetic_theory::collision_frequency(2, n / gas.volume(), 0.3, gas.temperature());
  gas.run(10 / omega);
  Scatter a2;
  for (int k = 0; k < 40; ++k)
    {
      gas.run(gas.clock() + 5 / omega);
      a2.values.push_back(sonine_a2<2>(gas));
    }
  EXPECT_NEAR(a2.mean(), 0.0, 4 * a2.error()) << a2.mean() << " ± " << a2.error();
}

TEST(Dsmc, CoolingFollowsHaffsLawPerCollisionWithTheMeasuredA2)
{
  // d ln T / d tau = -(1 - r^2)(1 + 3 a2 / 16) / d per collision per particle tau = 2 C / N, exact
  // for the kinetic equation with the cooling state's a2 (measured, and near van Noije-Ernst's)
  const int n = 4000;
  const double r = 0.8;
  auto gas = make_gas<2>(n, 0.1, r, 0.0, 50);
  double omega = kinetic_theory::collision_frequency(2, n / gas.volume(), 0.1, 1.0);
  gas.run(5 / omega); // the cooling state's a2 settles within a few collisions
  Scatter slope, a2;
  for (int k = 0; k < 20; ++k)
    {
      gas.synchronize();
      const double t0 = gas.temperature();
      const std::uint64_t c0 = gas.counts().collisions;
      omega = kinetic_theory::collision_frequency(2, n / gas.volume(), 0.1, t0);
      gas.run(1 / omega);
      slope.values.push_back(std::log(gas.temperature() / t0) / (2.0 * (gas.counts().collisions - c0) / n));
      a2.values.push_back(sonine_a2<2>(gas));
    }
  const double expected = kinetic_theory::haff_slope_per_collision(2, r, a2.mean());
  EXPECT_NEAR(slope.mean(), expected, 4 * slope.error()) << slope.mean() << " ± " << slope.error();
  // the first Sonine approximation of a2 (-0.0219 at r = 0.8 in 2D; measured -0.028 ± 0.003) within
  // its own model error, a tenth of it, and the measured error
  const double a2_sonine = kinetic_theory::sonine_a2_cooling(2, r);
  EXPECT_NEAR(a2.mean(), a2_sonine, 4 * a2.error() + 0.1 * std::abs(a2_sonine)) << a2.mean() << " ± " << a2.error();
}

TEST(Dsmc, BathHoldsTheEnergyBalancesTemperature)
{
  // g (T_b - T) = zeta(T) T with the kick interval dt (the bath's exact step) and the measured a2;
  // the split of bath and collisions within a step is first order in dt: halving the step moves T
  // by the first-order error, which the test bounds by four errors of the difference
  const int n = 1000;
  const double nu = 0.3, r = 0.8, tau_b = 10;
  Scatter t[2], a2[2];
  double steps[2];
  for (int s = 0; s < 2; ++s)
    {
      const double per_free_time = s == 0 ? 25 : 50;
      auto gas = make_gas<2, KramersBath<2>>(n, nu, r, 0.0, per_free_time, KramersBath<2>(1.0, tau_b, 1.0, 5));
      steps[s] = gas.time_step();
      gas.run(3 * tau_b);
      for (int k = 0; k < 20; ++k)
        {
          gas.synchronize();
          gas.reset_window();
          gas.run(tau_b / 2);
          t[s].values.push_back(gas.window().kinetic_integral.trace() / (2.0 * n * gas.window().duration));
          a2[s].values.push_back(sonine_a2<2>(gas));
        }
    }
  const double density = n / (periodic_cube<2>(n, nu)[0] * periodic_cube<2>(n, nu)[0]);
  for (int s = 0; s < 2; ++s)
    {
      const double expected =
        kinetic_theory::kramers_steady_temperature(2, density, nu, r, 1.0, tau_b, steps[s], a2[s].mean());
      // the step's first-order error, bounded by the change from halving it
      const double step_error = std::abs(t[0].mean() - t[1].mean()) * (s == 0 ? 2.0 : 1.0);
      EXPECT_NEAR(t[s].mean(), expected, 4 * std::hypot(t[0].error(), t[1].error()) + step_error)
        << "dt = " << steps[s] << ": T_g " << t[s].mean() << " ± " << t[s].error() << " against " << expected;
    }
  EXPECT_LT(std::abs(t[0].mean() - t[1].mean()), 0.01 * t[1].mean())
    << "the step error of T_g at 25 steps per free time exceeds 1 %: " << t[0].mean() << " against " << t[1].mean();
}

TEST(Dsmc, CheckpointContinuesBitForBit)
{
  auto a = make_gas<2, KramersBath<2>>(500, 0.2, 0.5, 2.0, 20, KramersBath<2>(1.0, 5.0, 1.0, 3));
  a.run(3.0);
  std::stringstream checkpoint;
  a.save(checkpoint);
  auto b = make_gas<2, KramersBath<2>>(500, 0.2, 0.5, 2.0, 20, KramersBath<2>(1.0, 5.0, 1.0, 3), 1.0, 99);
  b.load(checkpoint);
  a.run(a.clock() + 2.0);
  b.run(b.clock() + 2.0);
  EXPECT_EQ(a.counts().collisions, b.counts().collisions);
  for (int i = 0; i < a.size(); ++i)
    for (int k = 0; k < 2; ++k)
      {
        ASSERT_EQ(a.position(i)[k], b.position(i)[k]);
        ASSERT_EQ(a.velocity(i)[k], b.velocity(i)[k]);
      }
  // a truncated or foreign checkpoint is refused with a message
  std::stringstream cut(checkpoint.str().substr(0, 100));
  EXPECT_THROW(b.load(cut), std::runtime_error);
  auto c = make_gas<2>(500, 0.2, 0.5, 0.0, 20);
  std::stringstream again;
  a.save(again);
  EXPECT_THROW(c.load(again), std::runtime_error); // other cells
}

namespace
{
  /// Records what a DSMC gas of two reports: the flights' time, the collisions' virial and each
  /// bond's centre against the minimum-image midpoint of the two particles.
  template <int dim>
  struct Recorder : EventObserver<dim>
  {
    const Dsmc<dim> *gas = nullptr;
    double flight_time = 0.0, worst_centre = 0.0;
    int flights = 0, collisions = 0, far_pairs = 0;
    Tensor2<dim> virial = Tensor2<dim>::zero();
    void flight(const Vec<dim> &, const Vec<dim> &, const Vec<dim> &a, double dt) override
    {
      EXPECT_EQ(norm_square(a), 0.0);
      flight_time += dt;
      ++flights;
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double) override
    {
      ++collisions;
      virial.add_outer(1.0, r_ij, dp_i);
      EXPECT_NEAR(norm_square(r_ij), 1.0, 1e-12);
      // the gas of two: the bond's centre is their minimum-image midpoint
      const Vec<dim> centre = x_i - 0.5 * r_ij;
      const Vec<dim> a = gas->position(0), b = gas->position(1);
      Vec<dim> mid;
      bool across = false;
      for (int k = 0; k < dim; ++k)
        {
          double d = b[k] - a[k];
          const double L = 10.0;
          if (std::abs(d) > 0.5 * L)
            across = true;
          d -= L * std::round(d / L);
          mid[k] = a[k] + 0.5 * d;
          double off = centre[k] - mid[k];
          off -= L * std::round(off / L);
          worst_centre = std::max(worst_centre, std::abs(off));
        }
      far_pairs += across;
    }
    void wall_hit(const Vec<dim> &, int, const Vec<dim> &) override { ADD_FAILURE() << "a wall hit in a periodic box"; }
  };
} // namespace

// The observer sees every particle's flight of every step, every collision with the virial the gas
// books, and each bond centred at the colliding pair's minimum-image midpoint: two disks in a box of
// 10 drawn from the whole box (cell 0), one of them started across the periodic boundary, so that
// a bond placed by the plain difference would sit half a box away.  Observing changes nothing.
TEST(Dsmc, ObserverSeesEveryFlightAndCollisionWithItsBondAtThePairsMidpoint)
{
  const Vec<2> box{{10.0, 10.0}};
  DsmcSettings d;
  d.time_step = 0.01;
  d.seed = 3;
  Dsmc<2> gas(engine_settings(2, 1.0, 1.0, 0.0), box, NoForcing(), d), twin(gas);
  const std::vector<Vec<2>> x = {Vec<2>{{0.3, 5.0}}, Vec<2>{{9.6, 5.2}}};
  const std::vector<Vec<2>> v = {Vec<2>{{0.02, 3.0}}, Vec<2>{{-0.02, -3.0}}};
  gas.set_state(x, v);
  twin.set_state(x, v);
  Recorder<2> recorder;
  recorder.gas = &gas;
  gas.set_observer(&recorder);
  gas.run(400.0);
  twin.run(400.0);
  std::printf("[ measured ] two DSMC disks: %d collisions, %d of them with the pair across the boundary, the "
              "bond's centre at most %.2g from the midpoint\n",
              recorder.collisions, recorder.far_pairs, recorder.worst_centre);
  // 40000 steps of 0.01, and a sliver step where the summed clock falls short of 400 by round-off
  EXPECT_GE(recorder.flights, 2 * 40000);
  EXPECT_LE(recorder.flights, 2 * 40001);
  EXPECT_NEAR(recorder.flight_time, 2 * 400.0, 1e-9);
  ASSERT_GT(recorder.far_pairs, 10);
  EXPECT_LT(recorder.worst_centre, 1e-12);
  EXPECT_EQ(std::uint64_t(recorder.collisions), gas.window().collisions);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      EXPECT_NEAR(recorder.virial.c[a][b], gas.window().collisional_virial.c[a][b], 1e-9);
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k)
      {
        EXPECT_EQ(gas.position(i)[k], twin.position(i)[k]);
        EXPECT_EQ(gas.velocity(i)[k], twin.velocity(i)[k]);
      }
}

// Molecular chaos by the method itself (an elastic gas): with partners from the whole box the next
// collision of i or j is with each other for one of the 2 N - 3 pairs that hold them, so 1 / (2 N -
// 3) of the collisions are repeats (Poisson error); in cells of a third of a diameter at packing 0.3
// (0.03 particles per cell, a mean free path of 0.52) a pair that shares a cell collides again and
// again before either meets another: most collisions are repeats (0.86 measured here; 0.63 in the
// seed's inelastic gas, `seed_driven_dsmc_sigma_b`).
TEST(Dsmc, RepeatedCollisionsAreRareWithPartnersFromTheWholeBoxAndTheRuleInSmallCells)
{
  const int n = 2000;
  auto whole = make_gas<2>(n, 0.3, 1.0, 0.0, 25);
  auto cells = make_gas<2>(n, 0.3, 1.0, 0.3, 25);
  whole.run(20.0);
  cells.run(20.0);
  const double f_whole = whole.repeated_collision_fraction(), f_cells = cells.repeated_collision_fraction();
  std::printf("[ measured ] repeated collisions: whole box %.2e of %llu (1 / (2 N) = %.2e), cells of 0.3: %.3f\n",
              f_whole, (unsigned long long)whole.counts().collisions, 0.5 / n, f_cells);
  ASSERT_GT(whole.counts().collisions, 10u * n);
  const double expected = double(whole.counts().collisions) / (2 * n - 3);
  EXPECT_NEAR(double(whole.repeated_collisions()), expected, 4 * std::sqrt(expected));
  EXPECT_GT(f_cells, 0.5);
}
