// The shared parameter sections; see parameter_sections.h.
#include "app/parameter_sections.h"

#include "common/files.h"
#include "particles/dsmc.h"
#include "scenes/scene_settings.h"

#include <deal.II/base/parameter_handler.h>

#include <fstream>
#include <iomanip>

namespace granscale::app
{
  namespace Patterns = dealii::Patterns;
  using dealii::ParameterHandler;

  namespace
  {
    /// The engine holds 120-268 bytes per particle (docs/performance.md); a run that would not fit
    /// into the memory this machine has available is refused before it starts, with the estimate.
    void check_particle_memory(const EntryCheck &check, long long n)
    {
      constexpr double bytes_per_particle = 300;
      const double needed = bytes_per_particle * double(n);
      double available = 0;
      std::ifstream meminfo("/proc/meminfo");
      std::string key;
      double kib = 0;
      std::string unit;
      while (meminfo >> key >> kib >> unit)
        if (key == "MemAvailable:")
          {
            available = kib * 1024.0;
            break;
          }
      if (available > 0 && needed > available)
        {
          std::ostringstream o;
          o << "= " << n << " needs about " << std::setprecision(3) << needed / 1e9 << " GB (" << bytes_per_particle
            << " bytes per particle); this machine has " << available / 1e9 << " GB available";
          check.fail("Particles/Number of particles", o.str());
        }
    }
  } // namespace

  void check_bump_spacing(const EntryCheck &check, const particles::BumpyFloor &bumps, double length,
                          double diameter, const std::string &spacing_entry, const std::string &length_entry)
  {
    if (!bumps.spacing_divides(length))
      check.fail(spacing_entry, "= " + format(bumps.spacing) + " must divide " + length_entry + " = " + format(length));
    const double widest = bumps.widest_spacing(diameter);
    if (bumps.spacing > widest)
      check.fail(spacing_entry,
                 "= " + format(bumps.spacing) + " lets particles fall between the bumps; at most " + format(widest));
  }

  void ParticlesSection::declare(ParameterHandler &prm, const Defaults &d)
  {
    prm.declare_entry("Number of particles", d.n, Patterns::Integer(1), "N, at least 1.");
    prm.declare_entry("Diameter", "1", Patterns::Double(0), "Particle diameter sigma (> 0); the mass is 1.");
    prm.declare_entry("Restitution", d.restitution, Patterns::Double(0, 1),
                      "Normal restitution coefficient r in (0, 1] of particle-particle collisions; 1 is elastic.");
    prm.declare_entry("Collapse time", d.collapse_time, Patterns::Double(0),
                      "TC model (Luding and McNamara 1998): a collision of a particle (with another or with a "
                      "wall) less than this time after its previous one is elastic. 0 switches the model off.");
    prm.declare_entry("Initial temperature", "1", Patterns::Double(0),
                      "Temperature T0 > 0 of the initial Maxwellian (zero total momentum, exactly T0).");
  }

  void ParticlesSection::parse(ParameterHandler &prm, const EntryCheck &check, scenes::ParticleSettings &s)
  {
    s.n = prm.get_integer("Number of particles");
    s.diameter = prm.get_double("Diameter");
    s.restitution = prm.get_double("Restitution");
    s.collapse_time = prm.get_double("Collapse time");
    s.initial_temperature = prm.get_double("Initial temperature");
    check_particle_memory(check, s.n);
    check.positive("Particles/Diameter", s.diameter);
    check.positive("Particles/Restitution", s.restitution);
    check.positive("Particles/Initial temperature", s.initial_temperature);
  }

