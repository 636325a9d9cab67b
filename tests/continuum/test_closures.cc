// The closures against their elastic (2D Enskog) and dilute limits, the
// cooling rate against the collision-counted energy loss, and the automatic
// derivatives against finite differences.
#include "common/kinetic_theory.h"
#include "continuum/closures.h"
#include "continuum/steady_1d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <array>
#include <vector>

using namespace granscale;
using namespace granscale::continuum;

namespace
{
  ClosureSettings disks(ClosureKind kind, double alpha)
  {
    ClosureSettings s;
    s.kind = kind;
    s.restitution = alpha;
    return s;
  }
  double density(double nu) { return nu / particle_volume(2, 1.0); }
} // namespace

// Elastic limit: both closures reproduce 2D Enskog (Gass 1971), written here independently.
TEST(Closures, ElasticLimitIsTwoDimensionalEnskog)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    for (double nu : {1e-6, 0.05, 0.2, 0.4, 0.6})
      {
        const ClosureSettings s = disks(kind, 1.0);
        const double n = density(nu), T = 1.7;
        const Transport<double> t = transport(s, n, T);
        const double chi = (1 - 7 * nu / 16) / ((1 - nu) * (1 - nu));
        const double eta0 = std::sqrt(T / M_PI) / 2, kappa0 = 2 * std::sqrt(T / M_PI);
        EXPECT_NEAR(t.viscosity / eta0, 1 / chi + 2 * nu + (1 + 8 / M_PI) * nu * nu * chi, 1e-12) << nu;
        EXPECT_NEAR(t.conductivity / kappa0, 1 / chi + 3 * nu + (9.0 / 4 + 4 / M_PI) * nu * nu * chi, 1e-12) << nu;
        EXPECT_NEAR(t.bulk_viscosity / eta0, (16 / M_PI) * nu * nu * chi, 1e-12) << nu;
        EXPECT_NEAR(t.pressure / (n * T), kinetic_theory::compressibility_factor(2, nu), 1e-12) << nu;
        EXPECT_EQ(t.mu, 0.0);
        EXPECT_EQ(t.cooling_rate, 0.0);
      }
}

// Elastic hard spheres: jenkins_richman reproduces 3D Enskog in Chapman and Cowling's form (first
// Sonine eta0 = 5/(16 sigma^2) sqrt(T/pi), lambda0 = (15/4) eta0; b n = (2/3) pi n sigma^3 = 4 nu,
// y = b n chi): eta = eta0 [(1 + 2y/5)^2/chi + (3/5) kappa_b/eta0], bulk kappa_b = (16/(5 pi)) (b n)^2
// chi eta0, lambda = lambda0 [(1 + 3y/5)^2/chi + (32/(25 pi)) (b n)^2 chi]; Carnahan-Starling chi;
// the dilute limits eta0 and the Eucken ratio lambda/eta = 15/4.
TEST(Closures, ElasticLimitIsThreeDimensionalEnskog)
{
  for (double nu : {1e-6, 0.05, 0.2, 0.35, 0.5})
    {
      ClosureSettings s;
      s.kind = ClosureKind::jenkins_richman;
      s.dimension = 3;
      s.radial_distribution = RadialDistribution::carnahan_starling;
      s.restitution = 1.0;
      const double n = nu / particle_volume(3, 1.0), T = 0.8;
      const Transport<double> t = transport(s, n, T);
      const double chi = (1 - nu / 2) / std::pow(1 - nu, 3), bn = 2.0 / 3.0 * M_PI * n, y = bn * chi;
      const double eta0 = 5.0 / 16.0 * std::sqrt(T / M_PI), lambda0 = 15.0 / 4.0 * eta0;
      const double bulk = 16.0 / (5.0 * M_PI) * bn * bn * chi * eta0;
      EXPECT_NEAR(t.bulk_viscosity / eta0, bulk / eta0, 1e-12) << nu;
      EXPECT_NEAR(t.viscosity / eta0, (1 + 0.4 * y) * (1 + 0.4 * y) / chi + 0.6 * bulk / eta0, 1e-12) << nu;
      EXPECT_NEAR(t.conductivity / lambda0, (1 + 0.6 * y) * (1 + 0.6 * y) / chi + 32.0 / (25.0 * M_PI) * bn * bn * chi,
                  1e-12)
        << nu;
      EXPECT_NEAR(t.pressure / (n * T), kinetic_theory::compressibility_factor(3, nu), 1e-12) << nu;
      if (nu < 1e-3)
        {
          EXPECT_NEAR(t.viscosity / eta0, 1.0, 1e-5);
          EXPECT_NEAR(t.conductivity / t.viscosity, 15.0 / 4.0, 1e-5);
        }
    }
  // the Sonine closure is for disks only: a clear error for spheres
  ClosureSettings s;
  s.kind = ClosureKind::sonine;
  s.dimension = 3;
  s.radial_distribution = RadialDistribution::carnahan_starling;
  EXPECT_THROW(transport(s, 0.1, 1.0), std::invalid_argument);
}

