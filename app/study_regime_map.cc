// Regime maps (`Study = regime_map`); see study_regime_map.h.
#include "app/study_regime_map.h"

#include "app/parameter_sections.h"
#include "app/study.h"
#include "app/study_sweep.h"
#include "app/prm_text.h"
#include "app/study_common.h"
#include "scenes/summary_keys.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "coupling/compare.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace granscale::app
{
  using namespace study_detail;

  namespace
  {
    struct RegimeMap
    {
      std::string file, dir, base_file, base_text;
      std::vector<std::string> entries;
      std::vector<std::vector<std::string>> points; ///< per point, one value per entry
      std::string point_dir(std::size_t p) const { return dir + "/point_" + three_digits(int(p)); }
    };

    RegimeMap parse_regime_map(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      RegimeMap m;
      m.file = file;
      m.dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
      const auto fail = [&](const std::string &entry, const std::string &what) { fail_entry(file, entry, what); };
      prm.enter_subsection("Regime map");
      std::string base = prm.get("Study file");
      m.entries = split(prm.get("Sweep entries"), ',');
      for (const auto &point : split(prm.get("Points"), ';'))
        {
          std::vector<std::string> values;
          std::istringstream in(point);
          for (std::string v; in >> v;)
            values.push_back(v);
          if (values.size() != m.entries.size())
            fail("Regime map/Points", "has the point '" + dealii::Utilities::trim(point) + "' with " +
                                        std::to_string(values.size()) + " values for " +
                                        std::to_string(m.entries.size()) + " Sweep entries");
          for (const auto &v : values)
            {
              std::size_t used = 0;
              try
                {
                  (void)std::stod(v, &used);
                }
              catch (const std::exception &)
                {
                }
              if (used != v.size())
                fail("Regime map/Points", "has '" + v + "', which is not a number");
            }
          m.points.push_back(values);
        }
      prm.leave_subsection();
      if (m.entries.empty())
        fail("Regime map/Sweep entries", "must name at least one entry of the study file (e.g. Physics/Restitution)");
      if (m.points.size() < 2)
        fail("Regime map/Points", "must list at least two points, separated by ';'");
      m.base_file = relative_to(file, base);
      if (m.base_file.empty())
        fail("Regime map/Study file", "names a file that does not exist: " + base);
      m.base_text = file_text(m.base_file);
      return m;
    }

    /// The median of the finite values of `v` where `use` is set.
    double median(const std::vector<double> &v, const std::vector<double> &use)
    {
      std::vector<double> x;
      for (std::size_t i = 0; i < v.size(); ++i)
        if (use[i] > 0 && std::isfinite(v[i]))
          x.push_back(v[i]);
      if (x.empty())
        return nan;
      std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
      return x[x.size() / 2];
    }

    /// A temperature minimum of a point's summary (minimum_json in app/study.cc), copied.
    JsonObject temperature_minimum(const Summary &s, const std::string &key)
    {
      JsonObject j;
      j.set("interior", s.tree.get<bool>(key + ".interior"));
      for (const char *field : {"y", "temperature", "temperature_error", "knudsen", "rise", "rise_z", "beta_above",
                                "beta_above_error", "beta_above_fit_error", "beta_above_chi2", "beta_above_dof", "beta_above_points",
                                "density_span_above"})
        j.set(field, s.number(key + "." + field));
      return j;
    }

    /// One point's row of the map, from its study's summary.json and study.h5.
    JsonObject point_row(const RegimeMap &m, std::size_t p)
    {
      const std::string dir = m.point_dir(p);
      const Summary s(dir + "/summary.json");
      JsonObject row;
      for (std::size_t e = 0; e < m.entries.size(); ++e)
        row.set(m.entries[e], std::stod(m.points[p][e]));
      const double r = s.number("restitution"), n = s.number(scenes::keys::particles);
      row.set("restitution", r);
      row.set("sqrt_one_minus_r2", std::sqrt(std::max(0.0, 1.0 - r * r)));
      row.set("n_one_minus_r", n * (1.0 - r));
      const Hdf5Reader h5(dir + "/study.h5");
      row.set("bulk_knudsen", median(h5.read("/particles/knudsen"), h5.read("/particles/compared")));
      row.set("particle_temperature_minimum", temperature_minimum(s, "particle_temperature_minimum"));
      JsonObject closures;
      for (const auto &[name, model] : s.tree.get_child("continuum"))
        {
          JsonObject c;
          c.set("converged", model.get<bool>("converged"));
          if (model.get<bool>("converged"))
            c.set("temperature_minimum", temperature_minimum(s, "continuum." + name + ".temperature_minimum"));
          if (model.get<bool>("converged"))
            for (const auto &[quantity, d] : model.get_child("quantities"))
              {
                JsonObject q;
                const auto &band = d.get_child("bands.hydrodynamic");
                q.set("compared_points", band.get<int>("compared_points"));
                const auto rms = band.get<std::string>("rms_relative_difference");
                const auto err = band.get<std::string>("rms_relative_error");
                q.set("rms_relative_difference", rms == "null" ? nan : std::stod(rms));
                q.set("rms_relative_error", err == "null" ? nan : std::stod(err));
                q.set("verdict", d.get<std::string>("verdict"));
                c.set(quantity, q);
              }
          closures.set(name, c);
        }
      row.set("closures", closures);
      JsonObject local;
      if (const auto tests = s.tree.get_child_optional("local_tests"))
        for (const auto &[name, t] : *tests)
          {
            JsonObject l;
            for (const auto &[test, d] : t)
              {
                const auto f = d.get<std::string>("bands.hydrodynamic.factor");
                const auto fe = d.get<std::string>("bands.hydrodynamic.factor_error");
                JsonObject x;
                x.set("factor", f == "null" ? nan : std::stod(f));
                x.set("factor_error", fe == "null" ? nan : std::stod(fe));
                l.set(test, x);
              }
            local.set(name, l);
          }
      row.set("local_tests", local);
      return row;
    }
  } // namespace

  void declare_regime_map_study(ParameterHandler &prm)
  {
    declare_study_header(prm);
    prm.enter_subsection("Regime map");
    prm.declare_entry("Study file", "", Patterns::Anything(),
                      "A profile study (Study = vibrated_bed or inclined_channel), relative to this file's "
                      "directory unless absolute; each point runs it with the swept entries set.");
    prm.declare_entry("Sweep entries", "Physics/Restitution", Patterns::Anything(),
                      "Comma-separated entries of the study file that the points set, e.g. Physics/Restitution, "
                      "Physics/Inclination.");
    prm.declare_entry("Points", "", Patterns::Anything(),
                      "The points, separated by ';', each as many space-separated numbers as Sweep entries, e.g. "
                      "'0.99; 0.95; 0.9' or '0.9 20; 0.9 25'. At least two.");
    prm.leave_subsection();
  }

  std::string run_regime_map_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                                   bool report, bool check)
  {
    RegimeMap m = parse_regime_map(prm, file, output_dir);
    if (check)
      {
        // each point is a study file of its own: checked as such, in a scratch directory
        const ScratchDirectory scratch("granscale_check_map");
        for (std::size_t p = 0; p < m.points.size(); ++p)
          {
            const std::string point_file = (scratch.path / ("point_" + three_digits(int(p)) + ".prm")).string();
            std::string text = m.base_text + "\n" + override_marker() + "\n";
            for (std::size_t e = 0; e < m.entries.size(); ++e)
              text += prm_setting(m.entries[e], m.points[p][e]);
            std::ofstream(point_file) << text;
            run_study_file(point_file, m.point_dir(p), false, true);
          }
        return m.dir;
      }
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    if (rank == 0)
      {
        make_directories(m.dir);
        write_parameters(prm, file, m.dir);
      }
    for (std::size_t p = 0; p < m.points.size(); ++p)
      {
        const std::string dir = m.point_dir(p), point_file = dir + "/study.prm";
        if (rank == 0)
          {
            make_directories(dir);
            std::string text = m.base_text + "\n" + override_marker() + "\n# granscale regime map: this point's values\n";
            for (std::size_t e = 0; e < m.entries.size(); ++e)
              text += prm_setting(m.entries[e], m.points[p][e]);
            std::ofstream(point_file) << text;
          }
        dealii::Utilities::MPI::sum(0, MPI_COMM_WORLD); // the file exists for every rank
        std::cerr << "regime map: point " << p + 1 << "/" << m.points.size() << " (";
        for (std::size_t e = 0; e < m.entries.size(); ++e)
          std::cerr << (e ? ", " : "") << m.entries[e] << " = " << m.points[p][e];
        std::cerr << ")\n";
        run_study_file(point_file, dir, report);
      }
    if (rank == 0)
      {
        JsonObject summary, points;
        summary.set("study", std::string("regime_map"));
        summary.set("study_file", m.base_file);
        std::string entries;
        for (const auto &e : m.entries)
          entries += (entries.empty() ? "" : ", ") + e;
        summary.set("sweep_entries", entries);
        for (std::size_t p = 0; p < m.points.size(); ++p)
          points.set("point_" + three_digits(int(p)), point_row(m, p));
        summary.set("points", points);
        summary.write(m.dir + "/summary.json");
        if (report)
          write_report(m.dir);
      }
    return m.dir;
  }
} // namespace granscale::app
