// Steady one-dimensional granular hydrodynamics of disks: the vibrated bed
// (hydrostatic and energy balance, u = 0) and the fully developed flow down
// an inclined channel (both momentum balances and the energy balance).
// Finite elements of deal.II in y, Newton's method through SUNDIALS KINSOL
// with the exact Jacobian (continuum/dual.h), unknowns ln n, ln T (and u)
// so that n and T stay positive.  Equations, weak forms and boundary
// conditions: docs/models.md, "Continuum model".
//
// This header has no deal.II in it; steady_1d.cc does.
#pragma once

#include "common/json.h"
#include "continuum/closures.h"
#include "continuum/dual.h"

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granscale::continuum
{
  /// A boundary of the 1D domain and its hydrodynamic boundary condition.
  struct WallModel
  {
    enum class Kind
    {
      thermal,    ///< flux-weighted Maxwellian at T_w: q_in = F (d+1)/2 (T_w - T)
      vibrating,  ///< the seed's zero-amplitude wall v' = -r_w v + (1 + r_w) A w cos(w t)
      stochastic, ///< the seed's stochastic wall: a thermal wall at T_w = (A w)^2 / 2
      flat,       ///< flat, inelastic (r_w), smooth or with tangential restitution r_t (v_t' = r_t v_t)
      open,       ///< no wall: zero heat flux at the (far) end of the domain
      bumpy       ///< fixed disks of diameter d_w at spacing s, restitution r_w: slip traction and energy
    };
    Kind kind = Kind::flat;
    double restitution = 1.0;
    double temperature = 1.0;
    double amplitude = 0.0;
    double frequency = 0.0;
    double bump_diameter = 1.0;
    double bump_spacing = 1.0;
    /// Flat wall: tangential restitution r_t (1: smooth, no traction).
    double tangential = 1.0;
    /// If finite: the energy flux into the gas is this value (per unit length of wall), whatever
    /// the state at the wall, in place of the wall law's; the traction law stays.  The paired
    /// studies feed the flux measured in the particle run this way (`Boundary data = measured`).
    double prescribed_energy_flux = std::numeric_limits<double>::quiet_NaN();
    /// If finite: the wall's traction against the slip is this coefficient times the slip, in
    /// place of the wall law's.  With the traction fixed by the momentum balance (fully developed
    /// channel flow), the coefficient tau / u_s of a measured slip u_s reproduces that slip.
    double prescribed_friction = std::numeric_limits<double>::quiet_NaN();
    /// Weight w of the prescribed data against the wall law's: each prescribed flux is
    /// (1 - w) law + w data.  1 in every problem posed; the solver's continuation in the boundary
    /// data walks it from 0 (the wall law's problem) when it cannot start from the data directly.
    double prescribed_weight = 1.0;
  };

  WallModel::Kind wall_kind_from_name(const std::string &name);
  std::string name(WallModel::Kind kind);

  /// <sin^2 beta> over the contact angles of a bumpy wall (uniform in |beta| < beta_max,
  /// sin beta_max = min(1, s / (sigma + d_w))).
  double bump_sin2(const WallModel &wall, double sigma);

  /// The wall's traction per hit rate and slip, phi = traction / (F u_s): (1 + r_w) <sin^2 beta> for
  /// bumps, 1 - r_t for a flat wall, 0 for the others (they take up no shear).
  double wall_friction_factor(const WallModel &wall, double sigma);

  /// Mean energy gained per hit (normal component; tangential ones are unchanged) at the seed's
  /// zero-amplitude vibrating wall, with the particle engine's rule exactly: c' = r c + (1 + r) W,
  /// W = V cos(phi), the phase phi uniform at the hit, and a flat-wall bounce c' = r c when that
  /// would not send the particle away; incoming speeds c flux-weighted Maxwellian at T.
  /// Phase average in closed form, speed average split at c* = V (1 + r)/r (beyond it the rule
  /// always applies: closed form) and by 24-point Gauss-Legendre in c = c* sin(t) below
  /// (smooth in t).  For V << sqrt(T) it tends to (1 + r)^2 V^2 / 4 - (1 - r^2) T.
  template <typename S>
  S vibrating_wall_energy_per_hit(const S &T, double r, double V)
  {
    using std::exp;
    using std::sqrt;
    const double b = 1.0 + r;
    if (!(V > 0))
      return -(1.0 - r * r) * T;
    if (!(r > 0))
      return 0.25 * b * b * V * V - T; // c' = W^+ ... r = 0 is excluded by the input checks
    const double c_star = V * b / r;
    // beyond c*: <c'^2> = r^2 c^2 + b^2 V^2/2; int_{c*}^inf (c/T) e^{-c^2/2T} g dc
    const S s_star = c_star * c_star / (2.0 * T);
    const S tail = exp(-s_star) * (r * r * 2.0 * T * (s_star + 1.0) + 0.5 * b * b * V * V);
    // below c*: kappa = c/c* = sin t, Phi = pi/2 + t
    static const double x[12] = {0.0640568928626056, 0.1911188674736163, 0.3150426796961634, 0.4337935076260451,
                                 0.5454214713888396, 0.6480936519369755, 0.7401241915785544, 0.8200019859739029,
                                 0.8864155270044010, 0.9382745520027328, 0.9747285559713095, 0.9951872199970214};
    static const double w[12] = {0.1279381953467522, 0.1258374563468283, 0.1216704729278034, 0.1155056680537256,
                                 0.1074442701159656, 0.0976186521041139, 0.0861901615319533, 0.0733464814110803,
                                 0.0592985849154368, 0.0442774388174198, 0.0285313886289337, 0.0123412297999872};
    S body(0.0);
    for (int side = -1; side <= 1; side += 2)
      for (int k = 0; k < 12; ++k)
        {
          const double t = 0.25 * M_PI * (1.0 + side * x[k]); // t in (0, pi/2)
          const double kappa = std::sin(t), root = std::cos(t), phi = 0.5 * M_PI + t;
          const double c = c_star * kappa;
          const double c2 = r * r * c * c + 2.0 * r * b * c * V * root / M_PI +
                            b * b * V * V * (phi - kappa * root) / (2.0 * M_PI);
          // (c/T) e^{-c^2/2T} dc, dc = c* cos(t) dt, dt = (pi/4) w
          body += w[k] * 0.25 * M_PI * (c / T) * exp(-c * c / (2.0 * T)) * c_star * root * c2;
        }
    return 0.5 * (body + tail) - T;
  }

  /// Fluxes through a wall, per unit length of wall, for the gas state at the wall.
  /// F = n_c sqrt(T / 2 pi) is the rate of hits, n_c = p / T the contact density.
  template <typename S>
  struct WallFluxes
  {
    S energy_into_gas; ///< fluctuation energy flux from the wall into the gas
    S traction;        ///< tangential force per length the wall exerts against the slip (>= 0 for slip > 0)
  };

  template <typename S>
  WallFluxes<S> wall_fluxes(const WallModel &w, int dim, double sigma, const S &p, const S &T, const S &slip)
  {
    using std::sqrt;
    WallFluxes<S> f{S(0.0), S(0.0)};
    const S rate = (p / T) * sqrt(T / (2.0 * M_PI));
    const double r = w.restitution;
    switch (w.kind)
      {
        case WallModel::Kind::thermal:
          f.energy_into_gas = rate * (0.5 * (dim + 1)) * (w.temperature - T);
          break;
        case WallModel::Kind::stochastic:
          {
            const double t_w = 0.5 * std::pow(w.amplitude * w.frequency, 2);
            f.energy_into_gas = rate * (0.5 * (dim + 1)) * (t_w - T);
            break;
          }
        case WallModel::Kind::vibrating:
          {
            f.energy_into_gas = rate * vibrating_wall_energy_per_hit(T, r, w.amplitude * w.frequency);
            break;
          }
        case WallModel::Kind::flat:
          {
            // per hit the normal part loses (1 - r_w^2) <c_n^2>/2 = (1 - r_w^2) T (flux-weighted)
            f.energy_into_gas = -rate * (1.0 - r * r) * T;
            const double rt = w.tangential;
            if (rt != 1.0)
              {
                // each tangential part loses (1 - r_t^2) <v_t^2>/2, <v_t^2> = T + u_s^2 along the slip and
                // T across it, and the wall takes (1 - r_t) u_s of momentum, whose work on the slip stays
                // in the gas's fluctuations
                f.traction = (1.0 - rt) * rate * slip;
                f.energy_into_gas +=
                  slip * f.traction - rate * (0.5 * (1.0 - rt * rt) * ((dim - 1) * T + slip * slip));
              }
            break;
          }
        case WallModel::Kind::open:
          break;
        case WallModel::Kind::bumpy:
          {
            const double s2 = bump_sin2(w, sigma), c2 = 1.0 - s2;
            f.traction = (1.0 + r) * s2 * rate * slip;
            const S loss = 0.5 * (1.0 - r * r) * ((T + slip * slip) * s2 + 2.0 * T * c2);
            f.energy_into_gas = slip * f.traction - rate * loss;
            break;
          }
      }
    // at w = 1 (every posed problem) the data alone, as before the continuation existed: bitwise
    // the same solves, and the law need not even be finite there
    const double lambda = w.prescribed_weight;
    if (std::isfinite(w.prescribed_friction))
      f.traction = lambda == 1.0 ? w.prescribed_friction * slip
                                 : (1.0 - lambda) * f.traction + lambda * w.prescribed_friction * slip;
    if (std::isfinite(w.prescribed_energy_flux))
      f.energy_into_gas = lambda == 1.0 ? S(w.prescribed_energy_flux)
                                        : (1.0 - lambda) * f.energy_into_gas + S(lambda * w.prescribed_energy_flux);
    return f;
  }

  /// A manufactured solution for the convergence test: ln n, ln T, u and their
  /// y-derivatives at y (as Dual<1> numbers in y).
  using ManufacturedSolution = std::function<std::array<Dual<1>, 3>(double y)>;

  struct Steady1dSettings
  {
    enum class Problem
    {
      vibrated_bed,
      inclined_channel
    };
    Problem problem = Problem::vibrated_bed;
    ClosureSettings closure;
    double gravity = 1.0;
    /// Bed: angle of the tilted plane, g_y = g sin(theta) (90: vertical).
    /// Channel: inclination phi, g_x = g sin(phi), g_y = g cos(phi).
    double inclination_degrees = 90.0;
    double height = 50.0;          ///< domain [0, H]
    double mass_per_width = 20.0;  ///< integral of n over y (particles per unit width)
    WallModel bottom, top;

    // numerics
    int degree = 2;
    int cells = 64;
    double grading = 1.0; ///< ratio of the largest to the smallest cell (refined toward the walls)
    double tolerance = 1e-10; ///< scaled residual (each row over its magnitude)
    int max_newton_iterations = 60;
    std::string continuation = "auto"; ///< auto | none | mass | restitution | boundary
    double continuation_start = 0.0;   ///< start value (0: a dilute mass, r = 0.99, or weight 0)
    int max_continuation_steps = 100;
    int output_points_per_cell = 4;
    bool quiet = true;

    /// Tests only: solve the problem whose exact solution this is (manufactured solutions).
    ManufacturedSolution manufactured;
  };

  struct Steady1dSolution
  {
    bool converged = false;
    std::string message;
    // profiles at output points
    std::vector<double> y, n, nu, T, u, p, q, eta, kappa, mu;
    unsigned int dofs = 0, cells = 0;
    unsigned int newton_iterations = 0;    ///< summed over all solves
    unsigned int continuation_steps = 0;   ///< successful continuation steps (0: solved directly)
    double residual = 0;                   ///< final scaled max-norm residual
    double wall_seconds = 0;
    double mass = 0;
    double energy_in_bottom = 0, energy_out_top = 0, dissipation = 0, viscous_heating = 0;
    double shear_traction_bottom = 0;
    /// Resolution check: the largest amount by which ln n or ln T at an output point leaves the
    /// range of its cell's end values, and where (0 for profiles monotone within each cell; above
    /// ln 10 the state is under-resolved there: more cells).
    double log_overshoot = 0, log_overshoot_y = 0;
    /// A converged state whose log_overshoot exceeds ln 10 (a decade).
    bool under_resolved() const { return converged && log_overshoot > std::log(10.0); }
    /// "under-resolved near y = ... (...)" for the report lines, empty if it is not.
    std::string resolution_warning() const
    {
      return under_resolved() ? "under-resolved near y = " + std::to_string(log_overshoot_y) +
                                  " (ln n or ln T leaves its cell's range by " + std::to_string(log_overshoot) + ")"
                              : std::string();
    }
    /// Manufactured-solution runs: L2 errors of ln n, ln T and u.
    std::array<double, 3> l2_error{{0, 0, 0}};
  };

  /// Solve; never throws for a non-converging solve (converged = false, message says why),
  /// throws std::invalid_argument for impossible settings.
  Steady1dSolution solve_steady_1d(const Steady1dSettings &s);

  /// Largest difference between the exact (automatic) Jacobian and central finite differences
  /// at a perturbed initial state, relative to the largest entry of its column (a test of the Jacobian).
  double jacobian_error_against_finite_differences(const Steady1dSettings &s);

  /// Solve and write summary.json, profiles.h5 and profiles.vtu into `output_dir` ("" : nothing).
  JsonObject run_steady_1d(const Steady1dSettings &s, const std::string &output_dir);
  /// Write a solution as run_steady_1d does; returns the summary.
  JsonObject write_steady_1d(const Steady1dSettings &s, const Steady1dSolution &sol, const std::string &output_dir);
} // namespace granscale::continuum
