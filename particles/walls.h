// The walls of the particle engine, one home for each wall kind's rules: the
// kind and its data (`Wall`, built with the named constructors), the checks a
// wall must pass, the time to contact (planes, the moving floor, the fixed
// bumps of a bumpy floor) and the bounce.  The engine (engine.cc) calls these
// and adds what is not the wall's own business: the TC model's memory, the
// resting-particle rule and the bookkeeping.  The tests' Monte Carlo runs of
// the continuum's wall laws (tests/particles/test_wall_rules.cc) call the same
// functions.
#pragma once

#include "common/kinetic_theory.h"
#include "common/name_table.h"
#include "common/random.h"
#include "common/vec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace granscale::particles
{
  /// A plane wall at a box face, acting on the particle centre at sigma/2 from it.
  struct Wall
  {
    enum class Kind : std::uint8_t
    {
      flat,     ///< v_n' = -r_w v_n (r_w = 1: specular)
      thermal,  ///< v_n' drawn at T_w by the wall's thermal_rule, tangential parts Gaussian of variance T_w
      vibrating, ///< the seed's zero-amplitude wall: v_n' = -r_w v_n + (1 + r_w) A w cos(w t)
      sinusoidal, ///< a floor that really moves, at height A (1 + sin(w t)); v_n' = -r_w v_n + (1 + r_w) V_wall
                  ///< at the true contact (lower walls only)
      bumpy,      ///< fixed disks of diameter `bump_diameter` every `spacing` along axis 0, centred on the
                  ///< face (lower walls only); v_n' = -r_w v_n along the line of centres
      vibrating_limit ///< the A -> 0 limit at fixed A w of the sinusoidal floor: the arrival phase uniform,
                      ///< the bounces on the moving floor resolved exactly in units of A and 1/w (lower walls)
    };
    Kind kind = Kind::flat;
    double restitution = 1.0; ///< r_w of a flat or vibrating wall
    double temperature = 1.0; ///< T_w of a thermal wall
    double amplitude = 0.0;   ///< A of a vibrating wall
    double frequency = 0.0;   ///< angular frequency w of a vibrating wall
    double spacing = 1.0;       ///< bumpy wall: distance of the fixed disks (must divide the box side)
    double bump_diameter = 1.0; ///< bumpy wall: diameter of the fixed disks
    /// Flat wall: tangential restitution r_t, v_t' = r_t v_t (1: smooth).  Below 1 the wall takes up
    /// along-flow momentum, as the seed's inelastic channel walls must for its flow to be steady.
    double tangential = 1.0;
    /// How a thermal wall draws the outgoing normal speed u: `flux_weighted`, P(u) = (u / T_w)
    /// exp(-u^2 / 2 T_w), the flux of a Maxwellian at T_w leaving the wall (the wall is then a
    /// thermostat: a gas at T_w exchanges no energy with it); `gaussian`, |xi| sqrt(T_w) with xi
    /// standard normal, the rule of the Du-Li-Kadanoff paper and the seed (it sends out a mean
    /// u^2 of T_w instead of 2 T_w, and slow particles more often). Tangential parts: Gaussian of
    /// variance T_w either way.
    enum class ThermalRule : std::uint8_t
    {
      flux_weighted,
      gaussian
    };
    ThermalRule thermal_rule = ThermalRule::flux_weighted;

    static Wall flat(double restitution, double tangential = 1.0)
    {
      Wall w;
      w.restitution = restitution;
      w.tangential = tangential;
      return w;
    }
    static Wall thermal(double temperature, ThermalRule rule = ThermalRule::flux_weighted)
    {
      Wall w;
      w.kind = Kind::thermal;
      w.temperature = temperature;
      w.thermal_rule = rule;
      return w;
    }
    /// `kind` one of vibrating, sinusoidal, vibrating_limit.
    static Wall vibrating(Kind kind, double restitution, double amplitude, double frequency)
    {
      Wall w;
      w.kind = kind;
      w.restitution = restitution;
      w.amplitude = amplitude;
      w.frequency = frequency;
      return w;
    }
    static Wall bumpy(double restitution, double bump_diameter, double spacing)
    {
      Wall w;
      w.kind = Kind::bumpy;
      w.restitution = restitution;
      w.bump_diameter = bump_diameter;
      w.spacing = spacing;
      return w;
    }
  };

  /// The engine's wall kinds by their names in the scene files (which add `stochastic`, a thermal
  /// wall at (A w)^2 / 2, and `open`, a specular lid).
  inline const NameTable<Wall::Kind, 6> wall_kind_names{"particle wall kind",
                                                        {{{Wall::Kind::flat, "flat"},
                                                          {Wall::Kind::thermal, "thermal"},
                                                          {Wall::Kind::vibrating, "vibrating"},
                                                          {Wall::Kind::sinusoidal, "sinusoidal"},
                                                          {Wall::Kind::bumpy, "bumpy"},
                                                          {Wall::Kind::vibrating_limit, "vibrating_limit"}}}};

  inline const NameTable<Wall::ThermalRule, 2> thermal_rule_names{
    "thermal-wall rule", {{{Wall::ThermalRule::flux_weighted, "flux_weighted"}, {Wall::ThermalRule::gaussian, "gaussian"}}}};

  using kinetic_theory::stochastic_wall_temperature;

  /// Bumpy floor: the distance of the particle's centre from a bump's centre at contact.
  inline double bump_reach(const Wall &wall, double diameter) { return 0.5 * (diameter + wall.bump_diameter); }

  /// Bumpy floor: the widest bump spacing at which a particle cannot fall between two bumps (its
  /// centre then stays above the plane sigma/2 over the bumps' centres).
  inline double widest_bump_spacing(const Wall &wall, double diameter)
  {
    const double R = bump_reach(wall, diameter);
    return 2.0 * std::sqrt(R * R - 0.25 * diameter * diameter);
  }

  /// Bumpy floor: whether the spacing divides the periodic length along the floor.
  inline bool bump_spacing_divides(const Wall &wall, double length)
  {
    const double turns = length / wall.spacing;
    return std::abs(turns - std::round(turns)) <= 1e-9 * turns;
  }

  /// Empty if `wall` can stand at the lower (`lower`) or upper face of a walled axis k of a box whose
  /// axis 0 has length `length_along` and is periodic or not; otherwise what is wrong (the engine
  /// throws it; the parameter readers name their entries and use the rules above).
  inline std::string wall_problem(const Wall &wall, bool lower, int dim, int k, double diameter, double length_along,
                                  bool periodic_along)
  {
    const bool floor_only = wall.kind == Wall::Kind::bumpy || wall.kind == Wall::Kind::sinusoidal ||
                            wall.kind == Wall::Kind::vibrating_limit;
    if (floor_only && !lower)
      return "a bumpy, sinusoidal or amplitude-limit wall can only be a lower wall";
    if (wall.kind != Wall::Kind::bumpy)
      return "";
    if (dim < 2 || k == 0 || !periodic_along)
      return "a bumpy wall needs a periodic axis 0 along it";
    if (!bump_spacing_divides(wall, length_along))
      return "the bump spacing must divide the box side along the wall";
    if (wall.spacing > widest_bump_spacing(wall, diameter))
      return "the bumps are too far apart: particles would fall between them";
    return "";
  }

  /// Outgoing normal velocity, in units of A w, of a particle arriving with normal speed `c` (> 0, in
  /// units of A w) at a floor moving as A (1 + sin(w t)), in the limit A -> 0 at fixed A w (gravity
  /// and the flight across the band the floor sweeps vanish there): the particle enters the band at
  /// phase `phase` (uniform for a steady arrival flux) and bounces, v' - V = -r (v - V) with V the
  /// floor's velocity at the exact contact, until it leaves the band upwards.  The flux weighting of
  /// the phases (a floor met more often on its upstroke) and the repeated hits of a slow particle
  /// come out of the exact dynamics.  Defined after time_to_sinusoidal_floor.
  inline double vibrating_limit_bounce(double c, double r, double phase, int &bounces);

  /// Earliest t >= 0 at which d + v t + a t^2 / 2 reaches 0 while moving
  /// towards negative d (a particle at signed distance d from a plane, with
  /// normal velocity v and normal acceleration a, both along +d); infinity
  /// if never.  Cancellation-free roots; d <= 0 with v < 0 (round-off past
  /// the plane while approaching) gives 0; a receding particle at d ~ 0 does
  /// not count its own departure as a hit.
  inline double time_to_plane(double d, double v, double a)
  {
    constexpr double never = std::numeric_limits<double>::infinity();
    if (v < 0.0)
      {
        if (d <= 0.0)
          return 0.0;
        const double disc = v * v - 2.0 * a * d;
        if (disc < 0.0)
          return never; // turns around before reaching the plane (a > 0)
        return 2.0 * d / (-v + std::sqrt(disc));
      }
    // receding or at rest: comes back only if pulled towards the plane
    if (a >= 0.0)
      return never;
    const double disc = v * v - 2.0 * a * std::max(d, 0.0);
    return (v + std::sqrt(disc)) / (-a);
  }
} // namespace granscale::particles

