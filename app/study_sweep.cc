// Sweep studies; see study_sweep.h.
#include "app/study_sweep.h"

#include "app/prm_text.h"
#include "app/parameter_sections.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/statistics.h"
#include "continuum/homogeneous.h"
#include "coupling/compare.h"
#include "scenes/homogeneous_scene.h"
#include "scenes/summary_keys.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>

namespace granscale::app
{
  using namespace study_detail;

  namespace
  {
    using dealii::Utilities::trim;

    struct Quantity
    {
      std::string measured, reference; ///< summary keys, a number, or continuum_temperature
    };

    struct Sweep
    {
      std::string file, dir, scene_file, scene_text, entry, closure;
      std::vector<double> values;      ///< the points' values, when they are numbers
      std::vector<std::string> words;  ///< the points' values, when they are words (a Selection entry)
      std::vector<std::pair<std::string, std::string>> overrides;
      std::vector<Quantity> quantities;
      int replicas = 1;
      std::uint64_t seed = 1;
      double threshold = 3;
      int points() const { return std::max<int>(1, int(std::max(values.size(), words.size()))); }
      bool swept() const { return !values.empty() || !words.empty(); }
      std::string point_dir(int p) const { return dir + "/point_" + three_digits(p); }
      std::string replica_dir(int p, int k) const { return point_dir(p) + "/replica_" + three_digits(k); }
    };

    Sweep parse_sweep(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      Sweep sw;
      sw.file = file;
      sw.dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
      const auto fail = [&](const std::string &entry, const std::string &what) { fail_entry(file, entry, what); };
      prm.enter_subsection("Scene");
      std::string scene = prm.get("Parameter file");
      sw.entry = trim(prm.get("Sweep entry"));
      // numbers, or else words (the values of a Selection entry such as Floor/Kind), each as written
      for (const auto &v : split(prm.get("Sweep values"), ','))
        sw.words.push_back(trim(v));
      if (std::all_of(sw.words.begin(), sw.words.end(), [](const std::string &w) {
            char *end = nullptr;
            std::strtod(w.c_str(), &end);
            return !w.empty() && *end == '\0';
          }))
        {
          for (const auto &w : sw.words)
            sw.values.push_back(std::stod(w));
          sw.words.clear();
        }
      for (const auto &o : split(prm.get("Overrides"), ';'))
        {
          const auto eq = o.find('=');
          if (eq == std::string::npos || trim(o.substr(0, eq)).empty())
            fail("Scene/Overrides", "has '" + o + "'; each item must read Section/Entry = value");
          sw.overrides.push_back({trim(o.substr(0, eq)), trim(o.substr(eq + 1))});
        }
      sw.replicas = prm.get_integer("Replicas");
      sw.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
      prm.leave_subsection();
      prm.enter_subsection("Comparison");
      for (const auto &q : split(prm.get("Quantities"), ','))
        {
          const auto colon = q.find(':');
          if (colon == std::string::npos)
            fail("Comparison/Quantities", "has '" + q + "'; each item must read measured_key:reference");
          const std::string measured = trim(q.substr(0, colon));
          // the summary keeps one comparison per measured key: a second would replace the first
          for (const auto &earlier : sw.quantities)
            if (earlier.measured == measured)
              fail("Comparison/Quantities", "compares '" + measured + "' twice; each measured key takes one reference");
          sw.quantities.push_back({measured, trim(q.substr(colon + 1))});
        }
      sw.threshold = prm.get_double("Threshold");
      prm.leave_subsection();
      prm.enter_subsection("Continuum");
      sw.closure = prm.get("Homogeneous model");
      prm.leave_subsection();
      if (!(sw.threshold > 0))
        fail("Comparison/Threshold", "must be positive");
      if (sw.entry.empty() == sw.swept())
        fail(sw.entry.empty() ? "Scene/Sweep entry" : "Scene/Sweep values",
             "must be given together with Scene/" + std::string(sw.entry.empty() ? "Sweep values" : "Sweep entry"));
      // the scene file, relative to the study file's directory
      sw.scene_file = relative_to(file, scene);
      if (sw.scene_file.empty())
        fail("Scene/Parameter file", "names a file that does not exist: " + scene);
      sw.scene_text = file_text(sw.scene_file);
      for (const auto &q : sw.quantities)
        if (q.reference == "continuum_temperature" && sw.closure == "none")
          fail("Comparison/Quantities", "uses continuum_temperature but Continuum/Homogeneous model is none");
      return sw;
    }

