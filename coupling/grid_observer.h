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
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double) override
    {
      bins_.add_collision(x_i.c, r_ij.c, dp_i.c); // the grids keep no dissipation field
    }
    void wall_hit(const Vec<dim> &, int, const Vec<dim> &) override {}
    GridBins &bins() { return bins_; }

  private:
    GridBins bins_;
  };

  /// The same across walls (walled scenes): parabolic flights, and wall hits on the walled `axis` as
  /// in SlabObserver, the impulse as traction at the contact point half a diameter from the centre
  /// and the bond from the contact to the centre in the collisional stress.
  template <int dim>
  class GridWallObserver : public particles::EventObserver<dim>
  {
  public:
    GridWallObserver(const GridGeometry &g, double diameter, int axis) : bins_(g), radius_(0.5 * diameter), axis_(axis)
    {}
    void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &a, double dt) override
    {
      bins_.add_flight(x0.c, v0.c, a.c, dt);
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double) override
    {
      bins_.add_collision(x_i.c, r_ij.c, dp_i.c); // the grids keep no dissipation field
    }
    void wall_hit(const Vec<dim> &x, int axis_code, const Vec<dim> &dp) override
    {
      if (axis_code / 2 != axis_)
        return;
      const double offset = axis_code % 2 ? radius_ : -radius_;
      Vec<dim> contact = x;
      contact[axis_] += offset;
      bins_.add_wall_hit(contact.c, dp.c);
      Vec<dim> r = Vec<dim>::zero();
      r[axis_] = -offset;
      bins_.add_collision(x.c, r.c, dp.c);
    }
    GridBins &bins() { return bins_; }
    const GridBins &bins() const { return bins_; }

  private:
    GridBins bins_;
    double radius_;
    int axis_;
  };
} // namespace granscale::coupling
