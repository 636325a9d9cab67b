// Engine throughput: collisions/s and events/s for the standard cases of
// docs/performance.md.  Run: ./build/benchmarks/engine_benchmark
// (add --benchmark_filter=REGEX to pick cases).  Each case melts its lattice
// for a few collisions per particle first; only the timed loop counts.
#include "benchmarks/melted_start.h"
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
                double collapse_time = 0.0, double settle_time = 0.0)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    EngineSettings settings;
    settings.n = n;
    settings.restitution = 1.0; // melted elastic, then set
    settings.collapse_time = collapse_time;
    if (const char *occ = std::getenv("GRANSCALE_CELL_OCCUPANCY"))
      settings.cell_occupancy = std::atof(occ);
    Engine<dim, Forcing> engine(settings, box, forcing);
    benchmarks::melted_start(engine, box);
    engine.set_restitution(restitution);
    if (settle_time > 0.0)
      {
        // a driven gas is timed in its steady state, not on its way there
        engine.run(settle_time);
        engine.synchronize();
      }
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

// Elastic rods on a periodic line: found through their order (no cells, no crossings but the wraps).
static void BM_Rods(benchmark::State &state)
{
  run_case<1>(state, static_cast<int>(state.range(0)), state.range(1) / 100.0, 1.0);
}
BENCHMARK(BM_Rods)->ArgNames({"N", "phi%"})->ArgsProduct({{10000, 1000000}, {20}})->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The seed's strongly inelastic driven 2D gas, as in the InelasticCollapse test: N = 5000, r = 0.1,
// tau_b = 100, T_b = 1, packing fraction 0.3, TC model t_c = 1e-3, timed in its steady state
// (T_g = 0.080 T_b, reached within 100 time units) with the scene's kick interval
// 0.02 sqrt(tau_b t_mft(T_b)) (Kick interval = 0) and with 0.05 t_mft(T_b), where the kicks
// outnumber the collisions 39 to 1 (docs/performance.md, "The bath's kick interval").
static void seed_driven_gas(benchmark::State &state, double kick_interval)
{
  const double packing = 0.3;
  run_case<2, KramersBath<2>>(state, 5000, packing, 0.1, KramersBath<2>(1.0, 100.0, kick_interval, 3), 1e-3, 100.0);
}
static double seed_gas_mean_free_time()
{
  const double packing = 0.3;
  const double n_density = packing / particle_volume(2, 1.0);
  return ((1 - packing) * (1 - packing)) / (2.0 * std::sqrt(M_PI) * n_density * (1 - 7 * packing / 16)); // Enskog, T_b = 1
}
static void BM_SeedDrivenGas(benchmark::State &state)
{
  seed_driven_gas(state, 0.02 * std::sqrt(100.0 * seed_gas_mean_free_time()));
}
static void BM_SeedDrivenGas_KicksEveryTwentiethMeanFreeTime(benchmark::State &state)
{
  seed_driven_gas(state, 0.05 * seed_gas_mean_free_time());
}
BENCHMARK(BM_SeedDrivenGas)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_SeedDrivenGas_KicksEveryTwentiethMeanFreeTime)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The price of a compiled-in policy that does nothing: the same elastic gas
// with no forcing and with a Kramers bath that never kicks (interval 1e30).
static void BM_PolicyCost_NoForcing(benchmark::State &state) { run_case<2>(state, 10000, 0.2, 1.0); }
static void BM_PolicyCost_IdleBath(benchmark::State &state)
{
  run_case<2, KramersBath<2>>(state, 10000, 0.2, 1.0, KramersBath<2>(1.0, 1e300, 1e30, 3));
}
BENCHMARK(BM_PolicyCost_NoForcing)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_PolicyCost_IdleBath)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Start of the walled cases: random disks placed in a band of height
// L_y - margin lifted by `lift`, Maxwellian at T = 1, run for `time`, sorted.
template <class EngineType>
void settle(EngineType &engine, const Vec<2> &box, double lift, double margin, double time)
{
  RandomStream rng(2);
  auto x = random_positions<2>(engine.size(), Vec<2>{{box[0], box[1] - margin}}, 1.0, rng);
  for (auto &p : x)
    p[1] += lift;
  engine.set_state(x, maxwellian_velocities<2>(engine.size(), 1.0, rng));
  engine.run(time);
  engine.synchronize();
  engine.sort_spatially();
}

