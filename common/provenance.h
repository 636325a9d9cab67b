// Where every output comes from: the granscale version, the git commit it was built from
// ("unknown" outside a checkout; "-modified" when the tracked files differed from that commit),
// the build type, the date of the run and its command line.  Every summary.json carries them as
// its `provenance` object (common/json.h), every HDF5 file as root attributes
// (common/hdf5_file.h), parameters.prm and the reports in their headers, and `granscale
// --version` prints them (docs/outputs.md, "Provenance").
#pragma once

#include <string>

namespace granscale
{
  class JsonObject;

  struct BuildInfo
  {
    const char *version, *commit, *build_type;
  };
  /// What the executable was built from (generated at build time, cmake/build_info.cmake).
  const BuildInfo &build_info();

  /// The command line of this run, as the process was called (set once by main; empty in tests
  /// that call the libraries directly).
  void set_command_line(int argc, const char *const *argv);
  const std::string &command_line();

  /// The present time, ISO 8601 in UTC ("2026-12-17T18:30:00Z").
  std::string utc_now();

  /// version, commit, build_type, date (now) and command_line, for summary.json.
  JsonObject provenance_json();

  /// "granscale VERSION (commit COMMIT, BUILD_TYPE build)".
  std::string build_line();
} // namespace granscale
