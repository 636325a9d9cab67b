// What the grid coarse-graining of a homogeneous scene costs per sample window, and how the cost
// of many widths compares with one: the engine's window with and without the observer (the
// deposits), then grid_scalars (the per-window p(w) reduction) at each width alone and at all ten.
//   build/benchmarks/grid_cg_cost [N] [PACKING] [CELLS]     (defaults 5000 0.05 128: 2D disks)
// Prints seconds per window; see docs/performance.md "Coarse-graining".
#include "coupling/grid_observer.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace granscale;
using namespace granscale::particles;
using namespace granscale::coupling;

namespace
{
  double seconds_since(std::chrono::steady_clock::time_point t0)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
} // namespace

int main(int argc, char **argv)
{
  const int n = argc > 1 ? std::atoi(argv[1]) : 5000;
  const double packing = argc > 2 ? std::atof(argv[2]) : 0.05;
  const int cells = argc > 3 ? std::atoi(argv[3]) : 128;
  const Vec<2> box = periodic_cube<2>(n, packing);
  RandomStream rng(1);
  Engine<2, NoForcing, PeriodicBox<2>, true> engine(engine_settings(n, 1.0, 1.0, 0.0), box);
  engine.set_state(random_positions<2>(n, box, 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
  engine.run(20.0);
  engine.synchronize();
  GridGeometry g;
  g.dim = 2;
  g.box = {{box[0], box[1], 1.0}};
  g.cells = {{cells, cells, 1}};
  GridObserver<2> cg(g);
  const int windows = 20;
  // the engine alone, then with the deposits
  auto t0 = std::chrono::steady_clock::now();
  for (int w = 0; w < windows; ++w)
    {
      engine.run(engine.clock() + 1.0);
      engine.synchronize();
    }
  const double bare = seconds_since(t0) / windows;
  engine.set_observer(&cg);
  t0 = std::chrono::steady_clock::now();
  for (int w = 0; w < windows; ++w)
    {
      engine.run(engine.clock() + 1.0);
      engine.synchronize();
    }
  const double observed = seconds_since(t0) / windows;
  cg.bins().add_weight(double(windows));
  const std::vector<double> widths = {1, 1.36, 1.85, 2.52, 3.43, 4.67, 6.35, 8.64, 11.76, 16};
  const std::vector<std::array<double, 3>> probes = {{{0.0, 0.0, 0.0}}, {{0.5, 0.5, 0.5}}};
  std::printf("2D N = %d, packing %g, box %.1f, %d x %d cells (h = %.2f); per window of one time unit:\n", n, packing,
              box[0], cells, cells, box[0] / cells);
  std::printf("  engine %.4f s, deposits (observer) %.4f s\n", bare, observed - bare);
  double sum = 0;
  const int repeats = 5;
  for (double w : widths)
    {
      t0 = std::chrono::steady_clock::now();
      double sink = 0;
      for (int r = 0; r < repeats; ++r)
        sink += grid_scalars(cg.bins(), KernelKind::gaussian, w, probes).pressure_mass;
      const double s = seconds_since(t0) / repeats;
      sum += s;
      std::printf("  width %5.2f: reduction %.4f s (p_mass %.4f)\n", w, s, sink / repeats);
    }
  t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r)
    grid_scalars(cg.bins(), KernelKind::gaussian, widths, probes);
  const double all = seconds_since(t0) / repeats;
  const double deposits = observed - bare;
  std::printf("  ten widths: reductions %.4f s; coarse-graining per window %.4f s for ten widths against %.4f s for "
              "width 4.67 alone (ratio %.2f) and %.4f s for ten single-width passes\n",
              all, deposits + all, deposits + sum / widths.size() * 1.0, (deposits + all) / (deposits + sum / 10.0),
              10 * deposits + sum);
}