// Timed loop of the walled cases: advance by `step` time units per iteration.
template <class EngineType>
void time_walled(benchmark::State &state, EngineType &engine, double step)
{
  const EventCounts before = engine.counts();
  double t = engine.clock();
  for (auto _ : state)
    {
      t += step;
      engine.run(t);
    }
  const EventCounts after = engine.counts();
  state.counters["collisions/s"] =
    benchmark::Counter(double(after.collisions - before.collisions), benchmark::Counter::kIsRate);
  state.counters["events/s"] = benchmark::Counter(double(after.events() - before.events()), benchmark::Counter::kIsRate);
  state.counters["wall hits/coll"] =
    double(after.wall_hits - before.wall_hits) / double(after.collisions - before.collisions);
}

// A 2D vibrated bed, N = 1e4, fluidized as in scenes/prm/vibrated_bed_2d.prm:
// width 1250 (8 particles per unit width), height 60, g = 0.1, r = 0.9 (TC
// t_c = 1e-4), floor A = 0.1, w = 20 (zero-amplitude rule, or the floor that
// moves), lid r_w = 0.9; timed after 100 time units of settling.
static void BM_VibratedBed(benchmark::State &state)
{
  const int n = 10000;
  const Vec<2> box{{1250.0, 60.0}};
  WalledBox<2> geometry;
  geometry.gravity = Vec<2>{{0.0, -0.1}};
  geometry.is_periodic[1] = false;
  const bool moving = state.range(0) == 1;
  if (moving)
    geometry.lower[1] = SinusoidalFloor(0.9, 0.1, 20.0);
  else
    geometry.lower[1] = VibratingWall(0.9, 0.1, 20.0);
  geometry.upper[1] = FlatWall(0.9);
  Engine<2, NoForcing, WalledBox<2>> engine(engine_settings(n, 1.0, 0.9, 1e-4), box, NoForcing(), geometry);
  settle(engine, box, 0.75, 1.3, 100.0); // start above the moving floor's highest point, 2A + sigma/2
  time_walled(state, engine, 5.0);
}
BENCHMARK(BM_VibratedBed)->ArgName("moving_floor")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The inclined channel, N = 1e4: 2D, length 500 along the flow, height
// 100, phi = 20 degrees, g = 0.1, r = 0.9, bumpy floor (sigma_w = 1 every 1,
// r_w = 0.8), flat lid r_w = 0.9; timed after 20 time units, when the
// layer (about 20 particles thick) has settled onto the bumps and collides
// about 2e6 times per unit time.
static void BM_InclinedChannel(benchmark::State &state)
{
  const int n = 10000;
  const Vec<2> box{{500.0, 100.0}};
  const double g = 0.1, phi = 20.0 * M_PI / 180.0;
  WalledBox<2> geometry;
  geometry.gravity = Vec<2>{{g * std::sin(phi), -g * std::cos(phi)}};
  geometry.is_periodic[1] = false;
  geometry.lower[1] = BumpyFloor(0.8, 1.0, 1.0);
  geometry.upper[1] = FlatWall(0.9);
  Engine<2, NoForcing, WalledBox<2>> engine(engine_settings(n, 1.0, 0.9, 1e-4), box, NoForcing(), geometry);
  settle(engine, box, 1.0, 2.0, 20.0); // start above the bumps
  time_walled(state, engine, 0.2);
}
BENCHMARK(BM_InclinedChannel)->Unit(benchmark::kMillisecond)->MinTime(3.0);

BENCHMARK_MAIN();
