// The event heap alone: N keys, the top re-keyed to now + Exp(mean N) (a particle's next event after
// its own, far in the future) 3e6 times, and the same with one random particle re-keyed per step (a
// collision partner).  Prints nanoseconds per operation for N = 1e4, 1e5, 1e6 (docs/performance.md).
//   build/benchmarks/event_queue_cost
#include "common/random.h"
#include "particles/event_queue.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace granscale;
using namespace granscale::particles;

int main()
{
  for (int n : {10000, 100000, 1000000})
    {
      RandomStream rng(1);
      std::vector<double> keys(n);
      for (auto &k : keys)
        k = -std::log(rng.uniform()) * n;
      std::vector<double> draws(4096);
      for (auto &d : draws)
        d = -std::log(rng.uniform()) * n;
      const int steps = 3000000;
      EventQueue q;
      q.build(keys);
      auto t0 = std::chrono::steady_clock::now();
      for (int s = 0; s < steps; ++s)
        q.update(q.top(), q.top_time() + draws[s & 4095]);
      const double top = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
      q.build(keys);
      t0 = std::chrono::steady_clock::now();
      for (int s = 0; s < steps; ++s)
        {
          const double now = q.top_time();
          q.update(q.top(), now + draws[s & 4095]);
          q.update(int(rng.uniform() * n), now + draws[(s + 7) & 4095]);
        }
      const double pair = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
      std::printf("N = %7d: top re-keyed %.0f ns; top and a random particle re-keyed %.0f ns\n", n, top * 1e9,
                  pair * 1e9);
    }
}
