// The DSMC gas (dsmc.h): its time step, the no-time-counter collisions in cells, and its checkpoint.
#include "particles/dsmc.h"

#include "common/binary_io.h"
#include "particles/initial_state.h"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace granscale::particles
{
  namespace
  {
    constexpr std::uint64_t dsmc_checkpoint_magic = 0x64736d63'00000002ULL; // "dsmc" v2

    /// The cross-section S_d of the pair rate chi S_d |g| / V: 1 (rods), 2 sigma, pi sigma^2.
    double cross_section(int dim, double sigma)
    {
      return dim == 1 ? 1.0 : (dim == 2 ? 2.0 * sigma : M_PI * sigma * sigma);
    }

    /// The unit normal n = (x_i - x_j) / sigma at contact of a pair with relative velocity g (|g| > 0)
    /// whose impact parameter is drawn from the cross-section: g . n < 0, weight |g . n|.
    template <int dim>
    Vec<dim> contact_normal(const Vec<dim> &g, double speed, RandomStream &rng)
    {
      const Vec<dim> e = (1.0 / speed) * g;
      Vec<dim> n;
      if constexpr (dim == 1)
        n[0] = -e[0];
      else if constexpr (dim == 2)
        {
          const double b = 2.0 * rng.uniform() - 1.0; // impact parameter in units of sigma
          const double along = std::sqrt(std::max(0.0, 1.0 - b * b));
          n[0] = -along * e[0] - b * e[1];
          n[1] = -along * e[1] + b * e[0];
        }
      else
        {
          const double b2 = rng.uniform(); // b^2 uniform over the disc of radius sigma
          const double along = std::sqrt(std::max(0.0, 1.0 - b2)), across = std::sqrt(b2);
          const double phi = 2.0 * M_PI * rng.uniform();
          // two unit vectors perpendicular to e
          const int k = std::abs(e[0]) < 0.6 ? 0 : (std::abs(e[1]) < 0.6 ? 1 : 2);
          Vec<dim> a = Vec<dim>::zero();
          a[k] = 1.0;
          Vec<dim> p = a - dot(a, e) * e;
          p = (1.0 / std::sqrt(norm_square(p))) * p;
          Vec<dim> q;
          q[0] = e[1] * p[2] - e[2] * p[1];
          q[1] = e[2] * p[0] - e[0] * p[2];
          q[2] = e[0] * p[1] - e[1] * p[0];
          n = -along * e + (across * std::cos(phi)) * p + (across * std::sin(phi)) * q;
        }
      return n;
    }
  } // namespace

  template <int dim, class Forcing, class Geometry>
  Dsmc<dim, Forcing, Geometry>::Dsmc(const EngineSettings &settings, const Vec<dim> &box, Forcing forcing,
                                     const DsmcSettings &dsmc, Geometry geometry)
    : settings_(settings)
    , box_(box)
    , forcing_(std::move(forcing))
    , dsmc_(dsmc)
    , geometry_(std::move(geometry))
    , rng_(dsmc.seed, 0xd5ac0ULL)
  {
    if (settings.n < 2)
      throw std::invalid_argument("a DSMC gas needs at least 2 particles");
    if (!(settings.diameter > 0))
      throw std::invalid_argument("the diameter must be positive");
    if (!(settings.restitution > 0 && settings.restitution <= 1))
      throw std::invalid_argument("the restitution must lie in (0, 1]");
    if (!(dsmc.time_step > 0) || !std::isfinite(dsmc.time_step))
      throw std::invalid_argument("the DSMC time step must be positive");
    if (!(dsmc.cell >= 0) || !(dsmc.contact_value >= 1))
      throw std::invalid_argument("the DSMC cell must not be negative and the contact value at least 1");
    for (int k = 0; k < dim; ++k)
      if (!(box[k] > 0) || (!Geometry::has_walls && box[k] != box[0]))
        throw std::invalid_argument("the DSMC box is a cube of positive side");
    if constexpr (Geometry::has_walls)
      {
        if (!(dsmc.cell > 0))
          throw std::invalid_argument("a walled DSMC gas draws its partners within cells: give a cell side");
        for (int k = 0; k < dim; ++k)
          if (!geometry_.periodic(k))
            visit_wall(
              [&](const auto &wall) {
                if constexpr (std::decay_t<decltype(wall)>::has_bumps)
                  throw std::invalid_argument("the DSMC gas has no bumpy floor (its bumps are particles)");
              },
              geometry_.lower[k]);
      }
    std::int64_t total = 1;
    for (int k = 0; k < dim; ++k)
      {
        cells_[k] = dsmc.cell > 0 ? std::max(1, int(std::floor(box[k] / dsmc.cell))) : 1;
        total *= cells_[k];
      }
    if (double(total) > dsmc_max_cells(settings.n))
      throw std::invalid_argument("the DSMC cells (" + std::to_string(total) + ") exceed " + dsmc_max_cells_rule() +
                                  ": give a larger cell");
    cross_section_ = cross_section(dim, settings.diameter);
    start_.assign(std::size_t(total) + 1, 0);
  }

  template <int dim, class Forcing, class Geometry>
  double Dsmc<dim, Forcing, Geometry>::volume() const
  {
    double v = 1.0;
    for (int k = 0; k < dim; ++k)
      v *= box_[k];
    return v;
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::set_state(const std::vector<Vec<dim>> &x, const std::vector<Vec<dim>> &v)
  {
    if (int(x.size()) != settings_.n || int(v.size()) != settings_.n)
      throw std::invalid_argument("set_state: expected " + std::to_string(settings_.n) + " positions and velocities");
    for (const auto &xi : x)
      for (int k = 0; k < dim; ++k)
        if (!(xi[k] >= 0 && xi[k] < box_[k]))
          throw std::invalid_argument("set_state: a position lies outside the box");
    x_ = x;
    v_ = v;
    order_.assign(settings_.n, 0);
    wall_hits_.assign(settings_.n, 0);
    last_partner_.assign(settings_.n, -1);
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::set_velocities(const std::vector<Vec<dim>> &v)
  {
    if (int(v.size()) != settings_.n)
      throw std::invalid_argument("set_velocities: expected " + std::to_string(settings_.n) + " velocities");
    v_ = v;
  }

  template <int dim, class Forcing, class Geometry>
  StopReason Dsmc<dim, Forcing, Geometry>::run(double t_stop, std::uint64_t collision_limit)
  {
    const double dt = dsmc_.time_step;
    while (t_stop - now_ > 1e-12 * dt)
      {
        const bool last = t_stop - now_ <= dt * (1 + 1e-12);
        const double h = last ? t_stop - now_ : dt;
        step(h);
        now_ = last ? t_stop : now_ + h;
        if (counts_.collisions >= collision_limit)
          return StopReason::collision_limit;
      }
    return StopReason::time_reached;
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::step(double dt)
  {
    const int n = settings_.n;
    // free flight at the step's velocities: the kinetic stress integral, then the positions
    Tensor2<dim> kinetic = Tensor2<dim>::zero();
    double energy = 0.0;
    if constexpr (Geometry::has_walls)
      {
        // the flight integrals of sum v (x) v, as the engine's under gravity
        if (observer_)
          for (int i = 0; i < n; ++i)
            fly_walled<true>(i, dt, kinetic, energy);
        else
          for (int i = 0; i < n; ++i)
            fly_walled<false>(i, dt, kinetic, energy);
        window_.kinetic_integral.add(1.0, kinetic);
        window_.energy_integral += energy;
      }
    else
      {
        const Vec<dim> u = (1.0 / n) * momentum();
        if (observer_)
          for (int i = 0; i < n; ++i)
            observer_->flight(x_[i], v_[i], Vec<dim>::zero(), dt);
        for (int i = 0; i < n; ++i)
          {
            const Vec<dim> w = v_[i] - u;
            kinetic.add_outer(1.0, w, w);
            energy += 0.5 * norm_square(v_[i]);
            for (int k = 0; k < dim; ++k)
              {
                double xk = x_[i][k] + v_[i][k] * dt;
                xk -= box_[k] * std::floor(xk / box_[k]);
                x_[i][k] = xk < box_[k] ? xk : 0.0; // round-off can give exactly box_[k]
              }
          }
        window_.kinetic_integral.add(dt, kinetic);
        window_.energy_integral += energy * dt;
      }
    window_.duration += dt;
    // the bath's exact Ornstein-Uhlenbeck step over dt
    if constexpr (Forcing::active)
      {
        const double decay = std::exp(-dt / forcing_.damping_time());
        const double noise = std::sqrt(forcing_.temperature() * (1.0 - decay * decay));
        double injected = 0.0;
        for (int i = 0; i < n; ++i)
          {
            const double before = norm_square(v_[i]);
            for (int k = 0; k < dim; ++k)
              v_[i][k] = decay * v_[i][k] + noise * rng_.normal();
            injected += 0.5 * (norm_square(v_[i]) - before);
          }
        window_.energy_injected += injected;
        counts_.kicks += std::uint64_t(n);
      }
    if (observer_)
      collide_cells<true>(dt);
    else
      collide_cells<false>(dt);
  }

  template <int dim, class Forcing, class Geometry>
  template <bool Report>
  void Dsmc<dim, Forcing, Geometry>::fly_walled(int i, double dt, Tensor2<dim> &kinetic, double &energy)
  {
    if constexpr (Geometry::has_walls)
      {
        Vec<dim> &x = x_[i], &v = v_[i];
        const Vec<dim> &g = geometry_.gravity;
        const double radius = 0.5 * settings_.diameter;
        // a flight piece of length h: its integrals of v (x) v and |v|^2 / 2, then the state at its end
        const auto fly = [&](double h) {
          if constexpr (Report)
            observer_->flight(x, v, g, h);
          kinetic.add_outer(h, v, v);
          kinetic.add_outer(0.5 * h * h, v, g);
          kinetic.add_outer(0.5 * h * h, g, v);
          kinetic.add_outer(h * h * h / 3.0, g, g);
          energy += 0.5 * (norm_square(v) * h + dot(v, g) * h * h + norm_square(g) * h * h * h / 3.0);
          for (int k = 0; k < dim; ++k)
            {
              x[k] += (v[k] + 0.5 * g[k] * h) * h;
              v[k] += g[k] * h;
              if (geometry_.periodic(k))
                {
                  x[k] -= box_[k] * std::floor(x[k] / box_[k]);
                  if (!(x[k] < box_[k]))
                    x[k] = 0.0;
                }
            }
        };
        double left = dt;
        for (int hits = 0;; ++hits)
          {
            if (hits > 100000)
              throw std::runtime_error("a DSMC particle hit the walls 1e5 times within one time step of " +
                                       std::to_string(dt) + ": give a shorter Dynamics/DSMC time step");
            const double now = time() + (dt - left);
            double first = std::numeric_limits<double>::infinity();
            int code = -1;
            for (int k = 0; k < dim; ++k)
              if (!geometry_.periodic(k))
                for (const bool upper : {false, true})
                  {
                    const Wall &wall = upper ? geometry_.upper[k] : geometry_.lower[k];
                    const double gap = upper ? box_[k] - radius - x[k] : x[k] - radius;
                    const double vn = upper ? -v[k] : v[k], an = upper ? -g[k] : g[k];
                    visit_wall(
                      [&](const auto &kind) {
                        kind.contacts(Approach<dim>{gap, vn, an, x, v, g, k, radius, now, 0.0, box_[0]},
                                      [&](double t, int bump) {
                                        if (bump == -1 && t < first)
                                          {
                                            first = t;
                                            code = 2 * k + (upper ? 1 : 0);
                                          }
                                      },
                                      [&] { return left; });
                      },
                      wall);
                  }
            if (!(first < left))
              {
                fly(left);
                return;
              }
            fly(first);
            left -= first;
            const int k = code / 2;
            const bool upper = code % 2;
            const int inward = upper ? -1 : 1;
            const double t_hit = time() + (dt - left);
            visit_wall(
              [&](const auto &wall) {
                using Kind = std::decay_t<decltype(wall)>;
                double wall_position = upper ? box_[k] : 0.0, wall_velocity = 0.0;
                if constexpr (Kind::moves)
                  {
                    wall_position = wall.height(t_hit);
                    wall_velocity = wall.velocity(t_hit);
                    // a check where the moving floor's root search did not settle: no contact yet
                    if (x[k] - radius - wall_position > 1e-9 * settings_.diameter || v[k] - wall_velocity >= 0.0)
                      return;
                  }
                x[k] = wall_position + inward * radius;
                const Vec<dim> before = v;
                Vec<dim> w = plane_bounce<dim>(wall, k, inward, v, WallDraw{geometry_.seed, std::uint64_t(i), wall_hits_[i]++},
                                               false, t_hit);
                const double pull = -inward * g[k]; // > 0: gravity presses on this wall
                if (apply_resting_rule(w[k], inward, wall_velocity, pull, settings_.rest_height, settings_.diameter))
                  ++counts_.resting;
                book_wall_sums(window_, code, before, w, Kind::driving);
                ++counts_.wall_hits;
                if constexpr (Report)
                  observer_->wall_hit(x, code, w - before);
                v = w;
              },
              upper ? geometry_.upper[k] : geometry_.lower[k]);
          }
      }
  }

  template <int dim, class Forcing, class Geometry>
  template <bool Report>
  void Dsmc<dim, Forcing, Geometry>::collide_cells(double dt)
  {
    const int n = settings_.n;
    const std::size_t total = start_.size() - 1;
    // particles sorted by cell (counting sort)
    std::vector<std::int32_t> &cell_of = cell_of_;
    cell_of.resize(n);
    std::fill(start_.begin(), start_.end(), 0);
    for (int i = 0; i < n; ++i)
      {
        std::int64_t c = 0;
        for (int k = dim - 1; k >= 0; --k)
          c = c * cells_[k] + std::clamp(int(x_[i][k] / box_[k] * cells_[k]), 0, cells_[k] - 1);
        cell_of[i] = std::int32_t(c);
        ++start_[c + 1];
      }
    // the cells with a pair or more, in order: the only ones with candidates
    crowded_.clear();
    for (std::size_t c = 0; c < total; ++c)
      {
        if (start_[c + 1] >= 2)
          crowded_.push_back(std::int32_t(c));
        start_[c + 1] += start_[c];
      }
    next_.assign(start_.begin(), start_.end() - 1);
    for (int i = 0; i < n; ++i)
      order_[next_[cell_of[i]]++] = i;
    const Vec<dim> u = (1.0 / n) * momentum();
    const double cell_volume = volume() / double(total);
    const double rate = dsmc_.contact_value * cross_section_ * dt / cell_volume;
    const double r = settings_.restitution;
    for (const std::int32_t c : crowded_)
      {
        const int first = start_[c], count = start_[c + 1] - first;
        double fastest = 0.0;
        for (int a = first; a < first + count; ++a)
          fastest = std::max(fastest, norm_square(v_[order_[a]] - u));
        const double g_max = 2.0 * std::sqrt(fastest);
        if (!(g_max > 0))
          continue;
        // the expected number of candidates, rounded up or down at random: unbiased, with no
        // fraction carried to a cell whose particles and g_max will have changed
        const double expected = 0.5 * count * (count - 1.0) * rate * g_max;
        std::uint64_t candidates = std::uint64_t(expected);
        if (rng_.uniform() < expected - double(candidates))
          ++candidates;
        for (std::uint64_t m = 0; m < candidates; ++m)
          {
            const int a = int(rng_.uniform() * count);
            int b = int(rng_.uniform() * (count - 1));
            if (b >= a)
              ++b;
            const int i = order_[first + a], j = order_[first + b]; // uniform() < 1: a, b < count
            const Vec<dim> g = v_[i] - v_[j];
            const double speed = std::sqrt(norm_square(g));
            if (!(rng_.uniform() * g_max < speed))
              continue;
            const Vec<dim> normal = contact_normal<dim>(g, speed, rng_);
            const double gn = dot(g, normal); // < 0: approaching
            const Vec<dim> dv = (-0.5 * (1.0 + r) * gn) * normal;
            v_[i] += dv;
            v_[j] -= dv;
            window_.collisional_virial.add_outer(settings_.diameter, normal, dv);
            const double dissipated = 0.25 * (1.0 - r * r) * gn * gn;
            window_.energy_dissipated += dissipated;
            if constexpr (Report)
              report_collision(i, j, normal, dv, dissipated);
            if (last_partner_[i] == j && last_partner_[j] == i)
              ++repeated_;
            last_partner_[i] = j;
            last_partner_[j] = i;
            ++window_.collisions;
            ++counts_.collisions;
          }
      }
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::report_collision(int i, int j, const Vec<dim> &normal, const Vec<dim> &dv,
                                                      double dissipated)
  {
    // the bond sigma n centred at the midpoint of i and the minimum image of j
    Vec<dim> r = x_[i] - x_[j];
    for (int k = 0; k < dim; ++k)
      if (geometry_.periodic(k))
        r[k] -= box_[k] * std::round(r[k] / box_[k]);
    const Vec<dim> bond = settings_.diameter * normal;
    observer_->collision(x_[i] - 0.5 * r + 0.5 * bond, bond, dv, dissipated);
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::synchronize()
  {
    time_origin_ += now_;
    now_ = 0.0;
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::reset_window()
  {
    window_ = WindowSums<dim>();
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::restart_clock()
  {
    time_origin_ = 0.0;
    now_ = 0.0;
    counts_ = EventCounts();
    repeated_ = 0;
    reset_window();
  }

  template <int dim, class Forcing, class Geometry>
  double Dsmc<dim, Forcing, Geometry>::kinetic_energy() const
  {
    double e = 0.0;
    for (const auto &v : v_)
      e += 0.5 * norm_square(v);
    return e;
  }

  template <int dim, class Forcing, class Geometry>
  Vec<dim> Dsmc<dim, Forcing, Geometry>::momentum() const
  {
    Vec<dim> m = Vec<dim>::zero();
    for (const auto &v : v_)
      m += v;
    return m;
  }

  template <int dim, class Forcing, class Geometry>
  double Dsmc<dim, Forcing, Geometry>::temperature() const
  {
    const Vec<dim> m = momentum();
    return (2.0 * kinetic_energy() - norm_square(m) / settings_.n) / (dim * settings_.n);
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::save(std::ostream &out) const
  {
    BinaryWriter w{out};
    w(dsmc_checkpoint_magic);
    w(std::int32_t(dim));
    w(settings_);
    w(box_);
    w(dsmc_);
    w(x_);
    w(v_);
    w(wall_hits_);
    w(last_partner_);
    w(repeated_);
    w(rng_);
    w(now_);
    w(time_origin_);
    w(window_);
    w(counts_);
    if (!out)
      throw std::runtime_error("could not write the checkpoint");
  }

  template <int dim, class Forcing, class Geometry>
  void Dsmc<dim, Forcing, Geometry>::load(std::istream &in)
  {
    BinaryReader r{in};
    std::uint64_t magic = 0;
    r(magic);
    if (magic != dsmc_checkpoint_magic)
      throw std::runtime_error("not a checkpoint of a DSMC gas (or a different version)");
    std::int32_t d = 0;
    r(d);
    EngineSettings s;
    r(s);
    Vec<dim> box;
    r(box);
    DsmcSettings m;
    r(m);
    if (d != dim || s.n != settings_.n || m.time_step != dsmc_.time_step || m.cell != dsmc_.cell ||
        m.contact_value != dsmc_.contact_value)
      throw std::runtime_error("the checkpoint's DSMC gas differs from the run's (dimension, particles, time step "
                               "or cells)");
    for (int k = 0; k < dim; ++k)
      if (box[k] != box_[k])
        throw std::runtime_error("checkpoint box differs from the run's box");
    settings_ = s;
    r(x_);
    r(v_);
    r(wall_hits_);
    r(last_partner_);
    r(repeated_);
    r(rng_);
    r(now_);
    r(time_origin_);
    r(window_);
    r(counts_);
    bool valid = int(x_.size()) == settings_.n && int(v_.size()) == settings_.n &&
                 int(wall_hits_.size()) == settings_.n && int(last_partner_.size()) == settings_.n &&
                 std::isfinite(now_) && std::isfinite(time_origin_);
    for (int i = 0; valid && i < settings_.n; ++i)
      {
        valid = last_partner_[i] >= -1 && last_partner_[i] < settings_.n && last_partner_[i] != i;
        for (int k = 0; k < dim; ++k)
          valid = valid && x_[i][k] >= 0 && x_[i][k] < box_[k] && std::isfinite(v_[i][k]);
      }
    valid = valid && repeated_ <= counts_.collisions;
    if (!valid)
      throw std::runtime_error("corrupt checkpoint: the DSMC gas's state is not one a run can reach");
    order_.assign(settings_.n, 0);
  }

  template class Dsmc<1, NoForcing>;
  template class Dsmc<2, NoForcing>;
  template class Dsmc<3, NoForcing>;
  template class Dsmc<1, KramersBath<1>>;
  template class Dsmc<2, KramersBath<2>>;
  template class Dsmc<3, KramersBath<3>>;
  template class Dsmc<1, NoForcing, WalledBox<1>>;
  template class Dsmc<2, NoForcing, WalledBox<2>>;
  template class Dsmc<3, NoForcing, WalledBox<3>>;
} // namespace granscale::particles