// Dilute limit of the Sonine closure: eta* = 1/(nu_eta* - zeta*/2), kappa* = (1/2)(1 + 2 a2)/(nu_kappa* - 2 zeta*),
// mu* = 2 zeta* [kappa* + a2/(2 zeta*)] / (2 nu_kappa* - 3 zeta*), with chi = 1 (the a2 term: next test).
TEST(Closures, SonineDiluteLimit)
{
  for (double a : {0.9, 0.7, 0.5})
    {
      const ClosureSettings s = disks(ClosureKind::sonine, a);
      const double a2 = kinetic_theory::sonine_a2_cooling(2, a);
      EXPECT_NEAR(sonine_a2(s), a2, 1e-15);
      const double n = density(1e-9), T = 0.8;
      const Transport<double> t = transport(s, n, T);
      const double eta0 = std::sqrt(T / M_PI) / 2, kappa0 = 2 * std::sqrt(T / M_PI);
      const double zeta = 0.5 * (1 - a * a) * (1 + 3 * a2 / 16);
      const double nu_eta = (7 - 3 * a) * (1 + a) * (1 - a2 / 32) / 8;
      const double nu_kappa = 0.5 * (1 + a) * (0.5 + 15 * (1 - a) / 8 + (14 - 6 * a) * a2 / 512);
      const double eta_star = 1 / (nu_eta - zeta / 2), kappa_star = 0.5 * (1 + 2 * a2) / (nu_kappa - 2 * zeta);
      const double mu_star = 2 * zeta * (kappa_star + a2 / (2 * zeta)) / (2 * nu_kappa - 3 * zeta);
      EXPECT_NEAR(t.viscosity / eta0, eta_star, 1e-7 * eta_star) << a;
      EXPECT_NEAR(t.conductivity / kappa0, kappa_star, 1e-7 * kappa_star) << a;
      EXPECT_NEAR(t.mu * n / (T * kappa0), mu_star, 1e-7 * mu_star) << a;
      // Inelastic dilute gases conduct better than elastic ones (kappa* > 1) and have mu > 0.
      EXPECT_GT(kappa_star, 1.0);
      EXPECT_GT(mu_star, 0.0);
    }
}

// The a2 term of the dilute mu, from the Chapman-Enskog sources themselves: in the first Sonine
// approximation kappa* (nu_kappa* - 2 zeta*) and mu* (nu_kappa* - 3 zeta*/2) - zeta* kappa* are the
// projections on S(V) = (V^2/2 - (d + 2)/2) V (m = T = 1) of the temperature-gradient source
// -V T df0/dT - df0/dV and of the density-gradient source -V f0 - df0/dV, so their ratio is the ratio
// of the two moments. Here both moments are integrated numerically over the Sonine-corrected
// Maxwellian of disks (T df0/dT by a central difference in T), not from the closed forms; the
// closure's mu* must follow from its own kappa*, zeta* and that ratio. (The shared reference's
// a2/(4 zeta*) gives half the a2 term: mu* off by +8 % at alpha = 0.9 (cooling a2), -24 % at a2 = 0.33.)
TEST(Closures, SonineDiluteMuFromTheSourceMoments)
{
  const auto f0 = [](double v, double T, double a2) {
    const double x = v * v / (2 * T);
    return std::exp(-x) / (2 * M_PI * T) * (1 + a2 * (0.5 * x * x - 2 * x + 1));
  };
  const auto moments = [&](double a2, double &m_t, double &m_n) {
    // S.V-weighted radial integrals; the -df0/dV parts are left out: integrated by parts they are
    // int f0 div(S) d^2V = int f0 (2 V^2 - 4) d^2V = 0 whatever a2.
    m_t = m_n = 0;
    const double dv = 1e-3, dT = 1e-5;
    for (double v = 0.5 * dv; v < 14; v += dv)
      {
        const double sv = (0.5 * v * v - 2.0) * v * v; // S(V).V
        const double t_dfdt = (f0(v, 1 + dT, a2) - f0(v, 1 - dT, a2)) / (2 * dT);
        const double w = 2 * M_PI * v * dv;
        m_t += -sv * t_dfdt * w;
        m_n += -sv * f0(v, 1, a2) * w;
      }
  };
  for (double a : {0.9, 0.7})
    for (SonineA2 which : {SonineA2::cooling, SonineA2::measured})
      {
        ClosureSettings s = disks(ClosureKind::sonine, a);
        s.a2 = which;
        s.measured_a2 = 0.33; // the driven bed's pooled a2
        const double a2 = sonine_a2(s);
        double m_t, m_n;
        moments(a2, m_t, m_n);
        // The quadrature against the closed forms -d (d + 2) T^2 (1 + 2 a2)/2 and -d (d + 2) T^2 a2/2.
        EXPECT_NEAR(m_t, -4 * (1 + 2 * a2), 1e-6) << a2;
        EXPECT_NEAR(m_n, -4 * a2, 1e-6) << a2;
        const double n = density(1e-9), T = 0.8;
        const Transport<double> t = transport(s, n, T);
        const double kappa0 = 2 * std::sqrt(T / M_PI), eta0 = std::sqrt(T / M_PI) / 2;
        const double kappa_star = t.conductivity / kappa0;
        const double zeta_star = t.cooling_rate / (n * T / eta0);
        const double nu_kappa = 0.5 * (1 + a) * (0.5 + 15 * (1 - a) / 8 + (14 - 6 * a) * a2 / 512);
        const double source_t = kappa_star * (nu_kappa - 2 * zeta_star);
        const double mu_expected =
          (zeta_star * kappa_star + source_t * m_n / m_t) / (nu_kappa - 1.5 * zeta_star);
        const double mu_star = t.mu * n / (T * kappa0);
        EXPECT_NEAR(mu_star, mu_expected, 1e-6 * std::abs(mu_expected)) << "alpha " << a << ", a2 " << a2;
      }
}

