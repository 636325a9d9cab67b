// The linearised granular Navier-Stokes equations about the homogeneous
// cooling state (HCS): the growth rates of the shear and the longitudinal
// (heat and sound) modes of a Fourier mode of wavenumber k, and the critical
// wavenumbers below which they grow.  Derivation and conventions:
// docs/models.md, "Linear stability of the homogeneous cooling state".
//
// The rates are in the scaled time tau with d tau = sqrt(T(t)) dt (T in units
// of the mass times a squared speed, so tau has units of a length), and the
// fields are scaled by the cooling state: rho = dn/n, w = du/sqrt(T),
// theta = dT/T.  In these variables the linear equations are autonomous,
// since every transport coefficient and the cooling rate are proportional to
// sqrt(T).  No deal.II here.
#pragma once

#include "continuum/closures.h"

#include <array>
#include <complex>

namespace granscale::continuum
{
  /// The coefficients of the linear problem at number density n (T = 1).
  struct HcsCoefficients
  {
    double number_density = 0;
    double reduced_pressure = 0; ///< p* = p/(n T)
    double pressure_slope = 0;   ///< p_n = d ln p / d ln n at fixed T
    double cooling_rate = 0;     ///< zeta* = zeta / sqrt(T)
    double cooling_slope = 0;    ///< zeta_n = d ln zeta / d ln n at fixed T
    double viscosity = 0;        ///< eta* = eta / sqrt(T)
    double bulk_viscosity = 0;   ///< lambda* = lambda / sqrt(T)
    double conductivity = 0;     ///< kappa* = kappa / sqrt(T)
    double mu = 0;               ///< mu* = mu / T^(3/2)
    int dimension = 2;
  };

  HcsCoefficients hcs_coefficients(const ClosureSettings &closure, double number_density);

  /// Growth rate of a transverse velocity mode: zeta*/2 - eta* k^2 / n.
  double hcs_shear_rate(const HcsCoefficients &c, double k);

  /// The real 3x3 matrix of the longitudinal modes, acting on (rho, v, theta) with
  /// rho(x) = rho cos(k x), du_parallel(x) = -v sqrt(T) sin(k x), dT/T = theta cos(k x).
  std::array<std::array<double, 3>, 3> hcs_longitudinal_matrix(const HcsCoefficients &c, double k);

  /// Its three eigenvalues, largest real part first.
  std::array<std::complex<double>, 3> hcs_longitudinal_rates(const HcsCoefficients &c, double k);

  /// The eigenvector (rho, v, theta) of a real eigenvalue of the longitudinal matrix, scaled so that
  /// its largest entry has modulus 1.
  std::array<double, 3> hcs_longitudinal_mode(const HcsCoefficients &c, double k, double rate);

  /// The left eigenvector l of a real eigenvalue (l . A = rate l), scaled so that l . r = 1 for the
  /// eigenvector r of hcs_longitudinal_mode: l . (rho, v, theta) of any state is the amplitude of that
  /// mode in it (the other two modes' eigenvectors are orthogonal to l).
  std::array<double, 3> hcs_longitudinal_left_mode(const HcsCoefficients &c, double k, double rate);

  /// k_perp = sqrt(n zeta* / (2 eta*)): shear modes with k < k_perp grow (in scaled units).
  double hcs_shear_critical_wavenumber(const HcsCoefficients &c);

  /// The largest k at which a longitudinal mode grows (the heat mode's critical wavenumber),
  /// found by bisection on the largest real part; 0 if none grows at any k.
  double hcs_longitudinal_critical_wavenumber(const HcsCoefficients &c);
} // namespace granscale::continuum
