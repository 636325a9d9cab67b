// What the engine tells an observer about the dynamics, for streaming
// coarse-graining (coupling/): every free flight (from the particle's
// position and velocity at its last update, with the constant acceleration,
// over dt), every collision at the moment of contact (with the energy it dissipated) and every wall hit.
// Flights are reported whenever the engine brings a particle up to date
// (at each of its events and at synchronize()), so the flights of a window
// cover every particle's whole trajectory once synchronize() was called at
// both ends.  An engine without an observer pays one never-taken branch per
// update (docs/performance.md).
#pragma once

#include "common/vec.h"

namespace granscale::particles
{
  template <int dim>
  class EventObserver
  {
  public:
    virtual ~EventObserver() = default;
    /// Particle at x0 with velocity v0 flies for dt under the constant acceleration a.
    virtual void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &a, double dt) = 0;
    /// Collision: particle i at x_i, r_ij = x_i - x_j at contact (minimum image), impulse dp on i,
    /// kinetic energy lost (dissipated >= 0: (1 - alpha^2) (g.n)^2 / 4 with the alpha applied).
    virtual void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double dissipated) = 0;
    /// Wall hit on wall `axis_code` (2k lower, 2k+1 upper face of axis k): particle at x, impulse dp.
    virtual void wall_hit(const Vec<dim> &x, int axis_code, const Vec<dim> &dp) = 0;
  };

  /// Forwards every report to two observers (either may be null): one engine slot, two consumers.
  template <int dim>
  class ObserverPair : public EventObserver<dim>
  {
  public:
    void set(EventObserver<dim> *first, EventObserver<dim> *second)
    {
      first_ = first;
      second_ = second;
    }
    void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &a, double dt) override
    {
      if (first_)
        first_->flight(x0, v0, a, dt);
      if (second_)
        second_->flight(x0, v0, a, dt);
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double dissipated) override
    {
      if (first_)
        first_->collision(x_i, r_ij, dp_i, dissipated);
      if (second_)
        second_->collision(x_i, r_ij, dp_i, dissipated);
    }
    void wall_hit(const Vec<dim> &x, int axis_code, const Vec<dim> &dp) override
    {
      if (first_)
        first_->wall_hit(x, axis_code, dp);
      if (second_)
        second_->wall_hit(x, axis_code, dp);
    }

  private:
    EventObserver<dim> *first_ = nullptr, *second_ = nullptr;
  };
} // namespace granscale::particles
