// Paired particle/continuum studies: `granscale study FILE.prm`.
//
// One study file describes one physical scene (particles per unit width, r,
// r_w, gravity, the walls) once; the driver maps it onto the particle scene
// (independent replicas, streaming coarse-graining at several widths) and onto
// the steady continuum problem (one solve per closure and boundary-data
// choice), compares them at equal resolution, and writes study.h5,
// summary.json and the HTML report.  Replicas are spread over MPI ranks;
// everything is combined in replica order on rank 0, so the results do not
// depend on the number of ranks.  Definitions: docs/models.md "Paired
// studies"; outputs: docs/outputs.md.
#pragma once

#include <iosfwd>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  const std::vector<std::string> &study_names();
  /// "vibrated_bed|inclined_channel|..." (the Selection of the Study entry).
  std::string study_name_pattern();
  /// The entries every study file has: Study and Output directory.
  void declare_study_header(dealii::ParameterHandler &prm);

  /// Print every parameter of a study kind with default, pattern and description.
  void print_study_parameters(const std::string &study, std::ostream &out);

  /// Run the study of `file` into `output_dir` (the file's entry if empty); every MPI rank calls
  /// it.  Writes the report unless `report` is false.  Returns the output directory.  With `check`,
  /// the file and every scene file it would run are read and checked, and nothing runs or is
  /// written there (`granscale check`).
  std::string run_study_file(const std::string &file, const std::string &output_dir, bool report, bool check = false);

  /// Whether `file` sets a Study entry (a study file, not a scene file).
  bool is_study_file(const std::string &file);

  /// Write DIR/report.html from DIR/study.h5 (or a homogeneous run's output) and the index page of
  /// DIR's parent, with the Python found at configure time.  std::runtime_error if it fails.
  void write_report(const std::string &dir);
  /// A study's last phase, called on every rank: on rank 0 `analyse`, then `verdicts` of DIR on stdout
  /// (flushed before the report script writes its line) and, when asked, the report; a failure on
  /// any rank is one on all (`what` names the phase).
  void finish_study(const std::string &dir, const std::string &what, bool report, const std::function<void()> &analyse,
                    const std::function<void(const std::string &, std::ostream &)> &verdicts);
} // namespace granscale::app
