// Convection rolls in a walled particle run: the lateral Fourier modes of the
// vertical momentum in horizontal slabs, their mean power over the samples,
// and the part of it that is not the particles' own (uncorrelated) noise: the
// rolls' amplitude per mode and height, comparable with the continuum's
// (continuum/bed_navier_stokes.h).  Drift-invariant: rolls that wander
// sideways keep their power.  docs/models.md, "The vibrated bed in 2D".
// No deal.II here.
#pragma once

#include <cstdint>
#include <vector>

namespace granscale::coupling
{
  /// Sums over samples, per slab j of height `slab` along the walled axis (the last) and lateral
  /// mode m = 1..modes along axis 0 (k_m = 2 pi m / width): power = |sum_i v_i exp(-i k_m x_i)|^2 of
  /// the walled velocity component v of the slab's particles, self = sum_i v_i^2, count = N_slab.
  struct LateralModeSums
  {
    int dim = 2, modes = 0, slabs = 0;
    double width = 1, slab = 1;
    std::vector<double> power; ///< slabs x modes
    std::vector<double> self, count; ///< slabs
    double samples = 0;
    /// Per sample, per mode: the real and imaginary part of the whole bed's J_m = sum_i v_i
    /// exp(-i k_m x_i) (every particle, all heights): the modes' time series (samples x 2 modes).
    std::vector<double> series;

    LateralModeSums() = default;
    LateralModeSums(int dim, int modes, double width, double height, double slab);
    /// One sample of N particles (positions and velocities, N x dim, row-major).
    void add(const std::vector<double> &x, const std::vector<double> &v);
  };

  /// The rolls per slab and mode: the excess power E = <|sum v e^(-ikx)|^2> - <sum v^2> (the pair
  /// terms alone, zero on average for uncorrelated velocities), and the amplitude
  /// A = sqrt(2 max(E, 0)) / (<N> sqrt(T)), T = <sum v^2> / <N>: the rms over x of that mode of the
  /// mean walled velocity, over the thermal speed (for u = a cos(k x) in a uniform slab, a / sqrt(2)
  /// / sqrt(T)).  Slabs without particles have A = 0.
  struct LateralModeProfile
  {
    std::vector<double> y;             ///< slab centres
    std::vector<double> excess, amplitude; ///< slabs x modes
    std::vector<double> particles, temperature; ///< <N> and T per slab
    /// The largest amplitude over the slabs holding at least a tenth of the fullest slab's particles
    /// (the few particles of the dilute top give large, noisy amplitudes) and its slab's centre.
    double roll_amplitude = 0, roll_height = 0;
    int roll_mode = 0;                 ///< and its mode (0: no excess anywhere)
  };
  LateralModeProfile lateral_mode_profile(const LateralModeSums &sums);

  /// The time correlation of each mode of the whole bed, C_m(l) = sum_t Re(J_m(t) J_m(t + l)^*) /
  /// sum_t |J_m(t)|^2 over the pairs of samples l apart, for l = 0 .. lags (at most a quarter of the
  /// samples): 1 at l = 0; for steady rolls it stays near 1, for correlated fluctuations it decays
  /// over their lifetime (the particles' own noise decorrelates within a collision time, so from the
  /// first lag on C counts the correlated flow only).  Rows: lags; columns: modes.
  std::vector<double> lateral_mode_correlation(const LateralModeSums &sums, int lags);

  /// The first lag (in samples, linearly interpolated) at which C_m falls below 1/e; NaN if it does not
  /// within the lags given.
  double correlation_time(const std::vector<double> &correlation, int modes, int mode);
} // namespace granscale::coupling
