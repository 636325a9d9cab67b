// The driven gas's stationary tail law (common/bath_tail.h): its collision rate against quadrature,
// its exact collisionless limit, the equation it solves, and the exponents it can show.  Its
// comparison with the particle engine's own tails: tests/scenes/test_homogeneous.cc
// (InelasticCollapse.SeedDrivenGasRunsTenMillionCollisions).
#include "common/bath_tail.h"
#include "coupling/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

using namespace granscale;
namespace kt = granscale::kinetic_theory;

namespace
{
  /// <|v e_x - w|> over a Maxwellian w at T by the midpoint rule over +-8 sqrt(T) per axis (its
  /// error, from the kink of |v - w|, falls as the square of the step: at most 3e-8, 3e-9 and 8e-7 of
  /// the value in 1, 2, 3 dimensions with these steps at the speeds below).
  double relative_speed_by_quadrature(int dim, double v, double T)
  {
    const int m = dim == 1 ? 20000 : dim == 2 ? 2400 : 120;
    const double h = 16 * std::sqrt(T) / m, start = -8 * std::sqrt(T);
    double sum = 0, weight = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < (dim > 1 ? m : 1); ++j)
        for (int k = 0; k < (dim > 2 ? m : 1); ++k)
          {
            const double wx = start + (i + 0.5) * h;
            const double wy = dim > 1 ? start + (j + 0.5) * h : 0;
            const double wz = dim > 2 ? start + (k + 0.5) * h : 0;
            const double p = std::exp(-(wx * wx + wy * wy + wz * wz) / (2 * T));
            sum += p * std::sqrt((v - wx) * (v - wx) + wy * wy + wz * wz);
            weight += p;
          }
    return sum / weight;
  }

  kt::BathTail law_of(int dim, double T, double damping_time, double frequency)
  {
    kt::BathTail law;
    law.dim = dim;
    law.temperature = T;
    law.damping_time = damping_time;
    law.collision_frequency = frequency;
    return law;
  }
} // namespace

TEST(BathTail, CollisionRateAgainstQuadrature)
{
  for (int dim = 1; dim <= 3; ++dim)
    for (double v : {0.0, 0.3, 1.0, 2.5, 6.0})
      {
        const double T = 0.7, exact = kt::mean_relative_speed(dim, v * std::sqrt(T), T);
        const double quadrature = relative_speed_by_quadrature(dim, v * std::sqrt(T), T);
        EXPECT_NEAR(exact / quadrature, 1.0, dim == 1 ? 2e-7 : dim == 2 ? 1e-7 : 5e-6) << "d = " << dim << ", v = " << v;
      }
  // the thermal mean in 2D, <|v - w|> averaged over a Maxwellian v: the Enskog frequency's factor
  const double T = 1.3;
  double sum = 0, weight = 0;
  for (int i = 0; i < 4000; ++i)
    {
      const double v = (i + 0.5) * 1e-2 / 4 * std::sqrt(T), p = v * std::exp(-v * v / (2 * T));
      sum += p * kt::mean_relative_speed(2, v, T);
      weight += p;
    }
  EXPECT_NEAR(sum / weight / kt::thermal_relative_speed(2, T), 1.0, 1e-6);
  // large speeds: the expansion v + T / (2 v) joins the Bessel form at x = v^2 / (4 T) = 300
  const double below = kt::mean_relative_speed(2, std::sqrt(4 * 299.9), 1.0);
  const double above = kt::mean_relative_speed(2, std::sqrt(4 * 300.1), 1.0);
  EXPECT_NEAR(above / below, std::sqrt(300.1 / 299.9), 1e-6);
}

