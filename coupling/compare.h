// The arithmetic of a paired particle/continuum study, without deal.II and
// without files: combining independent replicas, putting the continuum
// profile on the particle data's resolution (the same kernel, the same
// walls), the discrepancy in units of the statistical error, the regions
// where it is significant, and the local Knudsen numbers.  The driver
// (app/study.cc) reads and writes; docs/models.md ("Paired studies") has
// the definitions.
#pragma once

#include "coupling/kernel.h"

#include <limits>
#include <utility>
#include <vector>

namespace granscale::coupling
{
  /// Values with standard errors, point by point.
  struct Series
  {
    std::vector<double> mean, error;
  };

  /// Mean of R independent replicas of a field and its standard error.  The error is
  /// the larger of the replica scatter sqrt(var / R) (for R >= 3; two replicas give too
  /// rough a scatter) and the pooled in-run (block) error sqrt(sum e_k^2) / R, so that
  /// neither an unlucky small scatter nor an underestimated block error can hide a
  /// discrepancy.  Points that are not finite in some replica are NaN.
  Series combine_replicas(const std::vector<std::vector<double>> &values,
                          const std::vector<std::vector<double>> &errors);

  /// Linear interpolation of (x, f) (x increasing) at the points `at`; NaN outside [x0, xn].
  std::vector<double> interpolate(const std::vector<double> &x, const std::vector<double> &f,
                                  const std::vector<double> &at);

  /// The convolution of a profile f(y) given at increasing points y (piecewise linear between them,
  /// zero outside [y_0, y_n], i.e. no mass beyond the walls) with the kernel, at the points `at`:
  /// the continuum field at the resolution of the particle fields.  Exact for piecewise-linear f up
  /// to the quadrature of the kernel (3-point Gauss on pieces of at most 1/16 of its support).
  std::vector<double> smooth_profile(const std::vector<double> &y, const std::vector<double> &f,
                                     const coupling::Kernel &kernel, const std::vector<double> &at);

  /// Difference model - particles in units of the particle data's standard error.
  struct Discrepancy
  {
    std::vector<double> difference; ///< model - particle mean (NaN where either is undefined)
    std::vector<double> z;          ///< difference / error
    /// Maximal intervals [y_first, y_last] of consecutive compared points with |z| > threshold.
    std::vector<std::pair<double, double>> failing;
    double max_abs_z = 0;
    double failing_fraction = 0; ///< of the compared points
    double rms_relative = 0;     ///< rms of difference / |particle mean| over the compared points
    double rms_relative_error = 0; ///< rms of error / |particle mean|: the resolution of rms_relative
    int compared = 0;            ///< points with finite data, model and a positive error
  };

  /// Compare at the points y where `use` is true (or everywhere if it is empty).
  Discrepancy compare(const std::vector<double> &y, const Series &particles, const std::vector<double> &model,
                      double threshold, const std::vector<bool> &use = {});

  /// Mean free path of hard disks (dim 2) or spheres (dim 3) at number density n:
  /// 1 / (sqrt(2) s_d n chi(nu)), s_2 = 2 sigma, s_3 = pi sigma^2, chi the contact value of
  /// common/kinetic_theory.h (Henderson, Carnahan-Starling).
  double mean_free_path(int dim, double sigma, double n);

  /// Local Knudsen number lambda / l along a profile, with the gradient length l the smallest of
  /// n / |n'|, T / |T'| and, if u is given, sqrt(T) / |u'|.  Derivatives by central differences
  /// between the farthest points within `stencil` of y (0: the neighbours), so that noisy
  /// coarse-grained data can be differentiated over the kernel width.  NaN where n or T is not positive.
  std::vector<double> knudsen_number(int dim, double sigma, const std::vector<double> &y,
                                     const std::vector<double> &n, const std::vector<double> &T,
                                     const std::vector<double> &u = {}, double stencil = 0.0);

  /// The Knudsen bands in which every profile comparison is reported separately: the local Knudsen
  /// number of the particle data (knudsen_number) below 0.1 (hydrodynamic: where a Navier-Stokes
  /// closure is meant to hold, and where a study's headline verdict comes from), from 0.1 to 1
  /// (transitional) and from 1 on (kinetic).  A point whose Kn is not finite is in no band.
  enum class KnudsenBand
  {
    hydrodynamic,
    transitional,
    kinetic
  };
  inline constexpr KnudsenBand knudsen_bands[] = {KnudsenBand::hydrodynamic, KnudsenBand::transitional,
                                                  KnudsenBand::kinetic};
  inline constexpr double hydrodynamic_knudsen_limit = 0.1, kinetic_knudsen_limit = 1.0;
  /// "hydrodynamic", "transitional", "kinetic" (the summary.json keys).
  const char *name(KnudsenBand band);
  /// Whether Kn lies in `band` (false for a Kn that is not finite).
  bool in_band(KnudsenBand band, double knudsen);

