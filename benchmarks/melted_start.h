// The benchmarks' common start: a lattice at the given box, Maxwellian velocities (seed 1, T = 1),
// melted for 5 collisions per particle, synchronized and sorted spatially, so that every
// benchmark measures the same well-mixed state (docs/performance.md).
#pragma once

#include "particles/engine.h"
#include "particles/initial_state.h"

#include <cstdint>
#include <limits>

namespace granscale::benchmarks
{
  template <class EngineType, int dim>
  void melted_start(EngineType &engine, const Vec<dim> &box)
  {
    const int n = engine.size();
    RandomStream rng(1);
    engine.set_state(particles::lattice_positions<dim>(n, box, 1.0, rng),
                     particles::maxwellian_velocities<dim>(n, 1.0, rng));
    engine.run(std::numeric_limits<double>::infinity(), std::uint64_t(5) * n);
    engine.synchronize();
    engine.sort_spatially();
  }
} // namespace granscale::benchmarks
