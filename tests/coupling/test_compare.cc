// The arithmetic of the paired studies (coupling/compare.h).
#include "coupling/compare.h"
#include "coupling/local_terms.h"

#include "common/kinetic_theory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace granscale;
using namespace granscale::coupling;

TEST(CombineReplicas, OneReplicaKeepsItsBlockError)
{
  const auto s = combine_replicas({{1.0, 2.0}}, {{0.1, 0.2}});
  EXPECT_DOUBLE_EQ(s.mean[1], 2.0);
  EXPECT_DOUBLE_EQ(s.error[1], 0.2);
}

TEST(CombineReplicas, PooledErrorFallsAsOneOverSqrtR)
{
  const auto s = combine_replicas({{1.0}, {1.0}, {1.0}, {1.0}}, {{0.2}, {0.2}, {0.2}, {0.2}});
  EXPECT_DOUBLE_EQ(s.mean[0], 1.0);
  EXPECT_NEAR(s.error[0], 0.1, 1e-15); // no scatter: the pooled error 0.2 / sqrt(4)
}

TEST(CombineReplicas, ScatterWinsWhenTheBlockErrorsAreTooSmall)
{
  // replicas 1, 2, 3 with tiny in-run errors: the scatter sqrt(var / R) = sqrt(1 / 3)
  const auto s = combine_replicas({{1.0}, {2.0}, {3.0}}, {{1e-6}, {1e-6}, {1e-6}});
  EXPECT_DOUBLE_EQ(s.mean[0], 2.0);
  EXPECT_NEAR(s.error[0], std::sqrt(1.0 / 3.0), 1e-14);
}

TEST(CombineReplicas, ErrorIsTheStandardErrorOfTheMean)
{
  // many replicas of Gaussian noise of variance 1: the error must be 1/sqrt(R) within its own
  // sampling error (relative sd of a standard deviation from R samples ~ 1/sqrt(2R))
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const int R = 400, points = 50;
  std::vector<std::vector<double>> v(R, std::vector<double>(points)), e(R, std::vector<double>(points, 0.0));
  for (auto &row : v)
    for (double &x : row)
      x = normal(rng);
  const auto s = combine_replicas(v, e);
  double mean_error = 0;
  for (double x : s.error)
    mean_error += x / points;
  EXPECT_NEAR(mean_error * std::sqrt(double(R)), 1.0, 4.0 / std::sqrt(2.0 * R * points));
}

TEST(CombineReplicas, NonFiniteValuesAreNotAveraged)
{
  const double nan = std::nan("");
  const auto s = combine_replicas({{1.0, nan}, {1.0, 1.0}}, {{0.1, 0.1}, {0.1, 0.1}});
  EXPECT_TRUE(std::isfinite(s.mean[0]));
  EXPECT_TRUE(std::isnan(s.mean[1]));
}

TEST(Interpolate, LinearIsExactAndOutsideIsNaN)
{
  const auto f = interpolate({0.0, 1.0, 3.0}, {1.0, 3.0, 7.0}, {0.0, 0.5, 2.0, 3.0, 3.5, -0.1});
  EXPECT_DOUBLE_EQ(f[0], 1.0);
  EXPECT_DOUBLE_EQ(f[1], 2.0);
  EXPECT_DOUBLE_EQ(f[2], 5.0);
  EXPECT_DOUBLE_EQ(f[3], 7.0);
  EXPECT_TRUE(std::isnan(f[4]));
  EXPECT_TRUE(std::isnan(f[5]));
}

class SmoothProfile : public ::testing::TestWithParam<coupling::KernelKind>
{};

TEST_P(SmoothProfile, LinearProfileAwayFromTheWallsIsUnchanged)
{
  // a symmetric kernel maps a linear profile onto itself where its support lies inside
  const coupling::Kernel k(GetParam(), 1.5);
  std::vector<double> y, f;
  for (int i = 0; i <= 200; ++i)
    {
      y.push_back(0.1 * i);
      f.push_back(2.0 + 0.3 * y.back());
    }
  const auto s = smooth_profile(y, f, k, {8.0, 10.0, 12.3});
  for (double x : {0, 1, 2})
    {
      const double at = x == 0 ? 8.0 : x == 1 ? 10.0 : 12.3;
      EXPECT_NEAR(s[int(x)], 2.0 + 0.3 * at, 1e-10);
    }
}

