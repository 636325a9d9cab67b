// The continuum's boundary fluxes, one home for every wall kind: the traction
// and the fluctuation-energy flux a wall exerts on the gas, for the gas state
// at the wall.  Each law is the flux-weighted average of the particle
// engine's own wall rule (particles/walls.h) over the arriving half of a
// Maxwellian with the wall's temperature and slip; tests/particles/
// test_wall_rules.cc holds each against a Monte Carlo of the engine's wall
// code.  Shared by the steady and the transient solvers; no deal.II here.
// Derivations: docs/models.md, "Wall laws".
#pragma once

#include "common/kinetic_theory.h"
#include "common/name_table.h"

#include <cmath>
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
      thermal,    ///< flux-weighted Maxwellian at T_w: q_in = F [(d+1)/2 (T_w - T) + u_s^2 / 2], traction F u_s
      vibrating,  ///< the seed's zero-amplitude wall v' = -r_w v + (1 + r_w) A w cos(w t)
      stochastic, ///< the seed's stochastic wall: a thermal wall at T_w = (A w)^2 / 2
      flat,       ///< flat, inelastic (r_w), smooth or with tangential restitution r_t (v_t' = r_t v_t)
      open,       ///< no wall: zero heat flux at the (far) end of the domain
      bumpy,      ///< fixed disks of diameter d_w at spacing s, restitution r_w: the engine's rule averaged over the
                  ///< arriving flux (BumpTable)
      vibrating_limit ///< the A -> 0 limit at fixed A w of a floor moving as A (1 + sin(w t)): the engine's
                      ///< bounce sequence on the moving floor averaged over the entry phase (VibratingLimitTable)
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
    /// If finite: the temperature held at this end of the domain (a Dirichlet condition) in place
    /// of the law's energy flux, which then follows from the energy balance.  The steady solver's
    /// bulk problems posed between the edges of the walls' Knudsen layers use it (`Boundary data
    /// = layer_edges`, docs/models.md); the other solvers refuse it.
    double prescribed_temperature = std::numeric_limits<double>::quiet_NaN();
    /// A temperature is held at this end (prescribed_temperature set).
    bool holds_temperature() const { return !std::isnan(prescribed_temperature); }
    /// Weight w of the prescribed data against the wall law's: each prescribed flux is
    /// (1 - w) law + w data.  1 in every problem posed; the solver's continuation in the boundary
    /// data walks it from 0 (the wall law's problem) when it cannot start from the data directly.
    double prescribed_weight = 1.0;
    /// How the gas's state at the wall enters the law (docs/models.md, "Wall laws"): `maxwellian`, one
    /// Maxwellian at the local T arrives; `two_stream`, the local n, T are those of the arriving
    /// half-Maxwellian at T_in together with what the wall's rule sends back, so T_in is solved for
    /// (thermal, stochastic and smooth flat walls; the others keep the Maxwellian level).
    enum class Level
    {
      maxwellian,
      two_stream
    };
    Level level = Level::two_stream; ///< the default of every parameter file's `Wall law` too
  };

  inline const NameTable<WallModel::Level, 2> wall_law_level_names{
    "wall law level", {{{WallModel::Level::maxwellian, "maxwellian"}, {WallModel::Level::two_stream, "two_stream"}}}};


  inline const NameTable<WallModel::Kind, 7> wall_kind_names{"wall kind",
                                                             {{{WallModel::Kind::thermal, "thermal"},
                                                               {WallModel::Kind::vibrating, "vibrating"},
                                                               {WallModel::Kind::vibrating_limit, "vibrating_limit"},
                                                               {WallModel::Kind::stochastic, "stochastic"},
                                                               {WallModel::Kind::flat, "flat"},
                                                               {WallModel::Kind::open, "open"},
                                                               {WallModel::Kind::bumpy, "bumpy"}}}};

  /// The engine's bump rule averaged over the launch point, per direction of arrival.  A particle
  /// crosses the plane of the bumps' tops (y = R above their centres, R = (sigma + d_w)/2) downwards
  /// with unit speed at angle theta below the horizontal (theta in (0, pi), velocity (cos theta,
  /// -sin theta)), at a point uniform over one spacing; it bounces off the bumps, v' = v - (1 + r_w)
  /// (v.n) n, as often as it meets one, until it crosses that plane upwards.  Without gravity inside
  /// the layer (its flight there is short against the mean free time) and without the TC model,
  /// the outcome scales with the speed, so these per-direction means (at nodes of a composite
  /// Gauss-Legendre rule in theta, weights included) determine the fluxes of any arriving
  /// distribution.  Computed once per (s / R, r_w) by tracing the bounces exactly (wall_laws.cc).
  struct BumpTable
  {
    std::vector<double> theta, weight;
    std::vector<double> dvx, dvy; ///< mean velocity change per arriving particle of unit speed
    std::vector<double> dv2;      ///< mean change of |v|^2
    std::vector<double> hits;     ///< mean number of bump contacts
  };

  /// The table for spacing / R and restitution r_w (cached; thread-safe).
  const BumpTable &bump_table(double spacing_over_reach, double restitution);

  /// The vibrating_limit floor's energy gain per hit in units of (A w)^2 against the arrival speed
  /// x = c / (A w): g(x) = <u'^2 - x^2> / 2 over the uniform phase at which the particle enters the
  /// band the floor sweeps, u' from the engine's own rule (particles::vibrating_limit_bounce: every
  /// bounce on the moving floor until the particle leaves the band), at 2048 midpoint phases per
  /// node.  Beyond x_single = (2 + r) / r a particle leaves after one hit faster than the floor can
  /// follow, the contact phase is flux-weighted, (x + cos phi) / x, and g is exactly
  /// -(1 - r^2) x^2 / 2 + r (1 + r) / 2 + (1 + r)^2 / 4; the nodes cover [0, x_single]. Built once
  /// per restitution (about 0.5 s), then shared.
  struct VibratingLimitTable
  {
    double restitution, x_single;
    std::vector<double> x, g;
    /// The closed form beyond x_single: g = single_constant - single_quadratic x^2.
    double single_constant() const
    {
      const double r = restitution;
      return 0.5 * r * (1.0 + r) + 0.25 * (1.0 + r) * (1.0 + r);
    }
    double single_quadratic() const { return 0.5 * (1.0 - restitution * restitution); }
  };
  const VibratingLimitTable &vibrating_limit_table(double restitution);

  /// Mean energy gained per hit at the vibrating_limit floor (velocity scale V = A w) by arrivals
  /// from the flux-weighted Maxwellian at T: V^2 int P(x) g(x) dx, P(x) = (x / theta)
  /// exp(-x^2 / (2 theta)), theta = T / V^2, with g linear between the table's nodes (each segment
  /// in closed form, so any theta is integrated exactly for that interpolant) and the closed form
  /// beyond x_single.
  template <typename S>
  S vibrating_limit_energy_per_hit(const S &T, double r, double V)
  {
    using std::erfc;
    using std::exp;
    using std::sqrt;
    const VibratingLimitTable &t = vibrating_limit_table(r);
    const S theta = T / (V * V);
    const S root = sqrt(2.0 * theta), half_pi_theta = sqrt(0.5 * M_PI * theta);
    // int (x/theta) e^{-x^2/2theta} dx = -E(x); int (x^2/theta) e^{-x^2/2theta} dx = -x E(x) + sqrt(pi theta / 2) erf
    S sum(0.0);
    S e_prev(1.0), erf_prev(0.0);
    for (std::size_t i = 0; i + 1 < t.x.size(); ++i)
      {
        const double x0 = t.x[i], x1 = t.x[i + 1];
        const double b = (t.g[i + 1] - t.g[i]) / (x1 - x0), a = t.g[i] - b * x0;
        const S e1 = exp(-(x1 * x1) / (2.0 * theta));
        const S erf1 = 1.0 - erfc(x1 / root);
        sum += a * (e_prev - e1) + b * ((x0 * e_prev - x1 * e1) + half_pi_theta * (erf1 - erf_prev));
        e_prev = e1;
        erf_prev = erf1;
      }
    // beyond x_single: int_X^inf P (c0 - c2 x^2) dx = E(X) (c0 - c2 (X^2 + 2 theta))
    const double X = t.x.back();
    sum += e_prev * (t.single_constant() - t.single_quadratic() * (X * X + 2.0 * theta));
    return V * V * sum;
  }

  /// Moments int_0^inf c^k exp(-(c - a)^2 / 2T) dc for k = 2, 3, 4, through the truncated Gaussian
  /// moments J_j(z) = int_z^inf t^j exp(-t^2/2) dt, z = -a / sqrt(T) (closed forms in erfc).
  template <typename S>
  void shifted_speed_moments(const S &a, const S &T, S &m2, S &m3, S &m4)
  {
    using std::erfc;
    using std::exp;
    using std::sqrt;
    const S s = sqrt(T), z = -a / s;
    const S e = exp(-0.5 * z * z);
    const S j0 = std::sqrt(0.5 * M_PI) * erfc(z * M_SQRT1_2), j1 = e;
    const S j2 = z * e + j0, j3 = z * z * e + 2.0 * j1, j4 = z * z * z * e + 3.0 * j2;
    // int (a + s t)^k e^{-t^2/2} s dt over t > z
    const S a2 = a * a, s2 = s * s;
    m2 = s * (a2 * j0 + 2.0 * a * s * j1 + s2 * j2);
    m3 = s * (a2 * a * j0 + 3.0 * a2 * s * j1 + 3.0 * a * s2 * j2 + s2 * s * j3);
    m4 = s * (a2 * a2 * j0 + 4.0 * a2 * a * s * j1 + 6.0 * a2 * s2 * j2 + 4.0 * a * s2 * s * j3 + s2 * s2 * j4);
  }

  /// Fluxes through a wall, per unit length of wall, for the gas state at the wall.
  /// F = n_c sqrt(T / 2 pi) is the rate of hits, n_c = p / T the contact density.
  template <typename S>
  struct WallFluxes
  {
    S energy_into_gas; ///< fluctuation energy flux from the wall into the gas
    S traction;        ///< tangential force per length the wall exerts against the slip (>= 0 for slip > 0)
  };

  /// A bumpy floor under a gas of contact density n_c, temperature T and slip u_s: the arriving
  /// particles' velocities v = c (cos theta, -sin theta) are Maxwellian about (u_s, 0), so their flux
  /// per unit length is n_c / (2 pi T) exp(-(c^2 - 2 c u_s cos theta + u_s^2) / 2T) c^2 sin theta dc
  /// dtheta; the speed integrals are closed forms (shifted_speed_moments), the angle integral the
  /// table's rule.  Energy into the gas: the change of the arrivals' kinetic energy plus the work
  /// u_s tau of the traction on the slip (that part stays in the fluctuations).
  template <typename S>
  WallFluxes<S> bump_fluxes(const BumpTable &table, const S &n_c, const S &T, const S &slip)
  {
    using std::exp;
    S traction(0.0), energy(0.0);
    for (std::size_t k = 0; k < table.theta.size(); ++k)
      {
        const double c = std::cos(table.theta[k]), s = std::sin(table.theta[k]);
        S m2, m3, m4;
        shifted_speed_moments(S(slip * c), T, m2, m3, m4);
        const S weight = table.weight[k] * s * exp(-0.5 * slip * slip * (s * s) / T);
        traction -= weight * m3 * table.dvx[k];
        energy += weight * m4 * (0.5 * table.dv2[k]);
      }
    const S prefactor = n_c / (2.0 * M_PI * T);
    traction *= prefactor;
    return WallFluxes<S>{prefactor * energy + slip * traction, traction};
  }

  /// The wall's traction per hit rate and slip at vanishing slip, phi = traction / (F u_s): the bump
  /// law's linear response, 1 - r_t for a flat wall, 1 for a thermal one, 0 for the others (they
  /// take up no shear).  The channel's initial guess uses it.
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

  /// The continuum's temperature of a thermal or stochastic wall.
  inline double wall_temperature(const WallModel &w)
  {
    return w.kind == WallModel::Kind::stochastic ? kinetic_theory::stochastic_wall_temperature(w.amplitude, w.frequency)
                                                 : w.temperature;
  }

  /// The temperature scale a wall gives the gas: T_w of a thermal wall, (A w)^2 of a driving floor
  /// (vibrating, vibrating_limit, stochastic); NaN for a wall that gives none (flat, bumpy, open).
  inline double wall_temperature_scale(const WallModel &w)
  {
    switch (w.kind)
      {
        case WallModel::Kind::thermal:
          return w.temperature;
        case WallModel::Kind::vibrating:
        case WallModel::Kind::vibrating_limit:
        case WallModel::Kind::stochastic:
          return std::pow(w.amplitude * w.frequency, 2);
        case WallModel::Kind::flat:
        case WallModel::Kind::open:
        case WallModel::Kind::bumpy:
          break;
      }
    return std::numeric_limits<double>::quiet_NaN();
  }

  template <typename S>
  WallFluxes<S> prescribed(const WallModel &w, WallFluxes<S> f, const S &slip);

  /// The two-stream level: the gas at the wall is the arriving half-Maxwellian (density n_in,
  /// temperature T_in, flux F = n_in sqrt(2 T_in / pi)) plus the stream the wall's rule returns with
  /// the same flux, and the local n, T, p_yy are the mixture's.  Thermal wall at T_w: the returning
  /// stream is a half-Maxwellian at T_w with n_out = n_in sqrt(T_in / T_w), so T = sqrt(T_in T_w),
  /// T_in = T^2 / T_w, p = F sqrt(pi / 2) (sqrt(T_in) + sqrt(T_w)).  Smooth flat wall: the normal
  /// speeds return r_w times slower (n_out = n_in / r_w), the normal temperature of the mixture is
  /// r_w T_in and the tangential one T_in, so T_in = d T / (d - 1 + r_w), p = F sqrt(pi / 2) (1 + r_w)
  /// sqrt(T_in).  Per hit then as at the Maxwellian level with T_in.  The slip is taken as the
  /// arrivals' (an approximation: the returning stream of a thermal wall has none).
  template <typename S>
  WallFluxes<S> two_stream_fluxes(const WallModel &w, int dim, const S &p, const S &T, const S &slip)
  {
    using std::sqrt;
    const double half_pi_root = std::sqrt(0.5 * M_PI);
    WallFluxes<S> f{S(0.0), S(0.0)};
    if (w.kind == WallModel::Kind::flat)
      {
        const double r = w.restitution;
        const S t_in = (double(dim) / (dim - 1 + r)) * T;
        const S rate = p / (half_pi_root * (1.0 + r) * sqrt(t_in));
        f.energy_into_gas = -rate * (1.0 - r * r) * t_in;
        return f;
      }
    const double t_w = wall_temperature(w);
    const S t_in = T * T / t_w;
    const S rate = p / (half_pi_root * (sqrt(t_in) + std::sqrt(t_w)));
    f.traction = rate * slip;
    f.energy_into_gas = rate * (0.5 * (dim + 1)) * (t_w - t_in) + rate * (0.5 * slip * slip);
    return f;
  }

  /// The fluxes through wall `w` for the gas state at the wall (pressure p, temperature T, slip u_s
  /// of the gas against the wall along the wall), each the engine's rule averaged over the arriving
  /// half of a Maxwellian at T about u_s.  Per hit: a thermal wall returns (d + 1) T_w / 2 of kinetic
  /// energy and takes the arrivals' (d + 1) T / 2 + u_s^2 / 2 and their slip momentum u_s; a flat wall
  /// takes (1 - r_w^2) T from the normal part and (1 - r_t^2) <v_t^2> / 2 with (1 - r_t) u_s of
  /// momentum from each tangential one; the vibrating wall: vibrating_wall_energy_per_hit; bumps:
  /// bump_fluxes.  Prescribed data (measured in a particle run) replace the law's where set.
  template <typename S>
  WallFluxes<S> wall_fluxes(const WallModel &w, int dim, double sigma, const S &p, const S &T, const S &slip)
  {
    using std::sqrt;
    WallFluxes<S> f{S(0.0), S(0.0)};
    const S rate = (p / T) * sqrt(T / (2.0 * M_PI));
    const double r = w.restitution;
    if (w.level == WallModel::Level::two_stream && (w.kind == WallModel::Kind::thermal ||
                                                    w.kind == WallModel::Kind::stochastic ||
                                                    (w.kind == WallModel::Kind::flat && w.tangential == 1.0)))
      return prescribed(w, two_stream_fluxes(w, dim, p, T, slip), slip);
    switch (w.kind)
      {
        case WallModel::Kind::thermal:
        case WallModel::Kind::stochastic:
          // the arrivals' slip momentum is taken, and its kinetic energy u_s^2 / 2 per hit less the
          // work u_s tau on the mean flow stays in the fluctuations
          f.traction = rate * slip;
          f.energy_into_gas = rate * (0.5 * (dim + 1)) * (wall_temperature(w) - T) + rate * (0.5 * slip * slip);
          break;
        case WallModel::Kind::vibrating:
          f.energy_into_gas = rate * vibrating_wall_energy_per_hit(T, r, w.amplitude * w.frequency);
          break;
        case WallModel::Kind::vibrating_limit:
          f.energy_into_gas = rate * vibrating_limit_energy_per_hit(T, r, w.amplitude * w.frequency);
          break;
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
          f = bump_fluxes(bump_table(w.bump_spacing / (0.5 * (sigma + w.bump_diameter)), r), p / T, T, slip);
          break;
      }
    return prescribed(w, f, slip);
  }

  /// The prescribed data (measured in a particle run) in place of the law's where set, weighted by
  /// the continuation's w.
  template <typename S>
  WallFluxes<S> prescribed(const WallModel &w, WallFluxes<S> f, const S &slip)
  {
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
} // namespace granscale::continuum
