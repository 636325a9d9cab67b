// Streaming slab coarse-graining of a running engine: an EventObserver that
// deposits every flight, collision and wall hit into SlabBins (one pass, any
// number of widths afterwards; slab_fields.h).  Use with an Observed engine:
//   Engine<2, NoForcing, WalledBox<2>, true> engine(...);
//   SlabObserver<2> cg(geometry, sigma);  engine.set_observer(&cg);
//   engine.run(dt); engine.synchronize(); cg.bins().add_weight(dt);
// Wall hits are placed at the contact point, half a diameter from the
// particle's centre toward the wall, with the bond from the contact point to
// the centre booked in the collisional stress (the wall as collision partner).  No deal.II.
#pragma once

#include "coupling/slab_fields.h"
#include "particles/observer.h"

namespace granscale::coupling
{
  template <int dim>
  class SlabObserver : public particles::EventObserver<dim>
  {
  public:
    SlabObserver(const SlabGeometry &g, double diameter) : bins_(g), radius_(0.5 * diameter), axis_(g.axis) {}

    void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &a, double dt) override
    {
      bins_.add_flight(x0[axis_], v0.c, a.c, dt);
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double dissipated) override
    {
      bins_.add_collision(x_i[axis_], r_ij.c, dp_i.c, dissipated);
    }
    void wall_hit(const Vec<dim> &x, int axis_code, const Vec<dim> &dp) override
    {
      if (axis_code / 2 != axis_)
        return;
      // traction at the contact point, and the bond from the contact to the centre (as for a
      // collision with the wall as partner: r = x - x_contact), which carries the impulse across
      // the half diameter; it is booked with the collisional stress.
      const double offset = axis_code % 2 ? radius_ : -radius_;
      bins_.add_wall_hit(x[axis_] + offset, dp.c);
      double r[dim] = {};
      r[axis_] = -offset;
      bins_.add_collision(x[axis_], r, dp.c);
    }

    SlabBins &bins() { return bins_; }
    const SlabBins &bins() const { return bins_; }

  private:
    SlabBins bins_;
    double radius_;
    int axis_;
  };
} // namespace granscale::coupling
