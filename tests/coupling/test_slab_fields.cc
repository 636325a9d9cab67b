// Kernels and slab coarse-graining: normalisation and width of each kernel,
// the sum rules (mass, momentum, kinetic tensor, global virial) for every
// kernel and width, exact flight integrals, and the uniform-shear case.
#include "common/random.h"
#include "coupling/kernel.h"
#include "coupling/slab_fields.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace granscale;
using namespace granscale::coupling;

namespace
{
  const KernelKind kinds[] = {KernelKind::gaussian, KernelKind::lucy, KernelKind::heaviside};
  const double widths[] = {0.3, 1.0, 2.5, 6.0};
} // namespace

TEST(Kernel, NormalisedWithStandardDeviationW)
{
  for (KernelKind k : kinds)
    for (double w : {0.5, 2.0})
      {
        const Kernel phi(k, w);
        const int n = 200000;
        const double a = -phi.support(), h = 2 * phi.support() / n;
        double m0 = 0, m2 = 0;
        for (int i = 0; i < n; ++i)
          {
            const double x = a + (i + 0.5) * h;
            m0 += phi.value(x) * h;
            m2 += x * x * phi.value(x) * h;
          }
        EXPECT_NEAR(m0, 1.0, 1e-8) << kernel_names.name(k);
        EXPECT_NEAR(std::sqrt(m2), w, 1e-7 * w) << kernel_names.name(k);
        EXPECT_EQ(phi.cdf(-phi.support()), 0.0);
        EXPECT_EQ(phi.cdf(phi.support()), 1.0);
        for (double x : {-0.7 * phi.support(), -0.1 * w, 0.3 * w, 0.9 * phi.support()})
          {
            const double e = 1e-6 * w;
            EXPECT_NEAR((phi.cdf(x + e) - phi.cdf(x - e)) / (2 * e), phi.value(x), 1e-6 * phi.value(0)) << kernel_names.name(k);
          }
      }
}

// Mass, momentum and kinetic tensor sum rules for snapshots and for flights with gravity, walled axis.
TEST(SlabFields, SumRulesForEveryKernelAndWidth)
{
  SlabGeometry g;
  g.dim = 3;
  g.axis = 1;
  g.lower = 0;
  g.upper = 20;
  g.cross_section = 7.0;
  g.bin = 0.05;
  g.padding = 25;
  SlabBins bins(g);
  RandomStream rng(7, 1, 0);
  double mass = 0, mom[3] = {0, 0, 0}, kin[9] = {};
  const double acc[3] = {0.02, -0.1, 0.0};
  for (int i = 0; i < 500; ++i)
    {
      const double y0 = 20 * rng.uniform(), dt = 3 * rng.uniform();
      double v[3];
      for (double &c : v)
        c = rng.normal();
      bins.add_flight(y0, v, acc, dt);
      mass += dt;
      for (int c = 0; c < 3; ++c)
        {
          mom[c] += v[c] * dt + 0.5 * acc[c] * dt * dt;
          for (int e = 0; e < 3; ++e)
            kin[3 * c + e] += v[c] * v[e] * dt + 0.5 * (v[c] * acc[e] + acc[c] * v[e]) * dt * dt +
                              acc[c] * acc[e] * dt * dt * dt / 3.0;
        }
    }
  bins.add_weight(1.0);
  for (KernelKind k : kinds)
    for (double w : widths)
      {
        const SlabFields f = smooth_slab(bins, k, w);
        double m = 0, p[3] = {0, 0, 0}, K[9] = {};
        for (std::size_t b = 0; b < f.y.size(); ++b)
          {
            const double dv = g.bin * g.cross_section;
            m += f.density[b] * dv;
            for (int c = 0; c < 3; ++c)
              {
                p[c] += f.density[b] * f.velocity[3 * b + c] * dv;
                for (int e = 0; e < 3; ++e)
                  K[3 * c + e] += (f.kinetic[9 * b + 3 * c + e] +
                                   f.density[b] * f.velocity[3 * b + c] * f.velocity[3 * b + e]) * dv;
              }
          }
        EXPECT_NEAR(m, mass, 1e-11 * mass) << kernel_names.name(k) << " " << w;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(p[c], mom[c], 1e-10 * mass) << kernel_names.name(k) << " " << w;
        for (int c = 0; c < 9; ++c)
          EXPECT_NEAR(K[c], kin[c], 1e-10 * mass) << kernel_names.name(k) << " " << w;
      }
}

// In a periodic box the domain average of the collisional stress equals the global virial for any
// width, including bonds across the period.
TEST(SlabFields, CollisionalStressAveragesToTheVirial)
{
  SlabGeometry g;
  g.dim = 2;
  g.axis = 1;
  g.lower = 0;
  g.upper = 60;
  g.periodic = true;
  g.cross_section = 12;
  g.bin = 0.1;
  SlabBins bins(g);
  RandomStream rng(3, 2, 0);
  double virial[4] = {};
  for (int i = 0; i < 2000; ++i)
    {
      const double angle = 2 * M_PI * rng.uniform(), y = 60 * rng.uniform();
      const double r[2] = {std::cos(angle), std::sin(angle)}; // sigma = 1
      const double s = std::abs(rng.normal());
      const double dp[2] = {s * r[0], s * r[1]};
      bins.add_collision(y, r, dp);
      for (int c = 0; c < 2; ++c)
        for (int e = 0; e < 2; ++e)
          virial[2 * c + e] += dp[c] * r[e];
    }
  bins.add_weight(2.0); // window duration
  for (KernelKind k : kinds)
    for (double w : widths)
      {
        const SlabFields f = smooth_slab(bins, k, w);
        double avg[4] = {};
        for (std::size_t b = 0; b < f.y.size(); ++b)
          for (int c = 0; c < 4; ++c)
            avg[c] += f.collisional[4 * b + c] * g.bin / 60.0;
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(avg[c], virial[c] / (2.0 * 60.0 * 12.0), 1e-12 * std::abs(virial[0])) << kernel_names.name(k) << " " << w;
      }
}