    /// The scene file of point p, replica k: the scene's text, then the overrides (later
    /// settings win in a .prm file).
    std::string input_text(const Sweep &sw, int p, int k)
    {
      std::string text = sw.scene_text + "\n" + override_marker() + "\n# granscale study: overrides of this point and replica\n";
      for (const auto &[path, value] : sw.overrides)
        text += prm_setting(path, value);
      if (!sw.values.empty())
        text += prm_setting(sw.entry, format(sw.values[p]));
      if (!sw.words.empty())
        text += prm_setting(sw.entry, sw.words[p]);
      text += prm_setting("Run/Seed", std::to_string(sw.seed + std::uint64_t(k)));
      text += prm_setting("Run/Quiet", "true");
      return text;
    }

    /// The 0D continuum partner of a homogeneous replica, from the parameters in its summary.
    continuum::HomogeneousSolution homogeneous_continuum(const Sweep &sw, const Summary &r, double tolerance = 1e-8)
    {
      continuum::HomogeneousProblemSettings s;
      s.closure.kind = continuum::closure_names.value(sw.closure);
      s.closure.dimension = int(r.number(scenes::keys::dimension));
      s.closure.radial_distribution = s.closure.dimension == 2 ? continuum::RadialDistribution::henderson
                                                               : continuum::RadialDistribution::carnahan_starling;
      s.closure.restitution = r.number(scenes::keys::restitution);
      s.packing_fraction = r.number(scenes::keys::packing_fraction);
      s.initial_temperature = r.number(scenes::keys::initial_temperature);
      s.bath = scenes::homogeneous_scene_names.value(r.tree.get<std::string>(scenes::keys::scene)) == scenes::HomogeneousScene::driven;
      if (s.bath)
        {
          s.bath_temperature = r.number(scenes::keys::bath_temperature);
          s.damping_time = r.number(scenes::keys::damping_time);
          s.kick_interval = r.number(scenes::keys::kick_interval);
        }
      s.end_time = r.number(scenes::keys::simulated_time);
      s.output_interval = s.end_time / 200.0;
      s.relative_tolerance = tolerance;
      s.absolute_tolerance = 1e-4 * tolerance;
      return continuum::solve_homogeneous(s);
    }

