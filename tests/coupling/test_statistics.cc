// The seed's statistics on point sets with known answers: Poisson cell
// occupation and d2 = d for uniform random points, d2 of the Sierpinski
// gasket (log 3 / log 2), a2 = 0 for Maxwellian velocities, and T_g(m) flat
// (beta = 0) when velocities do not depend on position.
#include "common/json.h"
#include "common/random.h"
#include "common/statistics.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_moments.h"
#include "coupling/statistics.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

using namespace granscale;
using namespace granscale::coupling;

namespace
{
  PointSet uniform(int n, int dim, std::uint64_t seed)
  {
    PointSet p;
    p.dim = dim;
    p.box = {{50.0, 50.0, 50.0}};
    RandomStream rng(seed, 0, 0);
    for (int i = 0; i < n * dim; ++i)
      p.x.push_back(50.0 * rng.uniform());
    return p;
  }
} // namespace

// Uniform random points: cell occupation is Poisson (chi-square within its 99.9 % range) with
// variance = mean to its statistical error.
TEST(Statistics, ClusterMassesOfUniformPointsArePoisson)
{
  ClusterMasses c;
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    cluster_masses(uniform(20000, 2, seed), 40, c); // 1600 cells, mean 12.5
  finish(c);
  const int dof = c.chi2_bins - 2;
  std::printf("[ measured ] uniform points: cell mean %.3f, variance %.3f, chi2 %.1f for %d dof\n", c.mean, c.variance,
              c.chi2, dof);
  EXPECT_NEAR(c.mean, 12.5, 1e-12);
  // variance of the sample variance of a Poisson(mu) over K cells: about (2 mu^2 + mu)/K
  EXPECT_NEAR(c.variance, c.mean, 4 * std::sqrt((2 * c.mean * c.mean + c.mean) / (5 * 1600.0)));
  EXPECT_LT(c.chi2, dof + 4.5 * std::sqrt(2.0 * dof)); // about the 99.9 % point
}

// A power law with exponential cut-off is recovered by the fit.
TEST(Statistics, PowerLawWithCutoffFit)
{
  ClusterMasses c;
  for (int m = 1; m <= 200; ++m)
    c.histogram.push_back(0.0);
  c.histogram.resize(201, 0.0);
  for (int m = 1; m <= 200; ++m)
    c.histogram[m] = 1e6 * std::pow(m, -1.7) * std::exp(-0.03 * m);
  const auto fit = fit_power_law_cutoff(c, 1, 200);
  EXPECT_NEAR(fit.alpha, 1.7, 1e-9);
  EXPECT_NEAR(fit.cutoff, 0.03, 1e-9);
  EXPECT_EQ(fit.dof, 197);
  EXPECT_LT(fit.chi2, 1e-12);
}

// Under Poisson noise the weighted fit's errors are its scatter and chi2 / dof is 1: forty
// histograms of a power law with cut-off (1e5 m^-1.7 exp(-0.03 m), fitted where n_m >= 10); the
// pulls (fit - truth) / error have an rms of 1 (within 2.5 standard errors of that rms), chi2 / dof
// averages 1 within 4 standard errors. A Poisson occupation, which is no power law, is told apart.
TEST(Statistics, PowerLawFitErrorsAndGoodnessUnderPoissonNoise)
{
  std::mt19937_64 engine(42);
  const int histograms = 40;
  double pull_alpha = 0, pull_cutoff = 0, chi2_per_dof = 0, dof = 0;
  for (int h = 0; h < histograms; ++h)
    {
      ClusterMasses c;
      c.histogram.assign(400, 0.0);
      for (int m = 1; m < 400; ++m)
        {
          std::poisson_distribution<long> draw(1e5 * std::pow(m, -1.7) * std::exp(-0.03 * m));
          c.histogram[m] = double(draw(engine));
        }
      const PowerLawFit fit = fit_power_law_cutoff(c);
      ASSERT_GT(fit.dof, 50);
      pull_alpha += std::pow((fit.alpha - 1.7) / fit.alpha_error, 2) / histograms;
      pull_cutoff += std::pow((fit.cutoff - 0.03) / fit.cutoff_error, 2) / histograms;
      chi2_per_dof += fit.chi2 / fit.dof / histograms;
      dof += double(fit.dof) / histograms;
    }
  const double rms_tolerance = 2.5 / std::sqrt(2.0 * histograms);
  std::printf("[ measured ] power-law fit: pull rms alpha %.3f, cutoff %.3f; chi2/dof %.3f at %.0f dof\n",
              std::sqrt(pull_alpha), std::sqrt(pull_cutoff), chi2_per_dof, dof);
  EXPECT_NEAR(std::sqrt(pull_alpha), 1.0, rms_tolerance);
  EXPECT_NEAR(std::sqrt(pull_cutoff), 1.0, rms_tolerance);
  EXPECT_NEAR(chi2_per_dof, 1.0, 4.0 * std::sqrt(2.0 / (dof * histograms)));

  ClusterMasses poisson;
  poisson.histogram.assign(60, 0.0);
  for (int m = 0; m < 60; ++m)
    poisson.histogram[m] = std::round(1e6 * std::exp(-12.0 + m * std::log(12.0) - std::lgamma(m + 1.0)));
  const PowerLawFit wrong = fit_power_law_cutoff(poisson);
  EXPECT_GT(wrong.chi2 / wrong.dof, 100.0) << "a Poisson occupation fitted as a power law";
}

