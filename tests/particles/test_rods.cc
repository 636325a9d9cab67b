// Rods (1D) are found through their order instead of cells: checked against an independent
// all-pairs event loop written here, on a periodic line, between flat walls and under gravity.
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <vector>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  constexpr double infinity = std::numeric_limits<double>::infinity();

  /// The reference: every pair and every wall is tested at every step (no order, no cells, no
  /// calendar), flights are parabolas under gravity g along -x, and walls are flat (v -> -r_w v)
  /// with the engine's resting-particle rule on the floor.
  struct AllPairsRods
  {
    std::vector<double> x, v;
    double length, sigma, r, g, r_floor, r_top, rest_speed;
    bool periodic;
    double time = 0.0;
    std::uint64_t collisions = 0;

    /// Time until a particle at x0 with velocity v0 (acceleration -g) reaches the level `target`,
    /// from above it (the floor) or from below (the lid); infinity if it never does.  A particle
    /// leaving the level it touches comes back only after a flight.
    double time_to_level(double x0, double v0, double target, bool above) const
    {
      const double h = std::max(above ? x0 - target : target - x0, 0.0); // distance to the level
      const double u = above ? -v0 : v0;                                  // speed towards it
      const double a = above ? g : -g;                                    // acceleration towards it
      if (a == 0.0)
        return u > 0.0 ? h / u : infinity;
      // first positive root of a t^2 / 2 + u t - h = 0
      const double disc = u * u + 2.0 * a * h;
      if (disc < 0.0)
        return infinity; // turns back before the lid
      const double root = a > 0.0 ? (-u + std::sqrt(disc)) / a : (u - std::sqrt(disc)) / -a;
      return root > 0.0 ? root : infinity;
    }

    /// One event; returns true if it was a collision.
    bool step()
    {
      const int n = static_cast<int>(x.size());
      double best = infinity;
      int kind = -1, a = -1, b = -1; // 0 pair, 1 floor, 2 top
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          {
            double d = x[j] - x[i];
            if (periodic)
              d -= length * std::floor(d / length);
            double dt = infinity;
            if (periodic)
              {
                if (v[i] > v[j])
                  dt = (d - sigma) / (v[i] - v[j]); // i reaches j from behind
                else if (v[j] > v[i])
                  dt = (length - d - sigma) / (v[j] - v[i]); // j reaches i across the seam
              }
            else if (d > 0.0 && v[i] > v[j])
              dt = (d - sigma) / (v[i] - v[j]);
            else if (d < 0.0 && v[j] > v[i])
              dt = (-d - sigma) / (v[j] - v[i]);
            dt = std::max(dt, 0.0);
            if (dt < best)
              {
                best = dt;
                kind = 0;
                a = i;
                b = j;
              }
          }
      if (!periodic)
        for (int i = 0; i < n; ++i)
          {
            const double floor = time_to_level(x[i], v[i], 0.5 * sigma, true);
            const double top = time_to_level(x[i], v[i], length - 0.5 * sigma, false);
            if (floor < best)
              {
                best = floor;
                kind = 1;
                a = i;
              }
            if (top < best)
              {
                best = top;
                kind = 2;
                a = i;
              }
          }
      for (int i = 0; i < n; ++i)
        {
          x[i] += v[i] * best - 0.5 * g * best * best;
          v[i] -= g * best;
          if (periodic)
            x[i] -= length * std::floor(x[i] / length);
        }
      time += best;
      if (kind == 0)
        {
          const double dv = 0.5 * (1.0 + r) * (v[a] - v[b]);
          v[a] -= dv;
          v[b] += dv;
          ++collisions;
          return true;
        }
      if (kind == 1)
        {
          x[a] = 0.5 * sigma;
          v[a] = std::max(-r_floor * v[a], g > 0.0 ? rest_speed : 0.0);
        }
      else
        {
          x[a] = length - 0.5 * sigma;
          v[a] = -r_top * v[a];
        }
      return false;
    }
  };

  struct Case
  {
    bool periodic;
    double g, r_floor, r_top;
    int n = 12;
  };

  template <class EngineType>
  void compare(EngineType &engine, AllPairsRods &reference, std::uint64_t collisions)
  {
    // Both are exact event loops in double precision, so they differ by round-off only, which
    // grows slowly in a 1D gas: the tolerances are far above it (the largest differences are
    // printed) and far below any physical error (a missed or misordered collision moves a rod by
    // ~0.1 and changes a velocity by ~1).
    const int n = engine.size();
    double worst_t = 0.0, worst_x = 0.0, worst_v = 0.0;
    for (std::uint64_t k = 1; k <= collisions; ++k)
      {
        while (!reference.step())
          ;
        engine.run(infinity, k);
        ASSERT_EQ(engine.counts().collisions, k);
        ASSERT_NEAR(engine.time(), reference.time, 1e-9 * (1.0 + reference.time)) << "collision " << k;
        worst_t = std::max(worst_t, std::abs(engine.time() - reference.time));
        // velocities relative to the current speed scale, so that the check keeps its strength
        // as the gas cools
        double speed = 0.0;
        for (double u : reference.v)
          speed = std::max(speed, std::abs(u));
        for (int i = 0; i < n; ++i)
          {
            const auto id = engine.id(i);
            double dx = engine.position(i)[0] - reference.x[id];
            if (reference.periodic)
              dx -= reference.length * std::round(dx / reference.length);
            ASSERT_NEAR(dx, 0.0, 1e-8) << "rod " << id << " after collision " << k;
            ASSERT_NEAR(engine.velocity(i)[0], reference.v[id], 1e-8 * speed) << "rod " << id << " after collision " << k;
            worst_x = std::max(worst_x, std::abs(dx));
            worst_v = std::max(worst_v, std::abs(engine.velocity(i)[0] - reference.v[id]) / speed);
          }
        if (k % 100 == 0)
          {
            ASSERT_EQ(engine.check_invariants(), "") << "after collision " << k;
          }
      }
    std::printf("[ measured ] rods against the all-pairs loop, %llu collisions: largest differences %.2g (time), "
                "%.2g (position), %.2g (velocity, relative); t = %.3g, |v| max %.3g at the end\n",
                static_cast<unsigned long long>(collisions), worst_t, worst_x, worst_v, reference.time,
                std::abs(*std::max_element(reference.v.begin(), reference.v.end(), [](double a, double b) { return std::abs(a) < std::abs(b); })));
    // the wraps are the only crossings of a periodic line, none between walls
    if (!reference.periodic)
      {
        EXPECT_EQ(engine.counts().cell_crossings, 0u);
      }
  }

  void run_case(const Case &c)
  {
    const int n = c.n;
    // r = 0.98: N (1 - r) = 0.24, a gas that cools but stays alive over the 2000 collisions (at
    // r = 0.9 it collapses into a cluster with speeds of 1e-13 within them)
    const double length = 40.0, r = 0.98;
    EngineSettings settings = engine_settings(n, 1.0, r, 0.0);
    RandomStream rng(7);
    std::vector<Vec<1>> x = random_positions<1>(n, Vec<1>{{length - 1.0}}, 1.0, rng);
    for (auto &p : x)
      p[0] += 0.5;
    // hand the rods over in a shuffled order: the engine must sort them itself
    std::vector<int> shuffle(n);
    std::iota(shuffle.begin(), shuffle.end(), 0);
    for (int i = n - 1; i > 0; --i)
      std::swap(shuffle[i], shuffle[static_cast<int>(rng.uniform() * (i + 1)) % (i + 1)]);
    std::vector<Vec<1>> xs(n);
    for (int i = 0; i < n; ++i)
      xs[i] = x[shuffle[i]];
    const std::vector<Vec<1>> v = maxwellian_velocities<1>(n, 1.0, rng);

    AllPairsRods reference;
    for (int i = 0; i < n; ++i)
      {
        reference.x.push_back(xs[i][0]);
        reference.v.push_back(v[i][0]);
      }
    reference.length = length;
    reference.sigma = 1.0;
    reference.r = r;
    reference.g = c.g;
    reference.r_floor = c.r_floor;
    reference.r_top = c.r_top;
    reference.rest_speed = std::sqrt(2.0 * c.g * settings.rest_height * settings.diameter);
    reference.periodic = c.periodic;

    if (c.periodic)
      {
        Engine<1> engine(settings, Vec<1>{{length}});
        engine.set_state(xs, v);
        compare(engine, reference, 2000);
      }
    else
      {
        WalledBox<1> walls;
        walls.is_periodic[0] = false;
        walls.gravity[0] = -c.g;
        walls.lower[0] = FlatWall(c.r_floor);
        walls.upper[0] = FlatWall(c.r_top);
        Engine<1, NoForcing, WalledBox<1>> engine(settings, Vec<1>{{length}}, NoForcing(), walls);
        engine.set_state(xs, v);
        compare(engine, reference, 2000);
      }
  }
} // namespace