// The energy equation's sink (d/2) n T zeta equals the energy lost in collisions per unit volume and time,
// (1 - alpha^2) <m (g.n)^2/4> (n omega / 2) = (1 - alpha^2) n omega T / 2 (Maxwellian), with omega the Enskog
// collision frequency of common/kinetic_theory.h, in 1, 2 and 3 dimensions.
TEST(Closures, CoolingSinkEqualsCollisionalLoss)
{
  for (int d = 1; d <= 3; ++d)
    for (double nu : {0.01, 0.2, 0.4})
      for (double a : {0.95, 0.6})
        {
          ClosureSettings s = disks(ClosureKind::jenkins_richman, a);
          s.dimension = d;
          s.radial_distribution = d == 3 ? RadialDistribution::carnahan_starling : RadialDistribution::henderson;
          if (d == 1)
            continue; // Henderson is not the rod chi; rods are not a continuum target
          const double n = nu / particle_volume(d, 1.0), T = 2.3;
          double p, zeta;
          pressure_and_cooling(s, n, T, p, zeta);
          const double omega = kinetic_theory::collision_frequency(d, n, nu, T);
          EXPECT_NEAR(0.5 * d * n * T * zeta, (1 - a * a) * n * omega * T / 2, 1e-12 * n * omega * T) << d << nu;
          EXPECT_NEAR(p / (n * T), kinetic_theory::compressibility_factor(d, nu, a), 1e-12);
        }
}

// The a2 correction enters the Sonine cooling rate as (1 + 3 a2/16) (Haff slope of kinetic_theory.h).
TEST(Closures, SonineCoolingCarriesA2)
{
  const double a = 0.7, nu = 0.1, n = density(nu), T = 1;
  double p, zeta_jr, zeta_s;
  pressure_and_cooling(disks(ClosureKind::jenkins_richman, a), n, T, p, zeta_jr);
  pressure_and_cooling(disks(ClosureKind::sonine, a), n, T, p, zeta_s);
  EXPECT_NEAR(zeta_s / zeta_jr, 1 + 3 * kinetic_theory::sonine_a2_cooling(2, a) / 16, 1e-14);
}

TEST(Closures, RadialDistributions)
{
  ClosureSettings s;
  for (double nu : {0.0, 0.1, 0.3, 0.6})
    EXPECT_NEAR(contact_value(s, nu), kinetic_theory::contact_value(2, nu), 1e-14);
  s.radial_distribution = RadialDistribution::carnahan_starling;
  s.dimension = 3;
  for (double nu : {0.0, 0.1, 0.3, 0.5})
    EXPECT_NEAR(contact_value(s, nu), kinetic_theory::contact_value(3, nu), 1e-14);
  // Torquato: continuous at freezing, diverging at random close packing, NaN beyond.
  for (int d : {2, 3})
    {
      ClosureSettings t;
      t.dimension = d;
      t.radial_distribution = RadialDistribution::torquato;
      const double nf = freezing_fraction(d), nc = random_close_packing(d);
      EXPECT_NEAR(contact_value(t, nf - 1e-9), contact_value(t, nf + 1e-9), 1e-6);
      EXPECT_GT(contact_value(t, nc - 1e-6), 1e5);
      EXPECT_TRUE(std::isnan(contact_value(t, nc)));
      EXPECT_LT(contact_value(t, 0.3), 1e3);
    }
  ClosureSettings h;
  EXPECT_TRUE(std::isnan(contact_value(h, 1.0)));
  EXPECT_TRUE(std::isnan(contact_value(h, -0.1)));
}

