// Pieces of the scenes' parameter declarations that the paired studies reuse
// (app/study.cc), so that every entry is still declared in one place.  Only
// app/ includes this header; it names deal.II's ParameterHandler.
#pragma once

#include "app/input.h"

#include <iosfwd>
#include <string>

namespace dealii
{
  class ParameterHandler;
}
namespace granscale::scenes
{
  struct WalledSceneSettings;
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
