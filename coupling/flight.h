// A coordinate along a parabolic flight, u(t) = u0 + v t + a t^2 / 2 for t in [0, dt]: its monotone
// pieces and the time at which it reaches a level inside one.  Shared by the slab and the grid
// deposits (slab_fields.cc, grid_fields.cc).  No deal.II.
#pragma once

#include <algorithm>
#include <cmath>

namespace granscale::coupling::detail
{
  /// Cuts [0, dt] at the apex, if it lies inside: cuts[0..pieces] are the pieces' ends (1 or 2 pieces).
  inline int monotone_pieces(double v, double a, double dt, double cuts[3])
  {
    cuts[0] = 0.0;
    cuts[1] = cuts[2] = dt;
    if (a != 0.0)
      {
        const double apex = -v / a;
        if (apex > 0.0 && apex < dt)
          {
            cuts[1] = apex;
            return 2;
          }
      }
    return 1;
  }

  /// The time in the monotone piece [ta, tb] at which u(t) = level: the root of the quadratic
  /// (cancellation-free) nearer the piece's middle, which is the one inside it (the other is its
  /// mirror image about the apex), clamped into the piece against round-off.
  inline double time_at_level(double u0, double v, double a, double level, double ta, double tb)
  {
    const double c = u0 - level;
    double t;
    if (a == 0.0)
      t = -c / v;
    else
      {
        const double disc = std::max(0.0, v * v - 2.0 * a * c);
        const double q = -0.5 * (v + (v >= 0 ? 1.0 : -1.0) * std::sqrt(disc));
        const double r1 = q / (0.5 * a), r2 = q != 0.0 ? c / q : r1;
        const double mid = 0.5 * (ta + tb);
        t = std::abs(r1 - mid) <= std::abs(r2 - mid) ? r1 : r2;
      }
    return std::clamp(t, ta, tb);
  }
} // namespace granscale::coupling::detail