namespace granscale::particles
{
  /// Height A (1 + sin(w t)) and velocity of a sinusoidal floor.
  inline double floor_height(const Wall &wall, double time)
  {
    return wall.amplitude * (1.0 + std::sin(wall.frequency * time));
  }
  inline double floor_velocity(const Wall &wall, double time)
  {
    return wall.amplitude * wall.frequency * std::cos(wall.frequency * time);
  }

  /// First time s in [0, horizon] at which a particle centre at height y
  /// with vertical velocity v and acceleration a (t = `time` now) meets the
  /// sinusoidal floor, f(s) = y(s) - radius - A (1 + sin(w (time + s))) = 0
  /// with f decreasing; infinity if not before the horizon.
  ///
  /// Robust bracketing by conservative advancement: with K = |a| + A w^2 a
  /// bound of |f''|, no root lies in [s, s + D) for D the positive root of
  /// f + f' D - K D^2 / 2 = 0, so stepping by D never jumps over a contact;
  /// near a transversal root the step is the Newton step from the safe side,
  /// so convergence is quadratic.  Above the wall's highest point the flight
  /// is first carried, exactly, to that level.  If `max_steps` does not
  /// settle the question, the time reached is returned with `settled` false:
  /// the engine then schedules a check there, not a collision.
  inline double time_to_sinusoidal_floor(double y, double v, double a, double radius, const Wall &wall,
                                         double time, double horizon, bool &settled, int max_steps = 200)
  {
    constexpr double never = std::numeric_limits<double>::infinity();
    settled = true;
    const double A = wall.amplitude, w = wall.frequency;
    const double top = radius + 2.0 * A;
    double s = 0.0;
    if (y > top)
      {
        s = time_to_plane(y - top, v, a); // cannot touch before entering the band the wall sweeps
        if (!(s <= horizon))
          return never;
      }
    const double K = std::abs(a) + A * w * w;
    const double tolerance = 1e-12 * (1.0 + radius);
    for (int step = 0; step < max_steps; ++step)
      {
        const double ys = y + v * s + 0.5 * a * s * s, vs = v + a * s;
        const double f = ys - radius - A * (1.0 + std::sin(w * (time + s)));
        const double fp = vs - A * w * std::cos(w * (time + s));
        if (f <= tolerance && fp < 0.0)
          return s;
        if (ys > top + tolerance && vs > 0.0)
          {
            // left the band upwards: jump to its next entry
            const double back = time_to_plane(ys - top, vs, a);
            if (!(s + back <= horizon))
              return never;
            s += std::max(back, 1e-15 * (1.0 + s));
            continue;
          }
        const double fpos = std::max(f, 0.0);
        const double d = K > 0 ? (fp + std::sqrt(fp * fp + 2.0 * K * std::max(fpos, tolerance))) / K : never;
        s += std::max(d, 1e-15 * (1.0 + s));
        if (!(s <= horizon))
          return never;
      }
    settled = false;
    return s;
  }