    void analyse(const Sweep &sw)
    {
      Hdf5File h5(sw.dir + "/study.h5");
      JsonObject summary;
      summary.set("study", "sweep");
      summary.set("scene_file", sw.scene_file);
      summary.set("sweep_entry", sw.entry);
      if (sw.words.empty())
        summary.set("sweep_values", sw.values);
      else
        summary.set("sweep_values", sw.words);
      summary.set("replicas", sw.replicas);
      summary.set("threshold", sw.threshold);
      summary.set("continuum_model", sw.closure);
      JsonObject points;
      std::vector<std::pair<double, double>> first; // point 0's value and error of every quantity
      double cpu = 0;
      int agree = 0, compared = 0;
      for (int p = 0; p < sw.points(); ++p)
        {
          std::vector<Summary> reps;
          for (int k = 0; k < sw.replicas; ++k)
            reps.emplace_back(sw.replica_dir(p, k) + "/summary.json");
          const std::string scene = reps[0].tree.get<std::string>(scenes::keys::scene);
          const bool homogeneous = scenes::homogeneous_scene_names.contains(scene);
          JsonObject point;
          point.set("scene", scene);
          if (!sw.values.empty())
            point.set("value", sw.values[p]);
          if (!sw.words.empty())
            point.set("value", sw.words[p]);
          for (const auto &r : reps)
            cpu += r.number(scenes::keys::wall_seconds);
          const std::string g = "/points/" + three_digits(p) + "/";
          double continuum_T = nan;
          if (homogeneous && sw.closure != "none")
            {
              const auto sol = homogeneous_continuum(sw, reps[0]);
              continuum_T = sol.steady_temperature > 0 ? sol.steady_temperature : sol.temperature.back();
              h5.write(g + "continuum/time", sol.time);
              h5.write(g + "continuum/temperature", sol.temperature);
              point.set("continuum_temperature", continuum_T);

              // run time against error for T: the particles' relative standard error after 1, 2, ...
              // replicas against their CPU time; the continuum's time-integration error (final T
              // against a solve at tolerance 1e-12) against its time; the model error between them
              std::vector<double> p_seconds, p_error, c_tolerance, c_seconds, c_error;
              std::vector<std::vector<double>> v, e;
              double t = 0;
              for (const auto &r : reps)
                {
                  v.push_back({r.number(scenes::keys::granular_temperature)});
                  const double err = r.number(std::string(scenes::keys::granular_temperature) + "_error");
                  e.push_back({std::isfinite(err) ? err : 0.0});
                  t += r.number(scenes::keys::wall_seconds);
                  const auto c = coupling::combine_replicas(v, e);
                  p_seconds.push_back(t);
                  p_error.push_back(c.error[0] > 0 ? c.error[0] / c.mean[0] : nan); // unknown: one run, no in-run error
                }
              const double T_exact = homogeneous_continuum(sw, reps[0], 1e-12).temperature.back();
              for (double tol = 1e-2; tol > 1e-9; tol /= 10)
                {
                  const auto c = homogeneous_continuum(sw, reps[0], tol);
                  c_tolerance.push_back(tol);
                  c_seconds.push_back(c.wall_seconds);
                  c_error.push_back(std::abs(c.temperature.back() / T_exact - 1.0));
                }
              const auto all = coupling::combine_replicas(v, e);
              const double model = std::abs(all.mean[0] / sol.temperature.back() - 1.0);
              h5.write(g + "work_precision/particle_seconds", p_seconds);
              h5.write(g + "work_precision/particle_error", p_error);
              h5.write(g + "work_precision/continuum_tolerance", c_tolerance);
              h5.write(g + "work_precision/continuum_seconds", c_seconds);
              h5.write(g + "work_precision/continuum_error", c_error);
              h5.attribute(g + "work_precision", "model_error", model);
              h5.attribute(g + "work_precision", "model_error_resolution", all.error[0] / all.mean[0]);
              point.set("model_error_temperature", model);
            }
          if (homogeneous)
            {
              const Hdf5Reader r0(sw.replica_dir(p, 0) + "/output.h5");
              h5.write(g + "timeseries/time", r0.read("/timeseries/time"));
              h5.write(g + "timeseries/temperature", r0.read("/timeseries/temperature_mean"));
              if (r0.exists("/resolution/widths"))
                {
                  h5.write(g + "resolution/widths", r0.read("/resolution/widths"));
                  for (const char *field : {"pressure_mass", "pressure_kinetic_mass", "pressure_collisional_mass",
                                            "temperature_mass", "density_mass", "pressure_volume"})
                    {
                      std::vector<std::vector<double>> v, e;
                      for (int k = 0; k < sw.replicas; ++k)
                        {
                          const Hdf5Reader r(sw.replica_dir(p, k) + "/output.h5");
                          v.push_back(r.read(std::string("/resolution/") + field));
                          e.push_back(r.read(std::string("/resolution/") + field + "_error"));
                        }
                      const auto s = coupling::combine_replicas(v, e);
                      h5.write(g + "resolution/" + field, s.mean);
                      h5.write(g + "resolution/" + field + "_error", s.error);
                    }
                }
            }
          JsonObject quantities;
          for (const auto &q : sw.quantities)
            {
              std::vector<std::vector<double>> v, e;
              for (const auto &r : reps)
                {
                  v.push_back({r.number(q.measured)});
                  const double err = r.optional_number(q.measured + "_error"); // some figures have none
                  e.push_back({std::isfinite(err) ? err : 0.0});
                }
              const auto s = coupling::combine_replicas(v, e);
              const std::size_t qi = &q - sw.quantities.data();
              if (p == 0)
                first.push_back({s.mean[0], s.error[0]});
              double reference = nan, reference_error = 0;
              if (q.reference == "first_point")
                {
                  if (p > 0)
                    {
                      reference = first[qi].first;
                      reference_error = first[qi].second;
                    }
                }
              else if (q.reference == "continuum_temperature")
                reference = continuum_T;
              else
                {
                  try
                    {
                      std::size_t used = 0;
                      reference = std::stod(q.reference, &used);
                      if (used != q.reference.size())
                        reference = nan;
                    }
                  catch (const std::exception &)
                    {
                      double sum = 0;
                      for (const auto &r : reps)
                        sum += r.number(q.reference);
                      reference = sum / reps.size();
                    }
                }
              const double z = z_score(s.mean[0], s.error[0], reference, reference_error);
              JsonObject j;
              j.set("value", s.mean[0]);
              j.set("error", s.error[0]);
              j.set("reference", reference);
              j.set("reference_error", reference_error);
              j.set("reference_key", q.reference);
              j.set("z", z);
              const bool finite = std::isfinite(z);
              j.set("verdict", !finite ? std::string("not compared")
                               : std::abs(z) <= sw.threshold ? std::string("agrees")
                                                              : std::string("fails"));
              compared += finite;
              agree += finite && std::abs(z) <= sw.threshold;
              quantities.set(q.measured, j);
            }
          point.set("quantities", quantities);
          points.set("point_" + three_digits(p), point);
        }
      summary.set("particle_wall_seconds", cpu);
      summary.set("compared", compared);
      summary.set("agreeing", agree);
      summary.set("points", points);
      h5.attribute("/", "study", std::string("sweep"));
      h5.close();
      summary.write(sw.dir + "/summary.json");
    }
  } // namespace

