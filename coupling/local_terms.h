// Which term of the hydrodynamic description fails, and where: the local
// constitutive tests of a profile study.  From one replica's coarse-grained
// particle fields (exact sums of the streaming coarse-graining: density,
// temperature, stresses, velocity and the collisional dissipation density)
// the fluxes the balance laws require are formed, and each closure is
// evaluated at the particles' own local state and gradients:
//   heat flux    q(y) = q_floor - int (D - H) dy  (the energy balance, H = -P_xy u' the viscous heating)
//                against Fourier's  -kappa(n, T) T' - mu(n, T) n'
//   dissipation  D(y) against the cooling term (d/2) n T zeta(n, T)
//   pressure     p(y) = (P_xx + P_yy)/2 against the equation of state p(n, T)
//   shear stress P_xy(y) against Newton's -eta(n, T) u'  (channels)
// Ratios particle / closure per replica, combined over the replicas into a
// mean and an error (their scatter).  Plain C++17 (the closures are
// templates of continuum/closures.h), no deal.II; docs/models.md, "Local
// constitutive tests".
#pragma once

#include "continuum/closures.h"
#include "coupling/compare.h"

#include <string>
#include <vector>

namespace granscale::coupling
{
  /// One replica's fields at the comparison width, on the coarse-graining points (2D disks).
  struct LocalProfiles
  {
    std::vector<double> y, density, temperature, pressure, dissipation;
    std::vector<double> velocity, shear_stress; ///< u_x and P_xy (compressive-positive); empty for a bed
  };

  /// The terms of one replica for one closure.
  struct LocalTerms
  {
    std::vector<double> heat_flux;          ///< q from the energy balance
    std::vector<double> fourier;            ///< -kappa T' - mu n'
    std::vector<double> fourier_mu;         ///< its -mu n' part
    std::vector<double> dissipation;        ///< the particles' D
    std::vector<double> cooling;            ///< (d/2) n T zeta
    std::vector<double> pressure;           ///< the particles' p
    std::vector<double> equation_of_state;  ///< p(n, T)
    std::vector<double> shear_stress;       ///< the particles' P_xy (channels)
    std::vector<double> newton;             ///< -eta u' (channels)
  };

  /// `floor_flux`: the fluctuation-energy flux into the gas at the floor (per unit width); the balance
  /// is integrated from the lowest point up (the coarse-grained dissipation below the floor's plane,
  /// spread there by the kernel, is counted).  Derivatives by central differences between the points
  /// `stencil` apart (as knudsen_number).
  LocalTerms local_terms(const LocalProfiles &p, const continuum::ClosureSettings &closure, double floor_flux,
                         double stencil);

  /// The derivative of f at each y by central differences between the farthest points within
  /// `stencil` (the neighbours at least; one-sided at the ends); NaN where those values are not finite.
  std::vector<double> derivative(const std::vector<double> &y, const std::vector<double> &f, double stencil);

  /// Point-by-point ratio a / b of each replica, combined over the replicas (mean, scatter error;
  /// NaN errors with fewer than 3 replicas).
  Series replica_ratio(const std::vector<std::vector<double>> &a, const std::vector<std::vector<double>> &b);

  /// The factor by which a closure's term must be multiplied to match the particles' over a set of
  /// points: the least-squares slope sum a b / sum b^2 of each replica (robust where a and b cross
  /// zero, weighted to where the term is large), combined over the replicas (mean, scatter error).
  /// NaN where no point of `use` has finite a and b.
  struct Factor
  {
    double value = 0, error = 0;
    int points = 0, replicas = 0;
  };
  Factor least_squares_factor(const std::vector<std::vector<double>> &a, const std::vector<std::vector<double>> &b,
                              const std::vector<bool> &use);

  /// The two-sided quantile of Student's t with `dof` degrees of freedom that has the tail mass of
  /// `gaussian_threshold` standard deviations of a Gaussian (3 -> 0.27 %): a mean of R replicas
  /// with their scatter as error is t-distributed with R - 1 degrees of freedom, so a threshold on
  /// it is this, not the Gaussian one (9.22 for 3 degrees of freedom, 3.0 for many).
  double student_threshold(double gaussian_threshold, int dof);

  /// The test names, in the order of the report and the summary.
  inline constexpr const char *local_test_names[] = {"fourier", "cooling", "equation_of_state", "newton"};
} // namespace granscale::coupling
