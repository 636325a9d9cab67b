// The lateral-mode statistics of walled particle runs (coupling/lateral_modes.h): the particles' own
// noise is taken out exactly (uncorrelated velocities leave no excess power), and a planted roll that
// wanders sideways from sample to sample is found with its mode and amplitude.
#include "coupling/lateral_modes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using granscale::coupling::LateralModeProfile;
using granscale::coupling::LateralModeSums;

namespace
{
  constexpr double W = 40, H = 20;

  /// `samples` samples of N particles uniform in W x H, v_y = a cos(2 pi m x / W + phase) + a
  /// Gaussian of variance T (the phase new in every sample, or fixed if `steady`), v_x Gaussian.
  LateralModeSums planted(int samples, int N, double a, int m, double T, unsigned seed, bool steady = false)
  {
    LateralModeSums s(2, 4, W, H, 5.0);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform;
    std::normal_distribution<double> gauss(0.0, std::sqrt(T));
    std::vector<double> x(2 * N), v(2 * N);
    for (int k = 0; k < samples; ++k)
      {
        const double phase = steady ? 0.7 : 2 * M_PI * uniform(rng);
        for (int i = 0; i < N; ++i)
          {
            x[2 * i] = W * uniform(rng);
            x[2 * i + 1] = H * uniform(rng);
            v[2 * i] = gauss(rng);
            v[2 * i + 1] = a * std::cos(2 * M_PI * m * x[2 * i] / W + phase) + gauss(rng);
          }
        s.add(x, v);
      }
    return s;
  }
} // namespace

// Without a roll the excess power of every slab and mode averages to zero: each sample's excess, over
// N T, has unit standard deviation (|sum v e^(-ikx)|^2 is exponential with mean N T), so the mean over
// S samples and 16 cells has standard error 1 / sqrt(16 S); its rms over the cells is 1 / sqrt(S).
// Without the noise subtraction the mean would be 1.
TEST(LateralModes, UncorrelatedVelocitiesLeaveNoExcessPower)
{
  const int S = 2000, N = 400;
  const LateralModeSums s = planted(S, N, 0.0, 1, 1.5, 7);
  const LateralModeProfile p = granscale::coupling::lateral_mode_profile(s);
  double mean = 0, square = 0;
  for (int j = 0; j < s.slabs; ++j)
    for (int m = 0; m < s.modes; ++m)
      {
        const double z = p.excess[j * s.modes + m] / (p.particles[j] * p.temperature[j]) * std::sqrt(double(S));
        mean += z;
        square += z * z;
      }
  const int cells = s.slabs * s.modes;
  mean /= cells;
  const double rms = std::sqrt(square / cells);
  std::printf("pooled z %.3f (standard error %.3f), rms z %.3f over %d cells\n", mean * std::sqrt(double(cells)),
              1.0, rms, cells);
  EXPECT_LT(std::abs(mean * std::sqrt(double(cells))), 4.0);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.5);
  for (int j = 0; j < s.slabs; ++j)
    EXPECT_NEAR(p.temperature[j], 1.5, 0.05);
}

// A roll of mode 2 and amplitude a that jumps sideways in every sample: its amplitude a / sqrt(2) /
// sqrt(T + a^2/2) in every slab (the slab's T includes the roll's own v_y^2) within the statistics'
// error (per slab, the excess power's standard error over S samples is about N (T + a^2/2) / sqrt(S)
// against the signal N^2 a^2 / 4), and the other modes near zero.
TEST(LateralModes, AWanderingRollIsFoundWithItsModeAndAmplitude)
{
  const int S = 500, N = 400;
  const double a = 0.3, T = 1.0;
  const LateralModeSums s = planted(S, N, a, 2, T, 11);
  const LateralModeProfile p = granscale::coupling::lateral_mode_profile(s);
  const double expected = a / std::sqrt(2.0) / std::sqrt(T + 0.5 * a * a);
  EXPECT_EQ(p.roll_mode, 2);
  for (int j = 0; j < s.slabs; ++j)
    {
      const double n_slab = p.particles[j], signal = n_slab * n_slab * a * a / 4;
      const double error_power = n_slab * (T + 0.5 * a * a) / std::sqrt(double(S)) * 2.0;
      // A = expected sqrt(E / signal): its error is expected * error_power / (2 signal)
      const double error = expected * error_power / (2 * signal);
      std::printf("slab %d: amplitude %.4f (expected %.4f +- %.4f), mode 1 %.4f, mode 3 %.4f\n", j,
                  p.amplitude[j * s.modes + 1], expected, error, p.amplitude[j * s.modes],
                  p.amplitude[j * s.modes + 2]);
      EXPECT_NEAR(p.amplitude[j * s.modes + 1], expected, 4 * error);
      EXPECT_LT(p.amplitude[j * s.modes], 0.3 * expected);
      EXPECT_LT(p.amplitude[j * s.modes + 2], 0.3 * expected);
    }
}

// The time correlation of the whole bed's modes: a steady roll keeps it at signal / (signal + noise)
// from the first lag on (here N^2 a^2 / 4 = 3600 against N T = 400: 0.9), a roll that jumps sideways
// every sample loses it at once (|C| within 4 / sqrt(S) of 0), and the noise alone has none; the
// correlation time of the steady roll is beyond the lags, that of the jumping one below one sample.
TEST(LateralModes, TimeCorrelationTellsSteadyRollsFromFluctuations)
{
  const int S = 800, N = 400;
  const LateralModeSums steady = planted(S, N, 0.3, 2, 1.0, 5, true), jumping = planted(S, N, 0.3, 2, 1.0, 6);
  const std::vector<double> cs = granscale::coupling::lateral_mode_correlation(steady, 50),
                            cj = granscale::coupling::lateral_mode_correlation(jumping, 50);
  ASSERT_EQ(cs.size(), std::size_t(51 * 4));
  for (int l : {1, 10, 50})
    {
      std::printf("lag %d: steady roll %.3f, jumping roll %.3f, mode 1 (noise) %.3f\n", l, cs[l * 4 + 1], cj[l * 4 + 1],
                  cs[l * 4]);
      EXPECT_NEAR(cs[l * 4 + 1], 0.9, 0.05);
      EXPECT_LT(std::abs(cj[l * 4 + 1]), 4.0 / std::sqrt(double(S)));
      EXPECT_LT(std::abs(cs[l * 4]), 4.0 / std::sqrt(double(S)));
    }
  EXPECT_TRUE(std::isnan(granscale::coupling::correlation_time(cs, 4, 1)));
  EXPECT_LT(granscale::coupling::correlation_time(cj, 4, 1), 1.0);
}
