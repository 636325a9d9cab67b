// The walls of the particle engine, one home for each wall kind: a kind is a type here, with its
// data, the checks it must pass, its time to contact and its bounce, and `Wall` is the variant of
// all kinds.  The engine (engine.cc) visits a wall once per prediction or hit, so that each kind's
// code is compiled in directly, and adds what is not the wall's own business: the TC model's
// memory, the resting-particle rule and the bookkeeping.  The tests' Monte Carlo runs of the
// continuum's wall laws (tests/coupling/test_wall_laws.cc) call the same functions.
//
// A new kind with a plane face (a new rule at the face, or a face that moves) is a type here,
// derived from PlaneFace, and one more alternative of `Wall`; a kind with new geometry provides its
// own `contacts` (as BumpyFloor does) and, for obstacles, what the engine's obstacle hit asks of it
// (`bump_offset`, `reach`, `bump_bounce`).
#pragma once

#include "common/json.h"
#include "common/kinetic_theory.h"
#include "common/name_table.h"
#include "common/random.h"
#include "common/vec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace granscale::particles
{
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
  inline double time_to_sinusoidal_floor(double y, double v, double a, double radius, double amplitude,
                                         double frequency, double time, double horizon, bool &settled, int max_steps = 200)
  {
    constexpr double never = std::numeric_limits<double>::infinity();
    settled = true;
    const double A = amplitude, w = frequency;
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

  /// Outgoing normal velocity, in units of A w, of a particle arriving with normal speed `c` (> 0, in
  /// units of A w) at a floor moving as A (1 + sin(w t)), in the limit A -> 0 at fixed A w (gravity
  /// and the flight across the band the floor sweeps vanish there): the particle enters the band at
  /// phase `phase` (uniform for a steady arrival flux) and bounces, v' - V = -r (v - V) with V the
  /// floor's velocity at the exact contact, until it leaves the band upwards.  The flux weighting of
  /// the phases (a floor met more often on its upstroke) and the repeated hits of a slow particle
  /// come out of the exact dynamics.
  inline double vibrating_limit_bounce(double c, double r, double phase, int &bounces)
  {
    // heights in A, times in 1/w, velocities in A w
    double y = 2.0, u = -c, s = phase;
    constexpr double horizon = 1e6;
    for (bounces = 0; bounces < 100000; ++bounces)
      {
        bool settled = true;
        const double dt = time_to_sinusoidal_floor(y, u, 0.0, 0.0, 1.0, 1.0, s, horizon, settled);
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

  /// What a thermal wall's or the amplitude-limit floor's bounce draws from: the scene's seed and
  /// the particle's id and count of wall hits, so that a draw does not depend on the event order.
  struct WallDraw
  {
    std::uint64_t seed = 0, id = 0, hits = 0;
    RandomStream stream(int dim) const { return RandomStream(seed, 0x3a11ULL + 2 * id, hits * (dim + 2)); }
  };

  /// What a wall kind's contact search is given: `gap`, `vn` and `an` are the distance of the
  /// particle's centre from where it touches the wall's face at rest (sigma/2 from it), and its
  /// velocity and acceleration along the inward normal (time_to_plane's arguments); the rest is the
  /// particle's absolute state, the wall's axis k (a floor lies at x_k = 0), the time now, and the
  /// extent along axis 0 of the particle's cell.
  template <int dim>
  struct Approach
  {
    double gap, vn, an;
    const Vec<dim> &x, &v, &g;
    int k;
    double radius, time;
    double along_lower, along_upper;
  };

  /// The parts every wall with a plane face shares: the contact is the plane's, the face stays at
  /// rest, nothing is asked of the box.  A kind derives from it and hides what it does otherwise.
  struct PlaneFace
  {
    static constexpr bool floor_only = false; ///< only at the lower face of an axis
    static constexpr bool moves = false;      ///< the face moves (height and velocity below)
    static constexpr bool has_bumps = false;  ///< obstacles beside the plane (BumpyFloor)
    /// How far the surface reaches into the box above its face (particles start above it).
    double top() const { return 0.0; }
    /// The least height of the cells next to the face (all contacts in the cell at the wall).
    double cell_height(double /*diameter*/) const { return 0.0; }
    double height(double /*time*/) const { return 0.0; }
    double velocity(double /*time*/) const { return 0.0; }
    /// Empty, or what keeps the wall from standing on axis k of a box whose axis 0 has length
    /// `length_along` (periodic or not).
    std::string problem(int /*dim*/, int /*k*/, double /*diameter*/, double /*length_along*/,
                        bool /*periodic_along*/) const
    {
      return "";
    }
    /// Schedules the contacts before the horizon: schedule(dt, bump) (bump -1: the face itself).
    template <int dim, class Schedule, class Horizon>
    void contacts(const Approach<dim> &a, Schedule &&schedule, Horizon && /*horizon*/) const
    {
      schedule(time_to_plane(a.gap, a.vn, a.an), -1);
    }
  };

  /// v_n' = -r_w v_n; the tangential parts v_t' = r_t v_t (r_t = 1: smooth).  Below 1 the wall takes
  /// up along-flow momentum, as the seed's inelastic channel walls must for its flow to be steady.
  struct FlatWall : PlaneFace
  {
    static constexpr const char *name = "flat";
    static constexpr bool driving = false; ///< exchanges energy by a rule of its own (booked as injected)
    double restitution = 1.0, tangential = 1.0;
    FlatWall() = default;
    explicit FlatWall(double r, double r_t = 1.0) : restitution(r), tangential(r_t) {}
    template <class F>
    void each_parameter(F &&f) const
    {
      f("restitution", restitution);
      f("tangential restitution", tangential);
    }
    template <int dim>
    Vec<dim> bounce(int k, int /*inward*/, const Vec<dim> &v, const WallDraw &, double /*time*/) const
    {
      Vec<dim> w = v;
      w[k] = -restitution * v[k];
      if (tangential != 1.0)
        for (int d = 0; d < dim; ++d)
          if (d != k)
            w[d] = tangential * v[d];
      return w;
    }
  };

  /// How a thermal wall draws the outgoing normal speed u: `flux_weighted`, P(u) = (u / T_w)
  /// exp(-u^2 / 2 T_w), the flux of a Maxwellian at T_w leaving the wall (the wall is then a
  /// thermostat: a gas at T_w exchanges no energy with it); `gaussian`, |xi| sqrt(T_w) with xi
  /// standard normal, the rule of the Du-Li-Kadanoff paper and the seed (it sends out a mean u^2 of
  /// T_w instead of 2 T_w, and slow particles more often).  Tangential parts: Gaussian of variance
  /// T_w either way.
  enum class ThermalRule : std::uint8_t
  {
    flux_weighted,
    gaussian
  };
  inline const NameTable<ThermalRule, 2> thermal_rule_names{
    "thermal-wall rule", {{{ThermalRule::flux_weighted, "flux_weighted"}, {ThermalRule::gaussian, "gaussian"}}}};

  /// v_n' drawn at T_w by its rule, the tangential parts Gaussian of variance T_w.
  struct ThermalWall : PlaneFace
  {
    static constexpr const char *name = "thermal";
    static constexpr bool driving = true;
    double temperature = 1.0;
    ThermalRule rule = ThermalRule::flux_weighted;
    ThermalWall() = default;
    explicit ThermalWall(double t_w, ThermalRule how = ThermalRule::flux_weighted) : temperature(t_w), rule(how) {}
    template <class F>
    void each_parameter(F &&f) const
    {
      f("temperature", temperature);
      f("gaussian rule", rule == ThermalRule::gaussian ? 1.0 : 0.0);
    }
    template <int dim>
    Vec<dim> bounce(int k, int inward, const Vec<dim> &, const WallDraw &draw, double /*time*/) const
    {
      RandomStream rng = draw.stream(dim);
      const double s = std::sqrt(temperature);
      const double u = rule == ThermalRule::gaussian ? s * std::abs(rng.normal())
                                                     : std::sqrt(-2.0 * temperature * std::log(rng.uniform()));
      Vec<dim> w;
      for (int d = 0; d < dim; ++d)
        w[d] = d == k ? inward * u : s * rng.normal();
      return w;
    }
  };

  /// The driving floors' motion: restitution r_w, amplitude A, angular frequency w.
  struct FloorMotion : PlaneFace
  {
    static constexpr bool driving = true;
    double restitution = 1.0, amplitude = 0.0, frequency = 0.0;
    FloorMotion() = default;
    FloorMotion(double r, double a, double w) : restitution(r), amplitude(a), frequency(w) {}
    double speed() const { return amplitude * frequency; } ///< A w
    template <class F>
    void each_parameter(F &&f) const
    {
      f("restitution", restitution);
      f("amplitude", amplitude);
      f("frequency", frequency);
    }
  };

  /// The seed's zero-amplitude vibrating wall, v_n' = -r_w v_n + (1 + r_w) A w cos(w t); where that
  /// would not send the particle away (the wall receding faster than it comes) it reflects like a
  /// flat wall of the same r_w.
  struct VibratingWall : FloorMotion
  {
    static constexpr const char *name = "vibrating";
    using FloorMotion::FloorMotion;
    template <int dim>
    Vec<dim> bounce(int k, int inward, const Vec<dim> &v, const WallDraw &, double time) const
    {
      const double r = restitution;
      const double wall_velocity = inward * amplitude * frequency * std::cos(frequency * time);
      Vec<dim> w = v;
      w[k] = -r * v[k] + (1.0 + r) * wall_velocity;
      if (inward * w[k] <= 0.0)
        w[k] = -r * v[k];
      return w;
    }
  };

  /// A floor that really moves, at height A (1 + sin(w t)): hit at the true contact,
  /// v_n' = -r_w v_n + (1 + r_w) V_wall, as the vibrating wall's rule at the floor's velocity.
  struct SinusoidalFloor : FloorMotion
  {
    static constexpr const char *name = "sinusoidal";
    static constexpr bool floor_only = true, moves = true;
    using FloorMotion::FloorMotion;
    double top() const { return 2.0 * amplitude; }
    /// The floor sweeps [0, 2A]: its contacts must all lie in the bottom cell.
    double cell_height(double diameter) const { return 2.0 * amplitude + diameter; }
    double height(double time) const { return amplitude * (1.0 + std::sin(frequency * time)); }
    double velocity(double time) const { return amplitude * frequency * std::cos(frequency * time); }
    template <int dim, class Schedule, class Horizon>
    void contacts(const Approach<dim> &a, Schedule &&schedule, Horizon &&horizon) const
    {
      bool settled = true;
      schedule(time_to_sinusoidal_floor(a.x[a.k], a.v[a.k], a.g[a.k], a.radius, amplitude, frequency, a.time,
                                        horizon(), settled),
               -1);
    }
    template <int dim>
    Vec<dim> bounce(int k, int inward, const Vec<dim> &v, const WallDraw &draw, double time) const
    {
      return VibratingWall(restitution, amplitude, frequency).bounce(k, inward, v, draw, time);
    }
  };

  /// The A -> 0 limit at fixed A w of the sinusoidal floor: the arrival phase uniform, the bounces on
  /// the moving floor resolved exactly in units of A and 1/w (vibrating_limit_bounce).
  struct VibratingLimitFloor : FloorMotion
  {
    static constexpr const char *name = "vibrating_limit";
    static constexpr bool floor_only = true;
    using FloorMotion::FloorMotion;
    template <int dim>
    Vec<dim> bounce(int k, int inward, const Vec<dim> &v, const WallDraw &draw, double /*time*/) const
    {
      RandomStream rng = draw.stream(dim);
      const double scale = amplitude * frequency;
      int bounces = 0;
      Vec<dim> w = v;
      w[k] = inward * scale *
             vibrating_limit_bounce(-inward * v[k] / scale, restitution, 2.0 * M_PI * rng.uniform(), bounces);
      return w;
    }
  };

  /// Fixed disks of diameter `bump_diameter` every `spacing` along axis 0, centred on the face;
  /// v_n' = -r_w v_n along the line of centres.  The plane through the bumps' centres, sigma/2 below
  /// a particle's centre, is a safety net that a spacing passing the checks keeps out of reach; it
  /// reflects as a flat wall of the bumps' r_w.
  struct BumpyFloor : PlaneFace
  {
    static constexpr const char *name = "bumpy";
    static constexpr bool floor_only = true, has_bumps = true, driving = false;
    double restitution = 1.0, bump_diameter = 1.0, spacing = 1.0;
    BumpyFloor() = default;
    BumpyFloor(double r, double diameter, double gap) : restitution(r), bump_diameter(diameter), spacing(gap) {}
    template <class F>
    void each_parameter(F &&f) const
    {
      f("restitution", restitution);
      f("bump diameter", bump_diameter);
      f("bump spacing", spacing);
    }
    /// The distance of a particle's centre from a bump's centre at contact.
    double reach(double diameter) const { return 0.5 * (diameter + bump_diameter); }
    /// The widest spacing at which a particle cannot fall between two bumps (its centre then stays
    /// above the plane sigma/2 over the bumps' centres).
    double widest_spacing(double diameter) const
    {
      const double R = reach(diameter);
      return 2.0 * std::sqrt(R * R - 0.25 * diameter * diameter);
    }
    /// Whether the spacing divides the periodic length along the floor.
    bool spacing_divides(double length) const
    {
      const double turns = length / spacing;
      return std::abs(turns - std::round(turns)) <= 1e-9 * turns;
    }
    double top() const { return 0.5 * bump_diameter; }
    double cell_height(double diameter) const { return reach(diameter); }
    double bump_offset(int m) const { return m * spacing; } ///< bump m's centre along axis 0
    std::string problem(int dim, int k, double diameter, double length_along, bool periodic_along) const
    {
      if (dim < 2 || k == 0 || !periodic_along)
        return "a bumpy wall needs a periodic axis 0 along it";
      if (!spacing_divides(length_along))
        return "the bump spacing must divide the box side along the wall";
      if (spacing > widest_spacing(diameter))
        return "the bumps are too far apart: particles would fall between them";
      return "";
    }
    /// The safety-net plane, then every bump within reach of the particle's cell along axis 0.
    template <int dim, class Schedule, class Horizon>
    void contacts(const Approach<dim> &a, Schedule &&schedule, Horizon &&horizon) const
    {
      schedule(time_to_plane(a.gap, a.vn, a.an), -1);
      const double R = reach(2.0 * a.radius), gap = spacing;
      const double lo = a.along_lower - R, hi = a.along_upper + R;
      for (int m = static_cast<int>(std::ceil(lo / gap)); m * gap <= hi; ++m)
        {
          Vec<dim> d = a.x;
          d[0] -= m * gap;
          bool settled = true;
          schedule(time_to_fixed_disk(d, a.v, a.g, R, horizon(), settled), m);
        }
    }
    template <int dim>
    Vec<dim> bounce(int k, int inward, const Vec<dim> &v, const WallDraw &draw, double time) const
    {
      return FlatWall(restitution).bounce(k, inward, v, draw, time);
    }
    /// At a bump: an infinitely heavy partner along the line of centres, v' = v - (1 + r) (v . n) n
    /// with n the unit vector from the bump's centre to the particle's (`elastic`: r = 1, the TC model).
    template <int dim>
    Vec<dim> bump_bounce(const Vec<dim> &normal, const Vec<dim> &v, bool elastic) const
    {
      const double r = elastic ? 1.0 : restitution;
      return axpy(v, -(1.0 + r) * dot(v, normal), normal);
    }
  };

  using kinetic_theory::stochastic_wall_temperature;

  /// Every wall kind.  Default: a specular flat wall.  A new kind is one more type above and one more
  /// alternative here; its name, its scene-file pattern and the checks follow from the type.
  using Wall = std::variant<FlatWall, ThermalWall, VibratingWall, SinusoidalFloor, BumpyFloor, VibratingLimitFloor>;

  namespace walls_detail
  {
    template <class... Kinds>
    NameTable<std::size_t, sizeof...(Kinds)> name_table(std::variant<Kinds...> *)
    {
      std::size_t i = 0;
      return {"particle wall kind", {{{i++, Kinds::name}...}}};
    }
    template <class W, class... Kinds>
    constexpr std::size_t index_of(std::variant<Kinds...> *)
    {
      constexpr bool same[] = {std::is_same_v<W, Kinds>...};
      std::size_t i = 0;
      while (i < sizeof...(Kinds) && !same[i])
        ++i;
      return i;
    }
    template <std::size_t... I>
    Wall default_wall(std::size_t index, std::index_sequence<I...>)
    {
      Wall w;
      ((index == I ? void(w.emplace<I>()) : void()), ...);
      return w;
    }
  } // namespace walls_detail

  /// The wall kinds by their names in the scene files (which add `stochastic`, a thermal wall at
  /// (A w)^2 / 2, and `open`, a specular lid), indexed by the kind's place in `Wall`.
  inline const NameTable<std::size_t, std::variant_size_v<Wall>> wall_kind_names =
    walls_detail::name_table(static_cast<Wall *>(nullptr));

  /// f(kind) for the kind `wall` holds, as std::visit, but always compiled into the caller: GCC 12
  /// leaves std::visit's switch out of line in the engine's prediction, a call per wall prediction
  /// that cost the bumpy channel 1.6 % of its run time (docs/performance.md).
  template <std::size_t I = 0, class F, class W>
  [[gnu::always_inline]] inline decltype(auto) visit_wall(F &&f, W &wall)
  {
    if constexpr (I + 1 == std::variant_size_v<std::remove_const_t<W>>)
      return f(*std::get_if<I>(&wall));
    else
      {
        if (wall.index() == I)
          return f(*std::get_if<I>(&wall));
        return visit_wall<I + 1>(std::forward<F>(f), wall);
      }
  }

  /// The index of kind W in `Wall` (for wall_kind_names).
  template <class W>
  inline constexpr std::size_t wall_kind = walls_detail::index_of<W>(static_cast<Wall *>(nullptr));

  inline const char *wall_name(const Wall &wall) { return wall_kind_names.name(wall.index()); }

  /// The wall of kind `name` with its default data (std::invalid_argument listing the kinds for an
  /// unknown name).
  inline Wall wall_named(std::string_view name)
  {
    return walls_detail::default_wall(wall_kind_names.value(name), std::make_index_sequence<std::variant_size_v<Wall>>{});
  }

  /// The motion of a driving floor (vibrating, sinusoidal, vibrating_limit); null for other kinds.
  inline const FloorMotion *floor_motion(const Wall &wall)
  {
    return std::visit(
      [](const auto &kind) -> const FloorMotion * {
        if constexpr (std::is_base_of_v<FloorMotion, std::decay_t<decltype(kind)>>)
          return &kind;
        else
          return nullptr;
      },
      wall);
  }

  inline FloorMotion *floor_motion(Wall &wall) { return const_cast<FloorMotion *>(floor_motion(std::as_const(wall))); }

  /// The kind's name and its data, each number in its shortest exact text ("flat restitution=0.9
  /// tangential restitution=1").
  inline std::string wall_text(const Wall &wall)
  {
    return std::visit(
      [](const auto &kind) {
        std::string text = kind.name;
        kind.each_parameter(
          [&](const char *what, double x) { text += std::string(" ") + what + "=" + shortest_text(x); });
        return text;
      },
      wall);
  }

  /// Empty if `wall` can stand at the lower (`lower`) or upper face of a walled axis k of a box whose
  /// axis 0 has length `length_along` and is periodic or not; otherwise what is wrong (the engine
  /// throws it; the parameter readers name their entries and use the kinds' own rules).
  inline std::string wall_problem(const Wall &wall, bool lower, int dim, int k, double diameter, double length_along,
                                  bool periodic_along)
  {
    return std::visit(
      [&](const auto &kind) -> std::string {
        if (kind.floor_only && !lower)
          return std::string("a ") + kind.name + " wall can only be a lower wall";
        return kind.problem(dim, k, diameter, length_along, periodic_along);
      },
      wall);
  }

  /// The resting-particle rule at a plane face (inward normal `inward` along its axis, the face moving
  /// at `wall_velocity`, gravity pressing on it with `pull` > 0): a particle that would leave with a
  /// normal speed below v_rest = sqrt(2 pull h_rest sigma) leaves with v_rest; `w_n` is its normal
  /// velocity component after the bounce.  Returns whether the rule applied.
  inline bool apply_resting_rule(double &w_n, int inward, double wall_velocity, double pull, double rest_height,
                                 double diameter)
  {
    if (!(pull > 0.0))
      return false;
    const double v_rest = std::sqrt(2.0 * pull * rest_height * diameter);
    if (inward * (w_n - wall_velocity) < v_rest)
      {
        w_n = wall_velocity + inward * v_rest;
        return true;
      }
    return false;
  }

  /// The TC model's bounce at a plane face: elastic and specular, v_n' = -v_n.
  template <int dim>
  Vec<dim> elastic_plane_bounce(int k, const Vec<dim> &v)
  {
    Vec<dim> w = v;
    w[k] = -v[k];
    return w;
  }

  /// The engine's rule at a plane face: the new velocity after particle `draw.id` (its `draw.hits`-th
  /// wall hit) meets `wall` on axis k; `inward` is +1 for the lower wall, -1 for the upper one;
  /// `elastic` (the TC model) forces an elastic specular bounce; `time` is the absolute time (a
  /// vibrating wall's phase).
  template <int dim, class Kind>
  Vec<dim> plane_bounce(const Kind &wall, int k, int inward, const Vec<dim> &v, const WallDraw &draw, bool elastic,
                        double time)
  {
    return elastic ? elastic_plane_bounce(k, v) : wall.template bounce<dim>(k, inward, v, draw, time);
  }

  /// The same for a wall of any kind.
  template <int dim>
  Vec<dim> plane_bounce(const Wall &wall, int k, int inward, const Vec<dim> &v, const WallDraw &draw, bool elastic,
                        double time)
  {
    return std::visit([&](const auto &kind) { return plane_bounce<dim>(kind, k, inward, v, draw, elastic, time); },
                      wall);
  }
} // namespace granscale::particles