TEST_P(SmoothProfile, AtAWallItKeepsTheKernelMassInside)
{
  // a constant profile on [0, 20], zero outside: at the wall the smoothed value is the kernel's
  // mass on one side, 1/2
  const coupling::Kernel k(GetParam(), 1.0);
  const auto s = smooth_profile({0.0, 20.0}, {1.0, 1.0}, k, {0.0, 10.0});
  EXPECT_NEAR(s[0], 0.5, 1e-6);
  EXPECT_NEAR(s[1], 1.0, 1e-6);
}

TEST_P(SmoothProfile, CurvatureShiftIsHalfTheVarianceTimesTheSecondDerivative)
{
  // f = y^2: (phi * f)(y) = y^2 + w^2 exactly, w the kernel's standard deviation
  const double w = 0.8;
  const coupling::Kernel k(GetParam(), w);
  std::vector<double> y, f;
  for (int i = 0; i <= 4000; ++i)
    {
      y.push_back(0.005 * i);
      f.push_back(y.back() * y.back());
    }
  const auto s = smooth_profile(y, f, k, {10.0});
  // piecewise-linear interpolation adds h^2/6 (f'' = 2: h^2/6 * 2 / 2)
  EXPECT_NEAR(s[0], 100.0 + w * w + 0.005 * 0.005 / 6.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Kernels, SmoothProfile,
                         ::testing::Values(coupling::KernelKind::gaussian, coupling::KernelKind::lucy,
                                           coupling::KernelKind::heaviside));

TEST(Compare, FailingRegionsAndVerdictFigures)
{
  std::vector<double> y, model;
  Series p;
  for (int i = 0; i < 100; ++i)
    {
      y.push_back(i);
      p.mean.push_back(1.0);
      p.error.push_back(0.01);
      // fails by 10 standard errors on [20, 29] and on [60, 64]
      model.push_back(((i >= 20 && i < 30) || (i >= 60 && i < 65)) ? 1.1 : 1.0);
    }
  const auto d = compare(y, p, model, 3.0);
  ASSERT_EQ(d.failing.size(), 2u);
  EXPECT_DOUBLE_EQ(d.failing[0].first, 20);
  EXPECT_DOUBLE_EQ(d.failing[0].second, 29);
  EXPECT_DOUBLE_EQ(d.failing[1].first, 60);
  EXPECT_DOUBLE_EQ(d.failing[1].second, 64);
  EXPECT_EQ(d.compared, 100);
  EXPECT_NEAR(d.failing_fraction, 0.15, 1e-15);
  EXPECT_NEAR(d.max_abs_z, 10.0, 1e-9);
  EXPECT_NEAR(d.rms_relative, std::sqrt(15 * 0.01 / 100.0), 1e-12);
  EXPECT_NEAR(d.rms_relative_error, 0.01, 1e-15);
  // points left out neither count nor split a region
  std::vector<bool> use(100, true);
  use[25] = false;
  const auto e = compare(y, p, model, 3.0, use);
  EXPECT_EQ(e.compared, 99);
  ASSERT_EQ(e.failing.size(), 2u);
  EXPECT_DOUBLE_EQ(e.failing[0].second, 29);
}

TEST(Compare, PureNoiseFailsAtTheGaussianRate)
{
  // model = truth, particles = truth + Gaussian noise of the stated error: 0.27 % beyond 3 sigma
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  const int n = 200000;
  std::vector<double> y(n), model(n, 1.0);
  Series p{std::vector<double>(n), std::vector<double>(n, 0.05)};
  for (int i = 0; i < n; ++i)
    {
      y[i] = i;
      p.mean[i] = 1.0 + 0.05 * normal(rng);
    }
  const auto d = compare(y, p, model, 3.0);
  const double expected = std::erfc(3.0 / std::sqrt(2.0));
  EXPECT_NEAR(d.failing_fraction, expected, 4.0 * std::sqrt(expected / n));
}

TEST(Knudsen, BarometricProfile)
{
  // isothermal dilute atmosphere n = n0 exp(-g y / T): gradient length T / g, so Kn = lambda g / T
  const double T = 2.0, g = 0.05, n0 = 1e-3;
  std::vector<double> y, n, t;
  for (int i = 0; i <= 100; ++i)
    {
      y.push_back(0.5 * i);
      n.push_back(n0 * std::exp(-g * y.back() / T));
      t.push_back(T);
    }
  const auto kn = knudsen_number(2, 1.0, y, n, t, {}, 2.0);
  for (int i : {10, 50, 90})
    EXPECT_NEAR(kn[i] / (mean_free_path(2, 1.0, n[i]) * g / T), 1.0, 2e-3);
  // the mean free path of disks in the dilute limit: 1 / (2 sqrt(2) n sigma)
  EXPECT_NEAR(mean_free_path(2, 1.0, 1e-9) * 2.0 * std::sqrt(2.0) * 1e-9, 1.0, 1e-8);
  EXPECT_NEAR(mean_free_path(3, 1.0, 1e-9) * std::sqrt(2.0) * M_PI * 1e-9, 1.0, 1e-8);
}

// Knudsen bands: the edges belong to the band above them, a Kn that is not finite is in none, and
// the three bands partition the compared points (a model off by 10 % only where Kn >= 1 fails
// there alone).
TEST(Knudsen, BandsPartitionTheComparedPoints)
{
  EXPECT_TRUE(in_band(KnudsenBand::hydrodynamic, 0.0999));
  EXPECT_TRUE(in_band(KnudsenBand::transitional, 0.1));
  EXPECT_TRUE(in_band(KnudsenBand::transitional, 0.999));
  EXPECT_TRUE(in_band(KnudsenBand::kinetic, 1.0));
  for (const KnudsenBand b : knudsen_bands)
    EXPECT_FALSE(in_band(b, std::numeric_limits<double>::quiet_NaN())) << name(b);
  const int n = 30;
  std::vector<double> y(n), kn(n), model(n);
  Series p{std::vector<double>(n, 1.0), std::vector<double>(n, 0.01)};
  for (int i = 0; i < n; ++i)
    {
      y[i] = i;
      kn[i] = 0.01 * std::pow(10.0, 0.1 * i); // 0.01 ... 7.9: 10 points per band
      model[i] = kn[i] >= 1.0 ? 1.1 : 1.0;
    }
  std::vector<bool> use(n, true);
  use[3] = false;
  int total = 0;
  for (const KnudsenBand b : knudsen_bands)
    {
      const auto d = compare_in_band(y, p, model, 3.0, use, kn, b);
      total += d.compared;
      EXPECT_EQ(d.compared, b == KnudsenBand::hydrodynamic ? 9 : 10) << name(b);
      EXPECT_DOUBLE_EQ(d.failing_fraction, b == KnudsenBand::kinetic ? 1.0 : 0.0) << name(b);
      EXPECT_NEAR(d.rms_relative, b == KnudsenBand::kinetic ? 0.1 : 0.0, 1e-12) << name(b);
    }
  EXPECT_EQ(total, compare(y, p, model, 3.0, use).compared);
}

// Student's t thresholds with the tail mass of 3 Gaussian standard deviations (0.27 %): tabulated
// values of the t quantile 0.99865 (dof 3: 9.219, dof 10: 3.957) and the Gaussian limit.
TEST(LocalTerms, StudentThresholds)
{
  EXPECT_NEAR(student_threshold(3.0, 3), 9.219, 0.01);
  EXPECT_NEAR(student_threshold(3.0, 10), 3.957, 0.005);
  EXPECT_NEAR(student_threshold(3.0, 100000), 3.0, 0.001);
}

// The least-squares factor of two profiles a = c b is c, with the replicas' scatter as its error.
TEST(LocalTerms, LeastSquaresFactor)
{
  std::vector<std::vector<double>> a, b;
  for (int k = 0; k < 4; ++k)
    {
      std::vector<double> x(20), y(20);
      for (int i = 0; i < 20; ++i)
        {
          y[i] = std::sin(0.3 * i) + 0.1 * i; // crosses zero
          x[i] = (1.5 + 0.01 * (k - 1.5)) * y[i];
        }
      a.push_back(x);
      b.push_back(y);
    }
  const Factor f = least_squares_factor(a, b, {});
  EXPECT_NEAR(f.value, 1.5, 1e-12);
  EXPECT_NEAR(f.error, 0.01 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12); // scatter of -1.5..1.5 steps of 0.01
  EXPECT_EQ(f.points, 20);
}

// Crossings of a level: linear interpolation between the points that straddle it, points left out
// by `use` or not finite skipped.
TEST(Compare, CrossingsOfALevel)
{
  const std::vector<double> y = {0, 1, 2, 3, 4, 5};
  const std::vector<double> f = {0.9, 0.7, 0.4, std::numeric_limits<double>::quiet_NaN(), 0.2, 0.6};
  const auto c = crossings(y, f, 0.5);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0], 1.0 + 0.2 / 0.3, 1e-12);
  EXPECT_NEAR(c[1], 4.0 + 0.3 / 0.4, 1e-12);
  EXPECT_TRUE(crossings(y, f, 0.5, {true, true, false, false, false, false}).empty());
}