  inline double vibrating_limit_bounce(double c, double r, double phase, int &bounces)
  {
    Wall unit; // heights in A, times in 1/w, velocities in A w
    unit.kind = Wall::Kind::sinusoidal;
    unit.amplitude = 1.0;
    unit.frequency = 1.0;
    double y = 2.0, u = -c, s = phase;
    constexpr double horizon = 1e6;
    for (bounces = 0; bounces < 100000; ++bounces)
      {
        bool settled = true;
        const double dt = time_to_sinusoidal_floor(y, u, 0.0, 0.0, unit, s, horizon, settled);
        if (!(dt < horizon))
          return u; // out of the band and rising: free
        y += u * dt;
        s += dt;
        if (!settled)
          continue; // the search stopped short of a contact: go on from there
        const double sine = std::sin(s);
        y = 1.0 + sine;
        const double V = std::cos(s);
        u = V - r * (u - V);
        // Held: at a relative speed below 1e-5 A w while the floor accelerates upwards (-sin s > 0) the
        // floor catches the particle again within 2e-5 / w, the bounces collapse (geometrically, down to
        // the contact search's resolution, where about 6e-7 A w per bounce remains), and the particle
        // rides the floor until it decelerates, leaving at the floor's top speed 1: the value the rule
        // returns after 1e5 bounces, found without them.
        if (std::abs(u - V) < 1e-5 && sine < 0.0)
          return 1.0;
      }
    return std::max(u, 1.0); // a particle held on the floor for 1e5 bounces leaves at its top speed
  }
} // namespace granscale::particles