// d2 = d for uniform random points in 2D and 3D, at N = 1e5 (2D), with the O(N) cell search.  Over
// seeds 1-10: 2.0000 with a spread of 0.0007 (2D), 2.9955 with 0.0126 (3D, N = 5e4): within the bias
// and four spreads, 0.004 and 0.055.
TEST(Statistics, CorrelationDimensionOfUniformPoints)
{
  for (int dim : {2, 3})
    {
      const int n = dim == 2 ? 100000 : 50000;
      const PointSet p = uniform(n, dim, 9);
      CorrelationIntegral c = make_correlation_integral(0.05, 2.0, 17);
      const auto t0 = std::chrono::steady_clock::now();
      add_pairs(p, c);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto d2 = correlation_dimension(c, 0.3, 2.0);
      std::printf("[ measured ] uniform points, dim %d, N = %d: d2 = %.4f +- %.4f (fit), %.2f s\n", dim, n, d2[0],
                  d2[1], seconds);
      EXPECT_NEAR(d2[0], dim, dim == 2 ? 0.004 : 0.055);
      // exact expectation for a periodic box: C(R) = V_d(R) / V
      const double vol = std::pow(50.0, dim), r = 1.0;
      const double expected = (dim == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r) / vol;
      const auto C = c.C();
      std::size_t k = 0;
      while (c.radii[k] < r * (1 - 1e-9))
        ++k;
      const double pairs = c.pairs[k];
      EXPECT_NEAR(C[k] * std::pow(r / c.radii[k], dim) / expected, 1.0, 5.0 / std::sqrt(0.5 * pairs)) << dim;
    }
}

// Sierpinski gasket by the chaos game: d2 = log 3 / log 2 = 1.585; over seeds 1-10 1.5840 with a
// spread of 0.0012, so within the bias and four spreads, 0.006.
TEST(Statistics, CorrelationDimensionOfAFractal)
{
  PointSet p;
  p.dim = 2;
  p.box = {{1.0, 1.0, 1.0}};
  p.periodic = {{false, false, false}};
  RandomStream rng(4, 0, 0);
  const double vx[3] = {0.0, 1.0, 0.5}, vy[3] = {0.0, 0.0, std::sqrt(3.0) / 2};
  double x = 0.3, y = 0.3;
  for (int i = 0; i < 40020; ++i)
    {
      const int k = std::min(2, int(3 * rng.uniform()));
      x = 0.5 * (x + vx[k]);
      y = 0.5 * (y + vy[k]);
      if (i >= 20)
        {
          p.x.push_back(x);
          p.x.push_back(y);
        }
    }
  CorrelationIntegral c = make_correlation_integral(1e-3, 0.06, 19);
  add_pairs(p, c);
  const auto d2 = correlation_dimension(c, 3e-3, 0.05);
  std::printf("[ measured ] Sierpinski gasket, N = 4e4: d2 = %.4f +- %.4f (exact %.4f)\n", d2[0], d2[1],
              std::log(3.0) / std::log(2.0));
  EXPECT_NEAR(d2[0], std::log(3.0) / std::log(2.0), 0.006);
}

// Maxwellian velocities: a2 = 0 and flatness 3 within their statistical errors.
TEST(Statistics, MaxwellianVelocitiesHaveZeroA2)
{
  for (int dim : {2, 3})
    {
      VelocityMoments m;
      RandomStream rng(8, dim, 0);
      std::vector<double> v;
      const int n = 200000;
      for (int i = 0; i < n * dim; ++i)
        v.push_back(rng.normal());
      add_velocities(v, dim, m);
      // standard errors (Gaussian): a2 about sqrt(8 / (d (d + 2) N)) * ..., flatness sqrt(96 / N)
      const double se_a2 = std::sqrt(8.0 / (dim * (dim + 2.0)) / n) * 1.2, se_f = std::sqrt(96.0 / n);
      std::printf("[ measured ] Maxwellian, dim %d, N = %d: a2 = %.5f (SE about %.5f), flatness %.4f (SE %.4f)\n", dim,
                  n, m.a2(), se_a2, m.flatness(), se_f);
      EXPECT_NEAR(m.a2(), 0.0, 4 * se_a2);
      EXPECT_NEAR(m.flatness(), 3.0, 4 * se_f);
    }
}

// Velocities independent of position: the local temperature does not depend on the cell mass.
TEST(Statistics, TemperatureIndependentOfMassForAnIdealGas)
{
  TemperatureByMass t;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    {
      const PointSet p = uniform(40000, 2, seed);
      RandomStream rng(seed, 7, 0);
      std::vector<double> v;
      for (int i = 0; i < 80000; ++i)
        v.push_back(std::sqrt(1.5) * rng.normal());
      add_temperature_by_mass(p, v, 50, t);
    }
  const auto mean = t.mean();
  // a cell's unbiased temperature from m Gaussian velocities has variance 2 T^2 / (d (m - 1))
  const double se_t = 1.5 * std::sqrt(2.0 / (2 * 15.0 * t.count[16]));
  const auto beta = fit_beta(t, 8, 25);
  std::printf("[ measured ] ideal gas: T_g(16) = %.4f +- %.4f (T = 1.5), beta = %.4f +- %.4f\n", mean[16], se_t,
              beta[0], beta[1]);
  EXPECT_NEAR(mean[16], 1.5, 4 * se_t);
  EXPECT_NEAR(beta[0], 0.0, 4 * beta[1]);
}

