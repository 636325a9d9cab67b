// A fixed amount of engine work for instruction-level profiling:
//   valgrind --tool=callgrind --instr-atstart=no --branch-sim=yes --cache-sim=yes
//            build/benchmarks/engine_profile DIM N PACKING COLLISIONS [OCCUPANCY]
// Only the timed collisions are instrumented (the melting is not); without
// valgrind it prints collisions per second of the same loop.
#include "benchmarks/melted_start.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <valgrind/callgrind.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

using namespace granscale;
using namespace granscale::particles;

template <int dim>
void profile(int n, double packing, std::uint64_t collisions, double occupancy)
{
  const Vec<dim> box = periodic_cube<dim>(n, packing);
  EngineSettings settings;
  settings.n = n;
  settings.cell_occupancy = occupancy;
  Engine<dim> engine(settings, box);
  benchmarks::melted_start(engine, box);
  const EventCounts before = engine.counts();
  const auto start = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  engine.run(std::numeric_limits<double>::infinity(), before.collisions + collisions);
  CALLGRIND_STOP_INSTRUMENTATION;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EventCounts after = engine.counts();
  std::printf("%dD N=%d packing=%g: %llu collisions, %.3g events/collision, %.3g collisions/s\n", dim, n, packing,
              (unsigned long long)(after.collisions - before.collisions),
              double(after.events() - before.events()) / (after.collisions - before.collisions),
              (after.collisions - before.collisions) / seconds);
  const double c = double(after.collisions - before.collisions);
  std::printf("  per collision: %.3f cell crossings, %.3f stale predictions, %.3f wall hits, %.3f kicks\n",
              (after.cell_crossings - before.cell_crossings) / c, (after.stale - before.stale) / c,
              (after.wall_hits - before.wall_hits) / c, (after.kicks - before.kicks) / c);
}

int main(int argc, char **argv)
{
  if (argc != 5 && argc != 6)
    {
      std::fprintf(stderr, "usage: engine_profile DIM N PACKING COLLISIONS [OCCUPANCY]\n");
      return 2;
    }
  const int dim = std::atoi(argv[1]), n = std::atoi(argv[2]);
  const double packing = std::atof(argv[3]);
  const auto collisions = static_cast<std::uint64_t>(std::atof(argv[4]));
  const double occupancy = argc == 6 ? std::atof(argv[5]) : EngineSettings().cell_occupancy;
  if (dim == 2)
    profile<2>(n, packing, collisions, occupancy);
  else if (dim == 3)
    profile<3>(n, packing, collisions, occupancy);
  else
    profile<1>(n, packing, collisions, occupancy);
}
