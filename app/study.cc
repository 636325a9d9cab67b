// The study driver: the kinds, their parameters, the dispatch of a study file to its kind, and a
// study's last phase; see study.h.
#include "app/study.h"

#include "app/input.h"
#include "app/study_bed_2d.h"
#include "app/study_common.h"
#include "app/study_hcs.h"
#include "app/study_profiles.h"
#include "app/study_regime_map.h"
#include "app/study_sweep.h"
#include "common/files.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace granscale::app
{
  using namespace study_detail;

  const std::vector<std::string> &study_names()
  {
    static const std::vector<std::string> names = {"vibrated_bed", "inclined_channel", "sweep", "regime_map",
                                                   "hcs_instability", "vibrated_bed_2d"};
    return names;
  }

  std::string study_name_pattern()
  {
    std::string s;
    for (const auto &n : study_names())
      s += (s.empty() ? "" : "|") + n;
    return s;
  }

  void declare_study_header(ParameterHandler &prm)
  {
    prm.declare_entry("Study", "vibrated_bed", Patterns::Selection(study_name_pattern()),
                      "Which study. vibrated_bed: a 2D bed of disks on a driving floor (thermal, the seed's "
                      "zero-amplitude vibrating wall, or its stochastic wall) under a flat lid or with an open top, "
                      "against the steady vibrated_bed_1d continuum profiles. inclined_channel: 2D flow down a tilted "
                      "channel with a bumpy floor and a flat lid, against inclined_channel_1d. sweep: a particle "
                      "scene over replicas and parameter points against kinetic theory and the 0D continuum. regime_map: a "
                      "profile study run at several points of its entries, the hydrodynamic band's errors against "
                      "the scale-separation parameters. hcs_instability: free cooling in boxes across the critical "
                      "size of the linear stability analysis, the shear and heat modes' growth rates from the "
                      "particles against the theory and the critical sizes measured beside the predicted ones. vibrated_bed_2d: "
                      "the vibrated_bed study's bed at several widths, particles against the 2D Navier-Stokes bed of "
                      "each width (convection rolls) and the laterally averaged profiles against the 1D solution.");
    prm.declare_entry("Output directory", "output/study", Patterns::Anything(),
                      "Directory of the study (parameters.prm, the runs, study.h5, summary.json, report.html); "
                      "overridden by --output.");
  }

  namespace
  {
    /// Declare the parameters of a study kind (one of study_names()).
    void declare_study_kind(ParameterHandler &prm, const std::string &kind)
    {
      if (kind == "sweep")
        declare_sweep_study(prm);
      else if (kind == "hcs_instability")
        declare_hcs_study(prm);
      else if (kind == "regime_map")
        declare_regime_map_study(prm);
      else
        {
          declare_study(prm, kind);
          if (kind == "vibrated_bed_2d")
            declare_bed_2d_section(prm);
        }
    }
  } // namespace

  namespace
  {
    bool is_study_kind(const std::string &name)
    {
      return std::find(study_names().begin(), study_names().end(), name) != study_names().end();
    }

    /// The kind a study file names in its entry 'Study' (InputError if it names none of them).
    std::string study_kind_of(const std::string &file)
    {
      ParameterHandler first;
      first.declare_entry("Study", "vibrated_bed", Patterns::Anything(), "");
      try
        {
          first.parse_input(file, "", true);
        }
      catch (const dealii::ExceptionBase &)
        {
          // reported with the full declarations when the file is read for its kind
        }
      const std::string kind = first.get("Study");
      if (!is_study_kind(kind))
        throw InputError(file + ": entry 'Study' is '" + kind + "'; allowed: " + study_name_pattern());
      return kind;
    }
  } // namespace

  void print_study_parameters(const std::string &study, std::ostream &out)
  {
    if (is_study_kind(study))
      {
        ParameterHandler prm;
        declare_study_kind(prm, study);
        print_declared_parameters(prm, "Parameters of study '" + study + "'", out);
        return;
      }
    // a study file, or the name of a shipped one (studies/NAME.prm of the source it was built from)
    const std::string shipped = std::string(GRANSCALE_STUDIES_DIR) + "/" + study + ".prm";
    const std::string file = file_exists(study) && !std::filesystem::is_directory(study) ? study
                             : file_exists(shipped)                                     ? shipped
                                                                                        : std::string();
    if (file.empty())
      {
        std::string names;
        std::error_code ec;
        std::vector<std::string> found;
        for (const auto &entry : std::filesystem::directory_iterator(GRANSCALE_STUDIES_DIR, ec))
          if (entry.path().extension() == ".prm")
            found.push_back(entry.path().stem().string());
        std::sort(found.begin(), found.end());
        for (const auto &f : found)
          names += (names.empty() ? "" : ", ") + f;
        throw InputError("unknown study '" + study + "': neither a study kind (" + study_name_pattern() +
                         "), nor a study file, nor a shipped study" +
                         (names.empty() ? std::string() : " (" + names + ")"));
      }
    const std::string kind = study_kind_of(file);
    out << file << " is a study of kind '" << kind << "'.\n\n";
    ParameterHandler prm;
    declare_study_kind(prm, kind);
    print_declared_parameters(prm, "Parameters of study '" + kind + "'", out);
  }

  bool is_study_file(const std::string &file)
  {
    ParameterHandler first;
    first.declare_entry("Study", "", Patterns::Anything(), "");
    try
      {
        first.parse_input(file, "", true);
      }
    catch (const dealii::ExceptionBase &)
      {
        return false; // read again, with the full declarations, by what the file is taken for
      }
    return !first.get("Study").empty();
  }

  std::string run_study_file(const std::string &file, const std::string &output_dir, bool report, bool check)
  {
    if (!file_exists(file))
      throw InputError(file + ": cannot open the parameter file (no such file)");
    const std::string kind = study_kind_of(file);
    ParameterHandler prm;
    declare_study_kind(prm, kind);
    read_parameter_file(file, prm, "granscale study-params " + kind);
    if (kind == "sweep")
      return run_sweep_study(prm, file, output_dir, report, check);
    if (kind == "hcs_instability")
      return run_hcs_study(prm, file, output_dir, report, check);
    if (kind == "regime_map")
      return run_regime_map_study(prm, file, output_dir, report, check);
    if (kind == "vibrated_bed_2d")
      return run_bed_2d_study(prm, file, output_dir, report, check);
    return run_profile_study(prm, file, output_dir, report, check);
  }

  void finish_study(const std::string &dir, const std::string &what, bool report, const std::function<void()> &analyse,
                    const std::function<void(const std::string &, std::ostream &)> &verdicts)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    on_all_ranks(
      [&] {
        if (rank != 0)
          return;
        analyse();
        verdicts(dir, std::cout);
        std::cout << std::flush; // before the report script writes its line
        if (report)
          write_report(dir);
      },
      what);
  }

  void write_report(const std::string &dir)
  {
    const char *env = std::getenv("GRANSCALE_PYTHON");
    const std::string python = env && *env ? env : GRANSCALE_PYTHON_EXECUTABLE;
    const std::string command = "\"" + python + "\" \"" + GRANSCALE_REPORT_SCRIPT + "\" \"" + dir + "\"";
    const int status = std::system(command.c_str());
    if (status != 0)
      throw std::runtime_error("the report script failed (" + command + ")");
  }
} // namespace granscale::app
