// Mode growth rates from particle data (coupling/mode_rates.h): the pooled least-squares rate recovers
// the rate of synthetic noise-driven linear modes, decaying and growing, on an uneven time grid; the
// scaled shear modes are read from the scenes' Fourier-mode rows; the longitudinal variables are read
// from them in the linear problem's convention, and the projection on a left eigenvector isolates one
// mode of a noise-driven three-variable linear system, whose density alone mixes three rates.
#include "coupling/mode_rates.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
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
  const int row = fourier_row_size(dim);
  ASSERT_EQ(row, 16);
  std::vector<double> modes(3 * row, 0.0);
  for (int i = 0; i < 3; ++i)
    {
      modes[i * row + 0 * 6 + 4] = 10.0 * (i + 1); // axis x, v_y, Re
      modes[i * row + 0 * 6 + 2] = 99.0;           // axis x, v_x (longitudinal): not a shear mode
      modes[i * row + 1 * 6 + 3] = -5.0;           // axis y, v_x, Im
      modes[i * row + 12] = 77.0;                  // axis x, energy: not a shear mode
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

// The layout of the longitudinal variables: rho = n_k / N, v = -i j_a / (N sqrt(T)), theta = e_k / (N d T)
// - rho, per axis a with its own momentum component and energy sum.
TEST(ModeRates, LongitudinalModesReadDensityMomentumAndEnergy)
{
  const int dim = 2, N = 50, row = fourier_row_size(dim);
  const std::vector<double> time = {0.0, 1.0}, T = {4.0, 4.0};
  std::vector<double> modes(2 * row, 0.0);
  for (int i = 0; i < 2; ++i)
    {
      double *y = &modes[i * row + 1 * 6];
      y[0] = 5.0;  // axis y, density, Re
      y[1] = -2.0; // Im
      y[4] = 8.0;  // axis y, v_y (longitudinal), Re
      y[2] = 99.0; // axis y, v_x: transverse
      modes[i * row + 12 + 2] = 1000.0; // axis y, energy, Re
      modes[i * row + 12 + 3] = 400.0;  // Im
    }
  const LongitudinalModes m = longitudinal_modes(time, T, modes, dim, N);
  ASSERT_EQ(m.axes.size(), 2u);
  const auto &y = m.axes[1];
  EXPECT_DOUBLE_EQ(y[0][1].real(), 5.0 / N);
  EXPECT_DOUBLE_EQ(y[0][1].imag(), -2.0 / N);
  EXPECT_DOUBLE_EQ(y[1][1].real(), 0.0);
  EXPECT_DOUBLE_EQ(y[1][1].imag(), -8.0 / (N * 2.0));
  EXPECT_DOUBLE_EQ(y[2][1].real(), 1000.0 / (N * 2 * 4.0) - 5.0 / N);
  EXPECT_DOUBLE_EQ(y[2][1].imag(), 400.0 / (N * 2 * 4.0) + 2.0 / N);
  const auto p = projected_modes(m, {1.0, 2.0, 0.5});
  EXPECT_DOUBLE_EQ(p[1][0].imag(), y[0][0].imag() + 2.0 * y[1][0].imag() + 0.5 * y[2][0].imag());
  EXPECT_THROW(longitudinal_modes(time, T, std::vector<double>(12 * 2), dim, N), std::invalid_argument);
}

// A noise-driven linear system of three variables with a real mode (rate 0.02 or -0.02) and a decaying
// oscillating pair (-0.05 +- 0.1 i), written into the scenes' rows as a cooling gas's rho, v, theta would
// be: the projection on the real mode's left eigenvector gives its rate within four standard errors over
// ten batches of 20 series (and the error below 15 % of it).  Where the real mode decays as well, the density alone,
// which carries all three modes, misses its rate by many errors (a growing mode takes the density over).
class LongitudinalProjection : public ::testing::TestWithParam<double>
{};

TEST_P(LongitudinalProjection, IsolatesOneMode)
{
  const double s1 = GetParam(), re = -0.05, im = 0.1;
  // M = R B R^-1 with B = [[s1, 0, 0], [0, re, im], [0, -im, re]]
  const double R[3][3] = {{1.0, 0.3, -0.2}, {0.5, 1.0, 0.4}, {-0.3, 0.2, 1.0}};
  double Ri[3][3];
  {
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        {
          const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
          Ri[i][j] = (R[a][c] * R[b][d] - R[a][d] * R[b][c]) / det;
        }
  }
  const double B[3][3] = {{s1, 0, 0}, {0, re, im}, {0, -im, re}};
  double M[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          M[i][j] += R[i][k] * B[k][l] * Ri[l][j];
  const std::array<double, 3> left = {Ri[0][0], Ri[0][1], Ri[0][2]};
  const int dim = 2, N = 1000, row = fourier_row_size(dim);
  const double T = 1.0, dt = 0.02;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  std::vector<double> projected, density;
  for (int batch = 0; batch < 10; ++batch)
    {
      std::vector<double> tau;
      std::vector<std::vector<std::complex<double>>> along_mode, along_density;
      for (int run = 0; run < 10; ++run) // 10 runs of 2 axes each per batch
        {
          std::vector<double> time, temperature;
          std::vector<double> modes;
          std::vector<std::array<std::complex<double>, 3>> x(dim, {std::complex<double>(0.0), 0.0, 0.0});
          const int steps = 10000, every = 25; // tau up to 200, a sample every 0.5
          for (int step = 0; step <= steps; ++step)
            {
              if (step % every == 0)
                {
                  time.push_back(step * dt);
                  temperature.push_back(T);
                  std::vector<double> r(row, 0.0);
                  for (int a = 0; a < dim; ++a)
                    {
                      const std::complex<double> n_k = double(N) * x[a][0], j = std::complex<double>(0.0, 1.0) * double(N) * x[a][1],
                                                 e_k = double(N * dim) * T * (x[a][2] + x[a][0]);
                      double *p = &r[a * 6];
                      p[0] = n_k.real();
                      p[1] = n_k.imag();
                      p[2 + 2 * a] = j.real();
                      p[3 + 2 * a] = j.imag();
                      r[12 + 2 * a] = e_k.real();
                      r[13 + 2 * a] = e_k.imag();
                    }
                  modes.insert(modes.end(), r.begin(), r.end());
                }
              for (int a = 0; a < dim; ++a)
                {
                  std::array<std::complex<double>, 3> next;
                  for (int i = 0; i < 3; ++i)
                    {
                      std::complex<double> drift = 0.0;
                      for (int j = 0; j < 3; ++j)
                        drift += M[i][j] * x[a][j];
                      next[i] = x[a][i] + dt * drift + std::sqrt(dt) * std::complex<double>(g(rng), g(rng));
                    }
                  x[a] = next;
                }
            }
          const LongitudinalModes m = longitudinal_modes(time, temperature, modes, dim, N);
          tau = m.tau;
          for (const auto &w : projected_modes(m, left))
            along_mode.push_back(w);
          for (const auto &w : projected_modes(m, {1.0, 0.0, 0.0}))
            along_density.push_back(w);
        }
      projected.push_back(pooled_rate(tau, along_mode, 5.0));
      density.push_back(pooled_rate(tau, along_density, 5.0));
    }
  auto mean_error = [](const std::vector<double> &v) {
    double mean = 0, var = 0;
    for (double e : v)
      mean += e / v.size();
    for (double e : v)
      var += (e - mean) * (e - mean) / (v.size() - 1);
    return std::make_pair(mean, std::sqrt(var / v.size()));
  };
  const auto [mean, error] = mean_error(projected);
  const auto [dmean, derror] = mean_error(density);
  std::printf("[ measured ] projected rate %.5f +- %.5f, density alone %.5f +- %.5f, true %.5f\n", mean, error, dmean,
              derror, s1);
  EXPECT_LT(std::abs(mean - s1), 4 * error);
  EXPECT_LT(error, 0.15 * std::abs(s1));
  if (s1 < 0)
    EXPECT_GT(std::abs(dmean - s1), 4 * derror);
}

INSTANTIATE_TEST_SUITE_P(ModeRates, LongitudinalProjection, ::testing::Values(0.02, -0.02));