// Automatic derivatives (first and nested second) against central finite differences.
TEST(Closures, AutomaticDerivativesMatchFiniteDifferences)
{
  for (ClosureKind kind : {ClosureKind::jenkins_richman, ClosureKind::sonine})
    for (RadialDistribution g : {RadialDistribution::henderson, RadialDistribution::torquato})
      {
        ClosureSettings s = disks(kind, 0.8);
        s.radial_distribution = g;
        const double psi = std::log(density(0.35)), theta = std::log(1.3), h = 1e-5;
        using D = Dual<2>;
        const Transport<D> t = transport(s, exp(D::variable(psi, 0)), exp(D::variable(theta, 1)));
        auto f = [&](double ps, double th) { return transport(s, std::exp(ps), std::exp(th)); };
        const auto pp = f(psi + h, theta), pm = f(psi - h, theta), tp = f(psi, theta + h), tm = f(psi, theta - h);
        auto check = [&](const D &x, double a_p, double a_m, double b_p, double b_m, const char *what) {
          const double fd0 = (a_p - a_m) / (2 * h), fd1 = (b_p - b_m) / (2 * h);
          EXPECT_NEAR(x.d[0], fd0, 1e-7 * (1 + std::abs(fd0))) << what;
          EXPECT_NEAR(x.d[1], fd1, 1e-7 * (1 + std::abs(fd1))) << what;
        };
        check(t.pressure, pp.pressure, pm.pressure, tp.pressure, tm.pressure, "p");
        check(t.viscosity, pp.viscosity, pm.viscosity, tp.viscosity, tm.viscosity, "eta");
        check(t.conductivity, pp.conductivity, pm.conductivity, tp.conductivity, tm.conductivity, "kappa");
        check(t.mu, pp.mu, pm.mu, tp.mu, tm.mu, "mu");
        check(t.cooling_rate, pp.cooling_rate, pm.cooling_rate, tp.cooling_rate, tm.cooling_rate, "zeta");
        // nested: d^2 p / d psi d theta
        using DD = Dual<2, Dual<2>>;
        const Dual<2> a = Dual<2>::variable(psi, 0), b = Dual<2>::variable(theta, 1);
        DD p2, z2;
        pressure_and_cooling(s, exp(DD::variable(a, 0)), exp(DD::variable(b, 1)), p2, z2);
        auto dp_dpsi = [&](double ps, double th) {
          Dual<1> p, z;
          pressure_and_cooling(s, exp(Dual<1>::variable(ps, 0)), Dual<1>(std::exp(th)), p, z);
          return p.d[0];
        };
        const double fd = (dp_dpsi(psi, theta + h) - dp_dpsi(psi, theta - h)) / (2 * h);
        EXPECT_NEAR(p2.d[0].d[1], fd, 1e-7 * (1 + std::abs(fd)));
        EXPECT_NEAR(p2.d[0].v, dp_dpsi(psi, theta), 1e-12 * std::abs(dp_dpsi(psi, theta)));
      }
}

// The Sonine closure stays positive where it is used.
TEST(Closures, SonineCoefficientsPositive)
{
  for (double a : {0.99, 0.9, 0.7, 0.5})
    for (double nu : {1e-4, 0.1, 0.3, 0.5, 0.65})
      {
        ClosureSettings s = disks(ClosureKind::sonine, a);
        const Transport<double> t = transport(s, density(nu), 1.0);
        EXPECT_GT(t.viscosity, 0) << a << " " << nu;
        EXPECT_GT(t.conductivity, 0) << a << " " << nu;
        EXPECT_GE(t.mu, 0) << a << " " << nu;
        s.heat_flux_mu = HeatFluxMu::dense;
        const double dense = transport(s, density(nu), 1.0).mu;
        EXPECT_GE(dense, 0) << a << " " << nu;
      }
}

// chi's density slope, d ln chi / d ln nu, against a central difference of chi itself.
TEST(Closures, ContactValueLogSlopeIsChisOwn)
{
  for (const auto &[dim, g] : {std::pair{2, RadialDistribution::henderson}, std::pair{2, RadialDistribution::torquato},
                               std::pair{3, RadialDistribution::carnahan_starling},
                               std::pair{3, RadialDistribution::torquato}})
    {
      ClosureSettings s;
      s.dimension = dim;
      s.radial_distribution = g;
      for (double nu : {1e-3, 0.1, 0.3, 0.45, 0.6, 0.75})
        {
          if (!(nu < maximum_solid_fraction(s) - 0.01) || std::abs(nu - freezing_fraction(dim)) < 1e-3)
            continue;
          const double h = 1e-6 * nu;
          const double fd = nu * (std::log(contact_value(s, nu + h)) - std::log(contact_value(s, nu - h))) / (2 * h);
          EXPECT_NEAR(contact_value_log_slope(s, nu), fd, 1e-7 * (1 + std::abs(fd)))
            << radial_distribution_names.name(g) << " d = " << dim << " nu = " << nu;
        }
    }
}

namespace
{
  // A reduced state (zeta*, nu_kappa*, kappa_k*) of the first-Sonine Enskog gas in d = 3, Garzo-
  // Dufty's forms with c* = 2 a2: only an input to the mu* checks below, which hold for any such
  // rates.
  struct Rates3
  {
    double zeta, nu_kappa, kappa_k;
  };
  Rates3 rates_3d(double alpha, double a2, double phi, double chi)
  {
    const double c = 2 * a2, p_star = 1 + 2 * (1 + alpha) * phi * chi;
    Rates3 r;
    r.zeta = (5.0 / 12.0) * chi * (1 - alpha * alpha) * (1 + 3 * c / 32);
    r.nu_kappa = (chi / 3) * (1 + alpha) * (1 + (33.0 / 16) * (1 - alpha) + (19 - 3 * alpha) * c / 1024);
    r.kappa_k = (2.0 / 3) * (1 + 0.5 * (1 + p_star) * c + 0.6 * phi * chi * (1 + alpha) * (1 + alpha) * (2 * alpha - 1)) /
                (r.nu_kappa - 2 * r.zeta);
    return r;
  }
} // namespace