// The temperature minimum of a profile: interior or at an end of the points used, the rise above it
// and its significance from the errors.
TEST(Compare, ProfileMinimumAndTheRiseAboveIt)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> y = {0, 1, 2, 3, 4, 5};
  const std::vector<double> T = {2.0, 1.5, 1.2, nan, 1.4, 1.8};
  const std::vector<double> e = {0.1, 0.1, 0.05, 0.1, 0.1, 0.1};
  const auto m = profile_minimum(y, T, e);
  EXPECT_TRUE(m.interior);
  EXPECT_EQ(m.index, 2u);
  EXPECT_EQ(m.y, 2.0);
  EXPECT_EQ(m.value, 1.2);
  EXPECT_EQ(m.error, 0.05);
  EXPECT_NEAR(m.rise, 1.5, 1e-12);
  EXPECT_NEAR(m.rise_z, 0.6 / std::sqrt(0.0125), 1e-12);
  // the top points left out: the profile falls all the way, the minimum is at its end
  const auto top = profile_minimum(y, T, e, {true, true, true, true, false, false});
  EXPECT_FALSE(top.interior);
  EXPECT_EQ(top.y, 2.0);
  EXPECT_TRUE(std::isnan(top.rise));
  // without errors the rise has no significance
  EXPECT_TRUE(std::isnan(profile_minimum(y, T).rise_z));
  EXPECT_EQ(profile_minimum(y, std::vector<double>(6, nan)).index, 6u);
  EXPECT_THROW(profile_minimum(y, {1.0, 2.0}), std::invalid_argument);
}

