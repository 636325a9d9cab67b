// The profile studies' set-up (`Study = vibrated_bed | inclined_channel`, and
// the 2D bed study built on the same sections, app/study_bed_2d.h): the
// particle scene, the pairing of its walls with the continuum's and the 1D
// continuum problems, parsed once (app/study_profiles.cc), and the study's run and analysis
// (app/study_profile_analysis.cc).  Only app/ includes this.
#pragma once

#include "common/name_table.h"
#include "continuum/steady_1d.h"
#include "coupling/profile_pairing.h"
#include "scenes/walled_scene.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app::study_detail
{
  /// What a continuum run takes at its ends (Continuum/Boundary data): the wall laws; the particles'
  /// measured floor data in place of the floor law; or the bulk between the walls' layer edges with
  /// the particles' temperatures held there (coupling::layer_edge_problem).
  enum class BoundaryData
  {
    model,
    measured,
    layer_edges
  };
  inline const NameTable<BoundaryData, 3> boundary_data_names{
    "boundary data",
    {{{BoundaryData::model, "model"}, {BoundaryData::measured, "measured"}, {BoundaryData::layer_edges, "layer_edges"}}}};

  struct ClosureRun
  {
    std::string name;    ///< directory and key: the closure's name, with _measured or _layer_edges but for model
    std::string closure; ///< the closure's name alone (its local tests are shared by its runs)
    continuum::Steady1dSettings settings;
    BoundaryData data = BoundaryData::model;
  };

  struct Study
  {
    std::string kind, file, dir;
    bool channel = false;
    coupling::ProfilePairing pairing;
    double acceleration = 0, inclination = 0; ///< Physics/Acceleration and Inclination (degrees)
    int replicas = 1;
    scenes::WalledSceneSettings particles;
    std::vector<ClosureRun> closures;
    int refinement_levels = 0;
    double comparison_width = 0, threshold = 3, minimum_solid_fraction = 1e-3, failing_fraction = 0.01;
    bool bulk_mass = false; ///< Comparison/Continuum mass = bulk
    double layer_edge_distance = 6; ///< Continuum/Layer edge distance (diameters) times the diameter
  };

  /// Sections Physics, Particles, Continuum and Comparison of a profile study of kind `study`.
  void declare_study(dealii::ParameterHandler &prm, const std::string &study);
  /// Parse them (InputError naming the entry for bad values).
  Study parse_study(dealii::ParameterHandler &prm, const std::string &file, const std::string &output_dir);

  /// Run the profile study of `file` (its entries read into `prm`) into `output_dir` (the file's
  /// entry if empty): the particle replicas over the MPI ranks, then on rank 0 the analysis, the
  /// verdict lines and, when asked, the report.  Every rank calls it; returns the output directory.
  std::string run_profile_study(dealii::ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                                bool report, bool check = false);
  /// Everything after the particle runs (rank 0): the replicas combined, the continuum solved and
  /// compared per closure run, the local tests; study.h5 and summary.json (study_profile_analysis.cc).
  void analyse_profile_study(const Study &st);
  /// One line per continuum run of a profile study in DIR (its summary.json): each quantity's verdict
  /// and rms difference in the hydrodynamic band (Kn < 0.1), or why the run has none.
  void print_profile_verdicts(const std::string &dir, std::ostream &out);
} // namespace granscale::app::study_detail