// The seed's fit range [2, 3 N/M] over Poisson boxes of mean 19.5 (its 2D gas: 5000 particles, 16 x 16
// boxes) reaches occupations that a few boxes in a run ever hold; velocities with heavy tails (a
// two-temperature mixture, a2 = 0.36) independent of position have T_g(m) flat, and the weighted fit
// finds beta = 0 within its scatter over ten runs, where a line through every occupation gave
// -0.08 on the DSMC gas of the same statistics (docs/models.md, "T_g(m) and beta").
TEST(Statistics, BetaOfAGasWithoutStructureIsZeroOverTheSeedsRange)
{
  std::vector<double> betas, fit_errors, unweighted;
  for (std::uint64_t run = 1; run <= 10; ++run)
    {
      TemperatureByMass t;
      RandomStream rng(run, 11, 0);
      for (int sample = 0; sample < 100; ++sample)
        {
          const PointSet p = uniform(5000, 2, 1000 * run + sample);
          std::vector<double> v;
          for (int i = 0; i < 5000; ++i)
            {
              const double width = rng.uniform() < 0.1 ? std::sqrt(2.8) : std::sqrt(0.8);
              v.push_back(width * rng.normal());
              v.push_back(width * rng.normal());
            }
          add_temperature_by_mass(p, v, 16, t);
        }
      const auto fit = fit_beta(t, 2, 59);
      betas.push_back(fit[0]);
      fit_errors.push_back(fit[1]);
      // the line the fit was before: every occupation with boxes weighs the same
      const auto mean = t.mean();
      std::vector<double> x, y;
      for (int m = 2; m <= 59 && m < int(mean.size()); ++m)
        if (t.count[m] > 0 && mean[m] > 0)
          {
            x.push_back(std::log(double(m)));
            y.push_back(std::log(mean[m]));
          }
      unweighted.push_back(-fit_slope(x, y).mean);
    }
  const Estimate beta = mean_of_independent(betas), line = mean_of_independent(unweighted);
  const double spread = beta.error * std::sqrt(10.0), line_spread = line.error * std::sqrt(10.0);
  const double fit_error = mean_of_independent(fit_errors).mean;
  std::printf("[ measured ] a gas without structure, mixture velocities: beta = %.4f +- %.4f over 10 runs (spread "
              "%.4f, the fit's own error %.4f); the unweighted line %.4f +- %.4f (spread %.4f)\n",
              beta.mean, beta.error, spread, fit_error, line.mean, line.error, line_spread);
  EXPECT_NEAR(beta.mean, 0.0, 4 * beta.error);
  // the fit's error is a standard error: the runs scatter by it (the spread of ten values is good to
  // about 25 %, so within a factor of 2)
  EXPECT_GT(spread, 0.5 * fit_error);
  EXPECT_LT(spread, 2.0 * fit_error);
  // and the weights matter: the unweighted line scatters far more (measured: 14 times)
  EXPECT_LT(3 * spread, line_spread);
}

