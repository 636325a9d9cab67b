// Growth rates of the hydrodynamic Fourier modes of a homogeneous particle
// run, in the scaled units of the linear stability analysis of the cooling
// state (continuum/hcs_dispersion.h): tau = int sqrt(T) dt, and the mode
// amplitudes scaled by the thermal speed.  Input: the scene's
// /timeseries/fourier_modes and temperature (docs/outputs.md).  The method:
// docs/models.md, "Mode growth rates from particles".  No deal.II here.
#pragma once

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

  /// From a run's sample times, temperatures and Fourier-mode rows (2 (1 + dim) dim values per
  /// sample, as the homogeneous scenes write them) of N particles.
  ShearModes shear_modes(const std::vector<double> &time, const std::vector<double> &temperature,
                         const std::vector<double> &fourier_modes, int dim, int particles);

  /// The rate lambda of w(tau') = exp(lambda (tau' - tau)) w(tau) that fits best (least squares over
  /// every pair of samples of a series whose tau differ by the first step of at least `lag`, pooled
  /// over the series): the estimator of a linear mode's rate driven by noise, for growing and decaying
  /// modes alike.  NaN when fewer than 3 pairs exist or the fit has no positive ratio.
  double pooled_rate(const std::vector<double> &tau, const std::vector<std::vector<std::complex<double>>> &series,
                     double lag);
} // namespace granscale::coupling
