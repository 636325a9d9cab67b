// Growth rates of the hydrodynamic Fourier modes of a homogeneous particle
// run, in the scaled units of the linear stability analysis of the cooling
// state (continuum/hcs_dispersion.h): tau = int sqrt(T) dt, and the mode
// amplitudes scaled by the thermal speed.  Input: the scene's
// /timeseries/fourier_modes and temperature (docs/outputs.md).  The method:
// docs/models.md, "Mode growth rates from particles".  No deal.II here.
#pragma once

#include <array>
#include <complex>
#include <vector>

namespace granscale::coupling
{
  /// The scaled time and the scaled transverse momentum modes of one run.
  struct ShearModes
  {
    std::vector<double> tau;                               ///< int sqrt(T) dt from the first sample
    std::vector<std::vector<std::complex<double>>> series; ///< one per (axis a, component b != a): j_b(k_a)/(N sqrt(T))
  };

  /// Values per sample of the scenes' Fourier-mode rows: per axis the density and the dim momentum
  /// components (Re, Im each), then per axis the energy sum |v|^2 exp(-i k.x) (Re, Im).
  constexpr int fourier_row_size(int dim) { return 2 * (2 + dim) * dim; }

  /// From a run's sample times, temperatures and Fourier-mode rows (fourier_row_size values per
  /// sample, as the homogeneous scenes write them) of N particles.
  ShearModes shear_modes(const std::vector<double> &time, const std::vector<double> &temperature,
                         const std::vector<double> &fourier_modes, int dim, int particles);

  /// The scaled longitudinal modes of one run, per axis a at k_a, in the variables (rho, v, theta) of
  /// the linear problem (continuum/hcs_dispersion.h, where rho cos(k x), -v sqrt(T) sin(k x) and
  /// theta cos(k x) are the relative density, the longitudinal velocity and the relative
  /// temperature): rho = n_k / N, v = -i j_a(k_a) / (N sqrt(T)) and, to linear order in the
  /// fluctuations, theta = e_k / (N d T) - n_k / N, with n_k, j, e_k the density, momentum and energy
  /// sums of the rows.
  struct LongitudinalModes
  {
    std::vector<double> tau;                                            ///< as ShearModes::tau
    std::vector<std::array<std::vector<std::complex<double>>, 3>> axes; ///< per axis: rho, v, theta
  };
  LongitudinalModes longitudinal_modes(const std::vector<double> &time, const std::vector<double> &temperature,
                                       const std::vector<double> &fourier_modes, int dim, int particles);

  /// Per axis the amplitude l . (rho, v, theta) of the mode whose left eigenvector is l (for the
  /// heat mode, continuum::hcs_longitudinal_left_mode): the series pooled_rate reads its rate from.
  std::vector<std::vector<std::complex<double>>> projected_modes(const LongitudinalModes &m,
                                                                 const std::array<double, 3> &left);

  /// The rate lambda of w(tau') = exp(lambda (tau' - tau)) w(tau) that fits best (least squares over
  /// every pair of samples of a series whose tau differ by the first step of at least `lag`, pooled
  /// over the series): the estimator of a linear mode's rate driven by noise, for growing and decaying
  /// modes alike.  NaN when fewer than 3 pairs exist or the fit has no positive ratio.
  double pooled_rate(const std::vector<double> &tau, const std::vector<std::vector<std::complex<double>>> &series,
                     double lag);
} // namespace granscale::coupling
