// Direct simulation Monte Carlo (Bird's no-time-counter scheme) of smooth inelastic hard rods, disks
// and spheres in a periodic box: the seed's other method, "collisions treated stochastically,
// assuming molecular chaos between particles at a distance smaller than sigma_B".
//
// It solves the kinetic equation the event-driven engine's gas obeys only in the mean: the
// Enskog-Boltzmann equation of the homogeneous gas (the collision rate of a pair is chi S_d |g| / V,
// chi the contact value at the packing fraction, S_d = 1, 2 sigma, pi sigma^2 the cross-section),
// with the Kramers bath as an exact Ornstein-Uhlenbeck step.  Pairs collide without meeting, so
// there is no excluded volume, no recollision and no inelastic collapse; the positions only stream.
// Partners are drawn from the whole box (`cell = 0`: the spatially homogeneous equation, whose
// positions carry no structure at all) or within cells of side `cell` (the seed's inhomogeneous
// Monte Carlo: the local density sets the local rate, so clusters can form).
//
// One time step dt: free flight (the kinetic stress integral at the step's velocities), the bath's
// Ornstein-Uhlenbeck step for every particle, then in each cell about N_c (N_c - 1) chi S_d g_max dt
// / (2 V_c) candidate pairs, each accepted with probability |g| / g_max and collided with the
// normal drawn as an impact parameter would give it (weight |g . n|); the expected number is rounded
// up or down at random, so that no fraction is carried over.  g_max is twice the cell's
// largest speed about the mean velocity, a bound, so the acceptance is exact.  The splitting of
// flight, bath and collisions is first order in dt (docs/models.md, "The DSMC gas").
//
// In a `WalledBox` (the walled scenes) the flights are parabolas under gravity, and a flight that
// meets a wall within the step bounces there by the wall kind's own rule (particles/walls.h, the
// engine's contact searches and bounces; bumpy floors excepted) with the engine's resting-particle
// rule; partners are then drawn within cells only, and the rate has no Enskog factor (chi = 1, the
// seed's molecular chaos: a bed's density varies too much for one contact value).
//
// An observer (particles/observer.h) sees what the engine would report, so that the coarse-graining
// is the engine's: every particle's flight of each step (the flight pieces between wall hits, and
// the hits), and every collision with the bond sigma n centred at the pair's midpoint (the minimum
// image), whose virial is the gas's collisional one.  Those bonds are where this method puts the
// momentum a collision carries, by choice: the pair is not in contact, and with partners from the
// whole box (`cell = 0`) the midpoint is anywhere.
//
// The interface is the part of `Engine`'s that the scene runners use, so that one runner drives
// both.  No deal.II here.
#pragma once

