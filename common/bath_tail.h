// The velocity tail of a gas driven by the Kramers bath (dv/dt = -v / tau_b + sqrt(2 T_b / tau_b)
// eta) in its stationary state, from the balance of the bath's Fokker-Planck operator with the
// collisions' loss term (the gain term left out: a fast particle is made only from a faster one).
// For an isotropic f = exp(-phi(v)) in d dimensions, psi = phi' obeys the Riccati equation
//
//   T_b (psi^2 - psi' - (d - 1) psi / v) - v psi + d = tau_b nu(v),
//
// nu(v) = omega_E <|v - w|> / <|v' - w|> the Enskog collision rate of a particle of speed v among
// Maxwellian partners at the gas's T (omega_E the Enskog frequency at T, the denominator the mean
// relative speed of two thermal particles).  Its solution decaying at large v has
// psi -> [v + sqrt(v^2 + 4 T_b tau_b nu)] / (2 T_b): with nu = nu0 v, the stretched exponential
// exp(-(2/3) sqrt(tau_b nu0 / T_b) v^(3/2)) of van Noije and Ernst (white noise) for v << 4 v*, and
// the bath's own Gaussian exp(-v^2 / (2 T_b)) for v >> 4 v*, v* = nu0 tau_b T_b.  The exponent
// of phi, d ln phi / d ln v, stays between 3/2 and 2 at large v, whatever the scale of nu (a fit
// over a finite range finds a little less, from the prefactors): the exponential tail of the
// cooling state needs that state's similarity term (an antifriction), which no stationary state
// under this bath has.  docs/models.md, "The driven gas's velocity tail".
#pragma once

#include <vector>

namespace granscale::kinetic_theory
{
  struct BathTail
  {
    int dim = 2;
    double temperature = 1;         ///< the gas's granular temperature T (partners' Maxwellian)
    double bath_temperature = 1;    ///< T_b
    double damping_time = 1;        ///< tau_b
    double collision_frequency = 1; ///< Enskog frequency per particle at T
  };

  /// <|v - w|> over a Maxwellian w at T in `dim` dimensions (speed v): v erf(v / sqrt(2 T)) +
  /// sqrt(2 T / pi) exp(-v^2 / (2 T)) in 1D, sqrt(pi T / 2) e^-x [(1 + 2x) I_0(x) + 2x I_1(x)] with
  /// x = v^2 / (4 T) in 2D, sqrt(2 T / pi) exp(-v^2 / (2 T)) + (v + T / v) erf(v / sqrt(2 T)) in 3D.
  double mean_relative_speed(int dim, double v, double T);
  /// Its mean over a thermal v: 2 sqrt(T / pi), sqrt(pi T), 4 sqrt(T / pi).
  double thermal_relative_speed(int dim, double T);

  /// 4 v* / sqrt(2 T): where the bath's Gaussian takes over from the 3/2 law, in the units of the
  /// component histograms (c = v / sqrt(2 T)).
  double bath_tail_crossover(const BathTail &law);

  /// ln P(v_x) of one Cartesian component at the values `v` (all >= 0.5 sqrt(2 T)), up to one
  /// additive constant: the marginal of the isotropic law over the other components.
  std::vector<double> bath_tail_log_density(const BathTail &law, const std::vector<double> &v);
} // namespace granscale::kinetic_theory
