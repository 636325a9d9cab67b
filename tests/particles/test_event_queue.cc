// The event calendar against a brute-force minimum under random updates.
#include "common/binary_io.h"
#include "common/random.h"
#include "particles/event_queue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

using granscale::RandomStream;
using granscale::particles::EventQueue;

class EventQueueSizes : public ::testing::TestWithParam<int>
{};

// Sizes around the 8-ary heap's edge cases: one node, a partial last group of
// siblings, full levels (1 + 8 = 9, 1 + 8 + 64 = 73) and a large heap.
INSTANTIATE_TEST_SUITE_P(EventQueue, EventQueueSizes, ::testing::Values(1, 2, 5, 8, 9, 10, 72, 73, 74, 1000));

namespace
{
  /// Random, non-monotone updates, every top checked against the brute-force minimum; with a
  /// near target (two tiers above 16 times it), or one heap.
  void check_against_brute_force(int n, int near_target, std::uint64_t seed)
  {
    RandomStream rng(seed);
    std::vector<double> keys(n);
    for (auto &k : keys)
      k = rng.uniform();
    EventQueue queue;
    if (near_target > 0)
      queue.set_near_target(near_target);
    queue.build(keys);
    EXPECT_EQ(queue.tiered(), near_target > 0 && n > 16 * near_target);
    ASSERT_TRUE(queue.valid());
    for (int step = 0; step < 20000; ++step)
      {
        const int i = static_cast<int>(rng.uniform() * n);
        keys[i] = rng.uniform() * 2.0;
        queue.update(i, keys[i]);
        const double lowest = *std::min_element(keys.begin(), keys.end());
        ASSERT_EQ(queue.top_time(), lowest);
        ASSERT_EQ(keys[queue.top()], lowest);
        if (step % 1000 == 0)
          {
            ASSERT_TRUE(queue.valid()) << "step " << step;
          }
      }
    queue.shift(0.5);
    EXPECT_TRUE(queue.valid());
    EXPECT_DOUBLE_EQ(queue.top_time(), *std::min_element(keys.begin(), keys.end()) - 0.5);
  }
} // namespace

TEST_P(EventQueueSizes, AgreesWithBruteForceMinimum) { check_against_brute_force(GetParam(), 0, 7 + GetParam()); }

// The two tiers (a heap below the horizon, time buckets beyond), forced at small sizes by a small
// near target (8: tiers above 128 entries).
TEST_P(EventQueueSizes, TwoTiersAgreeWithBruteForceMinimum)
{
  check_against_brute_force(GetParam(), 8, 11 + GetParam());
}

// The use the engine makes of it: the top is re-keyed into the future (often beyond the horizon)
// and so is a random partner, with some keys at infinity (particles at rest), some exactly equal,
// some beyond the ring of buckets (the overflow) that the run reaches later,
// and shifts of the time origin; every top checked against the brute-force minimum, and a copy
// saved and loaded half way gives the same sequence of tops.
TEST(EventQueueTiers, EngineLikeUseAgreesWithBruteForceAndSurvivesACheckpoint)
{
  const int n = 3000;
  RandomStream rng(5);
  std::vector<double> keys(n);
  for (auto &k : keys)
    k = -std::log(rng.uniform());
  EventQueue queue;
  queue.set_near_target(64);
  queue.build(keys);
  ASSERT_TRUE(queue.tiered());
  std::stringstream saved;
  std::vector<double> saved_keys;
  EventQueue copy;
  auto step = [&](EventQueue &q, std::vector<double> &k, RandomStream &r) {
    const double now = q.top_time();
    const int top = q.top();
    const double u = r.uniform();
    k[top] = u < 0.01 ? std::numeric_limits<double>::infinity() : now - std::log(r.uniform());
    q.update(top, k[top]);
    const int j = static_cast<int>(r.uniform() * n);
    const double w = r.uniform();
    if (w < 0.05)
      k[j] = k[static_cast<int>(r.uniform() * n)]; // an exactly equal key (possibly infinite)
    else if (w < 0.1)
      k[j] = now; // at once
    else if (w < 0.13)
      k[j] = now + 5.0 + 10.0 * r.uniform(); // a slow particle: beyond the ring of buckets, reached later
    else
      k[j] = now - 3.0 * std::log(r.uniform());
    if (!(k[j] >= now))
      k[j] = now; // keys never lie in the past
    q.update(j, k[j]);
  };
  RandomStream r1(9), r2(9);
  for (int s = 0; s < 60000; ++s)
    {
      if (s == 30000)
        {
          granscale::BinaryWriter w{saved};
          queue.save(w);
          granscale::BinaryReader rd{saved};
          copy.load(rd);
          saved_keys = keys;
          r2 = r1;
        }
      step(queue, keys, r1);
      const double lowest = *std::min_element(keys.begin(), keys.end());
      ASSERT_EQ(queue.top_time(), lowest) << "step " << s;
      ASSERT_EQ(keys[queue.top()], lowest) << "step " << s;
      if (s >= 30000)
        {
          step(copy, saved_keys, r2);
          ASSERT_EQ(copy.top(), queue.top()) << "step " << s;
          ASSERT_EQ(copy.top_time(), queue.top_time()) << "step " << s;
        }
      if (s % 5000 == 0)
        {
          ASSERT_TRUE(queue.valid()) << "step " << s;
        }
      if (s % 25000 == 0)
        {
          // rarely enough that the ring of buckets turns several times between shifts (a shift
          // rebuilds the tiers)
          const double dt = 0.5 * queue.top_time();
          if (std::isfinite(dt))
            {
              queue.shift(dt);
              for (auto &k : keys)
                k -= dt;
              if (s >= 30000)
                {
                  copy.shift(dt);
                  for (auto &k : saved_keys)
                    k -= dt;
                }
              ASSERT_TRUE(queue.valid()) << "after the shift at step " << s;
            }
        }
    }
  for (int i = 0; i < n; ++i)
    ASSERT_EQ(queue.time_of(i), keys[i]);
}

// Particles at rest: every key infinite but a few, then those few infinite too; the tiers must
// neither loop nor lose anybody, and one finite key afterwards is the top at once.
TEST(EventQueueTiers, InfiniteKeysAreKeptAndFiniteOnesStillComeFirst)
{
  const int n = 2000;
  std::vector<double> keys(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < 10; ++i)
    keys[i * 37] = 0.1 * i;
  EventQueue queue;
  queue.set_near_target(16);
  queue.build(keys);
  ASSERT_TRUE(queue.tiered());
  ASSERT_TRUE(queue.valid());
  for (int i = 0; i < 10; ++i)
    {
      ASSERT_EQ(queue.top(), i * 37);
      ASSERT_EQ(queue.top_time(), 0.1 * i);
      queue.update(queue.top(), std::numeric_limits<double>::infinity());
      ASSERT_TRUE(queue.valid()) << "after " << i;
    }
  EXPECT_TRUE(std::isinf(queue.top_time()));
  queue.update(1234, 5.0);
  EXPECT_EQ(queue.top(), 1234);
  EXPECT_EQ(queue.top_time(), 5.0);
  EXPECT_TRUE(queue.valid());
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(queue.time_of(i), i == 1234 ? 5.0 : std::numeric_limits<double>::infinity());
}