// An elastic hard-disk gas from the engine: beyond the pair correlations C(R) = (pi R^2 + (S(0) - 1)/n)/V,
// the excluded area given by the compressibility S(0) = 1 / (d(n Z)/dn) of Henderson's equation of state
// (S(0) = 0.4217 at nu = 0.2), so the slope over R = 4-16 is not 2 but 2.0290 with the scene's radii.
// Measured over seeds 1-10: 2.0291 with a spread of 0.0006; within 0.003 (Henderson's Z is good to
// about 0.1 % here, which moves the prediction by 2e-4).
TEST(Statistics, CorrelationDimensionOfAnElasticGas)
{
  using namespace granscale::particles;
  const int n = 20000;
  const Vec<2> box = periodic_cube<2>(n, 0.2);
  RandomStream rng(2, 0, 0);
  Engine<2> engine(engine_settings(n, 1.0, 1.0, 0.0), box);
  engine.set_state(random_positions<2>(n, box, 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
  CorrelationIntegral c = make_correlation_integral(1.0, 16.0, 17);
  for (int snapshot = 0; snapshot < 3; ++snapshot)
    {
      engine.run(engine.clock() + 5.0);
      engine.synchronize();
      PointSet p;
      p.dim = 2;
      p.box = {{box[0], box[1], 1.0}};
      for (int i = 0; i < n; ++i)
        {
          const Vec<2> x = engine.position(i);
          p.x.push_back(x[0]);
          p.x.push_back(x[1]);
        }
      add_pairs(p, c);
    }
  const auto d2 = correlation_dimension(c, 4.0, 16.0);
  const double nu = 0.2, z = (1 + nu * nu / 8) / std::pow(1 - nu, 2);
  const double dz = (nu / 4 * std::pow(1 - nu, 2) + 2 * (1 - nu) * (1 + nu * nu / 8)) / std::pow(1 - nu, 4);
  const double s0 = 1 / (z + nu * dz), excluded = (s0 - 1) / (nu / (M_PI / 4));
  // the same fit over the same radii, of that C(R) (up to its constant factor)
  CorrelationIntegral law = make_correlation_integral(1.0, 16.0, 17);
  for (std::size_t k = 0; k < law.radii.size(); ++k)
    law.pairs[k] = M_PI * law.radii[k] * law.radii[k] + excluded;
  law.normalisation = 1.0;
  const double predicted = correlation_dimension(law, 4.0, 16.0)[0];
  std::printf("[ measured ] elastic disks, N = %d, nu = 0.2: d2 = %.4f +- %.4f over R = 4-16 sigma; the excluded "
              "area's %.4f (S(0) = %.4f)\n",
              n, d2[0], d2[1], predicted, s0);
  EXPECT_NEAR(d2[0], predicted, 0.003);
  EXPECT_GT(predicted, 2.02);
}

namespace
{
  /// 'n' components of each exact law of the tail fits: 0 Gaussian (alpha 2), 1 Laplace (alpha 1),
  /// 2 |x| = G^3 with G ~ Gamma(3), whose density is exp(-|x|^(1/3)) / 6 (alpha 1/3)
  std::vector<double> tail_law_sample(int law, int n, granscale::RandomStream &rng)
  {
    std::vector<double> x;
    x.reserve(std::size_t(n));
    for (int i = 0; i < n; ++i)
      if (law == 0)
        x.push_back(rng.normal());
      else if (law == 1)
        {
          const double u = rng.uniform() - 0.5;
          x.push_back((u < 0 ? 1 : -1) * std::log(1 - 2 * std::abs(u)));
        }
      else
        {
          const double g = -std::log(rng.uniform()) - std::log(rng.uniform()) - std::log(rng.uniform());
          x.push_back((rng.uniform() < 0.5 ? -1 : 1) * g * g * g);
        }
    return x;
  }
  constexpr double tail_law_exponent[3] = {2.0, 1.0, 1.0 / 3.0};
} // namespace

// Tail fits on the exact laws exp(-b |c|^alpha), alpha = 2, 1, 1/3, from 1.6e6 values each: each
// exponent within four of its own fit errors, the law held at the true exponent fits (deviance per
// degree of freedom near 1) and the others do not; a flat tail has no exponent.
TEST(Statistics, VelocityTailExponents)
{
  RandomStream rng(12, 0, 0);
  for (int law = 0; law < 3; ++law)
    {
      std::vector<double> h;
      add_component_histogram(tail_law_sample(law, 1600000, rng), 2, h);
      const TailFit f = fit_tails(h, 0.8, 3.0);
      std::printf("[ measured ] tails of the law of exponent %.3f: alpha = %.4f +- %.4f, deviance %.1f on %d dof; "
                  "per dof held at 2 / 3/2 / 1: %.2f / %.2f / %.2f\n",
                  tail_law_exponent[law], f.exponent, f.exponent_error, f.chi2, f.dof, f.chi2_gaussian,
                  f.chi2_stretched, f.chi2_exponential);
      EXPECT_NEAR(f.exponent, tail_law_exponent[law], 4 * f.exponent_error) << law;
      EXPECT_GT(f.exponent_error, 0.0) << law;
      EXPECT_LT(f.chi2 / f.dof, 2.0) << law;
    }
  std::vector<double> hg, hl;
  add_component_histogram(tail_law_sample(0, 1600000, rng), 2, hg);
  add_component_histogram(tail_law_sample(1, 1600000, rng), 2, hl);
  const TailFit fg = fit_tails(hg, 0.8, 3.0), fl = fit_tails(hl, 0.8, 3.0);
  EXPECT_LT(fg.chi2_gaussian, 2.0);
  EXPECT_GT(fg.chi2_exponential, 100 * fg.chi2_gaussian);
  EXPECT_LT(fl.chi2_exponential, 2.0);
  EXPECT_GT(fl.chi2_gaussian, 100 * fl.chi2_exponential);
  const std::vector<double> flat(component_histogram_bins, 100.0);
  EXPECT_TRUE(std::isnan(fit_tails(flat, 0.8, 3.0).exponent));
  EXPECT_TRUE(std::isnan(fit_tails(std::vector<double>(component_histogram_bins, 0.0), 0.8, 3.0).exponent));
}

// The fit errors are standard errors: over 10 seeds x the three laws, 4e5 values each, the
// deviations from the true exponents in units of their own errors.
TEST(Statistics, TailExponentErrorsAreStandardErrors)
{
  double sum_z2 = 0;
  int fits = 0;
  for (int seed = 30; seed < 40; ++seed)
    {
      RandomStream rng(seed, 0, 0);
      for (int law = 0; law < 3; ++law)
        {
          std::vector<double> h;
          add_component_histogram(tail_law_sample(law, 400000, rng), 2, h);
          const TailFit f = fit_tails(h, 1.0, 4.0);
          const double z = (f.exponent - tail_law_exponent[law]) / f.exponent_error;
          sum_z2 += z * z;
          ++fits;
        }
    }
  const double rms = std::sqrt(sum_z2 / fits);
  std::printf("[ measured ] tail exponents over %d fits: rms deviation %.3f of their errors\n", fits, rms);
  EXPECT_GT(rms, 0.6);
  EXPECT_LT(rms, 1.45);
}

// What the fit estimates does not depend on how many samples fill the far bins: on a law that is
// not of the form exp(-b |c|^alpha) (two Gaussians of temperatures 1 and 4, half each: its exponent
// falls with |c|), 1e5 and 3.2e6 values give the same exponent within their errors.
TEST(Statistics, TailExponentOfAMixtureDoesNotDependOnTheSampleSize)
{
  RandomStream rng(7, 0, 0);
  std::vector<TailFit> fits;
  for (int n : {100000, 3200000})
    {
      std::vector<double> x;
      for (int i = 0; i < n; ++i)
        x.push_back(rng.normal() * (i % 2 ? 2.0 : 1.0));
      std::vector<double> h;
      add_component_histogram(x, 2, h);
      fits.push_back(fit_tails(h, 1.0, 4.0));
      std::printf("[ measured ] mixture of two temperatures, %d values: alpha = %.4f +- %.4f (deviance %.1f on %d dof)\n",
                  n, fits.back().exponent, fits.back().exponent_error, fits.back().chi2, fits.back().dof);
    }
  const double both = std::hypot(fits[0].exponent_error, fits[1].exponent_error);
  EXPECT_NEAR(fits[0].exponent, fits[1].exponent, 4 * both);
  EXPECT_LT(fits[1].exponent, 1.9); // heavier than one Gaussian
}

// Local tails (add_local_component_histogram): Gaussian velocities whose temperature (over a factor
// e^4) and mean flow change from box to box, a mixture whose pooled tails are heavy, follow box by box
// the Student t laws of local_component_null: the histogram's chi-square against it lies within its
// 99.9 % range (boxes from 16 particles, 32 on average; 60 bins, measured 37-72 over ten seeds).
// Laplace velocities in the same boxes keep tails far heavier. Including the particle in its own
// box's scale (the leave-one-out undone) bounds the tails and fails the chi-square.
TEST(Statistics, LocalTailsOfGaussianBoxesFollowTheirStudentLaw)
{
  const int dim = 2, per_side = 8, n = 64 * 32, from = 16; // 32 per box on average
  const std::array<int, 3> cells{{per_side, per_side, 1}};
  RandomStream rng(21, 0, 0);
  std::vector<double> local, laplace, pooled, boxes(n + 1, 0.0);
  for (int sample = 0; sample < 150; ++sample)
    {
      const PointSet p = uniform(n, dim, 100 + sample);
      std::vector<double> t(per_side * per_side), u(2 * per_side * per_side);
      for (std::size_t b = 0; b < t.size(); ++b)
        {
          t[b] = std::exp(4 * (rng.uniform() - 0.5));
          u[2 * b] = 2 * rng.normal();
          u[2 * b + 1] = 2 * rng.normal();
        }
      std::vector<double> v(n * dim), w(n * dim), count(t.size(), 0.0);
      for (int i = 0; i < n; ++i)
        {
          const int b = int(p.x[2 * i] / p.box[0] * per_side) + per_side * int(p.x[2 * i + 1] / p.box[1] * per_side);
          count[b] += 1;
          for (int k = 0; k < dim; ++k)
            {
              const double e = rng.uniform() - 0.5;
              v[i * dim + k] = u[2 * b + k] + std::sqrt(t[b]) * rng.normal();
              w[i * dim + k] = u[2 * b + k] + std::sqrt(t[b] / 2) * (e < 0 ? 1 : -1) * std::log(1 - 2 * std::abs(e));
            }
        }
      for (double c : count)
        boxes[int(c)] += 1;
      add_local_component_histogram(p, v, cells, from, n, local);
      add_local_component_histogram(p, w, cells, from, n, laplace);
      add_component_histogram(v, dim, pooled);
    }
  const std::vector<double> null = local_component_null(boxes, dim, from);
  double chi2 = 0, observed = 0, expected = 0;
  int bins = 0;
  for (int b = 0; b < component_histogram_bins; ++b)
    {
      observed += local[b];
      expected += null[b];
      if (null[b] >= 10)
        {
          chi2 += std::pow(local[b] - null[b], 2) / null[b];
          ++bins;
        }
    }
  const TailFit fl = fit_tails(local, 1.0, 4.0), fn = fit_tails(null, 1.0, 4.0), fx = fit_tails(laplace, 1.0, 4.0),
                fp = fit_tails(pooled, 1.0, 4.0);
  std::printf("[ measured ] local tails: chi2 %.1f on %d bins, exponents local %.3f, Student null %.3f, Laplace "
              "%.3f, pooled mixture %.3f; components %.0f of %.0f expected\n",
              chi2, bins, fl.exponent, fn.exponent, fx.exponent, fp.exponent, observed, expected);
  std::printf("[ measured ] the same over |c| = 2.5-6: local %.3f, Student null %.3f, Laplace %.3f\n",
              fit_tails(local, 2.5, 6.0).exponent, fit_tails(null, 2.5, 6.0).exponent,
              fit_tails(laplace, 2.5, 6.0).exponent);
  EXPECT_NEAR(observed, expected, 1e-9 * expected); // every component of a box of >= 16 inside [-8, 8)
  EXPECT_LT(chi2, bins + 3.1 * std::sqrt(2.0 * bins));
  // over seeds 21-30 the local exponent lies at 1.77-1.84 against the null's 1.809 (exact counts, no
  // noise) and the Laplace boxes' at 0.91-0.96 (0.75-1.10 over |c| = 2.5-6): far below it
  EXPECT_LT(fx.exponent, fn.exponent - 0.4);
  // only the boxes from the threshold on: one box of 20 among boxes of 2
  PointSet q;
  q.dim = 1;
  q.box = {{10.0, 1.0, 1.0}};
  std::vector<double> vq;
  for (int i = 0; i < 20; ++i)
    {
      q.x.push_back(0.05 * i);
      vq.push_back(rng.normal());
    }
  for (int b = 1; b < 10; ++b)
    for (int i = 0; i < 2; ++i)
      {
        q.x.push_back(b + 0.5);
        vq.push_back(rng.normal());
      }
  std::vector<double> hq;
  add_local_component_histogram(q, vq, {{10, 1, 1}}, 4, 1000, hq);
  double inside = 0;
  for (double c : hq)
    inside += c;
  EXPECT_EQ(inside, 20.0);
  hq.assign(hq.size(), 0.0);
  add_local_component_histogram(q, vq, {{10, 1, 1}}, 4, 19, hq); // above the largest occupation kept
  EXPECT_EQ(*std::max_element(hq.begin(), hq.end()), 0.0);
  EXPECT_THROW(add_local_component_histogram(q, vq, {{10, 1, 1}}, 3, 1000, hq), std::invalid_argument);
}

// A dilute elastic gas from the engine: cell occupations are Poisson within their statistical error
// (variance / mean = S(0) = 1 - 4 nu + ... = 0.98 for hard disks at nu = 0.005), and the velocities
// are Maxwellian (a2 = 0 within its error).
TEST(Statistics, DiluteElasticGasIsPoissonAndMaxwellian)
{
  using namespace granscale::particles;
  const int n = 20000;
  const double nu = 0.005;
  const Vec<2> box = periodic_cube<2>(n, nu);
  RandomStream rng(6, 0, 0);
  Engine<2> engine(engine_settings(n, 1.0, 1.0, 0.0), box);
  engine.set_state(random_positions<2>(n, box, 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
  ClusterMasses c;
  VelocityMoments m;
  const int snapshots = 5;
  for (int s = 0; s < snapshots; ++s)
    {
      engine.run(engine.clock() + 200.0); // about 1.6 collisions per particle apart
      engine.synchronize();
      PointSet p;
      p.dim = 2;
      p.box = {{box[0], box[1], 1.0}};
      std::vector<double> v;
      for (int i = 0; i < n; ++i)
        {
          const Vec<2> x = engine.position(i), u = engine.velocity(i);
          p.x.insert(p.x.end(), {x[0], x[1]});
          v.insert(v.end(), {u[0], u[1]});
        }
      cluster_masses(p, 40, c);
      add_velocities(v, 2, m);
    }
  finish(c);
  const int dof = c.chi2_bins - 2;
  const double se_var = std::sqrt((2 * c.mean * c.mean + c.mean) / (snapshots * 1600.0));
  const double se_a2 = std::sqrt(8.0 / (2 * 4.0) / (snapshots * n)) * 1.2;
  std::printf("[ measured ] dilute elastic disks nu = %g: occupation mean %.3f variance %.3f (S(0) = %.3f), chi2 %.1f "
              "for %d dof; a2 = %.5f (SE %.5f)\n",
              nu, c.mean, c.variance, 1 - 4 * nu, c.chi2, dof, m.a2(), se_a2);
  EXPECT_NEAR(c.variance / c.mean, 1 - 4 * nu, 4 * se_var / c.mean);
  EXPECT_LT(c.chi2, dof + 4.5 * std::sqrt(2.0 * dof));
  EXPECT_NEAR(m.a2(), 0.0, 4 * se_a2);
}

// Intermittency: Gaussian noise has flatness 3 at every averaging window; a series of rare bursts has a
// large flatness that falls toward 3 as the window grows.
TEST(Statistics, FlatnessAgainstWindow)
{
  RandomStream rng(21, 0, 0);
  std::vector<double> gauss, bursts;
  for (int i = 0; i < 200000; ++i)
    {
      gauss.push_back(rng.normal());
      bursts.push_back(rng.uniform() < 0.01 ? 50.0 : 0.0);
    }
  const std::vector<int> m = {1, 10, 100};
  const auto fg = flatness_against_window(gauss, m), fb = flatness_against_window(bursts, m);
  std::printf("[ measured ] flatness at windows 1, 10, 100: Gaussian %.3f %.3f %.3f, bursts %.1f %.1f %.2f\n", fg[0],
              fg[1], fg[2], fb[0], fb[1], fb[2]);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(fg[k], 3.0, 4 * std::sqrt(96.0 * m[k] / 200000)); // 4 SE: the flatness of n Gaussian samples has SE sqrt(96/n)
  // sums of m Bernoulli(p) spikes: flatness 3 + (1 - 6 p (1 - p)) / (m p (1 - p)) = 98.0 and 12.5 at m = 1, 10
  for (int k = 0; k < 2; ++k)
    {
      const double p = 0.01, expected = 3 + (1 - 6 * p * (1 - p)) / (m[k] * p * (1 - p));
      EXPECT_NEAR(fb[k], expected, 0.1 * expected) << m[k];
    }
  EXPECT_GT(fb[1], fb[2]);
  EXPECT_GT(fb[2], 3.0);
}

namespace
{
  /// N points per snapshot, uniform in x over [0, 50), with density exp(-y / 10) in y over [0, 50)
  /// (a barometric bed without excluded volume); velocities Gaussian with temperature
  /// exp(y / 20) (hotter where dilute, as in a vibrated bed).
  void stratified_snapshot(int n, std::uint64_t seed, PointSet &p, std::vector<double> &v)
  {
    p = PointSet();
    p.dim = 2;
    p.box = {{50.0, 50.0, 1.0}};
    p.periodic = {{true, false, true}};
    v.clear();
    RandomStream rng(seed, 11, 0);
    const double top = 1.0 - std::exp(-5.0);
    for (int i = 0; i < n; ++i)
      {
        const double x = 50.0 * rng.uniform(), y = -10.0 * std::log(1.0 - top * rng.uniform());
        const double s = std::sqrt(std::exp(y / 20.0));
        p.x.insert(p.x.end(), {x, y});
        v.insert(v.end(), {s * rng.normal(), s * rng.normal()});
      }
  }
} // namespace

// A stratified ideal gas is Poisson within each row of boxes, not overall: its P(m) agrees with
// the mixture of the rows' Poisson laws (chi-square within about its 99.9 % point) and is far from
// the single Poisson law of the pooled mean.
TEST(Statistics, StratifiedIdealGasIsAMixtureOfPoissonLaws)
{
  BoxStatistics rows;
  rows.reset({{25, 25, 1}}, 1, 400, 2);
  PointSet p;
  std::vector<double> v;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
      stratified_snapshot(20000, seed, p, v);
      add_box_statistics(p, v, rows);
    }
  EXPECT_EQ(rows.dropped, 0.0);
  ClusterMasses mixture = rows.pooled_masses(2);
  ClusterMasses single;
  single.histogram = mixture.histogram;
  finish(single);
  const int dof = mixture.chi2_bins - 1 - rows.rows; // the rows' means are fitted
  std::printf("[ measured ] stratified ideal gas: chi2 %.1f for %d dof against the rows' mixture, %.3g against one "
              "Poisson law (%d bins)\n",
              mixture.chi2, dof, single.chi2, single.chi2_bins);
  EXPECT_NEAR(mixture.mean, 20000.0 / 625.0, 1e-9);
  EXPECT_LT(mixture.chi2, dof + 4.5 * std::sqrt(2.0 * dof));
  EXPECT_GT(single.chi2, 100.0 * single.chi2_bins);
}

// T_g(m) of a stratified gas whose temperature rises where it is dilute falls with m (beta > 0)
// only because of the stratification; relative to each row's own temperature it is flat.  Error
// bars from SeedStatistics' 10 blocks of samples.
TEST(Statistics, RelativeTemperatureRemovesTheStratification)
{
  SeedStatisticsSettings settings;
  settings.dim = 2;
  settings.boxes = {{25, 25, 1}};
  settings.row_axis = 1;
  settings.cap = 400;
  settings.velocity_histogram = false;
  SeedStatistics statistics(settings);
  PointSet p;
  std::vector<double> v;
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    {
      stratified_snapshot(20000, 100 + seed, p, v);
      statistics.add(p, v);
    }
  std::vector<std::size_t> all(statistics.samples());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = i;
  JsonObject j;
  statistics.evaluate(all, j, nullptr);
  const double beta = j.number("beta"), beta_error = j.number("beta_error");
  const double relative = j.number("beta_relative"), relative_error = j.number("beta_relative_error");
  std::printf("[ measured ] stratified gas: beta = %.4f +- %.4f, relative to the rows: %.4f +- %.4f\n", beta,
              beta_error, relative, relative_error);
  EXPECT_GT(beta, 10 * beta_error);
  EXPECT_NEAR(relative, 0.0, 4 * relative_error);
  EXPECT_NEAR(j.number("cluster_mass_mean"), 20000.0 / 625.0, 1e-9);
  // within each row (a slab of the walled axis) T_g(m) is flat: the stratification lies across the rows
  const auto beta_rows = j.numbers("beta_rows"), errors = j.numbers("beta_rows_fit_error");
  ASSERT_EQ(beta_rows.size(), 25u);
  ASSERT_EQ(errors.size(), 25u);
  double z2 = 0;
  for (std::size_t q = 0; q < beta_rows.size(); ++q)
    z2 += std::pow(beta_rows[q] / errors[q], 2);
  const Estimate rows = mean_of_independent(beta_rows);
  std::printf("[ measured ] per row: beta %.3f ... %.3f, mean %.4f +- %.4f, rms deviation from 0 %.2f fit errors\n",
              *std::min_element(beta_rows.begin(), beta_rows.end()), *std::max_element(beta_rows.begin(), beta_rows.end()),
              rows.mean, rows.error, std::sqrt(z2 / beta_rows.size()));
  // the rows' mean is unbiased and the whole gas's beta is gone from it, each within 4 of the
  // errors (each row's unweighted fit error is about half its scatter, measured 1.8 in rms, so the
  // rows are judged by their spread: the error of their mean)
  EXPECT_NEAR(rows.mean, 0.0, 4 * rows.error);
  EXPECT_GT(beta - rows.mean, 4 * std::hypot(beta_error, rows.error));
}

// Hard rods of length sigma on a periodic line map exactly onto points on the free line of length
// L - N sigma (each rod less sigma times its rank from the leftmost): twelve rods placed from known
// free positions y, shifted round the ring (so that rank 4 is the leftmost) and listed out of order,
// come back at y - y_4 on the free ring, in order, with their own velocities; the free-length boxes
// count the point gas's occupations (3, 2, 6, 1), where boxes in space hold 3 each; a line the rods
// fill, or a plane, is refused.
TEST(Statistics, RodsOnTheFreeLineAreThePointGasTheyMapOnto)
{
  const std::vector<double> y = {0.0, 0.5, 0.5, 1.2, 3.0, 3.1, 3.2, 5.3, 6.3, 7.1, 7.5, 7.9};
  const double sigma = 1.0, length = 20.0, shift = 13.7;
  const std::size_t n = y.size();
  const std::vector<std::size_t> listed = {5, 11, 0, 7, 2, 9, 1, 4, 10, 3, 8, 6}; // rank of the k-th listed rod
  PointSet rods;
  rods.dim = 1;
  rods.box[0] = length;
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t rank = listed[k];
      rods.x.push_back(std::fmod(y[rank] + double(rank) * sigma + shift, length));
      v[k] = 0.1 * double(rank) - 0.3;
    }
  PointSet free;
  std::vector<double> free_v;
  map_rods_to_free_line(rods, v, sigma, free, free_v);
  const double free_length = length - double(n) * sigma;
  EXPECT_DOUBLE_EQ(free.box[0], free_length);
  for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t rank = (k + 4) % n;
      EXPECT_NEAR(free.x[k], std::fmod(y[rank] - y[4] + free_length, free_length), 1e-12) << k;
      EXPECT_DOUBLE_EQ(free_v[k], 0.1 * double(rank) - 0.3) << k;
    }

  const auto histogram = [&](ClusterBoxes where) {
    SeedStatisticsSettings settings;
    settings.dim = 1;
    settings.boxes = {{4, 1, 1}};
    settings.cap = 12;
    settings.velocity_histogram = false;
    settings.cluster_boxes = where;
    settings.rod_length = sigma;
    SeedStatistics statistics(settings);
    statistics.add(rods, v);
    JsonObject j;
    Datasets out;
    statistics.evaluate({0}, j, &out);
    EXPECT_EQ(j.text("cluster_boxes_in"), cluster_box_names.name(where));
    for (const auto &a : out.arrays)
      if (a.name == "/statistics/cluster_mass_histogram")
        return std::vector<double>(a.values.begin(), a.values.begin() + 7);
    ADD_FAILURE() << "no histogram";
    return std::vector<double>();
  };
  EXPECT_EQ(histogram(ClusterBoxes::free_length), (std::vector<double>{0, 1, 1, 1, 0, 0, 1}));
  EXPECT_EQ(histogram(ClusterBoxes::space), (std::vector<double>{0, 0, 0, 4, 0, 0, 0}));

  PointSet full = rods;
  full.box[0] = double(n) * sigma;
  EXPECT_THROW(map_rods_to_free_line(full, v, sigma, free, free_v), std::invalid_argument);
  PointSet plane = rods;
  plane.dim = 2;
  EXPECT_THROW(map_rods_to_free_line(plane, v, sigma, free, free_v), std::invalid_argument);
}

// The pair counts with walls along one axis (no images across them) agree with brute force.
TEST(Statistics, PairCountsWithWallsMatchBruteForce)
{
  for (int dim : {2, 3})
    {
      PointSet p;
      p.dim = dim;
      p.box = {{20.0, 26.0, 30.0}};
      p.periodic = {{true, dim == 3, dim == 2}};
      p.periodic[dim - 1] = false;
      RandomStream rng(3, dim, 0);
      const int n = 800;
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < dim; ++k)
          p.x.push_back(p.box[k] * rng.uniform());
      CorrelationIntegral c = make_correlation_integral(0.5, 6.0, 8);
      add_pairs(p, c);
      std::vector<double> brute(c.radii.size(), 0.0);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          {
            if (i == j)
              continue;
            double r2 = 0;
            for (int k = 0; k < dim; ++k)
              {
                double dx = p.x[i * dim + k] - p.x[j * dim + k];
                if (p.periodic[k])
                  dx -= p.box[k] * std::round(dx / p.box[k]);
                r2 += dx * dx;
              }
            for (std::size_t b = 0; b < c.radii.size(); ++b)
              if (r2 < c.radii[b] * c.radii[b])
                brute[b] += 1;
          }
      for (std::size_t b = 0; b < c.radii.size(); ++b)
        EXPECT_EQ(c.pairs[b], brute[b]) << "dim " << dim << ", R = " << c.radii[b];
      EXPECT_EQ(c.normalisation, double(n) * (n - 1));
    }
}

