// The settings that every scene's runner shares, grouped as the parameter files' sections hold
// them; app/parameter_sections.h declares and parses each group once for every scene.  The
// scenes' own settings derive from the groups they have, so a runner reads `s.end_time` whatever
// its scene.
#pragma once

#include "common/name_table.h"

#include <algorithm>
#include <cstdint>
#include <string>

namespace granscale::scenes
{
  /// The most events (collisions and bath kicks) a particle run may take, days at the engine's 1e6-1e7
  /// events per second: a run estimated beyond it is refused before it starts (app/input_*.cc), and
  /// one whose measured rate projects beyond it is stopped by the work watchdog (sampling_loop.h).
  inline constexpr double event_budget = 1e12;

  /// Section Run: how long, which random stream, checkpoints and restarts.
  struct RunSettings
  {
    double end_time = 100.0;
    double transient = 0.0;           ///< samples (or statistics) before this time are not averaged
    std::uint64_t seed = 1;
    bool quiet = false;               ///< no progress line
    double checkpoint_interval = 600; ///< wall-clock seconds between checkpoints (0: none during the run)
    bool keep_checkpoint = false;     ///< keep the final checkpoint of a completed run
    std::string restart_from;         ///< checkpoint file to continue from (empty: a fresh start)

    /// Whether what starts at time `t` belongs to the production (the averaged part of the run):
    /// t at or after the transient, to rounding.
    bool in_production(double t) const { return t >= transient - 1e-12 * std::max(1.0, transient); }
  };

  /// Section Run of the event-driven scenes: the sampling windows, a collision limit, snapshots,
  /// the event log and the re-sorting of the particle storage.
  struct SamplingSettings
  {
    std::uint64_t max_collisions = 0; ///< 0: no limit
    double sample_interval = 1.0;     ///< simulated time between samples
    double snapshot_interval = 0.0;   ///< simulated time between snapshots (0: none)
    bool event_log = false;           ///< record every production flight and collision (events.h5)
    int sort_interval = 20;           ///< samples between spatial re-sorts of the particle storage (0: never)
  };

  /// The seed's correlation integral C(R) (coupling/statistics.h) and the fit of its slope d2: R
  /// log-spaced from r_min to r_max; the fit range 0 .. 0 means the scene's default range.
  struct CorrelationSettings
  {
    double r_min = 1.0;
    double r_max = 0.0; ///< 0: no correlation integral (homogeneous scenes)
    int radii = 16;
    double fit_min = 0.0, fit_max = 0.0;
  };

  /// How the gas moves: the event-driven engine's exact hard-particle dynamics, or Bird's direct
  /// simulation Monte Carlo of the same gas's kinetic equation (particles/dsmc.h).
  enum class Dynamics
  {
    event_driven,
    dsmc
  };
  inline const NameTable<Dynamics, 2> dynamics_names{
    "dynamics", {{{Dynamics::event_driven, "event_driven"}, {Dynamics::dsmc, "dsmc"}}}};

  /// Section Dynamics of the particle scenes.
  struct DynamicsSettings
  {
    Dynamics dynamics = Dynamics::event_driven;
    double dsmc_cell = 0.0;      ///< side of the cells DSMC partners are drawn from; 0: the whole box
    double dsmc_time_step = 0.0; ///< 0: the homogeneous scenes' rule (dsmc_time_step())
  };

  /// Section Particles of the event-driven scenes.
  struct ParticleSettings
  {
    int n = 1000;
    double diameter = 1.0;
    double restitution = 1.0;
    double collapse_time = 0.0;       ///< TC model t_c (0: off)
    double initial_temperature = 1.0; ///< of the initial Maxwellian
  };
} // namespace granscale::scenes
