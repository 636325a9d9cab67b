// Streaming grid coarse-graining of a running periodic engine (see
// slab_observer.h for the pattern): flights and collisions into GridBins.
#pragma once

#include "coupling/grid_fields.h"
#include "particles/observer.h"

namespace granscale::coupling
{
  template <int dim>
  class GridObserver : public particles::EventObserver<dim>
  {
  public:
    explicit GridObserver(const GridGeometry &g) : bins_(g) {}
    void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &, double dt) override
    {
      bins_.add_flight(x0.c, v0.c, dt); // periodic scenes have no gravity: straight flights
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i) override
    {
      bins_.add_collision(x_i.c, r_ij.c, dp_i.c);
    }
    void wall_hit(const Vec<dim> &, int, const Vec<dim> &) override {}
    GridBins &bins() { return bins_; }

  private:
    GridBins bins_;
  };
} // namespace granscale::coupling
