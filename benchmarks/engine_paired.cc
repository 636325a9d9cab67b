// Two engine set-ups compared in one process: the same start, cell occupancy A and B, run
// alternately in chunks, so that the host's slow drifts (up to 40 % between runs on the project's
// VM) hit both alike.  Prints both rates and their ratio (docs/performance.md, "Cell width at
// large N"):
//   build/benchmarks/engine_paired DIM N PACKING ROUNDS CHUNK OCCUPANCY_A OCCUPANCY_B
// e.g. `engine_paired 2 1000000 0.2 6 3e5 0.5 1.5` (elastic disks or spheres, lattice start melted
// for 5 collisions per particle and sorted, as in engine_profile).
#include "benchmarks/melted_start.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>

using namespace granscale;
using namespace granscale::particles;

template <int dim>
void compare(int n, double packing, int rounds, std::uint64_t chunk, const double occupancy[2])
{
  const Vec<dim> box = periodic_cube<dim>(n, packing);
  std::unique_ptr<Engine<dim>> engine[2];
  for (int v = 0; v < 2; ++v)
    {
      EngineSettings settings;
      settings.n = n;
      settings.cell_occupancy = occupancy[v];
      engine[v] = std::make_unique<Engine<dim>>(settings, box);
      benchmarks::melted_start(*engine[v], box);
    }
  double seconds[2] = {0, 0};
  std::uint64_t collisions[2] = {0, 0};
  for (int r = 0; r < rounds; ++r)
    for (int v = 0; v < 2; ++v)
      {
        const std::uint64_t before = engine[v]->counts().collisions;
        const auto start = std::chrono::steady_clock::now();
        engine[v]->run(std::numeric_limits<double>::infinity(), before + chunk);
        seconds[v] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        collisions[v] += engine[v]->counts().collisions - before;
      }
  const double rate[2] = {collisions[0] / seconds[0], collisions[1] / seconds[1]};
  std::printf("%dD N=%d packing=%g: occupancy %g %.4g collisions/s, occupancy %g %.4g collisions/s, B/A %.3f\n", dim,
              n, packing, engine[0]->settings().cell_occupancy, rate[0], engine[1]->settings().cell_occupancy, rate[1],
              rate[1] / rate[0]);
}

int main(int argc, char **argv)
{
  if (argc != 8 || (std::atoi(argv[1]) != 2 && std::atoi(argv[1]) != 3))
    {
      std::fprintf(stderr, "usage: engine_paired DIM(2|3) N PACKING ROUNDS CHUNK OCCUPANCY_A OCCUPANCY_B\n");
      return 2;
    }
  const int n = std::atoi(argv[2]), rounds = std::atoi(argv[4]);
  const double packing = std::atof(argv[3]);
  const auto chunk = static_cast<std::uint64_t>(std::atof(argv[5]));
  const double occupancy[2] = {std::atof(argv[6]), std::atof(argv[7])};
  if (std::atoi(argv[1]) == 2)
    compare<2>(n, packing, rounds, chunk, occupancy);
  else
    compare<3>(n, packing, rounds, chunk, occupancy);
}
