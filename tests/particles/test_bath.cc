// The Kramers bath in the engine: a kicked particle is predicted only up to its next kick (the
// engine's horizon), and that prediction misses no collision and invents none.
#include "particles/engine.h"
#include "particles/forcing.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  /// A bath that kicks without changing any velocity (T_b = 0, tau_b infinite): every kick still
  /// moves the particle's clock and invalidates its partners, and its prediction looks only to the
  /// next kick. The run must follow the unforced engine from the same state: the same collisions,
  /// positions equal to round-off amplified by the chaos of a short run.
  template <int dim>
  void check_idle_bath_follows_the_free_gas(int n, double packing, double t_end)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    RandomStream rng(17);
    const auto x = random_positions<dim>(n, box, 1.0, rng);
    const auto v = maxwellian_velocities<dim>(n, 1.0, rng);
    EngineSettings settings;
    settings.n = n;
    Engine<dim> free(settings, box);
    free.set_state(x, v);
    // kicks 40 times per mean free time: most predictions end at the horizon
    const double interval = 0.01;
    Engine<dim, KramersBath<dim>> idle(settings, box,
                                      KramersBath<dim>(0.0, std::numeric_limits<double>::infinity(), interval, 3));
    idle.set_state(x, v);
    free.run(t_end);
    idle.run(t_end);
    ASSERT_GT(idle.counts().kicks, 10u * n);
    ASSERT_GT(free.counts().collisions, std::uint64_t(n));
    EXPECT_EQ(idle.counts().collisions, free.counts().collisions);
    free.synchronize();
    idle.synchronize();
    ASSERT_EQ(idle.check_invariants(), "");
    double worst = 0.0;
    for (int i = 0; i < n; ++i)
      {
        ASSERT_EQ(free.id(i), idle.id(i));
        for (int k = 0; k < dim; ++k)
          worst = std::max({worst, std::abs(free.position(i)[k] - idle.position(i)[k]),
                            std::abs(free.velocity(i)[k] - idle.velocity(i)[k])});
      }
    std::printf("[ measured ] %dD idle bath against the free gas: %llu collisions, %llu kicks, largest "
                "difference %.2g\n",
                dim, static_cast<unsigned long long>(free.counts().collisions),
                static_cast<unsigned long long>(idle.counts().kicks), worst);
    EXPECT_LT(worst, 1e-8);
  }

  /// A dense, strongly kicked inelastic gas: no two particles overlap after any of many short
  /// stretches (a collision missed beyond a too short horizon lets a pair pass through).
  template <int dim>
  void check_kicked_gas_never_overlaps(int n, double packing, double interval)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    RandomStream rng(23);
    EngineSettings settings;
    settings.n = n;
    settings.restitution = 0.5;
    settings.collapse_time = 1e-4;
    Engine<dim, KramersBath<dim>> engine(settings, box, KramersBath<dim>(1.0, 0.5, interval, 29));
    engine.set_state(dim == 1 ? random_positions<dim>(n, box, 1.0, rng) : lattice_positions<dim>(n, box, 1.0, rng),
                     maxwellian_velocities<dim>(n, 1.0, rng));
    for (int c = 1; c <= 200; ++c)
      {
        engine.run(0.05);
        engine.synchronize();
        ASSERT_EQ(engine.check_invariants(), "") << "after stretch " << c;
        if (c % 50 == 0)
          engine.sort_spatially();
      }
    EXPECT_GT(engine.counts().collisions, 10u * n);
    EXPECT_GT(engine.counts().kicks, 10u * n);
  }
} // namespace

TEST(BathHorizon, IdleKicksFollowTheFreeDisks) { check_idle_bath_follows_the_free_gas<2>(800, 0.3, 1.5); }
TEST(BathHorizon, IdleKicksFollowTheFreeSpheres) { check_idle_bath_follows_the_free_gas<3>(800, 0.25, 0.6); }
TEST(BathHorizon, IdleKicksFollowTheFreeRods) { check_idle_bath_follows_the_free_gas<1>(300, 0.4, 5.0); }

