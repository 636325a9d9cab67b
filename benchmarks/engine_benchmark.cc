// Engine throughput: collisions/s and events/s for the standard cases of
// docs/performance.md.  Run: ./build/benchmarks/engine_benchmark
// (add --benchmark_filter=REGEX to pick cases).  Each case melts its lattice
// for a few collisions per particle first; only the timed loop counts.
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <limits>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  template <int dim, class Forcing = NoForcing>
  void run_case(benchmark::State &state, int n, double packing, double restitution, Forcing forcing = Forcing(),
                double collapse_time = 0.0)
  {
    const double volume = n * particle_volume(dim, 1.0) / packing;
    Vec<dim> box;
    for (int k = 0; k < dim; ++k)
      box[k] = std::pow(volume, 1.0 / dim);
    RandomStream rng(1);
    EngineSettings settings;
    settings.n = n;
    settings.restitution = 1.0;
    settings.collapse_time = collapse_time;
    if (const char *occ = std::getenv("GRANSCALE_CELL_OCCUPANCY"))
      settings.cell_occupancy = std::atof(occ);
    Engine<dim, Forcing> engine(settings, box, forcing);
    engine.set_state(lattice_positions<dim>(n, box, 1.0, rng), maxwellian_velocities<dim>(n, 1.0, rng));
    engine.run(std::numeric_limits<double>::infinity(), std::uint64_t(5) * n); // melt
    engine.synchronize();
    engine.sort_spatially();
    engine.set_restitution(restitution);
    const std::uint64_t chunk = std::max<std::uint64_t>(200000, n);
    std::uint64_t target = engine.counts().collisions;
    const EventCounts before = engine.counts();
    for (auto _ : state)
      {
        target += chunk;
        engine.run(std::numeric_limits<double>::infinity(), target);
      }
    const EventCounts after = engine.counts();
    state.counters["collisions/s"] =
      benchmark::Counter(double(after.collisions - before.collisions), benchmark::Counter::kIsRate);
    state.counters["events/s"] =
      benchmark::Counter(double(after.events() - before.events()), benchmark::Counter::kIsRate);
    state.counters["events/collision"] =
      double(after.events() - before.events()) / double(after.collisions - before.collisions);
    const double dc = double(after.collisions - before.collisions);
    state.counters["crossings/coll"] = double(after.cell_crossings - before.cell_crossings) / dc;
    state.counters["stale/coll"] = double(after.stale - before.stale) / dc;
    state.counters["bytes/particle"] = engine.bytes_per_particle();
  }
} // namespace

static void BM_Disks(benchmark::State &state)
{
  run_case<2>(state, static_cast<int>(state.range(0)), state.range(1) / 100.0, 1.0);
}
BENCHMARK(BM_Disks)
  ->ArgNames({"N", "phi%"})
  ->ArgsProduct({{10000, 100000, 1000000}, {5, 20, 50}})
  ->Unit(benchmark::kMillisecond)
  ->MinTime(2.0);

static void BM_Spheres(benchmark::State &state)
{
  run_case<3>(state, static_cast<int>(state.range(0)), state.range(1) / 100.0, 1.0);
}
BENCHMARK(BM_Spheres)->ArgNames({"N", "phi%"})->Args({32000, 45})->Args({4000, 45})->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The seed's strongly inelastic driven 2D gas: N = 5000, r = 0.1,
// tau_b = 100, T_b = 1, packing fraction chosen so that the mean free time
// at T_b is about 0.5 (2D Enskog), kick interval 0.025.
static void BM_SeedDrivenGas(benchmark::State &state)
{
  const double packing = 0.05;
  run_case<2, KramersBath<2>>(state, 5000, packing, 0.1, KramersBath<2>(1.0, 100.0, 0.025, 3), 1e-4);
}
BENCHMARK(BM_SeedDrivenGas)->Unit(benchmark::kMillisecond)->MinTime(3.0);

BENCHMARK_MAIN();