#include "common/random.h"
#include "common/vec.h"
#include "particles/engine.h"
#include "particles/forcing.h"
#include "particles/geometry.h"
#include "particles/observer.h"

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace granscale::particles
{
  struct DsmcSettings
  {
    double time_step = 0.0; ///< dt > 0
    double cell = 0.0;      ///< side of the cells partners are drawn from; 0: the whole box
    double contact_value = 1.0; ///< chi: the Enskog factor of the collision rate
    std::uint64_t seed = 0;
  };

  /// The most cells a DSMC gas of n particles may draw its partners from: dsmc_cells_per_particle n +
  /// 1e5 (a tall walled box is mostly empty; the cells' bookkeeping is O(cells) per step).
  inline constexpr int dsmc_cells_per_particle = 64;
  inline double dsmc_max_cells(int n) { return double(dsmc_cells_per_particle) * n + 1e5; }
  /// The rule dsmc_max_cells states, for messages.
  inline std::string dsmc_max_cells_rule()
  {
    return std::to_string(dsmc_cells_per_particle) + " cells per particle and 1e5";
  }

  template <int dim, class Forcing = NoForcing, class Geometry = PeriodicBox<dim>>
  class Dsmc
  {
    static_assert(!(Geometry::has_walls && Forcing::active), "the walled DSMC gas has no bath");

  public:
    Dsmc(const EngineSettings &settings, const Vec<dim> &box, Forcing forcing, const DsmcSettings &dsmc,
         Geometry geometry = Geometry());

    /// Install positions (inside the box) and velocities.
    void set_state(const std::vector<Vec<dim>> &x, const std::vector<Vec<dim>> &v);
    /// Steps of dt (the last one shortened) until the clock reaches `t_stop` or the collisions reach
    /// `collision_limit` (checked after each step).
    StopReason run(double t_stop, std::uint64_t collision_limit = std::numeric_limits<std::uint64_t>::max());
    /// Move the time origin to the present.
    void synchronize();
    void sort_spatially() {}
    void reset_window();
    void restart_clock();
    const WindowSums<dim> &window() const { return window_; }
    const EventCounts &counts() const { return counts_; }
    double time() const { return time_origin_ + now_; }
    double clock() const { return now_; }
    int size() const { return settings_.n; }
    double volume() const;
    void set_restitution(double r) { settings_.restitution = r; }
    /// Report every flight, collision and wall hit from now on to `o` (nullptr: none); not part of
    /// the checkpoint.
    void set_observer(EventObserver<dim> *o) { observer_ = o; }
    /// The bath's parameters (its temperature, damping time and, as the step, its interval); its
    /// kick schedule is the engine's and is not used here.
    Forcing &forcing() { return forcing_; }
    Vec<dim> position(int i) const { return x_[i]; }
    Vec<dim> velocity(int i) const { return v_[i]; }
    std::uint64_t id(int i) const { return std::uint64_t(i); }
    double kinetic_energy() const;
    Vec<dim> momentum() const;
    double temperature() const;
    void set_velocities(const std::vector<Vec<dim>> &v);
    double bytes_per_particle() const { return 2.0 * sizeof(Vec<dim>) + sizeof(std::int32_t); }
    /// The cells along axis 0 partners are drawn from (1: the whole box).
    int cells_per_side() const { return cells_[0]; }
    double time_step() const { return dsmc_.time_step; }
    /// Collisions since the clock's start of a pair whose previous collisions were with each other:
    /// a pair that meets again before either met another (the method's own breach of molecular
    /// chaos where cells hold few particles).
    std::uint64_t repeated_collisions() const { return repeated_; }
    /// repeated_collisions() over the collisions since the clock's start (0 without collisions).
    double repeated_collision_fraction() const
    {
      return counts_.collisions > 0 ? double(repeated_) / double(counts_.collisions) : 0.0;
    }

    void save(std::ostream &out) const;
    /// std::runtime_error for a checkpoint of another set-up or a state no run can reach.
    void load(std::istream &in);

  private:
    void step(double dt);
    /// Walled boxes: particle i flies for dt under gravity, bouncing at the walls it meets.
    /// (`Report`: tell the observer; a run without one keeps the hooks out of its loops.)
    template <bool Report>
    void fly_walled(int i, double dt, Tensor2<dim> &kinetic, double &energy);
    template <bool Report>
    void collide_cells(double dt);
    /// The observer's collision of i and j: the bond sigma n at their midpoint.
    void report_collision(int i, int j, const Vec<dim> &normal, const Vec<dim> &dv, double dissipated);

    EngineSettings settings_;
    Vec<dim> box_;
    Forcing forcing_;
    DsmcSettings dsmc_;
    Geometry geometry_;
    int cells_[dim];
    double cross_section_ = 1.0;
    std::vector<Vec<dim>> x_, v_;
    std::vector<std::int32_t> order_, start_; ///< particles sorted by cell, and where each cell begins
    std::vector<std::int32_t> cell_of_, next_; ///< scratch of the sort
    std::vector<std::int32_t> crowded_;        ///< scratch: the cells holding two particles or more
    std::vector<std::uint64_t> wall_hits_;     ///< per particle: its wall hits (the walls' random draws)
    RandomStream rng_;
    double now_ = 0.0, time_origin_ = 0.0;
    WindowSums<dim> window_;
    EventCounts counts_;
    EventObserver<dim> *observer_ = nullptr;
    std::vector<std::int32_t> last_partner_; ///< per particle: its previous collision's partner (-1: none)
    std::uint64_t repeated_ = 0;
  };

  extern template class Dsmc<1, NoForcing>;
  extern template class Dsmc<2, NoForcing>;
  extern template class Dsmc<3, NoForcing>;
  extern template class Dsmc<1, KramersBath<1>>;
  extern template class Dsmc<2, KramersBath<2>>;
  extern template class Dsmc<3, KramersBath<3>>;
  extern template class Dsmc<1, NoForcing, WalledBox<1>>;
  extern template class Dsmc<2, NoForcing, WalledBox<2>>;
  extern template class Dsmc<3, NoForcing, WalledBox<3>>;
} // namespace granscale::particles