// The dense mu at d = 3 against Garzo, Tenneti, Subramaniam and Hrenya (J. Fluid Mech. 712, 129,
// 2012), eqs. (7.20)-(7.22) without the gas (gamma = 0, no drag terms), written here in their
// dimensional form: with eta0 = 5 sqrt(m T / pi)/(16 sigma^2), kappa0 = 15 eta0/(4 m), nu0 = n T/eta0,
// zeta = nu0 zeta*, nu_kappa = nu0 nu_kappa*, kappa_k = kappa0 kappa_k*,
//   mu_k = kappa0 nu0 T/n / (nu_kappa - 3 zeta/2) [kappa_k zeta (1 + phi chi'/chi)/(kappa0 nu0) + 2 a2/3
//          + (4/5) phi chi (1 + alpha)(1 + phi chi'/(2 chi))(alpha (alpha - 1) + (a2/6)(16 - 3 alpha + 3 alpha^2))],
//   mu = mu_k [1 + (6/5) phi chi (1 + alpha)].
TEST(Closures, DenseMuInThreeDimensionsIsTheEnskogResult)
{
  ClosureSettings s;
  s.dimension = 3;
  s.radial_distribution = RadialDistribution::carnahan_starling;
  const double sigma = 1.0, m = 1.0, T = 1.7;
  for (double alpha : {0.99, 0.9, 0.7, 0.5})
    for (double a2 : {-0.03, 0.0, 0.3})
      for (double phi : {0.01, 0.1, 0.25, 0.4, 0.5})
        {
          const double chi = contact_value(s, phi), dchi = contact_value_log_slope(s, phi) * chi / phi;
          const Rates3 r = rates_3d(alpha, a2, phi, chi);
          const double n = 6 * phi / (M_PI * sigma * sigma * sigma);
          const double eta0 = 5 * std::sqrt(m * T / M_PI) / (16 * sigma * sigma), kappa0 = 15 * eta0 / (4 * m);
          const double nu0 = n * T / eta0;
          const double zeta = nu0 * r.zeta, nu_kappa = nu0 * r.nu_kappa, kappa_k = kappa0 * r.kappa_k;
          const double mu_k =
            kappa0 * nu0 * T / n / (nu_kappa - 1.5 * zeta) *
            (kappa_k * zeta * (1 + phi * dchi / chi) / (kappa0 * nu0) + 2 * a2 / 3 +
             0.8 * phi * chi * (1 + alpha) * (1 + 0.5 * phi * dchi / chi) *
               (alpha * (alpha - 1) + (a2 / 6) * (16 - 3 * alpha + 3 * alpha * alpha)));
          const double mu = mu_k * (1 + 1.2 * phi * chi * (1 + alpha));
          const double mu_star = heat_flux_mu_star(HeatFluxMu::dense, 3, alpha, a2, phi, chi,
                                                   contact_value_log_slope(s, phi), r.zeta, r.nu_kappa, r.kappa_k);
          EXPECT_NEAR(mu_star * T * kappa0 / n, mu, 1e-12 * std::abs(mu))
            << "alpha " << alpha << " a2 " << a2 << " phi " << phi;
        }
}

