// From the smoothed sums of one point (mass, momentum[d], sum v (x) v [d x d], collisional
// [d x d], in that order, as the bins store them) to the fields there: density, velocity,
// kinetic stress K - rho u (x) u, collisional stress, and the traces of both stresses.
// Shared by slab_fields.cc and grid_fields.cc.
#pragma once

namespace granscale::coupling::detail
{
  inline void derive_point(const double *s, double norm, int d, double &rho, double *u, double *kinetic,
                           double *collisional, double &trace_kinetic, double &trace_collisional)
  {
    rho = s[0] * norm;
    for (int a = 0; a < d; ++a)
      u[a] = rho > 0 ? s[1 + a] * norm / rho : 0.0;
    trace_kinetic = trace_collisional = 0;
    for (int a = 0; a < d; ++a)
      for (int e = 0; e < d; ++e)
        {
          kinetic[a * d + e] = s[1 + d + a * d + e] * norm - rho * u[a] * u[e];
          collisional[a * d + e] = s[1 + d + d * d + a * d + e] * norm;
        }
    for (int a = 0; a < d; ++a)
      {
        trace_kinetic += kinetic[a * d + a];
        trace_collisional += collisional[a * d + a];
      }
  }
} // namespace granscale::coupling::detail