  void declare_sweep_study(ParameterHandler &prm)
  {
    declare_study_header(prm);
    prm.enter_subsection("Scene");
    prm.declare_entry("Parameter file", "", Patterns::Anything(),
                      "The particle scene's .prm (any scene of granscale run), relative to this study file's "
                      "directory unless absolute.");
    prm.declare_entry("Overrides", "", Patterns::Anything(),
                      "Settings applied to every point and replica, 'Section/Entry = value' separated by ';', e.g. "
                      "'Run/End time = 500; Coarse graining/Widths = 1, 2, 4'.");
    prm.declare_entry("Sweep entry", "", Patterns::Anything(),
                      "The entry varied over the points, as Section/Entry (e.g. Particles/Restitution); empty: one "
                      "point.");
    prm.declare_entry("Sweep values", "", Patterns::List(Patterns::Anything()),
                      "Its values, comma separated: numbers, or words for an entry that takes words (a "
                      "Selection such as Floor/Kind: vibrating, stochastic); each point's scene file checks them.");
    prm.declare_entry("Replicas", "3", Patterns::Integer(1, 10000),
                      "Independent runs per point (seeds Seed, Seed + 1, ...); errors over replicas from 3 on.");
    prm.declare_entry("Seed", "1", Patterns::Integer(0), "Seed of the first replica.");
    prm.leave_subsection();
    prm.enter_subsection("Comparison");
    prm.declare_entry("Quantities", "", Patterns::Anything(),
                      "Comma separated pairs measured:reference. measured: a key of the scene's summary.json "
                      "(its _error key, if any, gives the in-run error); reference: another key of it (e.g. "
                      "compressibility_factor_enskog), a number, continuum_temperature (the 0D continuum's "
                      "steady temperature, or its final one in free cooling), or first_point (the same quantity at "
                      "the first point, with its error: e.g. inelastic against elastic).");
    prm.declare_entry("Threshold", "3", Patterns::Double(0),
                      "A quantity agrees when |measured - reference| is at most this many standard errors.");
    prm.leave_subsection();
    prm.enter_subsection("Continuum");
    prm.declare_entry("Homogeneous model", "none", Patterns::Selection("none|" + continuum::closure_names.pattern()),
                      "Closure of the 0D continuum partner of a homogeneous scene (none: no continuum run); it "
                      "takes dimension, packing, r, T0, the bath and the end time from each point.");
    prm.leave_subsection();
  }

  namespace
  {
    /// One line: how many of the sweep's comparisons agree, and which fail with their z.
    void print_sweep_verdict(const std::string &dir, std::ostream &out)
    {
      const Summary summary(dir + "/summary.json");
      int agree = 0, compared = 0;
      std::string failing;
      for (const Summary &point : summary.children("points"))
        for (const Summary &d : point.children("quantities"))
          {
            const std::string verdict = d.word("verdict");
            if (verdict != "agrees" && verdict != "fails")
              continue; // a point compared with itself (first_point)
            ++compared;
            if (verdict == "agrees")
              ++agree;
            else
              {
                char z[32];
                std::snprintf(z, sizeof z, "%.3g", d.number("z"));
                failing += (failing.empty() ? "" : ", ") + point.name + " " + d.name + " z = " + z;
              }
          }
      out << "verdict: " << agree << " of " << compared << " comparisons agree within the threshold"
          << (failing.empty() ? std::string() : " (fail: " + failing + ")") << "\n";
    }
  } // namespace

  std::string run_sweep_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                              bool report, bool check)
  {
    const Sweep sw = parse_sweep(prm, file, output_dir);
    if (check)
      {
        check_scene_texts(sw.points(), [&](int p) { return input_text(sw, p, 0); });
        return sw.dir;
      }
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    if (rank == 0)
      write_parameters(prm, file, sw.dir);
    run_replicas("sweep", sw.points(), sw.replicas, [&](int p, int k) { return sw.replica_dir(p, k); },
                 [&](int p, int k) { return input_text(sw, p, k); });
    finish_study(sw.dir, "the sweep analysis", report, [&] { analyse(sw); }, print_sweep_verdict);
    return sw.dir;
  }
} // namespace granscale::app