namespace granscale::particles
{
  /// First s in [0, horizon] at which a particle at offset d from a fixed
  /// disk centre, with velocity v and acceleration g, reaches the contact
  /// distance R while approaching: f(s) = |d + v s + g s^2/2|^2 - R^2 = 0, f
  /// decreasing.  Conservative advancement as for the sinusoidal floor, with
  /// K = 2 ((|v| + |g| H)^2 + (|d| + |v| H + |g| H^2/2) |g|) bounding |f''| up to
  /// the horizon H.  `settled` false: the search stopped at the returned time
  /// without a decision (the engine schedules a check there).
  template <int dim>
  double time_to_fixed_disk(const Vec<dim> &d, const Vec<dim> &v, const Vec<dim> &g, double R, double horizon,
                            bool &settled, int max_steps = 200)
  {
    constexpr double never = std::numeric_limits<double>::infinity();
    settled = true;
    const double sv = std::sqrt(norm_square(v)), sg = std::sqrt(norm_square(g)), sd = std::sqrt(norm_square(d));
    const double H = std::isfinite(horizon) ? horizon : 1e300;
    if (sg == 0.0)
      {
        // straight flight: the classical quadratic
        const double b = dot(d, v), c = norm_square(d) - R * R;
        if (b >= 0.0)
          return never;
        const double disc = b * b - norm_square(v) * c;
        if (disc < 0.0)
          return never;
        const double t = c <= 0.0 ? 0.0 : c / (-b + std::sqrt(disc));
        return t <= horizon ? t : never;
      }
    if (!std::isfinite(horizon))
      return never; // the engine always has a finite horizon under gravity (cell crossings)
    const double w_max = sv + sg * H;
    const double K = 2.0 * (w_max * w_max + (sd + sv * H + 0.5 * sg * H * H) * sg);
    const double tolerance = 1e-12 * R * R;
    double s = 0.0;
    for (int step = 0; step < max_steps; ++step)
      {
        Vec<dim> ds = d, ws = v;
        for (int k = 0; k < dim; ++k)
          {
            ds[k] += v[k] * s + 0.5 * g[k] * s * s;
            ws[k] += g[k] * s;
          }
        const double f = norm_square(ds) - R * R;
        const double fp = 2.0 * dot(ds, ws);
        if (f <= tolerance && fp < 0.0)
          return s;
        const double step_length = (fp + std::sqrt(fp * fp + 2.0 * K * std::max(f, tolerance))) / K;
        s += std::max(step_length, 1e-15 * (1.0 + s));
        if (!(s <= horizon))
          return never;
      }
    settled = false;
    return s;
  }

