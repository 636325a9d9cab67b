// The parameter sections that several scenes and studies share, each declared and parsed in one
// place: the particle scenes' Particles and Run sections (scenes/scene_settings.h holds what they
// parse into), and the pieces of the scenes' declarations that the paired studies reuse
// (app/study.cc).  Only app/ includes this header; it names deal.II's ParameterHandler.
#pragma once

#include "app/input.h"
#include "coupling/statistics.h"
#include "particles/walls.h"

#include <iosfwd>
#include <sstream>
#include <string>

namespace dealii
{
  class ParameterHandler;
}
namespace granscale::scenes
{
  struct WalledSceneSettings;
  struct ParticleSettings;
  struct RunSettings;
  struct SamplingSettings;
  struct CorrelationSettings;
  struct DynamicsSettings;
}
namespace granscale::continuum
{
  struct Steady1dSettings;
}

namespace granscale::app
{
  /// Checks of parsed values with one-line messages naming the file and the entry (InputError).
  struct EntryCheck
  {
    std::string file;
    std::string prefix = ""; ///< the enclosing subsections (e.g. "Particles/") when reused in a study
    [[noreturn]] void fail(const std::string &entry, const std::string &what) const
    {
      throw InputError(file + ": entry '" + prefix + entry + "' " + what);
    }
    /// `value` of `entry` must be positive.
    void positive(const std::string &entry, double value) const;
    /// Read `entry` of the current subsection (named `section` + entry in messages); must be positive.
    double positive(dealii::ParameterHandler &prm, const std::string &section, const std::string &entry) const;
  };

  /// The bumpy floor's spacing rules (particles::BumpyFloor: a whole number of bumps along the floor's
  /// `length`, none so far apart that a particle of `diameter` falls between two), failing on
  /// `spacing_entry` with the length's entry named.
  void check_bump_spacing(const EntryCheck &check, const particles::BumpyFloor &bumps, double length,
                          double diameter, const std::string &spacing_entry, const std::string &length_entry);

  /// A number as it stands in a message: the shortest form that the stream gives.
  inline std::string format(double x)
  {
    std::ostringstream o;
    o << x;
    return o.str();
  }

  /// Section Dynamics of the particle scenes (entered and left here): the engine or the DSMC gas,
  /// its cells and time step.  `walled`: the walled scenes' description and checks (cells and a
  /// step required).
  struct DynamicsSection
  {
    static void declare(dealii::ParameterHandler &prm);
    static void parse(dealii::ParameterHandler &prm, const EntryCheck &check, bool walled, scenes::DynamicsSettings &s);
    /// The DSMC gas has no events to log, and is coarse-grained in homogeneous scenes only: refuse
    /// the event log, and coarse graining in a walled scene.
    static void check_observers(const EntryCheck &check, const scenes::DynamicsSettings &s, bool walled,
                                bool coarse_graining, bool event_log);
  };

  /// Section Particles of the event-driven scenes (declared inside the current subsection, which
  /// the caller enters, so that a scene can add its own entries beside these): N, sigma, r, the TC
  /// model's t_c and the initial temperature.  Parsing checks them (one line naming the entry).
  struct ParticlesSection
  {
    struct Defaults
    {
      const char *n, *restitution, *collapse_time;
    };
    static void declare(dealii::ParameterHandler &prm, const Defaults &defaults);
    static void parse(dealii::ParameterHandler &prm, const EntryCheck &check, scenes::ParticleSettings &s);
  };

  /// Section Run of every particle scene (inside the current subsection): end time, transient,
  /// seed, progress output, checkpoints and the restart.  Parsing checks that the end time is
  /// positive, the transient below it and the checkpoint to restart from there.
  struct RunSection
  {
    struct Defaults
    {
      const char *end_time, *transient;
    };
    static void declare(dealii::ParameterHandler &prm, const Defaults &defaults);
    static void parse(dealii::ParameterHandler &prm, const EntryCheck &check, scenes::RunSettings &s);
  };