// The time integrals of a parabolic flight agree with a brute-force Riemann sum.
TEST(SlabFields, FlightIntegralsAreExact)
{
  SlabGeometry g;
  g.dim = 2;
  g.axis = 1;
  g.lower = 0;
  g.upper = 10;
  g.bin = 0.25;
  g.padding = 0;
  SlabBins exact(g), brute(g);
  const double v[2] = {0.3, 2.0}, a[2] = {0.05, -1.0}, dt = 3.7; // up, apex at t = 2, then down
  exact.add_flight(4.0, v, a, dt);
  const int steps = 2000000;
  const double h = dt / steps;
  for (int s = 0; s < steps; ++s)
    {
      const double t = (s + 0.5) * h;
      const double vt[2] = {v[0] + a[0] * t, v[1] + a[1] * t};
      brute.add_particle(4.0 + v[1] * t + 0.5 * a[1] * t * t, vt, h);
    }
  for (std::size_t i = 0; i < exact.data().size(); ++i)
    EXPECT_NEAR(exact.data()[i], brute.data()[i], 1e-5) << i;
}

// Uniform shear u_x = gamma y (no thermal motion): the coarse-grained temperature is
// gamma^2 Var / d with Var the variance of the smoothing weights plus that of the particle
// positions within a bin: the resolution-dependent temperature of the reference, exactly.
TEST(SlabFields, UniformShearTemperature)
{
  SlabGeometry g;
  g.dim = 2;
  g.axis = 1;
  g.lower = 0;
  g.upper = 100;
  g.periodic = true;
  g.bin = 0.1;
  SlabBins bins(g);
  const int q = 5; // particles per bin, equally spaced
  const double gamma = 0.3;
  for (int b = 0; b < 1000; ++b)
    for (int j = 0; j < q; ++j)
      {
        const double y = (b + (j + 0.5) / q) * g.bin;
        const double v[2] = {gamma * (y - 50.0), 0.0};
        bins.add_particle(y, v);
      }
  bins.add_weight(1.0);
  const double within = g.bin * g.bin * (1.0 - 1.0 / (q * q)) / 12.0;
  for (KernelKind k : kinds)
    for (double w : {0.5, 2.0, 8.0})
      {
        const Kernel phi(k, w);
        double var = 0;
        for (int j = -2000; j <= 2000; ++j)
          var += (phi.cdf((j + 0.5) * g.bin) - phi.cdf((j - 0.5) * g.bin)) * j * j * g.bin * g.bin;
        const SlabFields f = smooth_slab(bins, k, w);
        const std::size_t mid = f.y.size() / 2;
        const double expected = gamma * gamma * (var + within) / 2.0;
        EXPECT_NEAR(f.temperature[mid], expected, 1e-9 * expected) << kernel_names.name(k) << " " << w;
        // and the continuum statement T_cg = m gamma^2 w^2 / d holds to the binning correction
        EXPECT_NEAR(f.temperature[mid], gamma * gamma * w * w / 2.0, gamma * gamma * g.bin * g.bin / 4.0 + 1e-6)
          << kernel_names.name(k) << " " << w;
      }
}

// Many widths in one pass: the deposits are made once; each width costs one convolution of the bins.
TEST(SlabFields, TenWidthsCostLittleMoreThanOne)
{
  SlabGeometry g;
  g.dim = 2;
  g.axis = 1;
  g.lower = 0;
  g.upper = 200;
  g.periodic = true;
  g.cross_section = 100;
  g.bin = 0.1;
  SlabBins bins(g);
  RandomStream rng(11, 0, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const double a[2] = {0, 0};
  for (int i = 0; i < 200000; ++i)
    {
      const double v[2] = {rng.normal(), rng.normal()};
      bins.add_flight(200 * rng.uniform(), v, a, 0.5);
    }
  bins.add_weight(1.0);
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<double> ten;
  for (int k = 0; k < 10; ++k)
    ten.push_back(0.5 * std::pow(40.0, k / 9.0)); // 0.5 to 20, log-spaced
  const auto fields = smooth_slab(bins, KernelKind::gaussian, ten);
  const auto t2 = std::chrono::steady_clock::now();
  smooth_slab(bins, KernelKind::gaussian, 4.0);
  const auto t3 = std::chrono::steady_clock::now();
  const double deposit = std::chrono::duration<double>(t1 - t0).count(),
               smooth10 = std::chrono::duration<double>(t2 - t1).count(),
               smooth1 = std::chrono::duration<double>(t3 - t2).count();
  std::printf("[ measured ] 2e5 flights: deposit %.3f s; smoothing 10 widths (0.5-20) %.3f s, one width (4) %.3f s; "
              "ten widths cost %.2f x one width (deposit + smoothing)\n",
              deposit, smooth10, smooth1, (deposit + smooth10) / (deposit + smooth1));
  EXPECT_EQ(fields.size(), 10u);
  EXPECT_LT(deposit + smooth10, 5.0 * (deposit + smooth1));
}