  /// The engine's rule at a plane wall: the new velocity after particle `id` (its `hits`-th wall hit) meets `wall`
  /// on axis k; `inward` is +1 for the lower wall, -1 for the upper one.
  /// `elastic` forces an elastic flat bounce (TC model); `seed` is the scene's (thermal walls
  /// and the limit rule draw from (seed, id, hits)).
  /// `time` is the absolute time (for the vibrating wall's phase).  A
  /// vibrating wall whose rule would not send the particle away (the wall
  /// moving away faster than the particle comes) reflects it like a flat
  /// wall of the same r_w.
  template <int dim>
  Vec<dim> plane_bounce(const Wall &wall, int k, int inward, const Vec<dim> &v, std::uint64_t seed, std::uint64_t id,
                        std::uint64_t hits, bool elastic, double time)
  {
    Vec<dim> w = v;
    if (wall.kind == Wall::Kind::flat || elastic)
      {
        const double r = elastic ? 1.0 : wall.restitution;
        w[k] = -r * v[k];
        if (wall.kind == Wall::Kind::flat && !elastic && wall.tangential != 1.0)
          for (int d = 0; d < dim; ++d)
            if (d != k)
              w[d] = wall.tangential * v[d];
        return w;
      }
    if (wall.kind == Wall::Kind::vibrating || wall.kind == Wall::Kind::sinusoidal)
      {
        const double r = wall.restitution;
        const double wall_velocity = inward * wall.amplitude * wall.frequency * std::cos(wall.frequency * time);
        w[k] = -r * v[k] + (1.0 + r) * wall_velocity;
        if (inward * w[k] <= 0.0)
          w[k] = -r * v[k];
        return w;
      }
    RandomStream rng(seed, 0x3a11ULL + 2 * id, hits * (dim + 2));
    if (wall.kind == Wall::Kind::vibrating_limit)
      {
        const double scale = wall.amplitude * wall.frequency;
        int bounces = 0;
        w[k] = inward * scale *
               vibrating_limit_bounce(-inward * v[k] / scale, wall.restitution, 2.0 * M_PI * rng.uniform(), bounces);
        return w;
      }
    // flux-weighted Maxwellian: P(u) = (u/T) exp(-u^2 / 2T), u > 0; or the half-Gaussian |xi| sqrt(T)
    const double s = std::sqrt(wall.temperature);
    const double u = wall.thermal_rule == Wall::ThermalRule::gaussian
                       ? s * std::abs(rng.normal())
                       : std::sqrt(-2.0 * wall.temperature * std::log(rng.uniform()));
    for (int d = 0; d < dim; ++d)
      w[d] = d == k ? inward * u : s * rng.normal();
    return w;
  }

  /// The engine's rule at a fixed bump: an infinitely heavy partner along the line of centres,
  /// v' = v - (1 + r) (v . n) n with n the unit vector from the bump's centre to the particle's
  /// (`elastic`: r = 1, the TC model).
  template <int dim>
  Vec<dim> bump_bounce(const Wall &wall, const Vec<dim> &normal, const Vec<dim> &v, bool elastic)
  {
    const double r = elastic ? 1.0 : wall.restitution;
    return axpy(v, -(1.0 + r) * dot(v, normal), normal);
  }
} // namespace granscale::particles