// a2 per slab on synthetic Maxwellian data as sparse as a bed's dilute top: 40 slabs whose mean
// occupancy per sample falls from 3 to 0.3 and whose temperature rises from 1 to 5 (each sample's
// counts Poisson).  The Bessel-scaled velocities about the bins' sample means give a2 = 0 per slab
// and pooled within their errors; the estimator without the scaling and without the minimum count
// (the project's until now) is printed beside it: it is biased upward, most in the sparsest slabs,
// as in the shipped bed's top (values of 4-12 there).
TEST(SlabMoments, SparseMaxwellianSlabsHaveNoA2)
{
  const int bins = 40, samples = 40000;
  RandomStream rng(21, 0x51abULL);
  std::vector<double> moments, naive(std::size_t(bins) * 3, 0.0);
  std::vector<PooledMoments> pooled;
  std::vector<double> occupancy(bins), temperature(bins);
  for (int b = 0; b < bins; ++b)
    {
      occupancy[b] = 3.0 * std::pow(0.1, b / double(bins - 1));
      temperature[b] = 1.0 + 4.0 * b / (bins - 1);
    }
  for (int s = 0; s < samples; ++s)
    {
      std::vector<int> bin;
      std::vector<Vec<2>> v;
      for (int b = 0; b < bins; ++b)
        {
          // Poisson count by inversion
          int k = 0;
          double p = std::exp(-occupancy[b]), cdf = p;
          const double u = rng.uniform();
          while (u > cdf && k < 100)
            {
              ++k;
              p *= occupancy[b] / k;
              cdf += p;
            }
          const double sd = std::sqrt(temperature[b]);
          Vec<2> mean{{0.0, 0.0}};
          std::vector<Vec<2>> here;
          for (int i = 0; i < k; ++i)
            {
              here.push_back(Vec<2>{{sd * rng.normal(), sd * rng.normal()}});
              mean[0] += here.back()[0] / k;
              mean[1] += here.back()[1] / k;
              bin.push_back(b);
              v.push_back(here.back());
            }
          for (const auto &x : here) // the old estimator: about the sample mean, unscaled, k >= 1
            {
              const double w2 = (x[0] - mean[0]) * (x[0] - mean[0]) + (x[1] - mean[1]) * (x[1] - mean[1]);
              naive[std::size_t(b) * 3] += 1;
              naive[std::size_t(b) * 3 + 1] += w2;
              naive[std::size_t(b) * 3 + 2] += w2 * w2;
            }
        }
      pooled.push_back(accumulate_slab_moments<2>(moments, bins, bin, v));
    }
  const auto a2 = slab_sonine_a2(moments, 2);
  // standard error of a2 per slab for 2D Gaussian data, by the delta method: |w|^2 = X is exponential
  // with mean mu, a2 = m2 / (2 m1^2) - 1, var = (var X^2 - 8 mu cov(X^2, X) + 16 mu^2 var X) / (4 mu^4 n)
  // = (20 - 32 + 16) / (4 n) = 1 / n
  double worst_z = 0;
  for (int b = 0; b < bins; ++b)
    {
      const double n = moments[std::size_t(b) * 5];
      const double se = 1.0 / std::sqrt(n);
      worst_z = std::max(worst_z, std::abs(a2[b]) / se);
      const double *m = &naive[std::size_t(b) * 3];
      const double old = 2.0 * (m[2] / m[0]) / (4.0 * std::pow(m[1] / m[0], 2)) - 1.0;
      if (b % 8 == 0 || b == bins - 1)
        std::printf("[ measured ] slab %d (occupancy %.2f, T %.2f): a2 %.4f +- %.4f; without the scaling and the "
                    "minimum count %.3f\n",
                    b, occupancy[b], temperature[b], a2[b], se, old);
      if (b == bins - 1)
        {
          EXPECT_GT(old, 0.5); // the old estimator's bias in the sparsest slab, for contrast
        }
    }
  std::printf("[ measured ] largest |a2| / standard error over the slabs: %.2f\n", worst_z);
  EXPECT_LT(worst_z, 4.0);
  const auto [mean, error] = pooled_sonine_a2(pooled, 2);
  std::printf("[ measured ] pooled a2 %.5f +- %.5f\n", mean, error);
  EXPECT_LT(std::abs(mean), 4.0 * error);
}

