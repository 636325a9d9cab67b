// The seed paper's statistics of a snapshot (positions, velocities in a
// box): the cluster-mass distribution over M equal cells with its Poisson
// reference, the correlation integral C(R) and the correlation dimension
// d2 (cell lists: O(N) pairs per snapshot for R_max << box), the velocity
// distribution's Sonine coefficient a2 and flatness, and the local
// temperature against cell mass T_g(m).  Plain data in, plain data out;
// accumulate over snapshots by calling repeatedly.  No deal.II.
#pragma once

#include "common/bath_tail.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace granscale::coupling
{
  /// Points in a box [0, L)^dim, stored as dim coordinates per point.
  struct PointSet
  {
    int dim = 2;
    std::array<double, 3> box{{1.0, 1.0, 1.0}};
    /// Periodic along each axis (else walls at 0 and box[k]: no pairs across them, points clamped
    /// into the edge boxes).
    std::array<bool, 3> periodic{{true, true, true}};
    std::vector<double> x; ///< size dim * N
    std::size_t size() const { return x.size() / dim; }
  };

  // ------------------------------------------------------------------ cluster masses

  struct ClusterMasses
  {
    int cells_per_side = 0;
    std::vector<double> histogram; ///< counts of cells holding m particles, m = 0, 1, ...
    double mean = 0, variance = 0; ///< of the cell occupation
    std::vector<double> poisson;   ///< the Poisson reference with the same mean, same normalisation
    double chi2 = 0;               ///< (observed - Poisson)^2 / Poisson summed over m with Poisson count >= 5
    int chi2_bins = 0;             ///< bins that entered chi2 (degrees of freedom: chi2_bins - 2)
  };

  /// P(m) over cells_per_side^dim equal cells, accumulated into `out` (histogram added to).
  void cluster_masses(const PointSet &points, int cells_per_side, ClusterMasses &out);
  /// Fill mean, variance, poisson and chi2 from the histogram.
  void finish(ClusterMasses &c);
  /// Add `boxes` times the Poisson law of mean `mean` to c.poisson (a mixture reference).
  void add_poisson_reference(double boxes, double mean, ClusterMasses &c);
  /// chi2 and chi2_bins of the histogram against c.poisson (bins expecting >= 5 boxes).
  void chi2_against_poisson(ClusterMasses &c);

  /// The seed's power law with exponential cut-off, P(m) = A m^(-alpha) exp(-cutoff m), fitted to a
  /// histogram of counts n_m.
  struct PowerLawFit
  {
    double alpha = std::numeric_limits<double>::quiet_NaN();
    double cutoff = std::numeric_limits<double>::quiet_NaN();
    /// Standard errors from the fit's covariance, scaled by sqrt(chi2 / dof) where that exceeds 1
    /// (counts of boxes in one sample and of successive samples are correlated, not Poisson).
    double alpha_error = std::numeric_limits<double>::quiet_NaN();
    double cutoff_error = std::numeric_limits<double>::quiet_NaN();
    /// Goodness of fit: the weighted residual sum and its degrees of freedom (bins - 3);
    /// chi2 / dof near 1 for a power law with cut-off under Poisson noise, far above it otherwise.
    double chi2 = std::numeric_limits<double>::quiet_NaN();
    int dof = 0;
  };

  /// Weighted least squares of log n_m = log A - alpha log m - cutoff m over m in [m_min, m_max]
  /// with n_m > 0, weights n_m (the inverse Poisson variance of log n_m); solved by a QR
  /// decomposition (Eigen). NaN with fewer than four bins.
  PowerLawFit fit_power_law_cutoff(const ClusterMasses &c, int m_min, int m_max);
  /// The same fit over m = 1 .. the largest m with at least `min_count` boxes (noise-limited tail).
  PowerLawFit fit_power_law_cutoff(const ClusterMasses &c, double min_count = 10.0);

  /// Mean local temperature of cells with m particles (m >= 2), T_g(m), over cells_per_side^dim cells.
  struct TemperatureByMass
  {
    std::vector<double> sum_t, count; ///< per m
    std::vector<double> mean() const;
  };
  // ------------------------------------------------------------------ boxes in rows (walled scenes)

  /// Boxes of a walled domain: `cells[k]` equal boxes along axis k, grouped in rows across `axis`
  /// (the walled one; -1: one row).  Per row and occupation m = 0..cap: the number of boxes, and
  /// for m >= 2 the summed local temperature of the boxes, raw and relative to the row's own
  /// temperature in the same snapshot (which removes the stratification of a bed from T_g(m)).
  /// Occupations above `cap` are counted in `dropped`.
  struct BoxStatistics
  {
    std::array<int, 3> cells{{1, 1, 1}};
    int axis = -1, cap = 0, rows = 1;
    std::vector<double> boxes;      ///< rows x (cap + 1)
    std::vector<double> sum_t;      ///< rows x (cap + 1)
    std::vector<double> sum_t_relative; ///< rows x (cap + 1)
    double dropped = 0;
    void reset(const std::array<int, 3> &cells, int axis, int cap, int dim);
    /// Boxes per row.
    double boxes_per_row(int dim) const;
    /// Everything summed over rows: P(m) with the Poisson reference of a mixture of the rows'
    /// means (a stratified ideal gas is Poisson in each row, not overall).
    ClusterMasses pooled_masses(int dim) const;
    /// T_g(m) summed over rows (relative: each box's T over its row's T).
    TemperatureByMass pooled_temperature(bool relative) const;
  };
  /// Add one snapshot (velocities as in add_temperature_by_mass).
  void add_box_statistics(const PointSet &points, const std::vector<double> &v, BoxStatistics &out);

  // ------------------------------------------------------------------ correlation dimension

  struct CorrelationIntegral
  {
    std::vector<double> radii;  ///< log-spaced R
    std::vector<double> pairs;  ///< ordered pairs i != j with |x_i - x_j| < R, summed over snapshots
    double normalisation = 0;   ///< sum over snapshots of N (N - 1)
    std::vector<double> C() const;
  };

  /// Radii log-spaced from r_min to r_max (count values).
  CorrelationIntegral make_correlation_integral(double r_min, double r_max, int count);
  /// Add one snapshot (cell lists with cells >= r_max: O(N) for r_max << box).
  void add_pairs(const PointSet &points, CorrelationIntegral &c);
  /// Slope of log C against log R over [r_lo, r_hi] (least squares) and its standard error from the fit.
  std::array<double, 2> correlation_dimension(const CorrelationIntegral &c, double r_lo, double r_hi);

  /// Slab-conditioned C_dy(y, R): pairs with both points in the slab |x_axis - y| < dy/2.
  void add_pairs_in_slab(const PointSet &points, int axis, double y, double dy, CorrelationIntegral &c);

  // ------------------------------------------------------------------ velocities

  struct VelocityMoments
  {
    double n = 0, s2 = 0, s4 = 0; ///< sums over particles of 1, |v - u|^2, |v - u|^4 (u per snapshot)
    int dim = 2;
    /// a2 = <c^4>/<c^4>_Maxwell - 1 with c^2 = |v-u|^2 / (2T): <|w|^4> d / ((d + 2) <|w|^2>^2) - 1.
    double a2() const;
    /// Flatness <w_x^4>/<w_x^2>^2 of the first Cartesian component (3 for a Gaussian).
    double flatness() const { return fx2 > 0 ? fx4 * n / (fx2 * fx2) : 0.0; }
    double fx2 = 0, fx4 = 0; ///< sums of w_x^2, w_x^4
  };

  void add_velocities(const std::vector<double> &v, int dim, VelocityMoments &m);

  /// Histogram of the Cartesian components c = (v_k - u_k) / sqrt(2 T) (all components pooled,
  /// T of this sample), bins of 0.1 over [-8, 8); `counts` is added to (size 160).
  void add_component_histogram(const std::vector<double> &v, int dim, std::vector<double> &counts);
  constexpr double component_histogram_limit = 8.0;
  constexpr int component_histogram_bins = 160;

  struct TailFit
  {
    /// alpha of the Poisson maximum-likelihood fit of the counts to exp(a - b |c|^alpha) over alpha in
    /// [0.1, 4] (a grid of 0.01, refined by a parabola); NaN where the best lies at an end of that
    /// range (no exponent in it describes the tail: a flat or rising one)
    double exponent = std::nan("");
    /// one standard error of alpha from the deviance profile (where it has risen by max(1, chi2 /
    /// dof)); NaN with the exponent or where the profile never rises that far
    double exponent_error = std::nan("");
    double chi2 = std::nan(""); ///< the best fit's Poisson deviance (a chi-square for large counts)
    int dof = 0;                ///< bins in the range - 3
    /// deviance per degree of freedom (bins - 2) of the best fit with alpha held at 2, 3/2, 1
    double chi2_gaussian = std::nan(""), chi2_stretched = std::nan(""), chi2_exponential = std::nan("");
    int points = 0; ///< bins in the range with counts
  };
  /// Fit the tails |c| in [c_min, c_max] (both signs pooled; every bin, empty ones too, enters with
  /// its Poisson likelihood, so the estimate does not depend on how many samples fill the far bins).
  TailFit fit_tails(const std::vector<double> &counts, double c_min, double c_max);
  /// The expected counts of add_component_histogram's bins, up to one factor, under the driven gas's
  /// stationary tail law (common/bath_tail.h) for the bins with |c| in [c_min, c_max] (0 elsewhere;
  /// c_min >= 1/2, a law of the tail): fit_tails of these gives the exponent the law shows over that
  /// range.
  std::vector<double> bath_tail_counts(const kinetic_theory::BathTail &law, double c_min, double c_max);
  /// The range of |c| that the scenes' tail fits cover (Statistics/Tail fit range).
  struct TailRange
  {
    double min = 1.0, max = 4.0;
  };
  inline TailFit fit_tails(const std::vector<double> &counts, const TailRange &range)
  {
    return fit_tails(counts, range.min, range.max);
  }

  /// The components standardised inside their own box of a `cells` grid by the box's other
  /// particles, added to `counts` (the bins of add_component_histogram): c = (v_i - u) / sqrt(2 T
  /// (1 + 1/(m - 1))), u and T (unbiased, about u) of the other m - 1 particles of a box of m, for
  /// the boxes with m_min <= m <= m_max (m_min >= 4).  Leaving the particle out keeps its own speed
  /// out of its scale, so the tails are not bounded by the box's size; with Gaussian velocities in a
  /// box of m, sqrt(2) c is Student t with d (m - 2) degrees of freedom (local_component_null).
  constexpr int local_tails_smallest_box = 4; ///< a box's other particles give its scale from 3 on
  void add_local_component_histogram(const PointSet &points, const std::vector<double> &v,
                                     const std::array<int, 3> &cells, int m_min, int m_max,
                                     std::vector<double> &counts);
  /// The expected counts of that histogram for Gaussian velocities (any temperature and mean flow per
  /// box) in `boxes[m]` boxes holding m particles (m_min <= m < boxes.size()): per box d m components
  /// of the Student t law above, integrated over each bin.
  std::vector<double> local_component_null(const std::vector<double> &boxes, int dim, int m_min);

  // ------------------------------------------------------------------ intermittency

  /// Flatness <(X - <X>)^4> / <(X - <X>)^2>^2 of the series averaged over m consecutive samples, for
  /// each m in `aggregation` (3 for Gaussian noise at every m; bursts give large values at small m).
  std::vector<double> flatness_against_window(const std::vector<double> &x, const std::vector<int> &aggregation);

  // ------------------------------------------------------------------ temperature against cell mass

  void add_temperature_by_mass(const PointSet &points, const std::vector<double> &v, int cells_per_side,
                               TemperatureByMass &out);
  /// Fit T_g ~ m^(-beta) over [m_min, m_max], each occupation m weighted by its boxes times m - 1
  /// (the inverse variance of ln T_g(m) for Gaussian velocities): returns beta and its standard error
  /// from the weighted residuals (NaN below three occupations with boxes).
  std::array<double, 2> fit_beta(const TemperatureByMass &t, int m_min, int m_max);
} // namespace granscale::coupling
