// Mode growth rates from particle data (coupling/mode_rates.h): the pooled least-squares rate recovers
// the rate of synthetic noise-driven linear modes, decaying and growing, on an uneven time grid; the
// scaled shear modes are read from the scenes' Fourier-mode rows.
#include "coupling/mode_rates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granscale::coupling;

namespace
{
  /// Exact Ornstein-Uhlenbeck (lambda < 0) or noise-driven growth (lambda > 0) steps of dw = lambda w dtau
  /// + complex white noise of unit strength, on the grid `tau`.
  std::vector<std::complex<double>> linear_mode(const std::vector<double> &tau, double lambda, std::mt19937_64 &rng)
  {
    std::normal_distribution<double> g;
    std::vector<std::complex<double>> w(tau.size());
    w[0] = {g(rng), g(rng)};
    for (std::size_t i = 1; i < tau.size(); ++i)
      {
        const double dt = tau[i] - tau[i - 1], e = std::exp(lambda * dt);
        const double sd = std::sqrt(0.5 * (e * e - 1.0) / (2.0 * lambda));
        w[i] = e * w[i - 1] + std::complex<double>(sd * g(rng), sd * g(rng));
      }
    return w;
  }
} // namespace

// Ten batches of 20 series each (tau up to 200, steps 0.3-0.7 at random): the batch estimates scatter
// about the true rate within four standard errors of their mean, and that error is small (below 15 % of
// the rate), for a decaying and a growing mode.
TEST(ModeRates, PooledRateRecoversDecayingAndGrowingModes)
{
  for (double lambda : {-0.05, 0.02})
    {
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> step(0.3, 0.7);
      std::vector<double> estimates;
      for (int batch = 0; batch < 10; ++batch)
        {
          std::vector<double> tau{0.0};
          while (tau.back() < 200)
            tau.push_back(tau.back() + step(rng));
          std::vector<std::vector<std::complex<double>>> series;
          for (int k = 0; k < 20; ++k)
            series.push_back(linear_mode(tau, lambda, rng));
          estimates.push_back(pooled_rate(tau, series, 5.0));
        }
      double mean = 0, var = 0;
      for (double e : estimates)
        mean += e / estimates.size();
      for (double e : estimates)
        var += (e - mean) * (e - mean) / (estimates.size() - 1);
      const double error = std::sqrt(var / estimates.size());
      std::printf("[ measured ] rate %.5f +- %.5f, true %.5f\n", mean, error, lambda);
      EXPECT_LT(std::abs(mean - lambda), 4 * error);
      EXPECT_LT(error, 0.15 * std::abs(lambda));
    }
  // too short for a pair at this lag
  EXPECT_TRUE(std::isnan(pooled_rate({0.0, 1.0}, {{{1.0, 0.0}, {0.5, 0.0}}}, 5.0)));
}

// The layout of the scenes' rows: axis a, then Re/Im of the density and of each momentum component; the
// shear series of axis a are the components b != a, over N sqrt(T); tau is the trapezoid of sqrt(T).
TEST(ModeRates, ShearModesReadTheTransverseComponents)
{
  const int dim = 2, N = 100;
  const std::vector<double> time = {0.0, 1.0, 2.0}, T = {4.0, 1.0, 1.0};
  std::vector<double> modes(3 * 12, 0.0);
  for (int i = 0; i < 3; ++i)
    {
      modes[i * 12 + 0 * 6 + 4] = 10.0 * (i + 1); // axis x, v_y, Re
      modes[i * 12 + 0 * 6 + 2] = 99.0;           // axis x, v_x (longitudinal): not a shear mode
      modes[i * 12 + 1 * 6 + 3] = -5.0;           // axis y, v_x, Im
    }
  const ShearModes s = shear_modes(time, T, modes, dim, N);
  ASSERT_EQ(s.series.size(), 2u);
  EXPECT_DOUBLE_EQ(s.tau[1], 1.5);
  EXPECT_DOUBLE_EQ(s.tau[2], 2.5);
  EXPECT_DOUBLE_EQ(s.series[0][0].real(), 10.0 / (N * 2.0));
  EXPECT_DOUBLE_EQ(s.series[0][2].real(), 30.0 / N);
  EXPECT_DOUBLE_EQ(s.series[1][1].imag(), -5.0 / N);
  EXPECT_DOUBLE_EQ(s.series[1][1].real(), 0.0);
  EXPECT_THROW(shear_modes(time, T, std::vector<double>(5), dim, N), std::invalid_argument);
}