// (The law's own numerical errors: at most 4e-7 in ln P here, and 4e-7 of the loss in the residual
// below; the bounds are five times those.)
TEST(BathTail, WithoutCollisionsItIsTheBathGaussian)
{
  for (int dim = 1; dim <= 3; ++dim)
    {
      kt::BathTail law = law_of(dim, 0.4, 7, 0);
      law.bath_temperature = 1.3;
      std::vector<double> v;
      for (double c = 0.5; c <= 8; c += 0.25)
        v.push_back(c * std::sqrt(2 * law.temperature));
      const auto log_p = kt::bath_tail_log_density(law, v);
      for (std::size_t i = 1; i < v.size(); ++i)
        EXPECT_NEAR(log_p[i] - log_p[0], -(v[i] * v[i] - v[0] * v[0]) / (2 * law.bath_temperature), 2e-6)
          << "d = " << dim << ", v = " << v[i];
    }
}

// In 1D the law is the radial solution itself: its logarithm's derivatives by finite differences
// satisfy T_b (psi^2 - psi') - v psi + 1 = tau_b nu(v), psi = -(ln P)'.
TEST(BathTail, SolvesTheBalanceOfTheBathWithTheCollisionLoss)
{
  const kt::BathTail law = law_of(1, 0.08, 100, 0.7);
  const double h = 1e-3;
  for (double c : {1.0, 2.0, 3.0, 5.0})
    {
      const double v = c * std::sqrt(2 * law.temperature);
      const auto p = kt::bath_tail_log_density(law, {v - h, v, v + h});
      const double psi = -(p[2] - p[0]) / (2 * h), dpsi = -(p[2] - 2 * p[1] + p[0]) / (h * h);
      const double loss = law.damping_time * law.collision_frequency * kt::mean_relative_speed(1, v, law.temperature) /
                          kt::thermal_relative_speed(1, law.temperature);
      const double residual = law.bath_temperature * (psi * psi - dpsi) - v * psi + 1 - loss;
      EXPECT_LT(std::abs(residual), 2e-6 * loss) << "c = " << c;
    }
}

// The exponent the law shows over the far range: 2 without collisions or beyond the crossover,
// falling toward 3/2 as the crossover moves out, never toward the exponential law of the cooling
// state.
TEST(BathTail, ItsExponentLiesBetweenThreeHalvesAndTwo)
{
  const coupling::TailRange far{2.5, 6.0};
  double previous = 2.1;
  for (double tau : {0.01, 0.5, 5.0, 100.0, 1e4})
    for (int dim = 1; dim <= 3; ++dim)
      {
        const kt::BathTail law = law_of(dim, 0.5, tau, 1.0);
        const double alpha = coupling::fit_tails(coupling::bath_tail_counts(law, far.min, far.max), far).exponent;
        std::printf("[ measured ] bath tail d = %d, tau_b = %g: crossover c %.3g, exponent over |c| = 2.5-6 %.3f\n",
                    dim, tau, kt::bath_tail_crossover(law), alpha);
        EXPECT_GT(alpha, 1.43) << dim << " " << tau;
        EXPECT_LT(alpha, 2.0) << dim << " " << tau;
        if (dim == 2)
          {
            EXPECT_LT(alpha, previous) << tau; // toward 3/2 as tau_b grows
            previous = alpha;
          }
        if (tau == 0.01)
          {
            EXPECT_GT(alpha, 1.98);
          }
      }
  // far beyond the core, the 3/2 law itself
  const kt::BathTail law = law_of(2, 0.05, 1e4, 1.0);
  EXPECT_NEAR(coupling::fit_tails(coupling::bath_tail_counts(law, 5.0, 8.0), 5.0, 8.0).exponent, 1.5, 0.02);
}

TEST(BathTail, RefusesWhatIsNoTail)
{
  kt::BathTail law;
  EXPECT_THROW(kt::bath_tail_log_density(law, {0.1}), std::invalid_argument);
  EXPECT_THROW(coupling::bath_tail_counts(law, 0.4, 4.0), std::invalid_argument);
  law.damping_time = 0;
  EXPECT_THROW(kt::bath_tail_crossover(law), std::invalid_argument);
  law.damping_time = 1;
  law.dim = 4;
  EXPECT_THROW(kt::bath_tail_log_density(law, {2.0}), std::invalid_argument);
}