TEST(BathHorizon, DenseKickedDisksNeverOverlap)
{
  check_kicked_gas_never_overlaps<2>(1000, 0.5, 0.002);
  check_kicked_gas_never_overlaps<2>(1000, 0.5, 0.05);
}
TEST(BathHorizon, DenseKickedSpheresNeverOverlap) { check_kicked_gas_never_overlaps<3>(1000, 0.35, 0.005); }
TEST(BathHorizon, DenseKickedRodsNeverOverlap) { check_kicked_gas_never_overlaps<1>(300, 0.6, 0.005); }

namespace
{
  /// The checkpoint bytes of the engine `make()` builds, with 50 disks at packing 0.2 run for a
  /// time unit (and the engine's ids then, in `ids`).
  template <class Make>
  std::string saved_gas(const Make &make, int n, const Vec<2> &box, std::vector<std::uint64_t> *ids = nullptr)
  {
    RandomStream rng(5);
    auto engine = make();
    engine.set_state(random_positions<2>(n, box, 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
    engine.run(1.0);
    engine.synchronize();
    std::stringstream out;
    engine.save(out);
    if (ids)
      *ids = engine.ids();
    return out.str();
  }
} // namespace

// The bath's part of a checkpoint is its kick schedule: a checkpoint whose wheel is not a
// permutation of the particles, or whose place on it is out of range, is refused, never run.
TEST(BathCheckpoint, CorruptKickScheduleIsRefused)
{
  const int n = 50;
  const Vec<2> box = periodic_cube<2>(n, 0.2);
  EngineSettings settings;
  settings.n = n;
  auto make = [&]() { return Engine<2, KramersBath<2>>(settings, box, KramersBath<2>(1.0, 1.0, 0.05, 7)); };
  const std::string good = saved_gas(make, n, box);
  // the bath writes last: ..., wheel (n int32), position (uint64)
  const std::size_t position_at = good.size() - 8, wheel_at = position_at - 4 * n;
  auto load = [&](const std::string &bytes) {
    std::stringstream in(bytes);
    auto e = make();
    e.load(in);
  };
  EXPECT_NO_THROW(load(good));
  std::string bad = good;
  std::memcpy(&bad[wheel_at], &good[wheel_at + 4], 4); // a particle twice on the wheel
  EXPECT_THROW(load(bad), std::runtime_error);
  bad = good;
  const std::uint64_t beyond = n;
  std::memcpy(&bad[position_at], &beyond, 8);
  EXPECT_THROW(load(bad), std::runtime_error);
  bad = good;
  const std::int32_t outside = -3;
  std::memcpy(&bad[wheel_at + 8], &outside, 4);
  EXPECT_THROW(load(bad), std::runtime_error);
}

// A checkpoint whose bytes are intact but whose state no run can reach (written by a faulty
// version, or edited) is refused on load with what is wrong: a position outside the box or not
// finite, a velocity that is not finite, a duplicated id, a cell list that misses a particle, two
// particles that overlap.
// Offsets: magic (8), dimension (4), settings, box, then the particles' array (its size, 8, then
// 64-byte records: x, v, t, counter, cell), the cells' grid records in its own array after it.
TEST(EngineCheckpoint, ImpossibleStatesAreRefused)
{
  const int n = 50;
  const Vec<2> box = periodic_cube<2>(n, 0.2);
  EngineSettings settings;
  settings.n = n;
  auto make = [&]() { return Engine<2, NoForcing>(settings, box); };
  std::vector<std::uint64_t> ids;
  const std::string good = saved_gas(make, n, box, &ids);
  const std::size_t particles_at = 8 + 4 + sizeof(EngineSettings) + sizeof(Vec<2>) + 8;
  const auto message = [&](const std::string &bytes) -> std::string {
    std::stringstream in(bytes);
    auto e = make();
    try
      {
        e.load(in);
      }
    catch (const std::runtime_error &error)
      {
        return error.what();
      }
    return "";
  };
  ASSERT_EQ(message(good), "");
  const auto with_double = [&](std::size_t at, double value) {
    std::string bad = good;
    std::memcpy(&bad[at], &value, sizeof value);
    return bad;
  };
  const std::size_t third = particles_at + 3 * sizeof(Particle<2>);
  EXPECT_NE(message(with_double(third, 3 * box[0])).find("particle 3 lies outside the box"), std::string::npos);
  EXPECT_NE(message(with_double(third, std::nan(""))).find("particle 3 has a position or velocity that is not finite"),
            std::string::npos);
  EXPECT_NE(message(with_double(third + sizeof(Vec<2>), 1.0 / 0.0)).find("not finite"), std::string::npos);
  // the ids: the last array before the calendar is ids_ (n uint64 after its size); find it by value
  std::string twice = good;
  const std::string ids_bytes(reinterpret_cast<const char *>(ids.data()), ids.size() * sizeof(ids[0]));
  const auto ids_at = good.find(ids_bytes);
  ASSERT_NE(ids_at, std::string::npos);
  std::memcpy(&twice[ids_at], &twice[ids_at + 8], 8); // id of particle 1 given to particle 0 too
  EXPECT_NE(message(twice).find("ids are not a permutation"), std::string::npos);
  // a particle moved to another cell than the one whose list holds it
  std::string moved = good;
  std::int32_t cell[2];
  std::memcpy(cell, &good[third + 2 * sizeof(Vec<2>) + 8 + 4], sizeof cell);
  cell[0] = cell[0] == 0 ? 1 : 0; // a neighbouring cell of the grid (14 cells across)
  std::memcpy(&moved[third + 2 * sizeof(Vec<2>) + 8 + 4], cell, sizeof cell);
  EXPECT_NE(message(moved).find("cell list"), std::string::npos) << message(moved);
  // two particles of one cell, one moved halfway to the other: in its cell still, overlapping
  const std::size_t cell_offset = 2 * sizeof(Vec<2>) + 8 + 4;
  const auto record = [&](int i) { return particles_at + std::size_t(i) * sizeof(Particle<2>); };
  bool found = false;
  for (int i = 0; i < n && !found; ++i)
    for (int j = i + 1; j < n && !found; ++j)
      if (std::memcmp(&good[record(i) + cell_offset], &good[record(j) + cell_offset], 2 * sizeof(std::int32_t)) == 0)
        {
          found = true;
          Vec<2> xi, xj;
          std::memcpy(&xi, &good[record(i)], sizeof xi);
          std::memcpy(&xj, &good[record(j)], sizeof xj);
          const Vec<2> middle{{0.5 * (xi[0] + xj[0]), 0.5 * (xi[1] + xj[1])}};
          std::string overlapping = good;
          std::memcpy(&overlapping[record(i)], &middle, sizeof middle);
          EXPECT_NE(message(overlapping).find("overlap"), std::string::npos) << message(overlapping);
        }
  EXPECT_TRUE(found) << "no cell holds two particles";
}

// The wheel hands out the kicks in the order of their times, through re-sorts of the storage and
// clock shifts: the next kick is always the earliest one, and every particle is kicked once per
// interval.
TEST(BathWheel, NextKickIsTheEarliestThroughPermutationsAndShifts)
{
  const int n = 1000;
  KramersBath<2> bath(1.0, 2.0, 0.01, 11);
  bath.initialize(n, 0.25);
  RandomStream rng(3);
  std::vector<int> kicks(n, 0);
  std::vector<std::uint64_t> ids(n);
  for (int i = 0; i < n; ++i)
    ids[i] = i;
  double last = -1.0, shifted = 0.0;
  for (int step = 0; step < 50 * n; ++step)
    {
      const int i = bath.next_kicked();
      const double t = bath.next_kick_time();
      double earliest = t;
      for (int k = 0; k < n; ++k)
        earliest = std::min(earliest, bath.next_kick(k));
      ASSERT_EQ(t, earliest) << "kick " << step;
      ASSERT_GE(t + shifted, last) << "kick " << step;
      last = t + shifted;
      Vec<2> v{{0.0, 0.0}};
      bath.kick(i, ids[i], v);
      ++kicks[ids[i]];
      if (step % 997 == 0)
        {
          std::vector<int> order(n);
          for (int k = 0; k < n; ++k)
            order[k] = k;
          for (int k = n - 1; k > 0; --k)
            std::swap(order[k], order[rng.uniform() * (k + 1)]);
          bath.permute(order);
          std::vector<std::uint64_t> ids2(n);
          for (int k = 0; k < n; ++k)
            ids2[k] = ids[order[k]];
          ids.swap(ids2);
        }
      if (step % 1009 == 0)
        {
          bath.shift(t);
          shifted += t;
        }
    }
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(kicks[i], 50) << "particle " << i;
}