// T ~ n^(-beta) above a temperature minimum: exact on a noiseless power law (the points below the
// minimum, which follow another law, left out); on noisy ones (1 % in T and 2 % in n, 30 points
// above the minimum) the error is a standard error: over 400 draws the deviations from beta = 0.15
// are 1 error in rms and chi2 averages its degrees of freedom.
TEST(Compare, DensityPowerLawAboveTheTemperatureMinimum)
{
  std::vector<double> y, n, T;
  for (int i = 0; i < 34; ++i)
    {
      y.push_back(i);
      n.push_back(i < 4 ? 1.0 + i : 4.0 * std::exp(-0.3 * (i - 3)));
      T.push_back(i < 4 ? 3.0 - 0.6 * i : 1.2 * std::pow(n.back() / 4.0, -0.15));
    }
  T[3] = 1.1; // the minimum, just below the law's first point
  const auto m = profile_minimum(y, T);
  ASSERT_TRUE(m.interior);
  ASSERT_EQ(m.index, 3u);
  const auto exact = density_power_law_above(m, n, T);
  EXPECT_NEAR(exact.beta, 0.15, 1e-12);
  EXPECT_EQ(exact.points, 30);
  EXPECT_NEAR(exact.density_span, std::exp(0.3 * 29), 1e-6 * std::exp(0.3 * 29));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  double z2 = 0, chi2 = 0;
  const int draws = 400;
  for (int d = 0; d < draws; ++d)
    {
      std::vector<double> nn = n, tt = T, en(n.size()), et(n.size());
      for (std::size_t i = 4; i < n.size(); ++i)
        {
          en[i] = 0.02 * n[i];
          et[i] = 0.01 * T[i];
          nn[i] = n[i] + en[i] * normal(rng);
          tt[i] = T[i] + et[i] * normal(rng);
        }
      const auto law = density_power_law_above(m, nn, tt, en, et);
      z2 += std::pow((law.beta - 0.15) / law.error, 2);
      chi2 += law.chi2 / law.dof;
    }
  std::printf("[ measured ] T ~ n^-beta above the minimum, %d draws: rms deviation %.3f errors, chi2 / dof %.3f\n",
              draws, std::sqrt(z2 / draws), chi2 / draws);
  EXPECT_NEAR(std::sqrt(z2 / draws), 1.0, 0.12);
  EXPECT_NEAR(chi2 / draws, 1.0, 0.05);
  // the minimum in the first point (a profile rising from the floor): the law over all the points
  // above it; no minimum found, or too few points above it: no law
  std::vector<double> n_rising(n.begin() + 3, n.end()), T_rising(T.begin() + 3, T.end()),
    y_rising(y.begin() + 3, y.end());
  const auto first = profile_minimum(y_rising, T_rising);
  ASSERT_FALSE(first.interior);
  ASSERT_TRUE(first.first);
  ASSERT_FALSE(m.first);
  ASSERT_EQ(first.index, 0u);
  EXPECT_NEAR(first.rise, T_rising.back() / 1.1, 1e-12);
  const auto from_first = density_power_law_above(first, n_rising, T_rising);
  EXPECT_NEAR(from_first.beta, 0.15, 1e-12);
  EXPECT_EQ(from_first.points, 30);
  ProfileMinimum none = m;
  none.index = n.size();
  EXPECT_TRUE(std::isnan(density_power_law_above(none, n, T).beta));
  ProfileMinimum high = m;
  high.index = 31;
  EXPECT_EQ(density_power_law_above(high, n, T).points, 0);
  EXPECT_THROW(density_power_law_above(m, n, {1.0}), std::invalid_argument);
}