// The dense mu of disks, d = 2 written out: mu_k* = 2/(2 nu_kappa* - 3 zeta*) [(1 + s) zeta* kappa_k*
// + a2/2 + (3/8) nu chi (1 + s/2)(1 + alpha)(alpha (alpha - 1) + (a2/6)(14 - 3 alpha + 3 alpha^2))],
// mu* = mu_k* [1 + (3/4) nu chi (1 + alpha)], s = d ln chi/d ln nu; through the closure itself.  Its
// dilute limit is the dilute mu, and at nu = 1e-8 the two agree to 1e-7.
TEST(Closures, DenseMuOfDisksAndItsDiluteLimit)
{
  for (double alpha : {0.99, 0.9, 0.7, 0.5})
    for (SonineA2 a2_model : {SonineA2::cooling, SonineA2::zero})
      for (double nu : {1e-8, 1e-3, 0.1, 0.3, 0.45, 0.6})
        {
          ClosureSettings s = disks(ClosureKind::sonine, alpha);
          s.a2 = a2_model;
          const double a2 = sonine_a2(s), n = density(nu), T = 2.3;
          const double chi = contact_value(s, nu);
          const double slope = nu * (-7.0 / 16 / (1 - 7 * nu / 16) + 2 / (1 - nu)); // Henderson's
          const double zeta = 0.5 * chi * (1 - alpha * alpha) * (1 + 3 * a2 / 16);
          const double nu_kappa =
            0.5 * chi * (1 + alpha) * (0.5 + (15.0 / 8) * (1 - alpha) + (14 - 6 * alpha) * a2 / 512);
          const double p_star = 1 + (1 + alpha) * nu * chi;
          const double kappa_k = 0.5 *
                                 (1 + (1 + p_star) * a2 +
                                  (3.0 / 8) * (1 + alpha) * (1 + alpha) * nu * chi * (2 * alpha - 1 + (1 + alpha) * a2)) /
                                 (nu_kappa - 2 * zeta);
          const double mu_k = 2 / (2 * nu_kappa - 3 * zeta) *
                              ((1 + slope) * zeta * kappa_k + a2 / 2 +
                               (3.0 / 8) * nu * chi * (1 + slope / 2) * (1 + alpha) *
                                 (alpha * (alpha - 1) + (a2 / 6) * (14 - 3 * alpha + 3 * alpha * alpha)));
          const double mu_star = mu_k * (1 + 0.75 * nu * chi * (1 + alpha));
          const double kappa0 = 2 * std::sqrt(T / M_PI);
          s.heat_flux_mu = HeatFluxMu::dense;
          const Transport<double> dense = transport(s, n, T);
          EXPECT_NEAR(dense.mu * n / (T * kappa0), mu_star, 1e-12 * std::abs(mu_star)) << alpha << " " << nu;
          s.heat_flux_mu = HeatFluxMu::dilute;
          const Transport<double> dilute = transport(s, n, T);
          if (nu == 1e-8)
            {
              EXPECT_NEAR(dense.mu / dilute.mu, 1.0, 1e-7) << alpha;
            }
          // everything but mu is the same closure
          EXPECT_EQ(dense.conductivity, dilute.conductivity);
          EXPECT_EQ(dense.viscosity, dilute.viscosity);
          EXPECT_EQ(dense.pressure, dilute.pressure);
          s.heat_flux_mu = HeatFluxMu::none;
          EXPECT_EQ(transport(s, n, T).mu, 0.0);
        }
}

namespace
{
  /// Gauss-Legendre nodes and weights on [a, b] (Newton on P_n).
  void gauss_legendre(int n, double a, double b, std::vector<double> &x, std::vector<double> &w)
  {
    x.assign(n, 0.0);
    w.assign(n, 0.0);
    for (int i = 0; i < n; ++i)
      {
        double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it)
          {
            double p0 = 1, p1 = z;
            for (int k = 2; k <= n; ++k)
              {
                const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
              }
            dp = n * (z * p1 - p0) / (z * z - 1);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16)
              break;
          }
        x[i] = 0.5 * (a + b) + 0.5 * (b - a) * z;
        w[i] = (b - a) / ((1 - z * z) * dp * dp);
      }
  }

  /// Nodes and weights for the integral of f(x) exp(-x^2/(2 s^2)) dx (Gauss-Hermite, Newton on the
  /// orthonormal Hermite functions).
  void gauss_hermite(int n, double s, std::vector<double> &x, std::vector<double> &w)
  {
    x.assign(n, 0.0);
    w.assign(n, 0.0);
    double z = 0;
    for (int i = 0; i < n; ++i)
      {
        if (i == 0)
          z = std::sqrt(2.0 * n + 1) - 1.85575 * std::pow(2.0 * n + 1, -1.0 / 6);
        else if (i == 1)
          z -= 1.14 * std::pow(double(n), 0.426) / z;
        else if (i == 2)
          z = 1.86 * z - 0.86 * x[0];
        else if (i == 3)
          z = 1.91 * z - 0.91 * x[1];
        else
          z = 2 * z - x[i - 2];
        double dp = 0;
        for (int it = 0; it < 200; ++it)
          {
            double p1 = std::pow(M_PI, -0.25), p0 = 0;
            for (int k = 1; k <= n; ++k)
              {
                const double p2 = z * std::sqrt(2.0 / k) * p1 - std::sqrt((k - 1.0) / k) * p0;
                p0 = p1;
                p1 = p2;
              }
            dp = std::sqrt(2.0 * n) * p0;
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-15)
              break;
          }
        x[i] = z;
        w[i] = 2 / (dp * dp);
      }
    // exp(-z^2) with z = x/(sqrt(2) s)
    for (int i = 0; i < n; ++i)
      {
        x[i] *= std::sqrt(2.0) * s;
        w[i] *= std::sqrt(2.0) * s;
      }
  }

  /// The first-Sonine collision moments of the engine's collision rule (particles/engine.cc,
  /// Engine::collide: dv_1 = -(1 + alpha)/2 (g.n) n = -dv_2 for g.n < 0), by quadrature of the
  /// Boltzmann collision integral: velocities in units of sqrt(2 T/m), f = phi (1 + a2 S2(c^2)),
  /// S2(x) = x^2/2 - (d + 2) x/2 + d (d + 2)/8.  mu_p = -int c^p I(f, f) = m[p][0] + a2 m[p][1] to
  /// first order in a2 (p = 2, 4), up to one common factor.  The centre of mass C is Gaussian
  /// (variance 1/4 per component), the relative velocity g = r e_1 by isotropy (r^(d-1) e^(-r^2/2)),
  /// n over the half sphere g.n < 0.
  std::array<std::array<double, 2>, 2> sonine_collision_moments(int d, double alpha)
  {
    std::vector<double> xc, wc, xr, wr, xp, wp, xb, wb;
    gauss_hermite(6, 0.5, xc, wc);
    gauss_legendre(60, 0.0, 12.0, xr, wr);
    gauss_legendre(16, 0.0, 0.5 * M_PI, xp, wp);
    gauss_legendre(16, 0.0, 2 * M_PI, xb, wb);
    struct Normal
    {
      double n[3], w;
    };
    std::vector<Normal> normals;
    if (d == 2)
      for (std::size_t i = 0; i < xp.size(); ++i)
        for (double sign : {-1.0, 1.0})
          normals.push_back({{-std::cos(xp[i]), sign * std::sin(xp[i]), 0}, wp[i]});
    else
      for (std::size_t i = 0; i < xp.size(); ++i)
        for (std::size_t j = 0; j < xb.size(); ++j)
          normals.push_back({{-std::cos(xp[i]), std::sin(xp[i]) * std::cos(xb[j]), std::sin(xp[i]) * std::sin(xb[j])},
                             wp[i] * wb[j] * std::sin(xp[i])});
    auto S2 = [d](double x) { return x * x / 2 - (d + 2) * x / 2.0 + d * (d + 2) / 8.0; };
    std::array<std::array<double, 2>, 2> m{};
    const int nc = int(xc.size());
    const int cells = d == 2 ? nc * nc : nc * nc * nc;
    for (std::size_t ir = 0; ir < xr.size(); ++ir)
      {
        const double r = xr[ir], wr_ = wr[ir] * std::pow(r, d - 1) * std::exp(-r * r / 2);
        for (int ic = 0; ic < cells; ++ic)
          {
            const int idx[3] = {ic % nc, (ic / nc) % nc, ic / (nc * nc)};
            double C[3] = {0, 0, 0}, wC = 1;
            for (int k = 0; k < d; ++k)
              {
                C[k] = xc[idx[k]];
                wC *= wc[idx[k]];
              }
            double c1[3], c2[3];
            for (int k = 0; k < 3; ++k)
              {
                c1[k] = C[k] + (k == 0 ? r / 2 : 0.0);
                c2[k] = C[k] - (k == 0 ? r / 2 : 0.0);
              }
            auto sq = [](const double *v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
            const double x1 = sq(c1), x2 = sq(c2), sonine = S2(x1) + S2(x2);
            for (const Normal &nv : normals)
              {
                const double gn = r * nv.n[0]; // < 0: approaching
                const double f = wC * wr_ * nv.w * (-gn);
                double y1[3], y2[3];
                for (int k = 0; k < 3; ++k)
                  {
                    const double dv = -0.5 * (1 + alpha) * gn * nv.n[k];
                    y1[k] = c1[k] + dv;
                    y2[k] = c2[k] - dv;
                  }
                const double z1 = sq(y1), z2 = sq(y2);
                const double d2 = z1 + z2 - x1 - x2, d4 = z1 * z1 + z2 * z2 - x1 * x1 - x2 * x2;
                m[0][0] -= f * d2;
                m[0][1] -= f * d2 * sonine;
                m[1][0] -= f * d4;
                m[1][1] -= f * d4 * sonine;
              }
          }
      }
    return m;
  }
} // namespace