TEST(Rods, PeriodicLineMatchesAllPairsReference) { run_case({true, 0.0, 1.0, 1.0}); }
// Three rods on the line of 40: gaps beyond half the box, where the neighbour's image must be
// the one on its side, not the nearest one.
TEST(Rods, SparsePeriodicLineMatchesAllPairsReference) { run_case({true, 0.0, 1.0, 1.0, 3}); }
TEST(Rods, FlatWallsMatchAllPairsReference) { run_case({false, 0.0, 0.95, 1.0}); }
TEST(Rods, ColumnUnderGravityMatchesAllPairsReference) { run_case({false, 1.0, 0.9, 1.0}); }

// A strongly inelastic periodic gas with the TC model: the order (each rod's successor a diameter
// or more ahead, the gaps winding once around the line) survives clustering and near-collapse.
TEST(Rods, KeepTheirOrderThroughClustering)
{
  const int n = 400;
  const Vec<1> box = periodic_cube<1>(n, 0.3);
  RandomStream rng(5);
  Engine<1> engine(engine_settings(n, 1.0, 0.3, 1e-3), box);
  engine.set_state(random_positions<1>(n, box, 1.0, rng), maxwellian_velocities<1>(n, 1.0, rng));
  for (int c = 1; c <= 40; ++c)
    {
      engine.run(infinity, std::uint64_t(5000) * c);
      ASSERT_EQ(engine.check_invariants(), "") << "after " << engine.counts().collisions << " collisions";
    }
  EXPECT_EQ(engine.counts().collisions, 200000u);
  // it did cool (to 0.022 from 1 with this seed): the check ran through the clustered state
  EXPECT_LT(engine.temperature(), 0.1);
}

