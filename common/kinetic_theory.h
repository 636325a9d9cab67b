// Kinetic-theory reference values for smooth inelastic hard particles (m = 1,
// k_B = 1), as collected in shared/reference/kinetic-theory.md sections 2-4.
// Each formula here is checked by tests/particles against the particle
// engine (equation of state, collision frequency, Haff's law, bath balance);
// see docs/validation.md.
#pragma once

#include <cmath>
#include <stdexcept>

namespace granscale::kinetic_theory
{
  /// Volume of one particle of diameter sigma: sigma, pi sigma^2/4, pi sigma^3/6.
  inline double particle_volume(int dim, double sigma)
  {
    switch (dim)
      {
        case 1:
          return sigma;
        case 2:
          return M_PI * sigma * sigma / 4.0;
        case 3:
          return M_PI * sigma * sigma * sigma / 6.0;
      }
    throw std::invalid_argument("dimension must be 1, 2 or 3");
  }

  /// The seed's stochastic wall (velocities after a hit drawn with the vibrating wall's speed scale
  /// A w) is a thermal wall at T_w = (A w)^2 / 2.  The particle walls and the continuum's wall laws
  /// both take it from here.
  inline double stochastic_wall_temperature(double amplitude, double frequency)
  {
    return 0.5 * (amplitude * frequency) * (amplitude * frequency);
  }

  /// Pair correlation at contact: exact for rods, Henderson for disks,
  /// Carnahan-Starling for spheres.
  inline double contact_value(int dim, double nu)
  {
    switch (dim)
      {
        case 1:
          return 1.0 / (1.0 - nu);
        case 2:
          return (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
        case 3:
          return (1.0 - 0.5 * nu) / std::pow(1.0 - nu, 3);
      }
    throw std::invalid_argument("dimension must be 1, 2 or 3");
  }

  /// Enskog compressibility factor p / (n T) = 1 + 2^(d-1) nu chi (1 + alpha)/2.
  inline double compressibility_factor(int dim, double nu, double alpha = 1.0)
  {
    return 1.0 + std::pow(2.0, dim - 1) * nu * contact_value(dim, nu) * 0.5 * (1.0 + alpha);
  }

  /// Kolafa-Labik-Malijevsky equation of state of elastic hard spheres,
  /// Z = (1 + eta + eta^2 - (2/3) eta^3 (1 + eta)) / (1 - eta)^3, accurate to
  /// about 1e-4 in the fluid: the reference that exposes the 0.26 % error of
  /// Carnahan-Starling at eta = 0.3.
  inline double compressibility_factor_klm(double eta)
  {
    return (1.0 + eta + eta * eta - (2.0 / 3.0) * eta * eta * eta * (1.0 + eta)) / std::pow(1.0 - eta, 3);
  }

  /// Enskog per-particle collision frequency at temperature T, diameter sigma.
  inline double collision_frequency(int dim, double number_density, double nu, double T, double sigma = 1.0)
  {
    const double chi = contact_value(dim, nu);
    switch (dim)
      {
        case 1:
          return 2.0 * number_density * chi * std::sqrt(T / M_PI);
        case 2:
          return 2.0 * std::sqrt(M_PI) * number_density * sigma * chi * std::sqrt(T);
        case 3:
          return 4.0 * std::sqrt(M_PI) * number_density * sigma * sigma * chi * std::sqrt(T);
      }
    throw std::invalid_argument("dimension must be 1, 2 or 3");
  }

  /// van Noije-Ernst first-Sonine a2 of the homogeneous cooling state.
  inline double sonine_a2_cooling(int dim, double a)
  {
    return 16.0 * (1.0 - a) * (1.0 - 2.0 * a * a) / (9.0 + 24.0 * dim - a * (41.0 - 8.0 * dim) + 30.0 * a * a * (1.0 - a));
  }

  /// van Noije-Ernst first-Sonine a2 under white-noise driving.
  inline double sonine_a2_white_noise(int dim, double a)
  {
    return 16.0 * (1.0 - a) * (1.0 - 2.0 * a * a) /
           (73.0 + 56.0 * dim - 3.0 * a * (35.0 + 8.0 * dim) + 30.0 * a * a * (1.0 - a));
  }

  /// Haff's law in collisions per particle tau = 2 C / N:
  /// d ln T / d tau = -(1 - alpha^2)(1 + 3 a2 / 16) / d.
  inline double haff_slope_per_collision(int dim, double alpha, double a2)
  {
    return -(1.0 - alpha * alpha) * (1.0 + 3.0 * a2 / 16.0) / dim;
  }

  /// Steady temperature of a homogeneous gas in a Kramers bath applied as
  /// Ornstein-Uhlenbeck kicks every dt: the energy balance
  ///   g (T_b - T) = zeta(T) T,  zeta = (1 - alpha^2)(1 + 3 a2/16) omega(T) / d,
  /// with g = (1 - exp(-2 dt / tau_b)) / dt (-> 2 / tau_b as dt -> 0, the
  /// continuous bath), solved by Newton's method in x = sqrt(T).
  inline double kramers_steady_temperature(int dim, double number_density, double nu, double alpha,
                                           double bath_temperature, double damping_time, double kick_interval,
                                           double a2 = 0.0, double sigma = 1.0)
  {
    const double g = kick_interval > 0 ? (1.0 - std::exp(-2.0 * kick_interval / damping_time)) / kick_interval
                                       : 2.0 / damping_time;
    const double omega1 = collision_frequency(dim, number_density, nu, 1.0, sigma);
    const double c = (1.0 - alpha * alpha) * (1.0 + 3.0 * a2 / 16.0) * omega1 / dim;
    // f(x) = c x^3 + g x^2 - g T_b
    double x = std::sqrt(bath_temperature);
    for (int it = 0; it < 100; ++it)
      {
        const double f = c * x * x * x + g * x * x - g * bath_temperature;
        const double df = 3.0 * c * x * x + 2.0 * g * x;
        const double step = f / df;
        x -= step;
        if (std::abs(step) < 1e-15 * x)
          break;
      }
    return x * x;
  }
} // namespace granscale::kinetic_theory
