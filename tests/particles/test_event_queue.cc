// The event calendar against a brute-force minimum under random updates.
#include "common/random.h"
#include "particles/event_queue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using granscale::RandomStream;
using granscale::particles::EventQueue;

class EventQueueSizes : public ::testing::TestWithParam<int>
{};

// Sizes around the 8-ary heap's edge cases: one node, a partial last group of
// siblings, full levels (1 + 8 = 9, 1 + 8 + 64 = 73) and a large heap.
INSTANTIATE_TEST_SUITE_P(EventQueue, EventQueueSizes, ::testing::Values(1, 2, 5, 8, 9, 10, 72, 73, 74, 1000));

TEST_P(EventQueueSizes, AgreesWithBruteForceMinimum)
{
  const int n = GetParam();
  RandomStream rng(7 + n);
  std::vector<double> keys(n);
  for (auto &k : keys)
    k = rng.uniform();
  EventQueue queue;
  queue.build(keys);
  ASSERT_TRUE(queue.valid());
  for (int step = 0; step < 20000; ++step)
    {
      const int i = static_cast<int>(rng.uniform() * n);
      keys[i] = rng.uniform() * 2.0;
      queue.update(i, keys[i]);
      const auto it = std::min_element(keys.begin(), keys.end());
      ASSERT_EQ(queue.top_time(), *it);
      ASSERT_EQ(keys[queue.top()], *it);
    }
  EXPECT_TRUE(queue.valid());
  queue.shift(0.5);
  EXPECT_TRUE(queue.valid());
  EXPECT_DOUBLE_EQ(queue.top_time(), *std::min_element(keys.begin(), keys.end()) - 0.5);
}
