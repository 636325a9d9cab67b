// Geometry policies of the event-driven engine: what the box is made of.
//
// `PeriodicBox` is periodic in every direction with ballistic flight; the
// engine compiled with it contains no wall or gravity code (`if constexpr`
// on the flags below).  `WalledBox` adds a constant gravity vector
// (parabolic flights) and, per direction, either periodic images or a pair of
// walls at the box faces, each a `Wall` (particles/walls.h: a variant of the wall
// kinds, each kind the home of its rules).
#pragma once

#include "common/vec.h"
#include "particles/walls.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace granscale::particles
{
  template <int dim>
  struct PeriodicBox
  {
    static constexpr bool has_walls = false;
    static constexpr bool has_gravity = false;
    bool periodic(int) const { return true; }
  };

  template <int dim>
  struct WalledBox
  {
    static constexpr bool has_walls = true;
    static constexpr bool has_gravity = true;

    Vec<dim> gravity = Vec<dim>::zero();
    bool is_periodic[dim];
    Wall lower[dim], upper[dim]; ///< walls at x_k = 0 and x_k = L_k where not periodic
    std::uint64_t seed = 0;      ///< what the walls' random draws start from (WallDraw)

    WalledBox()
    {
      for (int k = 0; k < dim; ++k)
        is_periodic[k] = true;
    }
    bool periodic(int k) const { return is_periodic[k]; }
  };

} // namespace granscale::particles