// summary.json numbers: the shortest text that reads back as the same double (0.05, not
// 0.050000000000000003), non-finite values as null, integers as integers.
TEST(Json, NumbersInTheirShortestRoundTripForm)
{
  JsonObject j;
  j.set("a", 0.05);
  j.set("b", 1.0 / 3.0);
  j.set("c", 1e-300);
  j.set("d", std::numeric_limits<double>::quiet_NaN());
  j.set("n", std::int64_t(200000));
  j.set("v", std::vector<double>{0.1, 2.5e7});
  const std::string text = j.str();
  EXPECT_NE(text.find("\"a\": 0.05,"), std::string::npos) << text;
  EXPECT_NE(text.find("\"d\": null"), std::string::npos) << text;
  EXPECT_NE(text.find("\"n\": 200000"), std::string::npos) << text;
  EXPECT_NE(text.find("[0.1, 2.5e+07]"), std::string::npos) << text; // the shorter of fixed and scientific
  for (const char *key : {"a", "b", "c"})
    {
      const auto at = text.find(std::string("\"") + key + "\": ") + 5;
      const double back = std::strtod(text.c_str() + at, nullptr);
      EXPECT_EQ(back, key[0] == 'a' ? 0.05 : key[0] == 'b' ? 1.0 / 3.0 : 1e-300) << key;
    }
}