// The wall layers: anisotropic points near each end of the compared range, significant and above
// the level; an isotropic point between the wall and an anisotropic one does not end a layer (the
// lid's last point), a noisy or small anisotropy in the middle third does not cut the range.
TEST(Compare, WallLayersAreTheAnisotropicEnds)
{
  const std::vector<double> y = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  Series p{std::vector<double>(9, 1.0), std::vector<double>(9, 0.001)};
  Series pyy{{1.10, 1.03, 1.005, 1.03, 1.05, 1.0, 0.95, 1.2, 1.0}, std::vector<double>(9, 0.001)};
  pyy.error[3] = 0.02; // 3 % but not significant
  // point 4: 5 %, significant, but in the middle third: not a layer
  const auto w = wall_layers(y, pyy, p, {}, 0.01);
  EXPECT_EQ(w.bottom_edge, 2.0);
  EXPECT_EQ(w.top_edge, 5.0);
  const std::vector<bool> inside = {false, false, true, true, true, true, false, false, false};
  EXPECT_EQ(w.inside, inside);
  // the first point left out of the compared range: the bottom layer starts at the next one
  const auto v = wall_layers(y, pyy, p, {false, true, true, true, true, true, true, true, true}, 0.01);
  EXPECT_EQ(v.bottom_edge, 2.0);
  // every point anisotropic: the layers are the outer thirds, the middle third is left
  Series all{std::vector<double>(9, 1.5), std::vector<double>(9, 0.001)};
  const auto thirds = wall_layers(y, all, p, {}, 0.01);
  EXPECT_EQ(thirds.bottom_edge, 3.0);
  EXPECT_EQ(thirds.top_edge, 5.0);
  // no point compared: no interior
  const auto none = wall_layers(y, all, p, std::vector<bool>(9, false), 0.01);
  EXPECT_TRUE(std::isnan(none.bottom_edge));
  EXPECT_EQ(none.inside, std::vector<bool>(9, false));
}