// The a2 the Sonine closures take, and the (1 + 3 a2/16) of their cooling rate, pinned to the
// engine's own collision rule: the first-Sonine solution of the moment equations with the collision
// integral of Engine::collide's rule computed by quadrature (not van Noije and Ernst's closed form).
// Cooling state: mu_4 = (d + 2)(1 + a2) mu_2 (the scaled distribution stationary); white noise:
// mu_4 = (d + 2) mu_2 (the noise's input to <c^4> is (d + 2) times its input to <c^2> at <c^2> = d/2);
// both to first order in a2.
TEST(Closures, SonineA2IsTheFirstSonineSolutionOfTheCollisionRule)
{
  for (int d : {2, 3})
    for (double alpha : {0.99, 0.9, 0.7, 0.5, 0.3})
      {
        const auto m = sonine_collision_moments(d, alpha);
        const double m20 = m[0][0], m21 = m[0][1], m40 = m[1][0], m41 = m[1][1];
        const double cooling = (m40 - (d + 2) * m20) / ((d + 2) * (m20 + m21) - m41);
        const double white_noise = (m40 - (d + 2) * m20) / ((d + 2) * m21 - m41);
        EXPECT_NEAR(kinetic_theory::sonine_a2_cooling(d, alpha), cooling, 1e-11) << "d = " << d << " alpha " << alpha;
        EXPECT_NEAR(kinetic_theory::sonine_a2_white_noise(d, alpha), white_noise, 1e-11)
          << "d = " << d << " alpha " << alpha;
        // the cooling rate's a2 factor: zeta(a2)/zeta(0) = 1 + a2 m21/m20
        ClosureSettings s = disks(ClosureKind::sonine, alpha);
        s.dimension = d;
        s.radial_distribution = d == 2 ? RadialDistribution::henderson : RadialDistribution::carnahan_starling;
        s.a2 = SonineA2::measured;
        s.measured_a2 = 0.2;
        double p, zeta, zeta0;
        pressure_and_cooling(s, 0.3, 1.0, p, zeta);
        s.measured_a2 = 0.0;
        pressure_and_cooling(s, 0.3, 1.0, p, zeta0);
        EXPECT_NEAR(zeta / zeta0, 1 + 0.2 * m21 / m20, 1e-12) << "d = " << d << " alpha " << alpha;
      }
}