  /// compare() restricted to the points of `use` (all if empty) whose Knudsen number lies in `band`.
  Discrepancy compare_in_band(const std::vector<double> &y, const Series &particles, const std::vector<double> &model,
                              double threshold, const std::vector<bool> &use, const std::vector<double> &knudsen,
                              KnudsenBand band);

  /// The heights at which f crosses `level` between consecutive points where `use` holds (all if
  /// empty) and f is finite, by linear interpolation, in increasing order.
  std::vector<double> crossings(const std::vector<double> &y, const std::vector<double> &f, double level,
                                const std::vector<bool> &use = {});

  /// The layers at the two ends of the compared range (the points where `use` holds) in which the
  /// normal stresses are anisotropic: a point is anisotropic when |p_yy / p - 1| exceeds `level` and
  /// twice its standard error (errors of p_yy and p combined as if independent); each layer reaches
  /// from its end to its last anisotropic point within the third of the range nearest that end.
  /// `bottom_edge` / `top_edge`: the first point from each end outside its layer (NaN when no point
  /// is outside both); `inside` marks the points between them.  A Navier-Stokes
  /// pressure is isotropic in these flows (u = u(y) has no normal-stress difference), so a layer is
  /// where the wall's kinetic or structural (layering) effects stand out at that level.
  /// The anisotropy level of the studies' wall layers: 1 %, the elastic-limit acceptance level.
  inline constexpr double wall_layer_anisotropy = 0.01;
  struct WallLayers
  {
    double bottom_edge, top_edge;
    std::vector<bool> inside;
  };
  WallLayers wall_layers(const std::vector<double> &y, const Series &pressure_yy, const Series &pressure,
                         const std::vector<bool> &use, double level);

  /// The lowest point of a profile over the points where `use` holds (all if empty) and f is finite.
  /// `interior` when it is neither the first nor the last such point (a temperature minimum with a
  /// rise above it, as in an open vibrated bed); `rise` is the largest value above it divided by
  /// the minimum, `rise_z` that excess over its standard error (from `error`, NaN without errors),
  /// both NaN when the minimum is the last point.
  struct ProfileMinimum
  {
    bool interior = false;
    std::size_t index; ///< of the lowest point in y (y.size() when no point is used)
    double y, value, error, rise, rise_z;
    bool first = false; ///< the lowest is the first point used (a profile rising from there)
  };
  ProfileMinimum profile_minimum(const std::vector<double> &y, const std::vector<double> &f,
                                 const std::vector<double> &error = {}, const std::vector<bool> &use = {});

  /// The seed's T ~ n^(-beta) along a profile above its temperature minimum: a line fitted to ln T
  /// against ln n over the points above `minimum` (where `use` holds and n, T are positive). With
  /// errors, weighted least squares with each point's variance (dT/T)^2 + beta^2 (dn/n)^2 (beta
  /// iterated) and the error scaled by sqrt(chi2 / dof) where that exceeds 1; without, the ordinary
  /// fit and its residual scatter.  `density_span`: the largest n over the smallest among the
  /// points.  NaN (and 0 points) with fewer than 3 points above the minimum (or none found); the
  /// minimum may be the first point (a profile that rises from its first point).
  struct DensityPowerLaw
  {
    double beta = std::numeric_limits<double>::quiet_NaN(), error = std::numeric_limits<double>::quiet_NaN();
    double chi2 = std::numeric_limits<double>::quiet_NaN(), density_span = std::numeric_limits<double>::quiet_NaN();
    int dof = 0, points = 0;
  };
  DensityPowerLaw density_power_law_above(const ProfileMinimum &minimum, const std::vector<double> &n,
                                          const std::vector<double> &T, const std::vector<double> &n_error = {},
                                          const std::vector<double> &T_error = {}, const std::vector<bool> &use = {});

  /// The verdict of a profile comparison: "not compared", "agrees" (at most `failing_fraction`
  /// of its points beyond the threshold) or "fails".
  const char *verdict(const Discrepancy &d, double failing_fraction);

  /// Relative root-mean-square difference of two profiles over the points where `use` holds.
  double rms_relative_difference(const std::vector<double> &a, const std::vector<double> &reference,
                                 const std::vector<bool> &use = {});
} // namespace granscale::coupling