  /// The Run entries of the event-driven scenes beside RunSection's: the sample interval, a
  /// collision limit, snapshots, the event log and the re-sorting.  Parsing refuses more than 1e7
  /// samples up to the end time.
  struct SamplingEntries
  {
    static void declare(dealii::ParameterHandler &prm, const char *sample_interval);
    static void parse(dealii::ParameterHandler &prm, const EntryCheck &check, double end_time,
                      scenes::SamplingSettings &s);
  };

  /// The entries of the seed's correlation integral C(R) and its d2 fit (inside the current
  /// subsection, Statistics): the radii and the fit range, with the scene's defaults and the text
  /// of what they measure.
  struct CorrelationEntries
  {
    struct Defaults
    {
      const char *r_max, *radii;
      const char *of;         ///< what the radii are of, e.g. "the correlation integral C(R)"
      const char *r_max_note; ///< said of the largest radius
      const char *fit_min, *fit_max; ///< what a fit bound of 0 means
    };
    static void declare(dealii::ParameterHandler &prm, const Defaults &defaults);
    static void parse(dealii::ParameterHandler &prm, scenes::CorrelationSettings &s);
  };

  /// The range of |c| of the velocity tails' fits (inside the current subsection, Statistics):
  /// `Tail fit range`, two numbers 0 <= min < max <= 8 at least 0.4 apart (four bins).
  struct TailRangeEntry
  {
    static void declare(dealii::ParameterHandler &prm);
    static void parse(dealii::ParameterHandler &prm, const EntryCheck &check, coupling::TailRange &range);
  };

  /// The walled scenes' `Run` and `Coarse graining` subsections, inside the current subsection.
  void declare_particle_run(dealii::ParameterHandler &prm, const char *end_time, const char *transient,
                            const char *bin);
  /// Parse them (and check them; messages name `prefix` + the entry) into `s`.
  void parse_particle_run(dealii::ParameterHandler &prm, const std::string &file, const std::string &prefix,
                          scenes::WalledSceneSettings &s);

  /// The walled scenes' `Coarse graining` subsection (widths, kernel, bin, blocks) and its parsing.
  void declare_slab_coarse_graining_section(dealii::ParameterHandler &prm);
  void parse_slab_coarse_graining_section(dealii::ParameterHandler &prm, const std::string &file,
                                          scenes::WalledSceneSettings &s);

  /// The bed's `Floor` and `Lid` subsections (continuum wall models), inside the current subsection.
  void declare_bed_walls(dealii::ParameterHandler &prm);
  void parse_bed_walls(dealii::ParameterHandler &prm, const std::string &file, const std::string &prefix,
                       continuum::Steady1dSettings &s);
  /// The channel's `Bumps` and `Lid` subsections.
  void declare_channel_walls(dealii::ParameterHandler &prm);
  void parse_channel_walls(dealii::ParameterHandler &prm, const std::string &file, const std::string &prefix,
                           continuum::Steady1dSettings &s);
  /// The steady solver's `Numerics` subsection.
  void declare_steady_numerics(dealii::ParameterHandler &prm);
  void parse_steady_numerics(dealii::ParameterHandler &prm, const std::string &file, const std::string &prefix,
                             continuum::Steady1dSettings &s);

  /// Parse `file` into declared `prm`; InputError (one line, naming `what` for the allowed entries).
  std::string read_parameter_file(const std::string &file, dealii::ParameterHandler &prm, const std::string &what);
  /// Write the complete parameters as parsed, defaults included, to dir/parameters.prm.
  void write_parameters(dealii::ParameterHandler &prm, const std::string &file, const std::string &dir);
  /// Print every declared entry with default, pattern and description.
  void print_declared_parameters(dealii::ParameterHandler &prm, const std::string &title, std::ostream &out);
} // namespace granscale::app