// Wall laws: elastic limits and the energy bookkeeping of the bumpy wall.
TEST(WallLaws, LimitsAndBookkeeping)
{
  const double p = 0.3, T = 2.0, rate = p / T * std::sqrt(T / (2 * M_PI));
  WallModel w;
  w.kind = WallModel::Kind::thermal;
  w.temperature = T;
  // the two-stream level reduces to the Maxwellian one where the wall returns what arrives
  EXPECT_NEAR(wall_fluxes(w, 2, 1.0, p, T, 0.0).energy_into_gas, 0.0, 1e-15); // T_w = T: no flux
  WallModel elastic;
  elastic.restitution = 1.0;
  EXPECT_EQ(wall_fluxes(elastic, 2, 1.0, p, T, 0.0).energy_into_gas, 0.0);
  // the Maxwellian level's formulas
  w.level = elastic.level = WallModel::Level::maxwellian;
  EXPECT_NEAR(wall_fluxes(w, 2, 1.0, p, T, 0.0).energy_into_gas, 0.0, 1e-15);
  w.temperature = 3.0;
  EXPECT_NEAR(wall_fluxes(w, 2, 1.0, p, T, 0.0).energy_into_gas, rate * 1.5 * (3.0 - T), 1e-14);
  w.kind = WallModel::Kind::flat;
  w.restitution = 1.0;
  EXPECT_EQ(wall_fluxes(w, 2, 1.0, p, T, 0.0).energy_into_gas, 0.0);
  w.kind = WallModel::Kind::vibrating;
  w.amplitude = 0.1;
  w.frequency = 10;
  w.restitution = 1.0;
  // slow wall (A w = 1 against thermal speed sqrt(2)): the flat-bounce branch matters a little
  EXPECT_GT(wall_fluxes(w, 2, 1.0, p, T, 0.0).energy_into_gas, 0.0);
  // Stochastic wall = thermal wall at (A w)^2 / 2.
  WallModel st = w, th = w;
  st.kind = WallModel::Kind::stochastic;
  th.kind = WallModel::Kind::thermal;
  th.temperature = 0.5;
  EXPECT_NEAR(wall_fluxes(st, 2, 1.0, p, T, 0.0).energy_into_gas, wall_fluxes(th, 2, 1.0, p, T, 0.0).energy_into_gas,
              1e-15);
  // Bumpy wall: elastic bumps dissipate nothing, so all slip work becomes fluctuation energy
  // (the bump table's quadrature keeps |v| = 1 to rounding).
  WallModel b;
  b.kind = WallModel::Kind::bumpy;
  b.restitution = 1.0;
  const double us = 0.7;
  const auto f = wall_fluxes(b, 2, 1.0, p, T, us);
  EXPECT_GT(f.traction, 0.0);
  EXPECT_NEAR(f.energy_into_gas, us * f.traction, 1e-12 * us * f.traction);
}

// The vibrating-wall energy per hit in its fast-particle limit and its automatic derivative (the
// law against the engine's rule: tests/coupling/test_wall_laws.cc).
TEST(WallLaws, VibratingWallLimitAndDerivative)
{
  // fast particles: the flat-bounce branch vanishes
  // (the flux below c* is c*^2/2T = 5.6e-5 of the hits here)
  EXPECT_NEAR(vibrating_wall_energy_per_hit(1e4, 0.9, 0.5), 0.25 * 1.9 * 1.9 * 0.25 - 0.19 * 1e4, 2e-4);
  // the automatic derivative in T
  const double h = 1e-6;
  const Dual<1> d = vibrating_wall_energy_per_hit(Dual<1>::variable(0.7, 0), 0.8, 1.3);
  const double fd = (vibrating_wall_energy_per_hit(0.7 + h, 0.8, 1.3) - vibrating_wall_energy_per_hit(0.7 - h, 0.8, 1.3)) / (2 * h);
  EXPECT_NEAR(d.d[0], fd, 1e-7);
}

// Sonine a2 = measured: the closure takes the value it is given (a study's particles' a2), and
// refuses to run without one; Jenkins-Richman stays Maxwellian.
TEST(Closures, MeasuredA2IsTheValueGiven)
{
  ClosureSettings s;
  s.kind = ClosureKind::sonine;
  s.a2 = SonineA2::measured;
  EXPECT_THROW(sonine_a2(s), std::invalid_argument);
  s.measured_a2 = 0.335;
  EXPECT_EQ(sonine_a2(s), 0.335);
  s.kind = ClosureKind::jenkins_richman;
  EXPECT_EQ(sonine_a2(s), 0.0);
  EXPECT_EQ(sonine_a2_names.value("measured"), SonineA2::measured);
}