  void DynamicsSection::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Dynamics");
    prm.declare_entry("Method", "event_driven", Patterns::Selection(scenes::dynamics_names.pattern()),
                      "event_driven: the exact dynamics of hard particles (the engine). dsmc: Bird's direct "
                      "simulation Monte Carlo of the same gas's kinetic equation, the seed's other method: pairs "
                      "collide at the kinetic rate without meeting (molecular chaos), so there is no excluded "
                      "volume, no recollision and no inelastic collapse (Particles/Collapse time is not used); "
                      "a bath is an exact Ornstein-Uhlenbeck step each time step, walls bounce a flight that meets "
                      "them by their own rules (docs/models.md, \"The DSMC gas\"). Coarse-grained as the engine in "
                      "homogeneous scenes (a collision's momentum on the bond sigma n at the pair's midpoint); not "
                      "with an event log, a bumpy floor or coarse graining in a walled scene.");
    prm.declare_entry("DSMC cell", "0", Patterns::Double(0),
                      "dsmc: side of the cells collision partners are drawn from (in the units of the diameter). "
                      "0 (homogeneous scenes only): the whole box, the spatially homogeneous kinetic equation, "
                      "whose positions carry no structure; > 0: partners within cells of this side (the seed's "
                      "inhomogeneous Monte Carlo, \"molecular chaos between particles at a distance smaller than "
                      "sigma_B\"), where clusters can form; the walled scenes need one. At most " +
                        particles::dsmc_max_cells_rule() + ".");
    prm.declare_entry("DSMC time step", "0", Patterns::Double(0),
                      "dsmc: the time step of flight, bath and collisions (first-order splitting). 0 (homogeneous "
                      "scenes only): 0.02 of the Enskog mean free time at the hottest temperature given (T_b or "
                      "the initial one), and under a bath at most the rule of Bath/Kick interval = 0; the walled "
                      "scenes need one.");
    prm.leave_subsection();
  }

  void DynamicsSection::parse(ParameterHandler &prm, const EntryCheck &check, bool walled, scenes::DynamicsSettings &s)
  {
    prm.enter_subsection("Dynamics");
    s.dynamics = scenes::dynamics_names.value(prm.get("Method"));
    s.dsmc_cell = prm.get_double("DSMC cell");
    s.dsmc_time_step = prm.get_double("DSMC time step");
    prm.leave_subsection();
    if (walled && s.dynamics == scenes::Dynamics::dsmc)
      {
        if (!(s.dsmc_cell > 0))
          check.fail("Dynamics/DSMC cell", "= 0 (the whole box) is for the homogeneous scenes; a walled DSMC gas "
                                           "draws its partners within cells: give their side (> 0)");
        if (!(s.dsmc_time_step > 0))
          check.fail("Dynamics/DSMC time step", "= 0 (the rule) is for the homogeneous scenes; a walled DSMC gas "
                                                "needs its step (> 0), short against a flight across a cell and "
                                                "against its mean free time");
      }
  }

  void DynamicsSection::check_observers(const EntryCheck &check, const scenes::DynamicsSettings &s,
                                        bool walled, bool coarse_graining, bool event_log)
  {
    if (s.dynamics != scenes::Dynamics::dsmc)
      return;
    if (coarse_graining && walled)
      check.fail("Dynamics/Method", "= dsmc coarse-grains homogeneous scenes only: leave 'Coarse graining/Widths' "
                                    "empty in a walled scene or use event_driven");
    if (event_log)
      check.fail("Dynamics/Method", "= dsmc reports no events to log: leave 'Run/Event log' false or use "
                                    "event_driven");
  }

  void RunSection::declare(ParameterHandler &prm, const Defaults &d)
  {
    prm.declare_entry("End time", d.end_time, Patterns::Double(0), "Simulated time at which the run stops (> 0).");
    prm.declare_entry("Transient", d.transient, Patterns::Double(0),
                      "What ends before this time is left out of the averages, profiles and statistics in "
                      "summary.json; must be smaller than the end time.");
    prm.declare_entry("Seed", "1", Patterns::Integer(0), "Random seed: the same seed gives the same run.");
    prm.declare_entry("Quiet", "false", Patterns::Bool(), "Suppress progress output.");
    prm.declare_entry("Checkpoint interval", "600", Patterns::Double(0),
                      "Wall-clock seconds between checkpoints (checkpoint.bin, written atomically); 0: none "
                      "during the run.");
    prm.declare_entry("Keep checkpoint", "false", Patterns::Bool(),
                      "Keep the checkpoint of a run that ran to its end (to continue it later with a larger End "
                      "time); false removes it. A run stopped by SIGTERM or SIGINT always keeps its checkpoint.");
    prm.declare_entry("Restart from", "", Patterns::Anything(),
                      "Checkpoint file to continue from; empty starts afresh. The set-up must be the same (the end "
                      "time may be larger); not with an event log.");
  }

  void RunSection::parse(ParameterHandler &prm, const EntryCheck &check, scenes::RunSettings &s)
  {
    s.end_time = prm.get_double("End time");
    s.transient = prm.get_double("Transient");
    s.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
    s.quiet = prm.get_bool("Quiet");
    s.checkpoint_interval = prm.get_double("Checkpoint interval");
    s.keep_checkpoint = prm.get_bool("Keep checkpoint");
    s.restart_from = prm.get("Restart from");
    check.positive("Run/End time", s.end_time);
    if (s.transient >= s.end_time)
      check.fail("Run/Transient", "= " + format(s.transient) +
                                    " leaves nothing to average: it must be smaller than Run/End time = " +
                                    format(s.end_time));
    if (!s.restart_from.empty() && !file_exists(s.restart_from))
      check.fail("Run/Restart from", "names a checkpoint that does not exist: " + s.restart_from);
  }

  void SamplingEntries::declare(ParameterHandler &prm, const char *sample_interval)
  {
    prm.declare_entry("Sample interval", sample_interval, Patterns::Double(0),
                      "Simulated time between samples (> 0): each sample integrates the pressure and temperature "
                      "exactly over its window.");
    prm.declare_entry("Maximum collisions", "0", Patterns::Double(0),
                      "Stop after this many binary collisions in total (may be written 1e9); 0 means no limit.");
    prm.declare_entry("Snapshot interval", "0", Patterns::Double(0),
                      "Simulated time between snapshots of positions and velocities (snapshot_NNNNNN.h5, from "
                      "t = 0), rounded to sample times; 0 writes none. 'granscale cg' computes the seed's "
                      "statistics from them.");
    prm.declare_entry("Event log", "false", Patterns::Bool(),
                      "Record every flight, collision and wall hit of the production windows in events.h5, so that "
                      "'granscale cg' can coarse-grain the run afterwards with any kernel and widths (about "
                      "(3d + 1) x 8 bytes per flight, 3d x 8 per collision; dimensions 2 and 3 for the "
                      "homogeneous scenes; not kept in checkpoints).");
    prm.declare_entry("Sort interval", "20", Patterns::Integer(0),
                      "Samples between spatial re-sorts of the particle storage (cache locality); 0 never.");
  }

  void SamplingEntries::parse(ParameterHandler &prm, const EntryCheck &check, double end_time,
                              scenes::SamplingSettings &s)
  {
    s.sample_interval = prm.get_double("Sample interval");
    s.max_collisions = static_cast<std::uint64_t>(prm.get_double("Maximum collisions"));
    s.snapshot_interval = prm.get_double("Snapshot interval");
    s.event_log = prm.get_bool("Event log");
    s.sort_interval = prm.get_integer("Sort interval");
    check.positive("Run/Sample interval", s.sample_interval);
    // every sample costs a pass over the particles: more than 1e7 of them cannot finish (the run
    // would seem to hang)
    const double samples = end_time / s.sample_interval;
    if (samples > 1e7)
      check.fail("Run/Sample interval", "= " + format(s.sample_interval) + " asks for " + format(samples) +
                                          " samples up to Run/End time = " + format(end_time) +
                                          "; at most 1e7 (each is a pass over every particle)");
  }

  void CorrelationEntries::declare(ParameterHandler &prm, const Defaults &d)
  {
    prm.declare_entry("Correlation radius min", "1", Patterns::Double(0),
                      std::string("Smallest R of ") + d.of + " (> 0).");
    prm.declare_entry("Correlation radius max", d.r_max, Patterns::Double(0),
                      std::string("Largest R of ") + d.of + ", log-spaced radii (" + d.r_max_note + ").");
    prm.declare_entry("Correlation radii", d.radii, Patterns::Integer(2, 1000), "Number of radii.");
    prm.declare_entry("Fit min", "0", Patterns::Double(0),
                      std::string("Smallest R of the d2 fit (0: ") + d.fit_min + ").");
    prm.declare_entry("Fit max", "0", Patterns::Double(0),
                      std::string("Largest R of the d2 fit (0: ") + d.fit_max + ").");
  }

  void TailRangeEntry::declare(ParameterHandler &prm)
  {
    prm.declare_entry("Tail fit range", "1, 4", Patterns::List(Patterns::Double(0), 2, 2),
                      "The range c_min, c_max of |c| (a velocity component over sqrt(2 T)) over which the tail "
                      "exponent alpha of P(c) ~ exp(-b |c|^alpha) is fitted (Poisson maximum likelihood on the "
                      "histogram's bins of 0.1, both signs pooled): 0 <= c_min < c_max <= 8, at least 0.4 apart. "
                      "The asymptotic tails of the kinetic theories lie beyond |c| of about 2.5.");
  }

  void TailRangeEntry::parse(ParameterHandler &prm, const EntryCheck &check, coupling::TailRange &range)
  {
    const auto items = dealii::Utilities::split_string_list(prm.get("Tail fit range"));
    range.min = std::stod(items[0]);
    range.max = std::stod(items[1]);
    if (!(range.max <= coupling::component_histogram_limit) || !(range.max - range.min >= 0.4 - 1e-12))
      check.fail("Tail fit range", "= " + prm.get("Tail fit range") + ": needs c_min < c_max <= " +
                                     format(coupling::component_histogram_limit) +
                                     " and at least 0.4 apart (four bins of 0.1)");
  }

  void CorrelationEntries::parse(ParameterHandler &prm, scenes::CorrelationSettings &s)
  {
    s.r_min = prm.get_double("Correlation radius min");
    s.r_max = prm.get_double("Correlation radius max");
    s.radii = prm.get_integer("Correlation radii");
    s.fit_min = prm.get_double("Fit min");
    s.fit_max = prm.get_double("Fit max");
  }
} // namespace granscale::app
