// Constitutive closures of the granular Navier-Stokes equations, selected by
// name at run time: pressure, shear and bulk viscosity, thermal
// conductivity, the extra heat-flux coefficient mu (q = -kappa grad T -
// mu grad n) and the cooling rate zeta (homogeneous gas: dT/dt = -zeta T).
//
// Units: particle mass 1, k_B = 1, lengths in any unit with diameter sigma.
// Formulas and sources: docs/models.md, "Continuum closures"; the elastic
// and dilute limits are checked in tests/continuum/test_closures.cc.
// The functions are templates on the scalar type so that the solvers get
// exact Jacobians through continuum/dual.h.  No deal.II here.
#pragma once

#include "common/kinetic_theory.h"
#include "common/name_table.h"
#include "continuum/dual.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace granscale::continuum
{
  /// The pair correlation at contact chi(nu).
  enum class RadialDistribution
  {
    henderson,         ///< disks: (1 - 7 nu/16)/(1 - nu)^2
    carnahan_starling, ///< spheres: (1 - nu/2)/(1 - nu)^3
    torquato           ///< the above up to freezing, then chi_f (nu_c - nu_f)/(nu_c - nu): diverges at rcp
  };

  /// The closure family.
  enum class ClosureKind
  {
    jenkins_richman, ///< Enskog transport at alpha -> 1, Maxwellian cooling, Fourier heat flux only
    sonine           ///< first-Sonine inelastic kinetic theory with a2 and the mu term
  };

  /// Which a2 enters the Sonine closure (and the cooling rate).
  enum class SonineA2
  {
    cooling,     ///< van Noije-Ernst a2 of the homogeneous cooling state
    white_noise, ///< van Noije-Ernst a2 under white-noise driving
    zero,        ///< Maxwellian: a2 = 0
    measured     ///< ClosureSettings::measured_a2 (a study feeds the particles' pooled a2: a diagnostic)
  };

  /// The -mu grad n heat flux of the Sonine closure.
  enum class HeatFluxMu
  {
    none,   ///< Fourier only
    dilute, ///< the kinetic (dilute-form) mu* with the Enskog chi in zeta*, nu_kappa*, kappa_k*
    dense   ///< the dense Enskog mu of Garzo and Dufty in d dimensions: density slope of chi, collisional transfer
  };

  struct ClosureSettings
  {
    ClosureKind kind = ClosureKind::jenkins_richman;
    RadialDistribution radial_distribution = RadialDistribution::henderson;
    SonineA2 a2 = SonineA2::cooling;
    int dimension = 2;
    double restitution = 0.9;
    double diameter = 1.0;
    /// Sonine closure: the mu grad n heat flux.
    HeatFluxMu heat_flux_mu = HeatFluxMu::dilute;
    /// The a2 of SonineA2::measured.
    double measured_a2 = std::numeric_limits<double>::quiet_NaN();
  };

  inline const NameTable<ClosureKind, 2> closure_names{
    "closure", {{{ClosureKind::jenkins_richman, "jenkins_richman"}, {ClosureKind::sonine, "sonine"}}}};
  inline const NameTable<RadialDistribution, 3> radial_distribution_names{
    "radial distribution",
    {{{RadialDistribution::henderson, "henderson"},
      {RadialDistribution::carnahan_starling, "carnahan_starling"},
      {RadialDistribution::torquato, "torquato"}}}};
  inline const NameTable<HeatFluxMu, 3> heat_flux_mu_names{
    "heat flux mu",
    {{{HeatFluxMu::none, "none"}, {HeatFluxMu::dilute, "dilute"}, {HeatFluxMu::dense, "dense"}}}};
  inline const NameTable<SonineA2, 4> sonine_a2_names{"a2 model",
                                                      {{{SonineA2::cooling, "cooling"},
                                                        {SonineA2::white_noise, "white_noise"},
                                                        {SonineA2::zero, "zero"},
                                                        {SonineA2::measured, "measured"}}}};

  /// Freezing and random-close-packing fractions used by the Torquato form.
  inline double freezing_fraction(int dim) { return dim == 2 ? 0.69 : 0.49; }
  inline double random_close_packing(int dim) { return dim == 2 ? 0.82 : 0.64; }

  /// Largest solid fraction at which chi is finite.
  inline double maximum_solid_fraction(const ClosureSettings &s)
  {
    return s.radial_distribution == RadialDistribution::torquato ? random_close_packing(s.dimension) : 1.0;
  }

  using kinetic_theory::particle_volume;

  namespace detail
  {
    template <typename S>
    S henderson(const S &nu)
    {
      return (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
    }
    template <typename S>
    S carnahan_starling(const S &nu)
    {
      return (1.0 - 0.5 * nu) / ((1.0 - nu) * (1.0 - nu) * (1.0 - nu));
    }
  } // namespace detail

  /// chi(nu); NaN outside the range where the chosen form is finite.
  template <typename S>
  S contact_value(const ClosureSettings &s, const S &nu)
  {
    if (!(value(nu) >= 0.0) || !(value(nu) < maximum_solid_fraction(s)))
      return S(std::numeric_limits<double>::quiet_NaN());
    auto plain = [&](const auto &x) {
      return s.dimension == 2 ? detail::henderson(x) : detail::carnahan_starling(x);
    };
    switch (s.radial_distribution)
      {
        case RadialDistribution::henderson:
          return detail::henderson(nu);
        case RadialDistribution::carnahan_starling:
          return detail::carnahan_starling(nu);
        case RadialDistribution::torquato:
          {
            const double nu_f = freezing_fraction(s.dimension), nu_c = random_close_packing(s.dimension);
            if (value(nu) <= nu_f)
              return plain(nu);
            return plain(nu_f) * (nu_c - nu_f) / (nu_c - nu);
          }
      }
    return S(std::numeric_limits<double>::quiet_NaN());
  }

  /// d ln chi / d ln nu of contact_value (what the dense mu needs); NaN where chi is.
  template <typename S>
  S contact_value_log_slope(const ClosureSettings &s, const S &nu)
  {
    if (!(value(nu) >= 0.0) || !(value(nu) < maximum_solid_fraction(s)))
      return S(std::numeric_limits<double>::quiet_NaN());
    // chi = (1 - b nu)/(1 - nu)^k: henderson b = 7/16, k = 2; carnahan_starling b = 1/2, k = 3
    auto slope = [&](double b, double k) { return -b * nu / (1.0 - b * nu) + k * nu / (1.0 - nu); };
    const bool disks = s.dimension == 2;
    switch (s.radial_distribution)
      {
        case RadialDistribution::henderson:
          return slope(7.0 / 16.0, 2.0);
        case RadialDistribution::carnahan_starling:
          return slope(0.5, 3.0);
        case RadialDistribution::torquato:
          if (value(nu) <= freezing_fraction(s.dimension))
            return disks ? slope(7.0 / 16.0, 2.0) : slope(0.5, 3.0);
          return nu / (random_close_packing(s.dimension) - nu);
      }
    return S(std::numeric_limits<double>::quiet_NaN());
  }

  /// The reduced heat-flux coefficient mu* = n mu / (T kappa0) of the first-Sonine Enskog theory
  /// in d dimensions, from the reduced rates the closure already has (zeta*, nu_kappa*, and the
  /// kinetic conductivity kappa_k*; chi included in each).  dilute: the kinetic part with phi
  /// d ln chi / d phi = 0 and no collisional part,
  ///   mu* = 2 [zeta* kappa_k* + ((d - 1)/d) a2] / (2 nu_kappa* - 3 zeta*);
  /// dense: Garzo and Dufty's Enskog result (docs/models.md, "Closures"),
  ///   mu_k* = 2 / (2 nu_kappa* - 3 zeta*) { (1 + s_chi) zeta* kappa_k* + ((d - 1)/d) a2
  ///           + 3 2^(d-2) (d - 1)/(d (d + 2)) phi chi (1 + s_chi/2)(1 + alpha)
  ///             [alpha (alpha - 1) + (a2/6)(10 + 2 d - 3 alpha + 3 alpha^2)] },
  ///   mu* = mu_k* [1 + 3 2^(d-2)/(d + 2) phi chi (1 + alpha)],   s_chi = d ln chi / d ln phi.
  template <typename S>
  S heat_flux_mu_star(HeatFluxMu kind, int d, double alpha, double a2, const S &phi, const S &chi,
                      const S &s_chi, const S &zeta_star, const S &nu_kappa_star, const S &kappa_k_star)
  {
    const double dd = d;
    const S denominator = 2.0 * nu_kappa_star - 3.0 * zeta_star;
    if (kind == HeatFluxMu::none)
      return S(0.0);
    if (kind == HeatFluxMu::dilute)
      return 2.0 * (zeta_star * kappa_k_star + ((dd - 1.0) / dd) * a2) / denominator;
    const double c = 3.0 * std::pow(2.0, d - 2) / (dd + 2.0);
    const S kinetic = 2.0 *
                      ((1.0 + s_chi) * zeta_star * kappa_k_star + ((dd - 1.0) / dd) * a2 +
                       c * ((dd - 1.0) / dd) * phi * chi * (1.0 + 0.5 * s_chi) * (1.0 + alpha) *
                         (alpha * (alpha - 1.0) + (a2 / 6.0) * (10.0 + 2.0 * dd - 3.0 * alpha + 3.0 * alpha * alpha))) /
                      denominator;
    return kinetic * (1.0 + c * phi * chi * (1.0 + alpha));
  }

  /// The a2 that enters the closure.
  double sonine_a2(const ClosureSettings &s);

  template <typename S>
  struct Transport
  {
    S pressure;       ///< p
    S viscosity;      ///< eta (shear)
    S bulk_viscosity; ///< lambda
    S conductivity;   ///< kappa
    S mu;             ///< q = -kappa grad T - mu grad n
    S cooling_rate;   ///< zeta: the energy equation's sink is (d/2) n T zeta
  };

  /// Pressure and cooling rate in any dimension (what the homogeneous problem needs):
  /// p = n T [1 + 2^(d-1) nu chi (1 + alpha)/2], zeta = (1 - alpha^2)(1 + 3 a2/16) omega / d.
  template <typename S>
  void pressure_and_cooling(const ClosureSettings &s, const S &n, const S &T, S &p, S &zeta)
  {
    using std::sqrt;
    const double a = s.restitution, sigma = s.diameter;
    const S nu = n * particle_volume(s.dimension, sigma);
    const S chi = contact_value(s, nu);
    p = n * T * (1.0 + std::pow(2.0, s.dimension - 1) * nu * chi * 0.5 * (1.0 + a));
    S omega;
    if (s.dimension == 1)
      omega = 2.0 * n * chi * sqrt(T / M_PI);
    else if (s.dimension == 2)
      omega = 2.0 * std::sqrt(M_PI) * n * sigma * chi * sqrt(T);
    else
      omega = 4.0 * std::sqrt(M_PI) * n * sigma * sigma * chi * sqrt(T);
    zeta = (1.0 - a * a) * (1.0 + 3.0 * sonine_a2(s) / 16.0) * omega / double(s.dimension);
  }

  /// All transport coefficients at number density n and temperature T: disks (dimension 2) for
  /// both closures, spheres (dimension 3) for jenkins_richman.  The 2D formulas are those of
  /// shared/reference/kinetic-theory.md section 5; the 3D Enskog ones are the d = 3 case of the
  /// same (Garzo-Dufty) structure at alpha = 1: with eta0 = 5/(16 sigma^2) sqrt(T/pi),
  /// kappa0 = 75/(64 sigma^2) sqrt(T/pi),
  ///   eta = eta0 [(1 + 8 nu chi/5)^2 / chi + 768/(25 pi) nu^2 chi],  lambda = eta0 256/(5 pi) nu^2 chi,
  ///   kappa = kappa0 [(1 + 12 nu chi/5)^2 / chi + 512/(25 pi) nu^2 chi],
  /// i.e. Chapman and Cowling's eta/eta0 = 1/chi + (4/5) b n + 0.7712 (b n)^2 chi (b n = 4 nu, first
  /// Sonine eta0). Elastic limits checked against 2D and 3D Enskog in tests/continuum/test_closures.cc.
  template <typename S>
  Transport<S> transport(const ClosureSettings &s, const S &n, const S &T)
  {
    using std::sqrt;
    if (s.dimension == 3 && s.kind == ClosureKind::jenkins_richman)
      {
        Transport<S> t;
        pressure_and_cooling(s, n, T, t.pressure, t.cooling_rate);
        const double sigma = s.diameter;
        const S nu = n * particle_volume(3, sigma);
        const S chi = contact_value(s, nu);
        const S eta0 = (5.0 / (16.0 * sigma * sigma)) * sqrt(T / M_PI);
        const S kappa0 = (75.0 / (64.0 * sigma * sigma)) * sqrt(T / M_PI);
        const S k_eta = 1.0 + 1.6 * nu * chi, k_kappa = 1.0 + 2.4 * nu * chi;
        t.viscosity = eta0 * (k_eta * k_eta / chi + (768.0 / (25.0 * M_PI)) * nu * nu * chi);
        t.bulk_viscosity = eta0 * (256.0 / (5.0 * M_PI)) * nu * nu * chi;
        t.conductivity = kappa0 * (k_kappa * k_kappa / chi + (512.0 / (25.0 * M_PI)) * nu * nu * chi);
        t.mu = S(0.0);
        return t;
      }
    if (s.dimension != 2)
      throw std::invalid_argument("transport coefficients: jenkins_richman for disks and spheres, sonine for disks "
                                  "(dimension 2) only");
    Transport<S> t;
    pressure_and_cooling(s, n, T, t.pressure, t.cooling_rate);
    const double sigma = s.diameter;
    const S nu = n * particle_volume(2, sigma);
    const S chi = contact_value(s, nu);
    const S eta0 = sqrt(T / M_PI) / (2.0 * sigma);
    const S kappa0 = (2.0 / sigma) * sqrt(T / M_PI);
    if (s.kind == ClosureKind::jenkins_richman)
      {
        // 2D Enskog transport (alpha = 1); the inelasticity enters p and zeta only.
        t.viscosity = eta0 * (1.0 / chi + 2.0 * nu + (1.0 + 8.0 / M_PI) * nu * nu * chi);
        t.bulk_viscosity = eta0 * (16.0 / M_PI) * nu * nu * chi;
        t.conductivity = kappa0 * (1.0 / chi + 3.0 * nu + (9.0 / 4.0 + 4.0 / M_PI) * nu * nu * chi);
        t.mu = S(0.0);
        return t;
      }
    const double a = s.restitution, a2 = sonine_a2(s);
    const S zeta_star = 0.5 * chi * (1.0 - a * a) * (1.0 + 3.0 * a2 / 16.0);
    const S nu_eta = 0.125 * chi * (7.0 - 3.0 * a) * (1.0 + a) * (1.0 - a2 / 32.0);
    const S eta_k = (1.0 - 0.25 * (1.0 + a) * (1.0 - 3.0 * a) * nu * chi) / (nu_eta - 0.5 * zeta_star);
    const S gamma = (8.0 / M_PI) * (1.0 + a) * nu * nu * chi * (1.0 - a2 / 16.0);
    t.viscosity = eta0 * (eta_k * (1.0 + 0.5 * (1.0 + a) * nu * chi) + 0.5 * gamma);
    t.bulk_viscosity = eta0 * gamma;
    const S nu_kappa = 0.5 * chi * (1.0 + a) * (0.5 + (15.0 / 8.0) * (1.0 - a) + (14.0 - 6.0 * a) * a2 / 512.0);
    const S p_star = 1.0 + (1.0 + a) * nu * chi;
    const S kappa_k = 0.5 *
                      (1.0 + (1.0 + p_star) * a2 + (3.0 / 8.0) * (1.0 + a) * (1.0 + a) * nu * chi *
                                                       (2.0 * a - 1.0 + (1.0 + a) * a2)) /
                      (nu_kappa - 2.0 * zeta_star);
    t.conductivity =
      kappa0 * (kappa_k * (1.0 + 0.75 * (1.0 + a) * nu * chi) + (2.0 / M_PI) * (1.0 + a) * nu * nu * chi * (1.0 + 7.0 * a2 / 16.0));
    // mu* from the same reduced rates (docs/models.md: the a2 term from the Chapman-Enskog
    // sources' heat-flux moments, the d = 3 case Garzo-Dufty's 2 [zeta* kappa* + c*/3], c* = 2 a2).
    t.mu = a < 1.0 ? heat_flux_mu_star(s.heat_flux_mu, 2, a, a2, nu, chi, contact_value_log_slope(s, nu), zeta_star,
                                       nu_kappa, kappa_k) *
                       T * kappa0 / n
                   : S(0.0);
    return t;
  }
} // namespace granscale::continuum
