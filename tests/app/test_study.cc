// `granscale study`: a paired study in equilibrium, where particles and
// continuum must agree (and where they must not: the wall layer), miniatures
// of the shipped studies with their reports, MPI runs identical to serial
// ones, and bad study files.
#include "app/prm_text.h"
#include "app/summary_reader.h"
#include "tests/app/cli_helpers.h"

#include "common/hdf5_file.h"
#include "common/statistics.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>

namespace
{
  /// The independent check of a run's grid-field XDMF (tests/app/check_grid_xdmf.py DIR MASS).
  const std::string grid_xdmf_check =
    std::string(GRANSCALE_PYTHON) + " " + GRANSCALE_SOURCE_DIR + "/tests/app/check_grid_xdmf.py ";

  /// The report at REPORT renders in headless Chromium with every figure decoded and no script or
  /// console error (tests/app/check_report.py); its screenshot stays in the build directory
  /// (report_screenshots/NAME.png).
  void expect_report_renders(const std::string &report, const std::string &name)
  {
    const std::string chromium = GRANSCALE_CHROMIUM;
    ASSERT_TRUE(!chromium.empty() && chromium.find("NOTFOUND") == std::string::npos)
      << "no chromium to render the reports with (scripts/test.sh installs Debian's chromium)";
    std::filesystem::create_directories(GRANSCALE_SCREENSHOTS);
    const std::string command = std::string(GRANSCALE_PYTHON) + " " + GRANSCALE_SOURCE_DIR +
                                "/tests/app/check_report.py " + chromium + " " + report + " " +
                                GRANSCALE_SCREENSHOTS + "/" + name + ".png";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
  }
} // namespace

namespace
{
  class Study : public testing::Test
  {
  protected:
    void SetUp() override { std::system(("mkdir -p " + dir()).c_str()); }
  };

  boost::property_tree::ptree summary(const std::string &run_dir)
  {
    boost::property_tree::ptree t;
    boost::property_tree::read_json(dir() + run_dir + "/summary.json", t);
    return t;
  }

  std::string source(const std::string &path) { return std::string(GRANSCALE_SOURCE_DIR) + "/" + path; }

  /// A shipped study file made small: fewer replicas, a shorter run, Cells 32.
  std::string miniature(const std::string &shipped, const std::string &name, const std::string &end_time,
                        const std::string &transient, int replicas)
  {
    std::ifstream in(source(shipped));
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    text = std::regex_replace(text, std::regex("set End time = [0-9.e]+"), "set End time = " + end_time);
    text = std::regex_replace(text, std::regex("set Transient = [0-9.e]+"), "set Transient = " + transient);
    text = std::regex_replace(text, std::regex("set Replicas = [0-9]+"), "set Replicas = " + std::to_string(replicas));
    return write_prm(name, text);
  }

  /// Every leaf of a summary as "path = value", but timings and provenance.
  void leaves(const boost::property_tree::ptree &t, const std::string &path, std::map<std::string, std::string> &out)
  {
    for (const auto &[key, child] : t)
      {
        const std::string p = path.empty() ? key : path + "." + key;
        if (key == "provenance" || key == "wall_seconds" || key.find("per_second") != std::string::npos)
          continue;
        if (child.empty())
          out[p] = child.data();
        else
          leaves(child, p, out);
      }
  }

  /// A study's replica k, run again alone from its own parameters.prm (`granscale run`), gives the
  /// same summary (but timings and provenance) and the same coarse-grained fields and profiles.
  void expect_replica_repeats(const std::string &study, int k)
  {
    const std::string replica = study + "/particles/replica_00" + std::to_string(k);
    const auto r = run("run " + dir() + replica + "/parameters.prm --output " + dir() + study + "_rerun");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    std::map<std::string, std::string> a, b;
    leaves(summary(replica), "", a);
    leaves(summary(study + "_rerun"), "", b);
    EXPECT_GT(a.size(), 30u); // the bed's summary holds 42 such figures
    EXPECT_EQ(a, b);
    const granscale::Hdf5Reader first(dir() + replica + "/output.h5"), again(dir() + study + "_rerun/output.h5");
    for (const char *dataset : {"/coarse_grained/w0/density", "/coarse_grained/w0/temperature",
                                "/coarse_grained/w0/kinetic_stress", "/profiles/sonine_a2"})
      {
        const auto x = first.read(dataset), y = again.read(dataset);
        ASSERT_EQ(x.size(), y.size()) << dataset;
        for (std::size_t i = 0; i < x.size(); ++i)
          {
            if (!(std::isnan(x[i]) && std::isnan(y[i])))
              {
                ASSERT_EQ(x[i], y[i]) << dataset << " at " << i;
              }
          }
      }
  }

  /// An elastic gas of 150 disks (7.5 per unit width on a width of 20) in a box of height 30 under
  /// gravity g, between the floor and lid given (Kind and their entries), 4 replicas of 2500.
  std::string elastic_gas(const std::string &g, const std::string &floor, const std::string &lid)
  {
    return "set Study = vibrated_bed\nsubsection Physics\n  set Restitution = 1\n  set Mass per width = 7.5\n"
           "  set Height = 30\n  set Acceleration = " + g + "\n  subsection Floor\n    set Kind = " + floor +
           "\n  end\n  subsection Lid\n    set Kind = " + lid + "\n  end\nend\nsubsection Particles\n"
           "  set Width = 20\n  set Replicas = 4\n  subsection Run\n    set End time = 2500\n"
           "    set Transient = 300\n    set Quiet = true\n  end\n  subsection Coarse graining\n"
           "    set Widths = 1, 2\n  end\nend\nsubsection Continuum\n  set Closures = jenkins_richman\nend\n";
  }

  // An elastic bed on a thermal floor under an elastic lid is in equilibrium: T = T_w everywhere and
  // n(y) hydrostatic with the 2D equation of state, in both descriptions.  Scale height T/g = 50.
  const std::string equilibrium = R"(set Study = vibrated_bed
subsection Physics
  set Restitution = 1
  set Mass per width = 8
  set Height = 60
  set Acceleration = 0.02
  subsection Floor
    set Kind = thermal
    set Temperature = 1
  end
  subsection Lid
    set Kind = flat
    set Restitution = 1
  end
end
subsection Particles
  set Width = 25
  set Replicas = 4
  subsection Run
    set End time = 2500
    set Transient = 300
    set Quiet = true
  end
  subsection Coarse graining
    set Widths = 1, 2
  end
end
subsection Continuum
  set Closures = jenkins_richman
  set Refinement levels = 2
end
)";
} // namespace

TEST_F(Study, EquilibriumBedAgreesExceptInTheWallLayer)
{
  const auto r = run("study " + write_prm("eq.prm", equilibrium) + " --no-report --output " + dir() + "eq");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("eq");
  const auto q = s.get_child("continuum.jenkins_richman.quantities");
  // momentum balance holds exactly in both: the yy stress agrees at every point
  EXPECT_EQ(q.get<std::string>("pressure_yy.verdict"), "agrees");
  EXPECT_LT(q.get<double>("pressure_yy.max_abs_z"), 3.0);
  // isothermal at T_w
  EXPECT_EQ(q.get<std::string>("temperature.verdict"), "agrees");
  // the density agrees away from the floor; next to it the hard wall layers the gas (contact
  // density p/T above the local equation of state), which no local hydrodynamics has: every
  // failing region must lie within 2.5 diameters of the floor
  for (const auto &to : q.get_child("density.failing_to"))
    EXPECT_LT(to.second.get_value<double>(), 2.5);
  EXPECT_LT(q.get<double>("density.rms_relative_difference"), 3.0 * q.get<double>("density.rms_relative_error"));
  // the Knudsen bands partition the compared points, and the headline verdict is the hydrodynamic band's
  for (const char *name : {"density", "temperature", "pressure_yy"})
    {
      const auto d = q.get_child(name);
      int in_bands = 0;
      for (const char *band : {"hydrodynamic", "transitional", "kinetic"})
        in_bands += d.get<int>(std::string("bands.") + band + ".compared_points");
      EXPECT_EQ(in_bands, d.get<int>("compared_points")) << name;
      EXPECT_GT(d.get<int>("bands.hydrodynamic.compared_points"), 0) << name;
      EXPECT_EQ(d.get<std::string>("verdict"), d.get<std::string>("bands.hydrodynamic.verdict")) << name;
    }
  // no temperature jump at a thermal wall in equilibrium, in either description
  EXPECT_LT(std::abs(s.get<double>("particle_walls.floor_temperature_jump.value")),
            3.0 * s.get<double>("particle_walls.floor_temperature_jump.error"));
  EXPECT_NEAR(s.get<double>("continuum.jenkins_richman.walls.floor_temperature_jump"), 0.0, 1e-6);
  // the floor's energy flux vanishes in equilibrium within its error
  const double flux = s.get<double>("particle_walls.floor_energy_flux.value");
  const double error = s.get<double>("particle_walls.floor_energy_flux.error");
  EXPECT_LT(std::abs(flux), 4.0 * error);
  // the continuum's discretisation error falls with the refinement
  std::vector<double> e;
  for (const auto &x : s.get_child("work_precision.continuum_error"))
    e.push_back(x.second.get_value<double>());
  ASSERT_EQ(e.size(), 3u);
  EXPECT_LT(e[2], e[0]);
  // local tests: the equation of state holds at the particles' own state in the hydrodynamic band, and
  // an elastic gas dissipates nothing, so there is no cooling term to test
  const auto eos = s.get_child("local_tests.jenkins_richman.equation_of_state.bands.hydrodynamic");
  EXPECT_EQ(eos.get<std::string>("verdict"), "agrees");
  EXPECT_LT(std::abs(eos.get<double>("factor") - 1.0), 0.01);
  EXPECT_EQ(s.get<std::string>("local_tests.jenkins_richman.cooling.verdict"), "not compared");
}

// The same bed with Comparison/Continuum mass = bulk: the wall layers hold a share of the particles
// (contact density p/T above the bulk's n), the continuum given the particles' own mass between the
// layers' edges agrees with them there to the 1 % of the elastic-limit acceptance.
TEST_F(Study, WallLayersHoldTheMassTheBulkMisses)
{
  const std::string prm = std::regex_replace(equilibrium, std::regex("subsection Continuum"),
                                             "subsection Comparison\n  set Continuum mass = bulk\nend\nsubsection Continuum");
  const auto r = run("study " + write_prm("bulk.prm", prm) + " --no-report --output " + dir() + "bulk");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("bulk");
  const double mass = s.get<double>("continuum.jenkins_richman.mass_per_width");
  const double bottom = s.get<double>("particle_wall_layers.bottom_edge"), top = s.get<double>("particle_wall_layers.top_edge");
  const auto q = s.get_child("continuum.jenkins_richman.quantities");
  std::printf("[ measured ] bulk-matched mass %.5f of 8; layers' edges %.2f, %.2f; outside them n / T / p_yy rms "
              "%.3f / %.3f / %.3f %%\n",
              mass, bottom, top, 100 * q.get<double>("density.bands.hydrodynamic_outside_wall_layers.rms_relative_difference"),
              100 * q.get<double>("temperature.bands.hydrodynamic_outside_wall_layers.rms_relative_difference"),
              100 * q.get<double>("pressure_yy.bands.hydrodynamic_outside_wall_layers.rms_relative_difference"));
  EXPECT_LT(mass, 8.0 * 0.999);
  EXPECT_GT(mass, 8.0 * 0.97);
  EXPECT_GT(bottom, 0.5);
  EXPECT_LT(top, 60.0);
  for (const char *name : {"density", "temperature", "pressure_yy"})
    {
      const auto d = q.get_child(std::string(name) + ".bands.hydrodynamic_outside_wall_layers");
      EXPECT_GT(d.get<int>("compared_points"), 100) << name;
      EXPECT_LE(d.get<int>("compared_points"), q.get<int>(std::string(name) + ".bands.hydrodynamic.compared_points"));
      EXPECT_LT(d.get<double>("rms_relative_difference"), 0.01) << name;
      // and consistent with the data's noise: the rms of n independent errors exceeds their rms error
      // by more than 4 of its standard deviations (about 1/sqrt(2 n) relative) with negligible odds
      const double rms = d.get<double>("rms_relative_difference"), noise = d.get<double>("rms_relative_error");
      const int points = d.get<int>("compared_points");
      std::printf("[ measured ] %s outside the layers: rms %.3f %% against the data's own rms error %.3f %%\n", name,
                  100 * rms, 100 * noise);
      EXPECT_LE(rms, noise * (1.0 + 4.0 / std::sqrt(2.0 * points))) << name;
    }
}

// Layer edges that leave no compared point between them once the particles have run (the check
// before the runs only knows the domain's height): that run is reported as not posed, and the study
// finishes with its other runs and its report data.
TEST_F(Study, ABulkTooThinToPoseIsSaidNotFatal)
{
  const std::string prm = std::regex_replace(equilibrium, std::regex("set Closures = jenkins_richman"),
                                             "set Closures = jenkins_richman\n  set Boundary data = model, layer_edges\n"
                                             "  set Layer edge distance = 29");
  const auto r = run("study " + write_prm("thin.prm", prm) + " --no-report --output " + dir() + "thin");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("thin");
  EXPECT_FALSE(s.get<bool>("continuum.jenkins_richman_layer_edges.converged"));
  EXPECT_EQ(s.get<std::string>("continuum.jenkins_richman_layer_edges.message").rfind("not posed: ", 0), 0u);
  EXPECT_TRUE(s.get<bool>("continuum.jenkins_richman.converged"));
}

// A SIGTERM during a study's first particle replica: that replica ends at the end of its window with
// its outputs (summary.json "interrupted": true, its checkpoint), and the study stops there with exit
// code 128 + 15 and a line saying where, without running the next replicas or the analysis. The
// signal goes to granscale alone (timeout --foreground): sent to its whole process group it also
// reaches the helper processes of MPI's singleton start-up, whose end takes granscale with it.
TEST_F(Study, SigtermStopsTheStudyAfterTheRunningReplica)
{
  const std::string prm = std::regex_replace(equilibrium, std::regex("set End time = 2500"), "set End time = 1e7");
  const auto r = run("study " + write_prm("endless.prm", prm) + " --no-report --output " + dir() + "endless",
                     "timeout --foreground --preserve-status -s TERM 2 ");
  ASSERT_EQ(r.exit_code, 128 + 15) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("interrupted: signal 15 after particle replica 1"), std::string::npos) << r.stderr_text;
  EXPECT_TRUE(summary("endless/particles/replica_000").get<bool>("interrupted"));
  EXPECT_TRUE(std::filesystem::exists(dir() + "endless/particles/replica_000/checkpoint.bin"));
  EXPECT_FALSE(std::filesystem::exists(dir() + "endless/particles/replica_001"));
  EXPECT_FALSE(std::filesystem::exists(dir() + "endless/summary.json"));
}

// An elastic gas on a thermal floor at T_w = 2 under a flat lid of restitution 0.5 (the review's
// case): the laws evaluated at the particles' own state at each wall (the wall's measured normal
// stress, T at the first and last compared point) against the measured fluxes.  The Maxwellian
// level, with the local T that mixes arriving and departing particles, gave 0.046 and 0.052
// against 0.084 when this was written (46 % and 38 % low); the two-stream level 0.086 and 0.080
// (2 % and 4 %).  Asserted: two-stream within 10 %, Maxwellian more than 30 % off, both walls.
TEST_F(Study, TwoStreamWallLawsMatchTheParticlesAtTheirState)
{
  const std::string prm = elastic_gas("0.02", "thermal\n    set Temperature = 2", "flat\n    set Restitution = 0.5");
  const auto r = run("study " + write_prm("lid.prm", prm) + " --no-report --output " + dir() + "lid");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("lid");
  const double floor = s.get<double>("particle_walls.floor_energy_flux.value");
  const double lid = s.get<double>("particle_walls.lid_energy_flux.value");
  const auto law = [&](const std::string &level, const std::string &key) {
    return s.get<double>("particle_walls.law_at_particle_state." + level + "." + key);
  };
  EXPECT_LT(std::abs(law("two_stream", "floor_fluctuation_energy_flux") / floor - 1.0), 0.1);
  EXPECT_LT(std::abs(law("two_stream", "lid_energy_flux") / lid - 1.0), 0.1);
  EXPECT_GT(std::abs(law("maxwellian", "floor_fluctuation_energy_flux") / floor - 1.0), 0.3);
  EXPECT_GT(std::abs(law("maxwellian", "lid_energy_flux") / lid - 1.0), 0.3);
  // the continuum with the two-stream laws (the default) carries the measured flux within 5 %
  EXPECT_LT(std::abs(s.get<double>("continuum.jenkins_richman.walls.floor_fluctuation_energy_flux") / floor - 1.0), 0.05);
}

// The same elastic gas under the lid of r_w = 0.5, posed twice: between the walls with their laws,
// and as the bulk alone between heights 6 diameters inside the walls with the particles' temperatures
// held there (Boundary data = layer_edges).  The walls' Knudsen layers put the first 2-3 % off in n
// (3.4 % with 5000 time units per replica, studies/elastic_bed.prm); the bulk agrees with the
// particles to their noise: rms <= rms_error (1 + 4 / sqrt(2 N)), as in WallLayersHoldTheMassTheBulkMisses.
// Its heat flux, the same at both edges in a gas without dissipation, is the particles' floor flux.
TEST_F(Study, BulkBetweenTheLayerEdgesHoldsWhereTheWallLawsDoNot)
{
  std::string prm = elastic_gas("0.02", "thermal\n    set Temperature = 2", "flat\n    set Restitution = 0.5");
  prm = std::regex_replace(prm, std::regex("set Closures = jenkins_richman"),
                           "set Closures = jenkins_richman\n  set Boundary data = model, layer_edges\n"
                           "  set Layer edge distance = 6");
  const auto r = run("study " + write_prm("edges.prm", prm) + " --no-report --output " + dir() + "edges");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("edges");
  const auto band = [&](const std::string &run, const std::string &q) {
    return s.get_child("continuum." + run + ".quantities." + q + ".bands.hydrodynamic");
  };
  const auto excess = [&](const std::string &run, const std::string &q) {
    const auto b = band(run, q);
    const double rms = b.get<double>("rms_relative_difference"), noise = b.get<double>("rms_relative_error");
    const int points = b.get<int>("compared_points");
    std::printf("[ measured ] %s %s: rms %.3f %% against the data's rms error %.3f %% (%d points)\n", run.c_str(),
                q.c_str(), 100 * rms, 100 * noise, points);
    return rms / (noise * (1.0 + 4.0 / std::sqrt(2.0 * points)));
  };
  for (const char *q : {"density", "temperature", "pressure_yy"})
    EXPECT_LE(excess("jenkins_richman_layer_edges", q), 1.0) << q;
  EXPECT_GT(excess("jenkins_richman", "density"), 1.0);
  const auto e = s.get_child("continuum.jenkins_richman_layer_edges.layer_edges");
  EXPECT_DOUBLE_EQ(e.get<double>("bottom"), 6.5);
  EXPECT_DOUBLE_EQ(e.get<double>("top"), 23.5);
  const double in = e.get<double>("bottom_heat_flux"), out = e.get<double>("top_heat_flux");
  EXPECT_NEAR(in, out, 1e-8 * in);
  const double floor = s.get<double>("particle_walls.floor_energy_flux.value"),
               floor_error = s.get<double>("particle_walls.floor_energy_flux.error");
  // the bulk's flux carries the error of the temperature difference it is held to: each held T has
  // the data's relative T error (the band's rms error)
  const double ta = e.get<double>("bottom_temperature"), tb = e.get<double>("top_temperature");
  const double t_error = band("jenkins_richman_layer_edges", "temperature").get<double>("rms_relative_error");
  const double bulk_error = in * t_error * std::hypot(ta, tb) / (ta - tb);
  std::printf("[ measured ] the bulk's heat flux %.5f +- %.5f against the particles' floor flux %.5f +- %.5f\n", in,
              bulk_error, floor, floor_error);
  EXPECT_LT(std::abs(in - floor), 4 * std::hypot(floor_error, bulk_error));
}

// An elastic gas between a thermal floor at T_w = 1 and a thermal lid at 2 (gravity 1e-3, solid
// fraction about 0.2): the energy balance gives a heat flux that is constant across the gas, and
// Fourier's law with the Enskog conductivity at the particles' own n, T and T' must carry it.  The
// least-squares factor particle / Fourier over the hydrodynamic band was 0.943 +- 0.036 (4 replicas)
// when this was written; it must agree with 1 within Student's threshold for 3 degrees of freedom
// and, tighter, within 3 of its standard errors.
TEST_F(Study, GasBetweenTwoThermalWallsObeysFourier)
{
  const std::string prm = elastic_gas("0.001", "thermal\n    set Temperature = 1", "thermal\n    set Temperature = 2");
  const auto r = run("study " + write_prm("fourier.prm", prm) + " --no-report --output " + dir() + "fourier");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("fourier");
  const auto f = s.get_child("local_tests.jenkins_richman.fourier.bands.hydrodynamic");
  EXPECT_GT(f.get<int>("compared_points"), 100);
  EXPECT_EQ(f.get<std::string>("verdict"), "agrees");
  EXPECT_LT(std::abs(f.get<double>("factor") - 1.0), 3.0 * f.get<double>("factor_error"));
  // heat flows from the lid to the floor: the floor takes energy out of the gas
  EXPECT_LT(s.get<double>("particle_walls.floor_energy_flux.value"), 0.0);
}

TEST_F(Study, MeasuredFloorFluxIsFedToTheContinuum)
{
  // the shipped bed study in miniature: the _measured solves take the particles' floor flux
  const auto r = run("study " + miniature("studies/vibrated_bed.prm", "bed.prm", "800", "200", 2) + " --output " +
                     dir() + "bed");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("bed");
  const double measured = s.get<double>("particle_walls.floor_energy_flux.value");
  for (const char *closure :
       {"jenkins_richman_measured", "sonine_measured", "sonine_no_mu_measured", "sonine_dense_mu_measured"})
    {
      const auto m = s.get_child(std::string("continuum.") + closure);
      ASSERT_TRUE(m.get<bool>("converged")) << closure;
      EXPECT_NEAR(m.get<double>("walls.floor_energy_flux"), measured, 1e-9 * std::abs(measured)) << closure;
    }
  // the report stands alone: figures embedded, verdict table present, and an index next to it
  std::ifstream in(dir() + "bed/report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.str().find("Verdicts"), std::string::npos);
  // the verdicts at a glance (a closure per row, its hydrodynamic-band rms per quantity) come first;
  // the table of every band and failing region follows, folded
  const std::size_t glance = html.str().find("<th>closure</th><th>density</th><th>temperature</th>");
  EXPECT_NE(glance, std::string::npos);
  EXPECT_LT(glance, html.str().find("<details><summary>Every band and every failing region</summary>"));
  // and says where its data come from: the commit in summary.json's provenance
  EXPECT_NE(html.str().find("(commit <code>" + s.get<std::string>("provenance.commit") + "</code>"), std::string::npos);
  EXPECT_TRUE(std::ifstream(dir() + "index.html").good());
  expect_report_renders(dir() + "bed/report.html", "vibrated_bed");
  // each replica keeps its own scene file, from which it runs again alone
  expect_replica_repeats("bed", 1);
}

TEST_F(Study, StochasticFloorMiniatureRuns)
{
  const auto r = run("study " + miniature("studies/vibrated_bed_stochastic.prm", "stoch.prm", "800", "200", 2) +
                     " --output " + dir() + "stoch");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("stoch");
  // the bed's weight on the floor: N g / width = 8 * 0.1
  EXPECT_NEAR(s.get<double>("particle_walls.floor_pressure.value"), 0.8,
              4 * s.get<double>("particle_walls.floor_pressure.error"));
  for (const char *closure : {"jenkins_richman", "sonine", "sonine_no_mu"})
    EXPECT_TRUE(s.get<bool>(std::string("continuum.") + closure + ".converged")) << closure;
  EXPECT_TRUE(std::ifstream(dir() + "stoch/report.html").good());
}

TEST_F(Study, ChannelMiniatureRunsAndBalancesTheWallShear)
{
  const auto r = run("study " + miniature("studies/inclined_channel.prm", "ch.prm", "1500", "500", 2) +
                     " --output " + dir() + "ch");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("ch");
  for (const char *closure : {"jenkins_richman", "sonine"})
    {
      const auto m = s.get_child(std::string("continuum.") + closure);
      ASSERT_TRUE(m.get<bool>("converged")) << closure;
      // fully developed flow: the bumps carry the weight along the slope, N g sin(phi) / L
      EXPECT_NEAR(m.get<double>("walls.wall_shear_traction"), 10 * 0.1 * std::sin(20 * M_PI / 180), 1e-8);
    }
  EXPECT_TRUE(std::ifstream(dir() + "ch/report.html").good());
  expect_report_renders(dir() + "ch/report.html", "inclined_channel");
  expect_replica_repeats("ch", 0);
}

// The seed's flat-walled channel, paired (studies/inclined_channel_flat.prm made small): the
// continuum's flat floor with tangential restitution carries the weight along the slope, N g sin(phi)
// / L = 3.4202, as the particles' floor does within its error.
TEST_F(Study, FlatChannelMiniatureBalancesTheWallShear)
{
  const auto r = run("study " + miniature("studies/inclined_channel_flat.prm", "chf.prm", "1500", "750", 2) +
                     " --output " + dir() + "chf");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("chf");
  const double weight = 10 * 1.0 * std::sin(20 * M_PI / 180);
  for (const char *closure : {"jenkins_richman", "sonine"})
    {
      const auto m = s.get_child(std::string("continuum.") + closure);
      ASSERT_TRUE(m.get<bool>("converged")) << closure << ": " << m.get<std::string>("message");
      EXPECT_NEAR(m.get<double>("walls.wall_shear_traction"), weight, 1e-8);
    }
  const double shear = s.get<double>("particle_walls.wall_shear_traction.value"),
               error = s.get<double>("particle_walls.wall_shear_traction.error");
  std::printf("[ measured ] flat channel study: particle wall shear %.5f +- %.5f against %.5f; slip %.3f, continuum "
              "(JR) slip %.3f\n",
              shear, error, weight, s.get<double>("particle_walls.slip_velocity.value"),
              s.get<double>("continuum.jenkins_richman.walls.slip_velocity"));
  EXPECT_LT(std::abs(shear - weight), 3 * error);
}

TEST_F(Study, MpiRunMatchesTheSerialRun)
{
  const std::string prm = write_prm("mpi.prm", std::regex_replace(equilibrium, std::regex("End time = 2500"), "End time = 400"));
  const auto serial = run("study " + prm + " --no-report --output " + dir() + "serial");
  ASSERT_EQ(serial.exit_code, 0) << serial.stderr_text;
  const auto parallel = run("study " + prm + " --no-report --output " + dir() + "parallel",
                            "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 ");
  ASSERT_EQ(parallel.exit_code, 0) << parallel.stderr_text;
  // the replicas ran on both ranks; progress goes to stderr, with the time left, and the results
  // to stdout: a verdict line per continuum run and where the summary is
  EXPECT_NE(parallel.stderr_text.find("(rank 1)"), std::string::npos) << parallel.stderr_text;
  EXPECT_NE(serial.stderr_text.find("particle replica 1/"), std::string::npos) << serial.stderr_text;
  EXPECT_NE(serial.stderr_text.find(" s left"), std::string::npos) << serial.stderr_text;
  EXPECT_EQ(serial.stdout_text.find("particle replica"), std::string::npos) << serial.stdout_text;
  EXPECT_TRUE(std::regex_search(serial.stdout_text,
                                std::regex("verdict jenkins_richman: density (agrees|fails) \\([0-9.]+ %\\).* in the "
                                           "hydrodynamic band \\([0-9]+ points, Kn < 0.1\\)\n")))
    << serial.stdout_text;
  EXPECT_NE(serial.stdout_text.find("study results in " + dir() + "serial/summary.json"), std::string::npos)
    << serial.stdout_text;
  const granscale::Hdf5Reader a(dir() + "serial/study.h5"), b(dir() + "parallel/study.h5");
  for (const char *set : {"/particles/density", "/particles/temperature_error", "/particles/pressure_yy",
                          "/particles/sonine_a2", "/resolution/pressure", "/continuum/jenkins_richman/density",
                          "/continuum/jenkins_richman/z/temperature", "/work_precision/particle_error"})
    {
      const auto x = a.read(set), y = b.read(set);
      ASSERT_EQ(x.size(), y.size()) << set;
      for (std::size_t i = 0; i < x.size(); ++i)
        {
          const bool same = (std::isnan(x[i]) && std::isnan(y[i])) || x[i] == y[i]; // bit for bit
          ASSERT_TRUE(same) << set << "[" << i << "]: " << x[i] << " against " << y[i];
        }
    }
}

// The studies read summaries by key: an absent key is an error, null is NaN, and `name[i]` is
// element i of an array (its error element i of name_error), as sweeps over per-slab figures use.
TEST_F(Study, SummaryReaderTakesKeysNullsAndArrayElements)
{
  const std::string path = dir() + "reader_summary.json";
  std::ofstream(path) << R"({"T": 1.5, "gone": null, "slab_d2": [1.1, null, 1.3], "slab_d2_error": [0.01, 0.02, 0.03],
                           "walls": {"floor": 2}})";
  const granscale::app::study_detail::Summary s(path);
  EXPECT_DOUBLE_EQ(s.number("T"), 1.5);
  EXPECT_TRUE(std::isnan(s.number("gone")));
  EXPECT_THROW(s.number("Tg"), std::runtime_error);
  EXPECT_TRUE(std::isnan(s.optional_number("Tg")));
  EXPECT_DOUBLE_EQ(s.number("walls.floor"), 2.0);
  EXPECT_DOUBLE_EQ(s.number("slab_d2[0]"), 1.1);
  EXPECT_TRUE(std::isnan(s.number("slab_d2[1]")));
  EXPECT_DOUBLE_EQ(s.number("slab_d2[2]"), 1.3);
  EXPECT_DOUBLE_EQ(s.number("slab_d2[2]_error"), 0.03);
  EXPECT_THROW(s.number("slab_d2[3]"), std::runtime_error); // beyond the array
  EXPECT_TRUE(std::isnan(s.optional_number("T[0]_error")));
  EXPECT_THROW(s.number("walls[0]"), std::runtime_error); // an object is not an array
  // the parts a verdict line reads: each child named, its missing keys errors naming the file and part
  const auto walls = s.children("walls");
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_EQ(walls[0].name, "floor");
  EXPECT_EQ(s.children("slab_d2")[2].name, "2");
  EXPECT_TRUE(s.has("walls") && s.has("walls.floor") && s.has("slab_d2[0]") && !s.has("pairing"));
  EXPECT_THROW(s.children("pairing"), std::runtime_error);
  const granscale::app::study_detail::Summary part(walls[0].tree, "part");
  EXPECT_THROW(part.word("verdict"), std::runtime_error);
  try
    {
      s.children("slab_d2")[1].number("z");
      ADD_FAILURE() << "a missing key read as a number";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find(path + ": slab_d2.1 has no key 'z'"), std::string::npos) << e.what();
    }
}

TEST_F(Study, BadStudyFilesNameTheEntry)
{
  struct Case
  {
    std::string change, expected;
  };
  const std::vector<Case> cases = {
    {"set Widths = 1, 2", "set Widths = "},
    {"set Mass per width = 8", "set Mass per width = 8.01"},
    {"set Closures = jenkins_richman", "set Closures = navier"},
    {"set Replicas = 4", "set Replicas = 0"},
    // the bulk between layer edges that leave no bulk (the domain is 59 diameters high), an unknown kind
    {"set Closures = jenkins_richman", "set Closures = jenkins_richman\n  set Boundary data = model, layer_edges\n"
                                       "  set Layer edge distance = 29.5"},
    {"set Closures = jenkins_richman", "set Closures = jenkins_richman\n  set Boundary data = model, edges"},
  };
  const std::vector<std::string> messages = {"Particles/Coarse graining/Widths", "Physics/Mass per width",
                                             "Closures", "Replicas", "Continuum/Layer edge distance",
                                             "Boundary data"};
  for (std::size_t k = 0; k < cases.size(); ++k)
    {
      std::string text = equilibrium;
      text.replace(text.find(cases[k].change), cases[k].change.size(), cases[k].expected);
      const auto r = run("study " + write_prm("bad.prm", text) + " --output " + dir() + "bad");
      EXPECT_EQ(r.exit_code, 2) << cases[k].expected << ": " << r.stderr_text;
      EXPECT_NE(r.stderr_text.find(messages[k]), std::string::npos) << r.stderr_text;
      EXPECT_NE(r.stderr_text.find("bad.prm"), std::string::npos) << r.stderr_text;
    }
  std::string text = equilibrium;
  text += "subsection Comparison\n  set Width = 3\nend\n";
  const auto r = run("study " + write_prm("bad.prm", text) + " --output " + dir() + "bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.stderr_text.find("Comparison/Width"), std::string::npos) << r.stderr_text;
  const auto missing = run("study " + dir() + "nope.prm");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.stderr_text.find("nope.prm"), std::string::npos);
}

namespace
{
  /// A shipped sweep study made small: the scene file by its absolute path, fewer replicas,
  /// extra overrides (appended: later settings win), other sweep values.
  std::string sweep_miniature(const std::string &shipped, const std::string &name, const std::string &overrides,
                              const std::string &values, int replicas)
  {
    std::ifstream in(source(shipped));
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    text = std::regex_replace(text, std::regex("set Parameter file = \\.\\./"),
                              "set Parameter file = " + source(""));
    text = std::regex_replace(text, std::regex("set Replicas = [0-9]+"), "set Replicas = " + std::to_string(replicas));
    std::smatch m;
    std::string old_overrides;
    if (std::regex_search(text, m, std::regex("set Overrides = ([^\n]*)")))
      old_overrides = m[1].str() + "; ";
    // later settings replace the file's own only below the override marker (app/prm_text.h)
    text += "\n" + granscale::app::override_marker() + "\nsubsection Scene\n  set Overrides = " + old_overrides +
            overrides + "\n";
    if (!values.empty())
      text += "  set Sweep values = " + values + "\n";
    text += "end\n";
    return write_prm(name, text);
  }

  /// point_NNN's quantity `q` of a sweep study's summary.
  boost::property_tree::ptree quantity(const boost::property_tree::ptree &s, int point, const std::string &q)
  {
    return s.get_child("points.point_00" + std::to_string(point) + ".quantities." + q);
  }
} // namespace

TEST_F(Study, SweepEquationOfStateAgreesWithEnskogAtModerateDensity)
{
  const auto r = run("study " +
                     sweep_miniature("studies/equation_of_state.prm", "eos.prm", "Run/End time = 60", "0.1, 0.3", 3) +
                     " --output " + dir() + "eos");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("eos");
  for (int p : {0, 1})
    {
      EXPECT_EQ(quantity(s, p, "compressibility_factor").get<std::string>("verdict"), "agrees") << p;
      EXPECT_EQ(quantity(s, p, "sonine_a2").get<std::string>("verdict"), "agrees") << p; // elastic: Maxwellian
    }
  EXPECT_TRUE(std::ifstream(dir() + "eos/report.html").good());
  expect_report_renders(dir() + "eos/report.html", "equation_of_state_sweep");
}

// `granscale report` on a homogeneous scene's run directory writes its short report, which renders
// with its figure embedded.
TEST_F(Study, ReportOfAHomogeneousRunRenders)
{
  const std::string prm = write_prm("driven_run.prm", "set Scene = homogeneous_driven\nset Dimension = 2\n"
                                                      "subsection Particles\n  set Number of particles = 500\n"
                                                      "  set Packing fraction = 0.05\n  set Restitution = 0.8\nend\n"
                                                      "subsection Run\n  set End time = 60\n  set Transient = 10\nend\n");
  const auto r = run("run " + prm + " --output " + dir() + "driven_run");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto report = run("report " + dir() + "driven_run");
  ASSERT_EQ(report.exit_code, 0) << report.stderr_text;
  expect_report_renders(dir() + "driven_run/report.html", "homogeneous_run");
}

TEST_F(Study, SweepDrivenElasticGasIsAtTheBathTemperature)
{
  const auto r = run("study " +
                     sweep_miniature("studies/homogeneous_driven.prm", "driven.prm",
                                     "Particles/Number of particles = 1000; Run/End time = 150; Run/Transient = 20; "
                                     "Coarse graining/Cells = 64",
                                     "", 8) +
                     " --output " + dir() + "driven");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("driven");
  // elastic: T = T_b (1 - 1/N) in the particles, T_b in the continuum; the particles within their
  // error. Eight replicas, so that their scatter sets the error: the block error of a run of 13 bath
  // times is 20 % below the scatter of 40 seeds (0.0058-0.0087 against 0.0096), and the run means
  // have a long low tail (6 of 40 runs of 28 bath times 1.6 standard deviations or more below;
  // seeds 1-3 of this set-up are three of them).
  EXPECT_NEAR(quantity(s, 0, "granular_temperature").get<double>("reference"), 1.0, 1e-6);
  EXPECT_EQ(quantity(s, 0, "granular_temperature").get<std::string>("verdict"), "agrees");
  // the inelastic point is held against the elastic one
  EXPECT_EQ(quantity(s, 1, "d2").get<std::string>("reference_key"), "first_point");
  EXPECT_NEAR(quantity(s, 1, "d2").get<double>("reference"), quantity(s, 0, "d2").get<double>("value"), 1e-12);
  expect_report_renders(dir() + "driven/report.html", "homogeneous_driven_sweep");
  std::ifstream in(dir() + "driven/report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("scale-dependence"), std::string::npos); // the p(w) figure is there
  EXPECT_NE(html.str().find("(commit <code>" + s.get<std::string>("provenance.commit") + "</code>"), std::string::npos);
  // it opens with its verdict in words, a sentence per quantity, before the table, which gives the
  // relative difference beside z
  const std::size_t words = html.str().find("<b>granular temperature</b> against continuum temperature: ");
  EXPECT_NE(words, std::string::npos);
  EXPECT_LT(words, html.str().find("<h2>Verdicts</h2>"));
  EXPECT_NE(html.str().find("<th>relative difference</th>"), std::string::npos);
}

TEST_F(Study, SweepCoolingDlkAndDoubleWellMiniaturesRun)
{
  const auto cool = run("study " +
                        sweep_miniature("studies/homogeneous_cooling.prm", "cool.prm",
                                        "Particles/Number of particles = 500; Run/End time = 150", "0.9", 2) +
                        " --output " + dir() + "cool");
  ASSERT_EQ(cool.exit_code, 0) << cool.stderr_text;
  EXPECT_EQ(quantity(summary("cool"), 0, "sonine_a2").get<std::string>("verdict"), "agrees");
  const auto dlk = run("study " +
                       sweep_miniature("studies/dlk_thermal_wall.prm", "dlk.prm", "Run/End time = 20000", "0.9", 2) +
                       " --output " + dir() + "dlk");
  ASSERT_EQ(dlk.exit_code, 0) << dlk.stderr_text;
  // N(1 - r) = 2: the leftmost rod carries far more than its equipartition share 1/N (the DLK effect)
  EXPECT_EQ(quantity(summary("dlk"), 0, "leftmost_energy_fraction").get<std::string>("verdict"), "fails");
  EXPECT_GT(quantity(summary("dlk"), 0, "leftmost_energy_fraction").get<double>("value"), 0.3);
  const auto well = run("study " +
                        sweep_miniature("studies/double_well.prm", "well.prm", "Run/End time = 30000", "1", 2) +
                        " --output " + dir() + "well");
  ASSERT_EQ(well.exit_code, 0) << well.stderr_text;
  // elastic rods: the bath temperature in both states
  EXPECT_EQ(quantity(summary("well"), 0, "T_double").get<std::string>("verdict"), "agrees");
  EXPECT_EQ(quantity(summary("well"), 0, "T_single").get<std::string>("verdict"), "agrees");
}

TEST_F(Study, SweepOverMpiRanksMatchesSerial)
{
  const std::string prm =
    sweep_miniature("studies/equation_of_state.prm", "eos_mpi.prm", "Run/End time = 20", "0.1, 0.3", 2);
  const auto serial = run("study " + prm + " --no-report --output " + dir() + "eos_serial");
  ASSERT_EQ(serial.exit_code, 0) << serial.stderr_text;
  const auto parallel = run("study " + prm + " --no-report --output " + dir() + "eos_parallel",
                            "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 ");
  ASSERT_EQ(parallel.exit_code, 0) << parallel.stderr_text;
  const auto a = summary("eos_serial"), b = summary("eos_parallel");
  for (int p : {0, 1})
    for (const char *q : {"compressibility_factor", "sonine_a2"})
      for (const char *field : {"value", "error", "z"})
        EXPECT_EQ(quantity(a, p, q).get<std::string>(field), quantity(b, p, q).get<std::string>(field)) << q;
}

TEST_F(Study, BadSweepFilesNameTheEntry)
{
  const auto bad_override =
    run("study " + sweep_miniature("studies/equation_of_state.prm", "bad1.prm", "Particles/Colour = red", "", 1) +
        " --output " + dir() + "bad1");
  EXPECT_EQ(bad_override.exit_code, 2) << bad_override.stderr_text;
  EXPECT_NE(bad_override.stderr_text.find("Colour"), std::string::npos) << bad_override.stderr_text;
  const auto missing = run("study " + write_prm("bad2.prm", "set Study = sweep\nsubsection Scene\n  set Parameter file = "
                                                            "nowhere.prm\nend\n") +
                           " --output " + dir() + "bad2");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.stderr_text.find("Scene/Parameter file"), std::string::npos) << missing.stderr_text;
  // a measured key compared twice: the summary would keep only the second comparison
  const auto twice = run("study " + write_prm("bad3.prm", "set Study = sweep\nsubsection Scene\n  set Parameter file = " +
                                                          source("scenes/prm/double_well.prm") + "\nend\n"
                                                          "subsection Comparison\n  set Quantities = T_double:T_single, "
                                                          "T_double:T_double_seed_estimate\nend\n") +
                         " --output " + dir() + "bad3");
  EXPECT_EQ(twice.exit_code, 2) << twice.stderr_text;
  EXPECT_NE(twice.stderr_text.find("compares 'T_double' twice"), std::string::npos) << twice.stderr_text;
}

namespace
{
  /// A 2D driven gas at packing 0.1 (Kramers bath, tau_b = 5) with the given particles, restitution,
  /// end time (transient 5), extra Run entries and Coarse graining entries.
  std::string driven_disks(int n, const std::string &restitution, const std::string &end_time,
                           const std::string &run_entries, const std::string &coarse_graining)
  {
    return "set Scene = homogeneous_driven\nset Dimension = 2\nsubsection Particles\n  set Number of particles = " +
           std::to_string(n) + "\n  set Packing fraction = 0.1\n  set Restitution = " + restitution +
           "\nend\nsubsection Bath\n  set Damping time = 5\nend\nsubsection Run\n  set End time = " + end_time +
           "\n  set Transient = 5\n  set Quiet = true\n" + run_entries + "end\nsubsection Coarse graining\n" +
           coarse_graining + "end\n";
  }

  /// Every value of `set` in the two files agrees to `relative` of the largest finite one (NaN where
  /// the first is NaN is not compared).
  void expect_same_dataset(const granscale::Hdf5Reader &a, const granscale::Hdf5Reader &b, const std::string &set,
                           double relative)
  {
    const auto x = a.read(set), y = b.read(set);
    ASSERT_EQ(x.size(), y.size()) << set;
    double scale = 0;
    for (double v : x)
      scale = std::isfinite(v) ? std::max(scale, std::abs(v)) : scale;
    for (std::size_t i = 0; i < x.size(); ++i)
      {
        const double difference = std::isfinite(x[i]) ? std::abs(x[i] - y[i]) : 0.0;
        ASSERT_LE(difference, relative * scale) << set << "[" << i << "]";
      }
  }
} // namespace

// The periodic box writes its fields at the cell centres of a periodic grid (Run/Field grid cells) at
// every output: the shear mode's u_y at t = 0 is A sqrt(T0) sin(k x) at the centres to the Q2
// interpolation error (measured 3.7e-7 against A = 1e-3 on 7.5-diameter cells; the bound is 1e-6),
// the density and the temperature uniform.
TEST_F(Study, PeriodicBoxWritesItsFieldsOnAGrid)
{
  std::ifstream in(std::string(GRANSCALE_SOURCE_DIR) + "/continuum/prm/periodic_box_2d.prm");
  std::stringstream text;
  text << in.rdbuf();
  std::string prm = text.str();
  const std::string from = "  set Output interval = 5";
  prm.replace(prm.find(from), from.size(), from + "\n  set Field grid cells = 24, 6\n  set Write fields = false");
  const auto r = run("run " + write_prm("box_grid.prm", prm) + " --output " + dir() + "box_grid");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const granscale::Hdf5Reader h5(dir() + "box_grid/output.h5");
  const auto n = h5.read("/fields/density"), u = h5.read("/fields/velocity"), T = h5.read("/fields/temperature");
  const auto times = h5.read("/fields/time");
  ASSERT_EQ(times.size(), 21u);
  ASSERT_EQ(n.size(), 21u * 144);
  ASSERT_EQ(u.size(), 21u * 144 * 2);
  const double k = 2 * M_PI / 120.0, n0 = 0.1 / (M_PI / 4);
  double worst = 0;
  for (int c = 0; c < 144; ++c)
    {
      const double x = (c % 24 + 0.5) * 5.0;
      worst = std::max(worst, std::abs(u[2 * c + 1] - 1e-3 * std::sin(k * x)));
      EXPECT_NEAR(n[c], n0, 1e-12);
      EXPECT_NEAR(T[c], 1.0, 1e-12);
    }
  EXPECT_LT(worst, 1e-6);
}

namespace
{
  std::string replace_once(std::string text, const std::string &from, const std::string &to)
  {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return pos == std::string::npos ? text : text.replace(pos, from.size(), to);
  }
} // namespace

// The cooling gas's instability study in miniature (r = 0.8, nu = 0.1, boxes 0.6 and 1.6 times the
// predicted critical size, 12 replicas of 92 and 651 disks): the shear mode decays in the small box and
// grows in the large one, each by more than five of its standard errors (measured -0.094 +- 0.015 and
// 0.0215 +- 0.0030); the critical size interpolated between them, 48.9 +- 2.2, lies between the boxes
// and agrees with the theory's 44.7 within 3 errors; the continuum paired with the particles (below);
// the report is written. Bad input names the entry.
TEST_F(Study, HcsInstabilityMiniatureFindsTheCriticalSizeBetweenItsBoxes)
{
  const std::string base = "set Study = hcs_instability\nsubsection Particles\n  set Restitutions = 0.8\nend\n"
                           "subsection Runs\n  set Box sizes = 0.6, 1.6\n  set Replicas = 12\nend\n"
                           "subsection Pairing\n  set Restitution = 0.8\n  set Box sizes = 0.8, 1.6\n"
                           "  set Kernel widths = 4, 8\n  set Replicas = 3\n  set Duration = 20\n  set Outputs = 10\nend\n";
  const auto r = run("study " + write_prm("hcs.prm", base) + " --output " + dir() + "hcs");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("hcs");
  const auto small = s.get_child("points.point_000"), large = s.get_child("points.point_001");
  EXPECT_LT(small.get<double>("measured_rate"), -5 * small.get<double>("measured_rate_error"));
  EXPECT_GT(large.get<double>("measured_rate"), 5 * large.get<double>("measured_rate_error"));
  const auto fit = s.get_child("restitutions.r_000");
  const double size = fit.get<double>("measured_critical_size"), error = fit.get<double>("measured_critical_size_error");
  EXPECT_GT(size, small.get<double>("box_length"));
  EXPECT_LT(size, large.get<double>("box_length"));
  EXPECT_GT(error, 0.0);
  EXPECT_NEAR(fit.get<double>("predicted_critical_size"), 44.7046, 1e-3);
  EXPECT_EQ(fit.get<std::string>("critical_size_verdict"), "agrees");
  // its verdict in one line on stdout, the progress on stderr
  EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex("verdict r = 0.8: critical box size [0-9.]+ \\+- [0-9.e+-]+ "
                                                          "from the particles against 44.7: agrees")))
    << r.stdout_text;
  EXPECT_NE(r.stderr_text.find("study hcs_instability: point 2/2"), std::string::npos) << r.stderr_text;
  expect_report_renders(dir() + "hcs/report.html", "hcs_instability");
  std::ifstream in(dir() + "hcs/report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("Critical box size and the two terms"), std::string::npos);
  // it opens with its verdict in words: the critical size and its terms, and where the pairing parts
  const std::size_t verdict = html.str().find("<p><b>Verdict:</b></p><ul><li>r = 0.8: the shear mode's critical box size");
  EXPECT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.str().find("<h2>"));
  EXPECT_NE(html.str().find("<li>Paired at a box of 1.6 L_c (mean free times since the start): w = 4: "), std::string::npos);
  // the heat mode: no real one at 0.6 L_c (an oscillating pair), real and read from the particles at
  // 1.6 L_c (measured -0.0120 +- 0.0074 against -0.0109); one box is too few for its critical size
  EXPECT_FALSE(small.get<bool>("heat_mode_real"));
  EXPECT_EQ(small.get<std::string>("heat_verdict"), "no real heat mode");
  EXPECT_TRUE(large.get<bool>("heat_mode_real"));
  EXPECT_NEAR(large.get<double>("heat_predicted_rate"), -0.010917, 1e-6); // hcs_longitudinal_rates at the box
  EXPECT_GT(large.get<double>("heat_measured_rate_error"), 0.0);
  EXPECT_EQ(large.get<std::string>("heat_verdict"), "agrees");
  EXPECT_EQ(fit.get<int>("heat_boxes_fitted"), 1);
  EXPECT_EQ(fit.get<std::string>("heat_critical_size_verdict"), "not compared");
  EXPECT_NEAR(fit.get<double>("heat_predicted_critical_size"), 84.10, 0.01);
  EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex("verdict r = 0.8: heat mode's critical box size")))
    << r.stdout_text;
  EXPECT_NE(html.str().find("The heat mode's critical box size"), std::string::npos);
  // the pairing: the continuum started from the particles' fields agrees with them at the start to the
  // mesh's representation (measured 0.3-1.5 %), and parts from them later at the wider kernel, where the
  // particles' thermal noise weighs less (velocity after 2 / 14 and 2 / 10.7 mean free times at w = 4 / 8)
  for (const char *box : {"box_000", "box_001"})
    {
      const auto k = s.get_child(std::string("pairing.per_box.") + box + ".per_kernel_width");
      const auto narrow = k.get_child("kernel_000"), wide = k.get_child("kernel_001");
      for (const auto &w : {narrow, wide})
        for (const char *field : {"density", "velocity", "temperature"})
          EXPECT_LT(w.get<double>(std::string("initial_rms_") + field), 0.02) << box << " " << field;
      EXPECT_GT(wide.get<double>("parting_time_velocity"), narrow.get<double>("parting_time_velocity") + 4) << box;
    }
  EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex("verdict pairing box 1.6 L_c, w = 8: the continuum parts")))
    << r.stdout_text;
  EXPECT_NE(html.str().find("Paired with the particles"), std::string::npos);
  const auto bad_pairing = run("study " + write_prm("hcs_bad3.prm", replace_once(base, "Restitution = 0.8", "Restitution = 1")) +
                               " --output " + dir() + "hcs_bad3");
  EXPECT_EQ(bad_pairing.exit_code, 2) << bad_pairing.stderr_text;
  EXPECT_NE(bad_pairing.stderr_text.find("Pairing/Restitution"), std::string::npos) << bad_pairing.stderr_text;

  const auto elastic = run("study " + write_prm("hcs_bad1.prm", replace_once(base, "Restitutions = 0.8", "Restitutions = 1")) +
                           " --output " + dir() + "hcs_bad1");
  EXPECT_EQ(elastic.exit_code, 2) << elastic.stderr_text;
  EXPECT_NE(elastic.stderr_text.find("Particles/Restitutions"), std::string::npos) << elastic.stderr_text;
  const auto one_box = run("study " + write_prm("hcs_bad2.prm", replace_once(base, "Box sizes = 0.6, 1.6", "Box sizes = 1")) +
                           " --output " + dir() + "hcs_bad2");
  EXPECT_EQ(one_box.exit_code, 2) << one_box.stderr_text;
  EXPECT_NE(one_box.stderr_text.find("Runs/Box sizes"), std::string::npos) << one_box.stderr_text;
}

// The 2D bed study in miniature (the shipped bed's physics at widths 12 and 24, 3 short replicas, the
// 2D continuum to t = 30): the particles carry a correlated lateral flow of the box's mode at both
// widths, far above their noise (measured 0.136 +- 0.012 and 0.244 +- 0.037), while the deterministic
// continuum's seeded rolls have decayed below their seed (4e-5 and 8e-4 against 0.01); the 2D
// continuum's lateral profiles, not yet moved from the 1D start, compare with the particles as the
// 1D solution does (hydrodynamic band: rms n 0.161 against 0.162); the continuum paired with the
// particles' fields at width 24 (below); the report is written. Bad input names the entry.
TEST_F(Study, BedIn2dMiniatureMeasuresRollsOfParticlesAndContinuum)
{
  const std::string base = "set Study = vibrated_bed_2d\nsubsection Particles\n  set Replicas = 3\n"
                           "  subsection Run\n    set End time = 1500\n    set Transient = 300\n    set Quiet = true\n"
                           "  end\n  subsection Coarse graining\n    set Widths = 1\n  end\nend\n"
                           "subsection Continuum\n  set Closures = sonine\nend\n"
                           "subsection Two dimensions\n  set Widths = 12, 24\n  set Vertical cells = 24\n"
                           "  set Continuum end time = 30\n  set Continuum output interval = 10\n"
                           "  subsection Pairing\n    set Bed width = 24\n    set Kernel widths = 2, 4\n"
                           "    set Replicas = 1\n    set Starts = 2\n    set Duration = 10\n  end\nend\n";
  const auto r = run("study " + write_prm("bed2d.prm", base) + " --output " + dir() + "bed2d");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  // a verdict line per width on stdout
  for (const char *width : {"12", "24"})
    EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex(std::string("verdict width ") + width +
                                                            ": roll [0-9.e+-]+ \\+- [0-9.e+-]+ \\(mode 1\\) in the "
                                                            "particles, .* \\(1D\\)\n")))
      << r.stdout_text;
  const auto s = summary("bed2d");
  for (const char *key : {"per_width.w_000", "per_width.w_001"})
    {
      const auto w = s.get_child(key);
      EXPECT_TRUE(w.get<bool>("continuum_completed")) << key;
      EXPECT_EQ(w.get<int>("particle_roll_mode"), 1) << key;
      EXPECT_GT(w.get<double>("particle_roll_amplitude"), 4 * w.get<double>("particle_roll_amplitude_error")) << key;
      EXPECT_LT(w.get<double>("continuum_roll_amplitude"), 0.005) << key;
      // the particles' flow lives for a finite time (measured 2.9 +- 0.7 and 21.0 +- 0.4)
      EXPECT_GT(w.get<double>("particle_roll_correlation_time"), 0.0) << key;
      EXPECT_LT(w.get<double>("particle_roll_correlation_time"), 100.0) << key;
      const auto h = w.get_child("profiles_hydrodynamic");
      EXPECT_GT(h.get<int>("points"), 30) << key;
      EXPECT_NEAR(h.get<double>("rms_n_2d"), h.get<double>("rms_n_1d"), 0.01) << key;
      EXPECT_NEAR(h.get<double>("rms_T_2d"), h.get<double>("rms_T_1d"), 0.01) << key;
    }
  // the pairing: from the particles' fields the two agree at the start to the mesh's representation
  // (measured 0.3-0.9 % in n, u, T), and part in T within the run, first at the floor, whose row the
  // continuum heats (measured 1.5 / 1.7 times the particles' T after one output at w = 2 / 4)
  for (const char *key : {"pairing.per_kernel_width.kernel_000", "pairing.per_kernel_width.kernel_001"})
    {
      const auto k = s.get_child(key);
      EXPECT_EQ(k.get<int>("runs"), 2) << key;
      for (const char *field : {"density", "velocity", "temperature"})
        EXPECT_LT(k.get<double>(std::string("initial_rms_") + field), 0.02) << key << " " << field;
      EXPECT_EQ(k.get<int>("parting_time_temperature_runs"), 2) << key;
      EXPECT_GT(k.get<double>("floor_row_temperature_ratio_first"), 1.2) << key;
    }
  EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex("verdict pairing w = 2: .* parts from the particles after")))
    << r.stdout_text;
  expect_report_renders(dir() + "bed2d/report.html", "vibrated_bed_2d");
  std::ifstream in(dir() + "bed2d/report.html");
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("Convection rolls"), std::string::npos);
  EXPECT_NE(html.str().find("Paired with the particles"), std::string::npos);
  // it opens with its verdict in words: per width the rolls and the band's errors, then the pairing
  const std::size_t verdict = html.str().find("<p><b>Verdict:</b></p><ul><li>width ");
  EXPECT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.str().find("<h2>"));
  EXPECT_NE(html.str().find("in the hydrodynamic band (Kn &lt; 0.1, "), std::string::npos);
  EXPECT_NE(html.str().find("<li>Paired at width 24 (time since the start, hydrodynamic band): w = 2: "),
            std::string::npos);
  const auto bad_pairing =
    run("study " + write_prm("bed2d_bad_pairing.prm", replace_once(base, "Bed width = 24", "Bed width = 30")) +
        " --output " + dir() + "bed2d_bad_pairing");
  EXPECT_EQ(bad_pairing.exit_code, 2) << bad_pairing.stderr_text;
  EXPECT_NE(bad_pairing.stderr_text.find("Two dimensions/Pairing/Bed width"), std::string::npos)
    << bad_pairing.stderr_text;

  const auto bad = run("study " + write_prm("bed2d_bad.prm", replace_once(base, "Widths = 12, 24", "Widths = 12.3")) +
                       " --output " + dir() + "bed2d_bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.stderr_text;
  EXPECT_NE(bad.stderr_text.find("Two dimensions/Widths"), std::string::npos) << bad.stderr_text;
}

// The local pressure tensor at a resolution (output.h5 /resolution/local_pressure_tensor): in a
// homogeneous elastic gas its average over time and probes is the volume average of the same field
// (/resolution/pressure_volume; below the global pressure at small w, because the kinetic part is
// taken about the local mean velocity), isotropic and symmetric, within the scatter of the probes.
TEST_F(Study, LocalPressureTensorAveragesToItsVolumeAverage)
{
  const std::string prm = write_prm("local.prm", driven_disks(1000, "1", "80", "", "  set Widths = 1, 4\n"));
  const auto r = run("run " + prm + " --output " + dir() + "local");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const double pressure = summary("local").get<double>("pressure");
  const granscale::Hdf5Reader h5(dir() + "local/output.h5");
  const auto shape = h5.shape("/resolution/local_pressure_tensor");
  ASSERT_EQ(shape.size(), 2u);
  ASSERT_EQ(shape[1], 2u * 4u * 4u); // widths x probes x (2 x 2)
  const auto t = h5.read("/resolution/local_pressure_tensor");
  const auto flat = h5.read("/intermittency/local_pressure_flatness");
  const auto volume = h5.read("/resolution/pressure_volume");
  for (int w = 0; w < 2; ++w)
    {
      std::vector<double> p, shear;
      for (std::size_t row = 0; row < shape[0]; ++row)
        for (int q = 0; q < 4; ++q)
          {
            const double *x = &t[row * shape[1] + (w * 4 + q) * 4];
            p.push_back(0.5 * (x[0] + x[3]));
            shear.push_back(x[1]);
            EXPECT_NEAR(x[1], x[2], 1e-12 * (std::abs(x[0]) + std::abs(x[3]))); // symmetric to round-off
          }
      const auto mean_se = [](const std::vector<double> &v) {
        double m = 0, m2 = 0;
        for (double x : v)
          m += x / v.size();
        for (double x : v)
          m2 += (x - m) * (x - m) / (v.size() - 1);
        return std::make_pair(m, std::sqrt(m2 / v.size()));
      };
      const auto [pm, pe] = mean_se(p);
      const auto [sm, se] = mean_se(shear);
      std::printf("[ measured ] width %d: local p %.5f +- %.5f (volume average %.5f, global %.5f), shear %.5f +- "
                  "%.5f, flatness(window 1) %.2f\n",
                  w, pm, pe, volume[w], pressure, sm, se, flat[w * (flat.size() / 2)]);
      EXPECT_NEAR(pm, volume[w], 4 * pe);
      EXPECT_NEAR(sm, 0.0, 4 * se);
    }
}

namespace
{
  /// 100 disks (r = 0.9) on the vibrated bed scene's default floor, 20 wide and 40 high, g = 0.1.
  const std::string small_bed = R"(set Scene = vibrated_bed
subsection Particles
  set Number of particles = 100
  set Restitution = 0.9
end
subsection Box
  set Width = 20
  set Height = 40
end
subsection Gravity
  set Acceleration = 0.1
end
)";
} // namespace

namespace
{
  /// small_bed over 300 time units (production from 100) with its event log, coarse-grained at
  /// widths 0.5 and 2 (plus `cg_extra` entries of section Coarse graining).
  std::string logged_bed(const std::string &cg_extra)
  {
    return small_bed + "subsection Run\n  set End time = 300\n  set Transient = 100\n  set Event log = true\n"
                       "  set Quiet = true\nend\nsubsection Coarse graining\n  set Widths = 0.5, 2\n" +
           cg_extra + "end\n";
  }
} // namespace

// A sweep over words: the values of a Selection entry (the bed's floor kind), each point's scene
// file setting its word, the summary and the report keeping them as words; a misspelt word is
// refused by the point's scene file with the entry named, before any point runs.
TEST_F(Study, SweepOverTheWordsOfAnEntry)
{
  write_prm("floors_bed.prm", small_bed + "subsection Run\n  set End time = 400\n  set Transient = 100\nend\n");
  const auto study = [&](const std::string &name, const std::string &values) {
    return write_prm(name, "set Study = sweep\nsubsection Scene\n  set Parameter file = floors_bed.prm\n"
                           "  set Sweep entry = Floor/Kind\n  set Sweep values = " + values +
                           "\n  set Replicas = 2\nend\nsubsection Comparison\n"
                           "  set Quantities = power_injected:power_dissipated\nend\n");
  };
  const auto r = run("study " + study("floors.prm", "vibrating, stochastic") + " --output " + dir() + "floors");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto tree = summary("floors");
  std::vector<std::string> values;
  for (const auto &v : tree.get_child("sweep_values"))
    values.push_back(v.second.get_value<std::string>());
  EXPECT_EQ(values, (std::vector<std::string>{"vibrating", "stochastic"}));
  EXPECT_EQ(tree.get<std::string>("points.point_001.value"), "stochastic");
  std::ifstream point(dir() + "floors/point_001/replica_000/parameters.prm");
  std::stringstream text;
  text << point.rdbuf();
  EXPECT_NE(text.str().find("set Kind        = stochastic"), std::string::npos) << text.str();
  // the two floors drive the bed differently: their powers differ by many errors
  const double a = quantity(tree, 0, "power_injected").get<double>("value"),
               b = quantity(tree, 1, "power_injected").get<double>("value"),
               ea = quantity(tree, 0, "power_injected").get<double>("error"),
               eb = quantity(tree, 1, "power_injected").get<double>("error");
  EXPECT_GT(std::abs(a - b), 5 * std::hypot(ea, eb)) << a << " +- " << ea << " against " << b << " +- " << eb;
  EXPECT_TRUE(std::ifstream(dir() + "floors/report.html").good());
  // the results on stdout: the verdict in one line, the paths; the progress on stderr
  EXPECT_TRUE(std::regex_search(r.stdout_text, std::regex("verdict: [0-2] of 2 comparisons agree within the threshold")))
    << r.stdout_text;
  EXPECT_EQ(r.stdout_text.find("replica"), std::string::npos) << r.stdout_text;
  EXPECT_NE(r.stderr_text.find("point 2/2, replica 2/2"), std::string::npos) << r.stderr_text;
  const auto bad = run("study " + study("floors_bad.prm", "vibrating, stochastc") + " --output " + dir() + "floors_bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.stderr_text;
  EXPECT_NE(bad.stderr_text.find("stochastc"), std::string::npos) << bad.stderr_text;
  EXPECT_FALSE(std::ifstream(dir() + "floors_bad/point_000/replica_000/summary.json").good())
    << "the points are checked before any replica runs";
}

// `granscale cg` on a walled run's event log repeats the streaming coarse-graining (same kernel,
// widths, bin and blocks) to round-off, and coarse-grains it afresh with another kernel and width
// with the mass sum rule exact.
TEST_F(Study, CgOnAnEventLogRepeatsTheStreamingFields)
{
  const std::string bed = logged_bed("");
  ASSERT_EQ(run("run " + write_prm("bed_log.prm", bed) + " --output " + dir() + "bed_log").exit_code, 0);
  const std::string same = write_prm("cg_same.prm", "set Event log = " + dir() + "bed_log/events.h5\n"
                                                    "subsection Coarse graining\n  set Widths = 0.5, 2\nend\n");
  const auto r = run("cg " + same + " --output " + dir() + "cg_same");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const granscale::Hdf5Reader a(dir() + "bed_log/output.h5"), b(dir() + "cg_same/output.h5");
  for (const char *w : {"w0", "w1"})
    for (const char *field : {"density", "temperature", "velocity", "kinetic_stress", "collisional_stress", "traction",
                              "density_error", "pressure_collisional_error"})
      expect_same_dataset(a, b, std::string("/coarse_grained/") + w + "/" + field, 1e-10);
  // another kernel and width, afterwards: the integral of n over y is N / width
  const std::string other = write_prm("cg_lucy.prm", "set Event log = " + dir() + "bed_log/events.h5\n"
                                                     "subsection Coarse graining\n  set Widths = 3\n  set Kernel = lucy\n"
                                                     "  set Bin = 0.1\nend\n");
  ASSERT_EQ(run("cg " + other + " --output " + dir() + "cg_lucy").exit_code, 0);
  const granscale::Hdf5Reader c(dir() + "cg_lucy/output.h5");
  const auto y = c.read("/coarse_grained/w0/y"), n = c.read("/coarse_grained/w0/density");
  double mass = 0;
  for (double v : n)
    mass += v * 0.1;
  EXPECT_NEAR(mass, 100.0 / 20.0, 1e-9);
  // bad input
  const auto missing = run("cg " + write_prm("cg_bad.prm", "set Event log = nowhere.h5\n") + " --output " + dir() + "x");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.stderr_text.find("Event log"), std::string::npos) << missing.stderr_text;

  // a corrupt log is refused with one line naming it and what is wrong, before its replay (a NaN or
  // a flight through the lid made the replay walk bins forever; a window past its rows read beyond
  // a table; an unknown wall code dropped hits)
  const granscale::Hdf5Reader log(dir() + "bed_log/events.h5");
  struct Tables
  {
    std::vector<double> flights, collisions, wall_hits, windows;
    double dimension, height, cross_section, diameter;
  };
  const Tables good{log.read("/events/flights"),
                    log.read("/events/collisions"),
                    log.read("/events/wall_hits"),
                    log.read("/events/windows"),
                    log.attribute("/events", "dimension"),
                    log.attribute("/events", "height"),
                    log.attribute("/events", "cross_section"),
                    log.attribute("/events", "diameter")};
  ASSERT_EQ(good.dimension, 2.0);
  ASSERT_GT(good.wall_hits.size(), 30u);
  const std::string widths = "\nsubsection Coarse graining\n  set Widths = 0.5\nend\n";
  const std::pair<const char *, std::string (*)(Tables &)> corruptions[] = {
    {"nan_flight", [](Tables &t) { t.flights[7 * 7 + 1] = std::nan(""); return std::string("not finite"); }},
    {"through_the_lid", [](Tables &t) { t.flights[7 * 3 + 3] = 1e10; return std::string("leaves the walls' box"); }},
    {"window_past_its_rows", [](Tables &t) { t.windows[t.windows.size() - 4] += 5; return std::string("/events/flights has"); }},
    {"decreasing_windows", [](Tables &t) { t.windows[4 + 1] = -1; return std::string("/events/windows row 1"); }},
    {"unknown_wall", [](Tables &t) { t.wall_hits[5 * 5 + 2] = 9; return std::string("wall code 9"); }},
    {"height_zero", [](Tables &t) { t.height = 0; return std::string("height"); }},
    {"height_nan", [](Tables &t) { t.height = std::nan(""); return std::string("height"); }},
    {"dimension_wrong", [](Tables &t) { t.dimension = 3; return std::string("values, not the last window's rows"); }},
    {"columns_missing", [](Tables &t) { t.collisions.resize(t.collisions.size() - 7); return std::string("/events/collisions has"); }},
  };
  for (const auto &[name, corrupt] : corruptions)
    {
      Tables t = good;
      const std::string must_name = corrupt(t);
      const std::string path = dir() + name + "_events.h5";
      {
        granscale::Hdf5File h5(path);
        h5.write("/events/flights", t.flights, t.flights.size() / 7, 7);
        h5.write("/events/collisions", t.collisions, t.collisions.size() / 7, 7);
        h5.write("/events/wall_hits", t.wall_hits, t.wall_hits.size() / 5, 5);
        h5.write("/events/windows", t.windows, t.windows.size() / 4, 4);
        h5.attribute("/events", "dimension", t.dimension);
        h5.attribute("/events", "height", t.height);
        h5.attribute("/events", "cross_section", t.cross_section);
        h5.attribute("/events", "diameter", t.diameter);
        h5.attribute("/events", "periodic", std::int64_t(0));
        h5.close();
      }
      const auto c = run("cg " + write_prm(std::string(name) + "_cg.prm", "set Event log = " + path + widths) +
                         " --output " + dir() + name + "_cg");
      EXPECT_EQ(c.exit_code, 2) << name << ": " << c.stderr_text;
      EXPECT_EQ(std::count(c.stderr_text.begin(), c.stderr_text.end(), '\n'), 1) << name << ": " << c.stderr_text;
      EXPECT_NE(c.stderr_text.find("entry 'Event log'"), std::string::npos) << name << ": " << c.stderr_text;
      EXPECT_NE(c.stderr_text.find(must_name), std::string::npos) << name << ": " << c.stderr_text;
    }
  // a file that is not HDF5 at all (its bytes are not echoed), and an HDF5 file that is not a log
  {
    std::ofstream garbage(dir() + "garbage_events.h5", std::ios::binary);
    for (int i = 0; i < 4096; ++i)
      garbage.put(char((i * 131 + 7) % 256));
  }
  const auto g = run("cg " + write_prm("garbage_cg.prm", "set Event log = " + dir() + "garbage_events.h5" + widths) +
                     " --output " + dir() + "garbage_cg");
  EXPECT_EQ(g.exit_code, 2) << g.stderr_text;
  EXPECT_EQ(std::count(g.stderr_text.begin(), g.stderr_text.end(), '\n'), 1) << g.stderr_text;
  EXPECT_LT(g.stderr_text.size(), 400u) << g.stderr_text;
  const auto not_a_log = run("cg " + write_prm("not_log_cg.prm", "set Event log = " + dir() + "bed_log/output.h5" + widths) +
                             " --output " + dir() + "not_log_cg");
  EXPECT_EQ(not_a_log.exit_code, 2) << not_a_log.stderr_text;
  EXPECT_NE(not_a_log.stderr_text.find("is not a granscale event log"), std::string::npos) << not_a_log.stderr_text;
}

// The seed's slab-conditioned C_dy(y, R) in a walled scene: a dilute elastic gas in a bed with
// negligible gravity is uniform, so in a slab of thickness h the pair count within R is that of
// uniform points with a hard core sigma,
//   C(R) ~ int_0^min(h,R) (h - t) 2 [sqrt(R^2 - t^2) - sqrt(max(0, sigma^2 - t^2))] dt,
// and its log-log slope over the fit range is the reference for slab_d2 (between 1 and 2: the
// slab is 2D below h and 1D above).
TEST_F(Study, SlabCorrelationDimensionOfAUniformGas)
{
  const std::string prm = write_prm("slab.prm", R"(set Scene = vibrated_bed
subsection Particles
  set Number of particles = 60
  set Restitution = 1
end
subsection Box
  set Width = 40
  set Height = 40
end
subsection Gravity
  set Acceleration = 0.0001
end
subsection Floor
  set Kind = thermal
  set Temperature = 1
end
subsection Lid
  set Restitution = 1
end
subsection Run
  set End time = 8000
  set Transient = 100
  set Sample interval = 1
  set Quiet = true
end
subsection Statistics
  set Slab positions = 10, 20, 30
  set Slab thickness = 4
  set Correlation radius min = 2
  set Correlation radius max = 12
  set Correlation radii = 10
  set Fit min = 3
  set Cluster box size = 10
  set Global correlation = true
end
)");
  const auto r = run("run " + prm + " --output " + dir() + "slab");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const double h = 4.0, sigma = 1.0;
  std::vector<double> lx, ly;
  for (int k = 0; k < 10; ++k)
    {
      const double R = 2.0 * std::pow(6.0, k / 9.0);
      if (R < 3.0 * (1 - 1e-12))
        continue;
      double c = 0;
      const int steps = 20000;
      const double top = std::min(h, R), dt = top / steps;
      for (int i = 0; i <= steps; ++i)
        {
          const double t = i * dt, weight = (i == 0 || i == steps) ? 0.5 : 1.0;
          c += weight * dt * (h - t) * 2.0 *
               (std::sqrt(std::max(0.0, R * R - t * t)) - std::sqrt(std::max(0.0, sigma * sigma - t * t)));
        }
      lx.push_back(std::log(R));
      ly.push_back(std::log(c));
    }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < lx.size(); ++i)
    {
      mx += lx[i] / lx.size();
      my += ly[i] / lx.size();
    }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < lx.size(); ++i)
    {
      sxy += (lx[i] - mx) * (ly[i] - my);
      sxx += (lx[i] - mx) * (lx[i] - mx);
    }
  const double reference = sxy / sxx;
  const auto s = summary("slab");
  std::vector<double> d2, err;
  for (const auto &x : s.get_child("slab_d2"))
    d2.push_back(x.second.get_value<double>());
  for (const auto &x : s.get_child("slab_d2_error"))
    err.push_back(x.second.get_value<double>());
  ASSERT_EQ(d2.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    {
      std::printf("[ measured ] slab %zu: d2 = %.4f +- %.4f, uniform hard-core reference %.4f\n", k, d2[k], err[k],
                  reference);
      EXPECT_NEAR(d2[k], reference, 4 * err[k]);
    }
  // The global C(R) over the whole walled domain: uniform centres over a span L = H - sigma across
  // the walls, periodic along x, hard core sigma:
  //   C(R) ~ int_sigma^R r (2 pi L - 4 r) dr = pi L (R^2 - sigma^2) - 4/3 (R^3 - sigma^3).
  {
    const double L = 40.0 - sigma;
    std::vector<double> gx, gy;
    for (int k = 0; k < 10; ++k)
      {
        const double R = 2.0 * std::pow(6.0, k / 9.0);
        if (R < 3.0 * (1 - 1e-12))
          continue;
        gx.push_back(std::log(R));
        gy.push_back(std::log(M_PI * L * (R * R - sigma * sigma) - 4.0 / 3.0 * (R * R * R - sigma * sigma * sigma)));
      }
    const double global_reference = granscale::fit_slope(gx, gy).mean;
    const double d2_global = s.get<double>("d2"), d2_global_error = s.get<double>("d2_error");
    std::printf("[ measured ] whole domain: d2 = %.4f +- %.4f, uniform hard-core reference with walls %.4f\n",
                d2_global, d2_global_error, global_reference);
    EXPECT_NEAR(d2_global, global_reference, 4 * d2_global_error);
  }
  // P(m) in 4 x 4 boxes of 10 x 10: every particle counted once, none above the cap; variance
  // below the mean by the excluded area (S(0) ~ 1 - 2 pi n sigma^2 / 2 = 0.88 at n = 60/1600); the
  // temperature is uniform, so T_g(m) relative to the rows is flat within its error.
  EXPECT_DOUBLE_EQ(s.get<double>("cluster_mass_mean"), 60.0 / 16.0);
  EXPECT_EQ(s.get<double>("cluster_mass_dropped"), 0.0);
  std::printf("[ measured ] boxes: variance/mean %.4f; beta %.4f +- %.4f, relative %.4f +- %.4f\n",
              s.get<double>("cluster_mass_variance") / s.get<double>("cluster_mass_mean"), s.get<double>("beta"),
              s.get<double>("beta_error"), s.get<double>("beta_relative"), s.get<double>("beta_relative_error"));
  EXPECT_LT(s.get<double>("cluster_mass_variance"), s.get<double>("cluster_mass_mean"));
  EXPECT_NEAR(s.get<double>("beta_relative"), 0.0, 4 * s.get<double>("beta_relative_error"));
}

// Grid fields of a homogeneous scene (Coarse graining/Field output): on their grid, each width, the
// production mean, its block error and the last window; the mass sum rule holds for every one.
TEST_F(Study, GridFieldsKeepTheMassSumRule)
{
  const std::string prm =
    write_prm("fields.prm", driven_disks(500, "0.8", "40", "", "  set Widths = 1, 4\n  set Field output = true\n"));
  const auto r = run("run " + prm + " --output " + dir() + "fields");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const granscale::Hdf5Reader h5(dir() + "fields/output.h5");
  const auto s = summary("fields");
  const double box = h5.attribute("/fields", "box_length"), n_mean = 500 / (box * box);
  for (const char *w : {"w0", "w1"})
    {
      const auto cells = h5.read(std::string("/fields/") + w + "/cells");
      ASSERT_EQ(cells.size(), 2u);
      for (const char *set : {"/density", "/last_density"})
        {
          const auto n = h5.read(std::string("/fields/") + w + set);
          ASSERT_EQ(n.size(), std::size_t(cells[0] * cells[1])) << w << set;
          double sum = 0;
          for (double v : n)
            sum += v / n.size();
          EXPECT_NEAR(sum, n_mean, 1e-9 * n_mean) << w << set;
        }
      const auto e = h5.read(std::string("/fields/") + w + "/density_error");
      EXPECT_TRUE(std::isfinite(e[0]) && e[0] > 0);
      // its real shape: rows along y, x fastest; vectors and tensors with their components last
      EXPECT_EQ(h5.shape(std::string("/fields/") + w + "/density"),
                (std::vector<std::size_t>{std::size_t(cells[1]), std::size_t(cells[0])}));
      EXPECT_EQ(h5.shape(std::string("/fields/") + w + "/kinetic_stress"),
                (std::vector<std::size_t>{std::size_t(cells[1]), std::size_t(cells[0]), 2, 2}));
      EXPECT_EQ(h5.read(std::string("/fields/") + w + "/velocity").size(), std::size_t(2 * cells[0] * cells[1]));
      // the collisional stress, kept apart from the kinetic one: its domain average is the global
      // virial of the run at every width
      const auto c = h5.read(std::string("/fields/") + w + "/collisional_stress");
      ASSERT_EQ(c.size(), std::size_t(4 * cells[0] * cells[1]));
      double trace = 0;
      for (std::size_t k = 0; k < c.size() / 4; ++k)
        trace += (c[4 * k] + c[4 * k + 3]) / 2.0 / (c.size() / 4);
      EXPECT_NEAR(trace, s.get<double>("pressure_collisional"), 1e-9 * trace) << w;
      EXPECT_EQ(h5.read(std::string("/fields/") + w + "/kinetic_stress").size(), c.size());
    }
  // beside output.h5 its XDMF, which a viewer reads: every field on its grid, the geometry that
  // integrates the density to the particles' number
  EXPECT_EQ(std::system((grid_xdmf_check + dir() + "fields 500").c_str()), 0);
}

// `granscale cg` on a homogeneous run's event log: the grid fields of the run (Field output) again.
TEST_F(Study, CgOnAHomogeneousEventLogRepeatsTheGridFields)
{
  const std::string prm = write_prm("hom_log.prm", driven_disks(300, "0.8", "25", "  set Event log = true\n",
                                                                "  set Widths = 1, 3\n  set Field output = true\n"));
  ASSERT_EQ(run("run " + prm + " --output " + dir() + "hom_log").exit_code, 0);
  const std::string cg = write_prm("hom_cg.prm", "set Event log = " + dir() + "hom_log/events.h5\n"
                                                 "subsection Coarse graining\n  set Widths = 1, 3\nend\n");
  const auto r = run("cg " + cg + " --output " + dir() + "hom_cg");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const granscale::Hdf5Reader a(dir() + "hom_log/output.h5"), b(dir() + "hom_cg/output.h5");
  for (const char *w : {"w0", "w1"})
    for (const char *field : {"density", "velocity", "temperature", "pressure", "pressure_error", "last_pressure"})
      expect_same_dataset(a, b, std::string("/fields/") + w + "/" + field, 1e-10);
}

// Velocity distributions per slab (Statistics/Velocity slab width): in an elastic bed in equilibrium
// every slab is Maxwellian at its own temperature, so the pooled, locally rescaled tails are Gaussian
// across the walled axis and along it: exponent 2 within the bias and four times the spread over
// seeds 1-10 (horizontal 2.013 with a spread of 0.044, vertical 1.998 with 0.032; the fit's own error,
// 0.02, is smaller: the samples are correlated), well apart from the 0.3-1.6 of the inelastic beds.
TEST_F(Study, SlabVelocityTailsOfAnElasticBedAreGaussian)
{
  const std::string prm = write_prm("tails.prm", R"(set Scene = vibrated_bed
subsection Particles
  set Number of particles = 200
  set Restitution = 1
end
subsection Box
  set Width = 25
  set Height = 60
end
subsection Gravity
  set Acceleration = 0.02
end
subsection Floor
  set Kind = thermal
  set Temperature = 1
end
subsection Lid
  set Restitution = 1
end
subsection Run
  set End time = 6000
  set Transient = 200
  set Sample interval = 1
  set Quiet = true
end
subsection Statistics
  set Velocity slab width = 10
end
)");
  const auto r = run("run " + prm + " --output " + dir() + "tails");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("tails");
  // the Gaussian law describes both (its deviance per dof over seeds 1-10: mean 1.96 and 1.52, spreads
  // 0.55 and 0.48; the samples are correlated) and the exponential one does not (110-138)
  const struct
  {
    const char *suffix;
    double tolerance, gaussian_misfit;
  } directions[] = {{"", 0.19, 4.2}, {"_vertical", 0.13, 3.4}};
  for (const auto &d : directions)
    {
      const std::string sfx = d.suffix;
      const double alpha = s.get<double>("tail_exponent_pooled" + sfx);
      std::printf("[ measured ] elastic bed, pooled slab tails%s: alpha = %.3f +- %.3f, deviance per dof held at 2 / "
                  "3/2 / 1: %.2f / %.2f / %.2f\n",
                  d.suffix, alpha, s.get<double>("tail_exponent_pooled" + sfx + "_fit_error"),
                  s.get<double>("tail_chi2_gaussian_pooled" + sfx), s.get<double>("tail_chi2_stretched_pooled" + sfx),
                  s.get<double>("tail_chi2_exponential_pooled" + sfx));
      EXPECT_NEAR(alpha, 2.0, d.tolerance) << sfx;
      EXPECT_LT(s.get<double>("tail_chi2_gaussian_pooled" + sfx), d.gaussian_misfit) << sfx;
      EXPECT_GT(s.get<double>("tail_chi2_exponential_pooled" + sfx), 20 * s.get<double>("tail_chi2_gaussian_pooled" + sfx))
        << sfx;
      for (const char *key : {"tail_exponent_slabs", "tail_fit_chi2_slabs", "tail_fit_dof_slabs"})
        EXPECT_EQ(s.get_child(key + sfx).size(), 6u) << key << sfx;
    }
}

// The transient cross-check of a continuum scene (Transient/Run = true): the bed relaxes from rest to
// the steady solver's state (the two discretise the hydrostatic balance differently; the library
// test shows the difference shrinking under refinement, here 64 cells Q2 give 0.6 %).
TEST_F(Study, ContinuumSceneRunsTheTransientCrossCheck)
{
  std::ifstream in(source("continuum/prm/vibrated_bed_1d.prm"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string prm = write_prm("transient.prm", std::regex_replace(text.str(), std::regex("set Height = 60"),
                                                                          "set Height = 25") +
                                                         "subsection Transient\n  set Run = true\nend\n");
  const auto r = run("run " + prm + " --output " + dir() + "transient");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_EQ(r.stderr_text.find("IDAS ERROR"), std::string::npos) << r.stderr_text; // SUNDIALS kept quiet
  const auto s = summary("transient");
  EXPECT_TRUE(s.get<bool>("transient_completed"));
  EXPECT_LT(s.get<double>("transient_steady_max_relative_difference_T"), 0.01);
  EXPECT_LT(s.get<double>("transient_final_max_speed"), 1e-3);
  const granscale::Hdf5Reader h5(dir() + "transient/transient.h5");
  EXPECT_GT(h5.read("/transient/time").size(), 10u);
  // the final state named as the profile files name theirs, one value per mesh node
  const std::size_t nodes = h5.read("/transient/final/position").size();
  EXPECT_GT(nodes, 10u);
  for (const char *field : {"density", "temperature", "velocity", "vertical_velocity"})
    EXPECT_EQ(h5.read(std::string("/transient/final/") + field).size(), nodes) << field;
}

// Walled scenes restart from their checkpoints: a run to t = 300 continued to 600 ends where the
// uninterrupted run to 600 ends (dynamics bit for bit; the coarse-grained means to round-off, since
// the longer run assigns the windows to its error blocks differently); another set-up is refused.
TEST_F(Study, WalledSceneRestartMatchesTheUninterruptedRun)
{
  const std::string base = small_bed + R"(subsection Coarse graining
  set Widths = 1
  set Grid cell size = 0.5
end
subsection Statistics
  set Velocity slab width = 10
end
subsection Run
  set Transient = 100
  set Quiet = true
)";
  ASSERT_EQ(run("run " + write_prm("w_full.prm", base + "  set End time = 600\nend\n") + " --output " + dir() + "w_full")
              .exit_code,
            0);
  ASSERT_EQ(run("run " + write_prm("w_half.prm", base + "  set End time = 300\n  set Keep checkpoint = true\nend\n") +
                " --output " + dir() + "w_half")
              .exit_code,
            0);
  const auto r = run("run " +
                     write_prm("w_rest.prm", base + "  set End time = 600\n  set Restart from = " + dir() +
                                               "w_half/checkpoint.bin\nend\n") +
                     " --output " + dir() + "w_rest");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto a = summary("w_full"), b = summary("w_rest");
  for (const char *key : {"collisions", "events", "granular_temperature", "power_injected", "wall_force",
                          "slab_sonine_a2", "tail_exponent_pooled", "floor_power"})
    EXPECT_EQ(a.get<std::string>(key), b.get<std::string>(key)) << key;
  const granscale::Hdf5Reader fa(dir() + "w_full/output.h5"), fb(dir() + "w_rest/output.h5");
  {
    const auto ta = fa.read("/profiles/temperature"), tb = fb.read("/profiles/temperature");
    ASSERT_EQ(ta.size(), tb.size());
    for (std::size_t i = 0; i < ta.size(); ++i)
      {
        const bool same = (std::isnan(ta[i]) && std::isnan(tb[i])) || ta[i] == tb[i]; // empty bins are NaN
        EXPECT_TRUE(same) << i;
      }
  }
  const auto x = fa.read("/coarse_grained/w0/density"), y = fb.read("/coarse_grained/w0/density");
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], y[i], 1e-12);
  // (the means only: the half run spread its 200 windows over all the blocks, the continued run adds
  // its 300 to blocks 4-9, so the block errors come from another partition than the full run's)
  for (const char *set : {"/fields/w0/density", "/fields/w0/traction", "/fields/w0/pressure"})
    {
      const auto gx = fa.read(set), gy = fb.read(set);
      ASSERT_EQ(gx.size(), gy.size()) << set;
      for (std::size_t i = 0; i < gx.size(); ++i)
        EXPECT_NEAR(gx[i], gy[i], 1e-12 * std::max(1.0, std::abs(gx[i]))) << set << ' ' << i;
    }
  // a checkpoint of another set-up is refused with a message, as bad input
  const auto other = run("run " +
                         write_prm("w_other.prm", std::regex_replace(base, std::regex("Restitution = 0.9"),
                                                                     "Restitution = 0.8") +
                                                    "  set End time = 600\n  set Restart from = " + dir() +
                                                    "w_half/checkpoint.bin\nend\n") +
                         " --output " + dir() + "w_other");
  EXPECT_EQ(other.exit_code, 2) << other.stderr_text; // bad input of Run/Restart from
  EXPECT_NE(other.stderr_text.find("different set-up"), std::string::npos) << other.stderr_text;
}

namespace
{
  /// The summary keys of the seed's statistics agree between a scene and `granscale cg` on its snapshots.
  void expect_same_statistics(const boost::property_tree::ptree &a, const boost::property_tree::ptree &b,
                              const std::vector<std::string> &keys)
  {
    for (const auto &key : keys)
      {
        // (null: a fit without enough points, in both or in neither)
        const std::string tx = a.get<std::string>(key), ty = b.get<std::string>(key);
        ASSERT_EQ(tx == "null", ty == "null") << key << ": " << tx << " against " << ty;
        if (tx == "null")
          continue;
        const double x = a.get<double>(key), y = b.get<double>(key);
        EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << key;
      }
  }
} // namespace

// `granscale cg` on the snapshots of a run (Run/Snapshot interval = the sample interval, First time =
// the first production sample) gives the statistics the run gathered while streaming: P(m), T_g(m),
// d2 and the tails of a homogeneous gas; P(m) in rows, beta_relative and the global d2 of a bed;
// P(m) and T_g(m) of driven rods in boxes of the free line (refused for disks).
TEST_F(Study, CgOnSnapshotsRepeatsTheSceneStatistics)
{
  {
    const std::string prm = write_prm(
      "hom_snap.prm", driven_disks(300, "0.8", "40", "  set Sample interval = 1\n  set Snapshot interval = 1\n", "") +
                        "subsection Statistics\n  set Cluster cells = 4\n  set Correlation radius max = 16\n"
                        "  set Correlation radii = 12\n  set Local tails from = 20\nend\n");
    const auto r = run("run " + prm + " --output " + dir() + "hom_snap");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const double box = granscale::Hdf5Reader(dir() + "hom_snap/snapshot_000000.h5").attribute("/", "box_length");
    const std::string cg_text = "set Snapshots = " + dir() + "hom_snap\nset First time = 6\n"
                                "subsection Statistics\n  set Cluster box size = " + std::to_string(box / 4) +
                                "\n  set Correlation radius max = 16\n  set Correlation radii = 12\n";
    const std::string cg = write_prm("hom_snap_cg.prm", cg_text + "  set Local tails from = 20\nend\n");
    const auto c = run("cg " + cg + " --output " + dir() + "hom_snap_cg");
    ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
    const auto a = summary("hom_snap"), b = summary("hom_snap_cg");
    EXPECT_EQ(b.get<int>("snapshots"), 35);
    // boxes on the free line are for rods: refused for these disks with the entry named
    const auto disks_on_a_line =
      run("cg " + write_prm("hom_snap_free.prm", cg_text + "  set Cluster boxes = free_length\nend\n") + " --output " +
          dir() + "hom_snap_free");
    EXPECT_EQ(disks_on_a_line.exit_code, 2);
    EXPECT_NE(disks_on_a_line.stderr_text.find("Statistics/Cluster boxes"), std::string::npos)
      << disks_on_a_line.stderr_text;
    // the local tails need boxes of at least 4 particles
    const auto too_few = run("cg " + write_prm("hom_snap_few.prm", cg_text + "  set Local tails from = 3\nend\n") +
                             " --output " + dir() + "hom_snap_few");
    EXPECT_EQ(too_few.exit_code, 2);
    EXPECT_NE(too_few.stderr_text.find("Statistics/Local tails from"), std::string::npos) << too_few.stderr_text;
    expect_same_statistics(a, b,
                           {"cluster_mass_mean", "cluster_mass_variance", "cluster_mass_chi2_poisson",
                            "cluster_mass_alpha", "cluster_mass_cutoff", "beta", "beta_error", "d2", "d2_error",
                            "tail_exponent", "tail_exponent_fit_error", "tail_chi2_gaussian", "tail_exponent_local", "tail_exponent_local_error",
                            "tail_exponent_local_null", "tail_local_fraction"});
    EXPECT_GT(a.get<double>("tail_local_fraction"), 0.1);
    EXPECT_LT(a.get<double>("tail_local_fraction"), 0.9);
  }
  {
    // rods of the seed's 1D gas, P(m) and T_g(m) on the free line in both
    const std::string scene = "set Scene = homogeneous_driven\nset Dimension = 1\nsubsection Particles\n"
                              "  set Number of particles = 100\n  set Packing fraction = 0.75\n"
                              "  set Restitution = 0.7\n  set Collapse time = 1e-3\nend\n"
                              "subsection Bath\n  set Damping time = 5\nend\n"
                              "subsection Run\n  set End time = 40\n  set Transient = 5\n  set Quiet = true\n"
                              "  set Sample interval = 1\n  set Snapshot interval = 1\nend\n"
                              "subsection Statistics\n  set Cluster cells = 5\n  set Cluster boxes = free_length\nend\n";
    const auto r = run("run " + write_prm("rods_snap.prm", scene) + " --output " + dir() + "rods_snap");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const double box = granscale::Hdf5Reader(dir() + "rods_snap/snapshot_000000.h5").attribute("/", "box_length");
    const std::string cg = "set Snapshots = " + dir() + "rods_snap\nset First time = 6\nsubsection Statistics\n"
                           "  set Cluster box size = " + std::to_string(box / 5) + "\n  set Cluster boxes = free_length\n"
                           "  set Velocity tails = false\nend\n";
    const auto c = run("cg " + write_prm("rods_snap_cg.prm", cg) + " --output " + dir() + "rods_snap_cg");
    ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
    const auto a = summary("rods_snap"), b = summary("rods_snap_cg");
    EXPECT_EQ(b.get<std::string>("cluster_boxes_in"), "free_length");
    expect_same_statistics(a, b, {"cluster_mass_mean", "cluster_mass_variance", "beta", "beta_error"});
  }
  {
    const std::string prm = write_prm("bed_snap.prm", R"(set Scene = vibrated_bed
subsection Particles
  set Number of particles = 120
  set Restitution = 0.95
end
subsection Box
  set Width = 30
  set Height = 40
end
subsection Gravity
  set Acceleration = 0.05
end
subsection Floor
  set Kind = thermal
  set Temperature = 1
end
subsection Run
  set End time = 300
  set Transient = 20
  set Sample interval = 2
  set Snapshot interval = 2
  set Quiet = true
end
subsection Statistics
  set Cluster box size = 5
  set Global correlation = true
end
)");
    const auto r = run("run " + prm + " --output " + dir() + "bed_snap");
    ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
    const std::string cg = write_prm("bed_snap_cg.prm", "set Snapshots = " + dir() + "bed_snap\nset First time = 22\n"
                                                        "subsection Statistics\n  set Cluster box size = 5\n"
                                                        "  set Correlation radius max = 8\n  set Correlation radii = 12\n"
                                                        "  set Velocity tails = false\nend\n");
    const auto c = run("cg " + cg + " --output " + dir() + "bed_snap_cg");
    ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
    const auto a = summary("bed_snap"), b = summary("bed_snap_cg");
    EXPECT_EQ(b.get<int>("snapshots"), 140);
    expect_same_statistics(a, b,
                           {"cluster_mass_mean", "cluster_mass_variance", "cluster_mass_chi2_poisson", "beta",
                            "beta_relative", "beta_relative_error", "d2", "d2_error"});
    std::printf("[ measured ] bed of 120 disks, g = 0.05: P(m) in 6 x 8 boxes variance/mean %.3f, chi2 against the "
                "rows' mixture %.1f for %d bins; beta %.3f +- %.3f, relative to the rows %.3f +- %.3f; d2 %.3f\n",
                a.get<double>("cluster_mass_variance") / a.get<double>("cluster_mass_mean"),
                a.get<double>("cluster_mass_chi2_poisson"), a.get<int>("cluster_mass_chi2_bins"), a.get<double>("beta"),
                a.get<double>("beta_error"), a.get<double>("beta_relative"), a.get<double>("beta_relative_error"),
                a.get<double>("d2"));
  }
  // bad input names the entry
  const auto none = run("cg " + write_prm("snap_bad.prm", "set Snapshots = " + dir() + "nowhere\n") + " --output " +
                        dir() + "snap_bad");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.stderr_text.find("Snapshots"), std::string::npos) << none.stderr_text;
  const auto big = run("cg " +
                       write_prm("snap_big.prm", "set Snapshots = " + dir() +
                                                   "bed_snap\nsubsection Statistics\n  set Cluster box size = 50\nend\n") +
                       " --output " + dir() + "snap_big");
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.stderr_text.find("Cluster box size"), std::string::npos) << big.stderr_text;
}

// Slab fields of a homogeneous scene (Coarse graining/Slab fields: one resolved direction, periodic):
// at every width the profile integrates to N, and its collisional pressure averaged across the box is
// the run's own collisional pressure (the virial over the production windows).
TEST_F(Study, HomogeneousSlabFieldsKeepTheSumRules)
{
  const std::string prm = write_prm("hom_slab.prm", driven_disks(400, "0.8", "45", "  set Sample interval = 1\n",
                                                                 "  set Widths = 1, 4\n  set Slab fields = true\n"));
  const auto r = run("run " + prm + " --output " + dir() + "hom_slab");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("hom_slab");
  const granscale::Hdf5Reader h5(dir() + "hom_slab/output.h5");
  const double box = h5.attribute("/", "box_length");
  for (const char *w : {"w0", "w1"})
    {
      const std::string g = std::string("/coarse_grained/") + w;
      const auto y = h5.read(g + "/y"), n = h5.read(g + "/density"), pc = h5.read(g + "/pressure_collisional");
      ASSERT_GT(y.size(), 10u);
      const double dy = y[1] - y[0];
      double mass = 0, p = 0;
      for (std::size_t i = 0; i < y.size(); ++i)
        {
          mass += n[i] * dy * box;
          p += pc[i] * dy / box;
        }
      std::printf("[ measured ] slab fields %s: mass %.10f (N = 400), mean collisional pressure %.8f (run %.8f)\n", w,
                  mass, p, s.get<double>("pressure_collisional"));
      EXPECT_NEAR(mass, 400.0, 1e-9 * 400);
      EXPECT_NEAR(p, s.get<double>("pressure_collisional"), 1e-9 * s.get<double>("pressure_collisional"));
    }
}

// The slab blocks are kept in the homogeneous checkpoint: a run restarted half way has the
// uninterrupted run's slab profiles (means; the block errors depend on the blocks' assignment,
// which follows each part's own end time).
TEST_F(Study, HomogeneousSlabFieldsSurviveARestart)
{
  const std::string cg = "  set Widths = 2\n  set Slab fields = true\n";
  const std::string whole = write_prm("slab_whole.prm", driven_disks(200, "0.8", "30", "", cg));
  ASSERT_EQ(run("run " + whole + " --output " + dir() + "slab_whole").exit_code, 0);
  const std::string first =
    write_prm("slab_first.prm", driven_disks(200, "0.8", "15", "  set Keep checkpoint = true\n", cg));
  ASSERT_EQ(run("run " + first + " --output " + dir() + "slab_first").exit_code, 0);
  const std::string rest = write_prm(
    "slab_rest.prm", driven_disks(200, "0.8", "30", "  set Restart from = " + dir() + "slab_first/checkpoint.bin\n", cg));
  const auto r = run("run " + rest + " --output " + dir() + "slab_rest");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const granscale::Hdf5Reader a(dir() + "slab_whole/output.h5"), b(dir() + "slab_rest/output.h5");
  for (const char *field : {"density", "pressure_collisional", "pressure_kinetic", "temperature"})
    expect_same_dataset(a, b, std::string("/coarse_grained/w0/") + field, 1e-12);
}

// Grid fields across the walls (Coarse graining/Grid cell size): the grid reaches beyond the floor
// and the lid by the widest kernel's support, so the mass sum rule holds to round-off, and the
// boundary traction summed over the grid is the walls' mean force, which the summary measures from
// the wall impulses (wall_force: the weight N g to within the drift of the total momentum); smooth
// flat walls give no tangential traction.  `granscale cg` on the run's event log repeats the fields.
TEST_F(Study, WalledGridFieldsKeepTheSumRulesAndReplay)
{
  const std::string bed = logged_bed("  set Grid cell size = 0.25\n");
  const auto r = run("run " + write_prm("bed_grid.prm", bed) + " --output " + dir() + "bed_grid");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("bed_grid");
  const granscale::Hdf5Reader h5(dir() + "bed_grid/output.h5");
  const auto lower = h5.read("/fields/lower"), extent = h5.read("/fields/extent"), periodic = h5.read("/fields/periodic");
  ASSERT_EQ(lower.size(), 2u);
  EXPECT_EQ(periodic[0], 1.0);
  EXPECT_EQ(periodic[1], 0.0);
  EXPECT_LT(lower[1], -2.0);               // beyond the floor by more than the Gaussian's 3 w reach
  EXPECT_GT(lower[1] + extent[1], 42.0); // and beyond the lid at 40
  EXPECT_DOUBLE_EQ(extent[0], 20.0);
  for (const char *w : {"w0", "w1"})
    {
      const std::string g = std::string("/fields/") + w;
      const auto cells = h5.read(g + "/cells");
      const double volume = extent[0] * extent[1] / (cells[0] * cells[1]);
      const auto n = h5.read(g + "/density"), t = h5.read(g + "/traction");
      ASSERT_EQ(t.size(), 2 * n.size());
      double mass = 0, fx = 0, fy = 0;
      for (std::size_t k = 0; k < n.size(); ++k)
        {
          mass += n[k] * volume;
          fx += t[2 * k] * volume;
          fy += t[2 * k + 1] * volume;
        }
      std::printf("[ measured ] %s: mass %.12f, wall force (%.3e, %.10f), summary %.10f, weight %.3f\n", w, mass, fx,
                  fy, s.get<double>("wall_force"), s.get<double>("weight"));
      EXPECT_NEAR(mass, 100.0, 1e-9);
      EXPECT_NEAR(fx, 0.0, 1e-9);
      EXPECT_NEAR(fy, s.get<double>("wall_force"), 1e-9 * fy);
    }
  // the sampled profiles: the rarely visited bins near the top (empty in some blocks) keep a velocity
  {
    const auto n = h5.read("/profiles/density"), u = h5.read("/profiles/velocity");
    int sparse = 0;
    for (std::size_t b = 0; b < n.size(); ++b)
      {
        EXPECT_EQ(n[b] > 0, std::isfinite(u[2 * b])) << "bin " << b << ", density " << n[b];
        sparse += n[b] > 0 && n[b] < 0.01;
      }
    EXPECT_GT(sparse, 3); // the case arises
  }
  const std::string cg = write_prm("bed_grid_cg.prm", "set Event log = " + dir() + "bed_grid/events.h5\n"
                                                      "subsection Coarse graining\n  set Widths = 0.5, 2\n"
                                                      "  set Grid cell size = 0.25\nend\n");
  const auto c = run("cg " + cg + " --output " + dir() + "bed_grid_cg");
  ASSERT_EQ(c.exit_code, 0) << c.stderr_text;
  // both grids' XDMF: the walled grid extends beyond the walls, and the mass is all inside it
  EXPECT_EQ(std::system((grid_xdmf_check + dir() + "bed_grid 100").c_str()), 0);
  EXPECT_EQ(std::system((grid_xdmf_check + dir() + "bed_grid_cg 100").c_str()), 0);
  const granscale::Hdf5Reader b(dir() + "bed_grid_cg/output.h5");
  for (const char *w : {"w0", "w1"})
    for (const char *field : {"density", "velocity", "temperature", "pressure", "traction", "pressure_error"})
      expect_same_dataset(h5, b, std::string("/fields/") + w + "/" + field, 1e-10);
  // a 1D scene has no grid
  const std::string dlk = write_prm("dlk_grid.prm", "set Scene = dlk_thermal_wall\nsubsection Coarse graining\n"
                                                    "  set Widths = 1\n  set Grid cell size = 0.5\nend\n");
  const auto bad = run("run " + dlk + " --output " + dir() + "dlk_grid");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.stderr_text.find("Grid cell size"), std::string::npos) << bad.stderr_text;
}

// The open dilute bed (studies/open_bed.prm at r = 0.9, as in its regime map, g = 0.1): the
// particles' temperature has an interior minimum and above it rises as a power of the falling density,
// T ~ n^(-beta) with a small positive beta (0.074 +- 0.002 from 4 replicas of 5000 time units,
// seed_bed_temperature_minimum; here 4 of 2000: 0.090 +- 0.010, within 9.22 of the combined errors,
// Student's t of 3 degrees of freedom at 99.73 %), the replicas' error several times the fit's own
// (the profile's points are correlated); the Sonine closure with the mu term has the minimum too and a steeper rise above it
// (0.15), Jenkins-Richman none.
TEST_F(Study, OpenBedTemperatureRisesAsAPowerOfTheDensityAboveItsMinimum)
{
  std::ifstream in(source("studies/open_bed.prm"));
  std::stringstream shipped;
  shipped << in.rdbuf();
  std::string text = shipped.str();
  text = replace_once(text, "set Restitution = 0.95", "set Restitution = 0.9");
  text = replace_once(text, "set Height = 400", "set Height = 200");
  text = replace_once(text, "set End time = 5000", "set End time = 2000");
  text = replace_once(text, "set Widths = 0.5, 1, 2, 4, 8", "set Widths = 1");
  text = replace_once(text, "set Closures = jenkins_richman, sonine, sonine_no_mu, sonine_dense_mu",
                      "set Closures = jenkins_richman, sonine");
  const std::string prm = write_prm("open_bed.prm", text);
  const auto r = run("study " + prm + " --output " + dir() + "open_bed --no-report");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("open_bed");
  const auto m = s.get_child("particle_temperature_minimum");
  std::printf("[ measured ] open bed: T minimum at y = %.1f, rise %.3f; above it beta = %.4f +- %.4f (fit's %.4f), n "
              "falls %.1f times; Sonine beta %.4f\n",
              m.get<double>("y"), m.get<double>("rise"), m.get<double>("beta_above"), m.get<double>("beta_above_error"),
              m.get<double>("beta_above_fit_error"), m.get<double>("density_span_above"),
              s.get<double>("continuum.sonine.temperature_minimum.beta_above"));
  ASSERT_TRUE(m.get<bool>("interior"));
  EXPECT_GT(m.get<double>("beta_above"), 5 * m.get<double>("beta_above_error"));
  EXPECT_LT(std::abs(m.get<double>("beta_above") - 0.074), 9.22 * std::hypot(m.get<double>("beta_above_error"), 0.002));
  EXPECT_GT(m.get<double>("beta_above_error"), 2 * m.get<double>("beta_above_fit_error"));
  EXPECT_GT(m.get<double>("density_span_above"), 10.0);
  EXPECT_GT(m.get<int>("beta_above_points"), 100);
  EXPECT_TRUE(s.get<bool>("continuum.sonine.temperature_minimum.interior"));
  EXPECT_GT(s.get<double>("continuum.sonine.temperature_minimum.beta_above"), m.get<double>("beta_above"));
  EXPECT_FALSE(s.get<bool>("continuum.jenkins_richman.temperature_minimum.interior"));
  EXPECT_EQ(s.get<int>("continuum.jenkins_richman.temperature_minimum.beta_above_points"), 0);
}

// A regime map of the shipped bed in miniature: two restitutions, each a whole paired study in its
// own directory; the map holds the hydrodynamic band's figures of every closure per point, the
// scale-separation parameters, and a report; a point with the wrong number of values is refused.
TEST_F(Study, RegimeMapRunsItsPointsAndCollectsTheBands)
{
  {
    // one closure and no refinement study, to keep the test short
    std::ifstream in(miniature("studies/vibrated_bed.prm", "vibrated_bed.prm", "600", "200", 2));
    std::stringstream text;
    text << in.rdbuf();
    std::string base = std::regex_replace(text.str(), std::regex("set Closures = [a-z_, ]+"),
                                          "set Closures = jenkins_richman\n  set Refinement levels = 0");
    base = std::regex_replace(base, std::regex("set Boundary data = [a-z_, ]+"), "set Boundary data = model");
    write_prm("vibrated_bed.prm", base);
  }
  const std::string map = write_prm("map.prm", R"(set Study = regime_map
subsection Regime map
  set Study file = vibrated_bed.prm
  set Sweep entries = Physics/Restitution
  set Points = 0.95; 0.8
end
)");
  const auto r = run("study " + map + " --output " + dir() + "map");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("map");
  EXPECT_EQ(s.get<std::string>("study"), "regime_map");
  const auto p0 = s.get_child("points.point_000"), p1 = s.get_child("points.point_001");
  EXPECT_DOUBLE_EQ(p0.get<double>("restitution"), 0.95);
  EXPECT_DOUBLE_EQ(p1.get<double>("restitution"), 0.8);
  EXPECT_NEAR(p1.get<double>("sqrt_one_minus_r2"), 0.6, 1e-12);
  EXPECT_NEAR(p1.get<double>("n_one_minus_r"), 200 * 0.2, 1e-9);
  EXPECT_GT(p0.get<double>("closures.jenkins_richman.density.compared_points"), 0);
  EXPECT_GT(p0.get<double>("closures.jenkins_richman.density.rms_relative_difference"), 0);
  // the temperature minima, copied from the point's own summary
  const auto point = summary("map/point_001");
  for (const char *field : {"y", "temperature", "temperature_error"})
    EXPECT_DOUBLE_EQ(p1.get<double>(std::string("particle_temperature_minimum.") + field),
                     point.get<double>(std::string("particle_temperature_minimum.") + field))
      << field;
  EXPECT_EQ(p1.get<bool>("particle_temperature_minimum.interior"),
            point.get<bool>("particle_temperature_minimum.interior"));
  EXPECT_DOUBLE_EQ(p1.get<double>("closures.jenkins_richman.temperature_minimum.y"),
                   point.get<double>("continuum.jenkins_richman.temperature_minimum.y"));
  EXPECT_TRUE(std::filesystem::exists(dir() + "map/point_001/report.html"));
  // the map's report opens with its verdict in words (the closest closure, and how its errors run
  // with the scale separation), before its figure, and renders
  std::ifstream in(dir() + "map/report.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::size_t verdict =
    html.str().find("<b>Verdict:</b> in the hydrodynamic band (local Kn &lt; 0.1) jenkins_richman comes closest at 2 of 2");
  EXPECT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.str().find("<figure"));
  EXPECT_NE(html.str().find("Its rms relative difference: n from "), std::string::npos);
  expect_report_renders(dir() + "map/report.html", "regime_map");
  const std::string bad = write_prm("bad_map.prm", R"(set Study = regime_map
subsection Regime map
  set Study file = vibrated_bed.prm
  set Sweep entries = Physics/Restitution, Physics/Inclination
  set Points = 0.95 90; 0.8
end
)");
  const auto refused = run("study " + bad + " --output " + dir() + "bad_map");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.stderr_text.find("Regime map/Points"), std::string::npos) << refused.stderr_text;
}

namespace
{
  /// The output of a shell command (empty if it fails).
  std::string shell(const std::string &command)
  {
    FILE *pipe = popen((command + " 2>/dev/null").c_str(), "r");
    std::string out;
    std::array<char, 4096> buffer;
    while (pipe && std::fgets(buffer.data(), buffer.size(), pipe))
      out += buffer.data();
    if (pipe)
      pclose(pipe);
    while (!out.empty() && (out.back() == '\n' || out.back() == ' '))
      out.pop_back();
    return out;
  }
} // namespace

// Every output says where it comes from: `granscale --version` names the commit the binary was
// built from (that of the source tree, or "unknown" outside a checkout), and a run's summary.json,
// output.h5 and parameters.prm carry the same commit, the version, the build type, the date and
// the command line.
TEST_F(Study, EveryOutputCarriesItsProvenance)
{
  const auto v = run("--version");
  ASSERT_EQ(v.exit_code, 0);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(v.stdout_text, m, std::regex("granscale ([0-9.]+)\ncommit (\\S+)\nbuild type (\\S+)")))
    << v.stdout_text;
  const std::string version = m[1], commit = m[2], build_type = m[3];
  EXPECT_EQ(version, GRANSCALE_VERSION);
  // the commit is one of this checkout's: HEAD, or an ancestor of it when the binary was built before
  // the last commits (a build of a modified tree that was then committed names its parent, "-modified")
  const std::string git = "git -C " + std::string(GRANSCALE_SOURCE_DIR);
  const std::string head = shell(git + " rev-parse HEAD");
  if (head.empty())
    EXPECT_EQ(commit, "unknown");
  else
    {
      const std::string built = commit.substr(0, commit.find("-modified"));
      EXPECT_EQ(built.size(), 40u) << commit;
      EXPECT_TRUE(built == head || shell(git + " merge-base --is-ancestor " + built + " HEAD && echo yes") == "yes")
        << commit << " is not in the history of the checkout's " << head;
    }

  const std::string prm = write_prm("provenance.prm", R"(set Scene = homogeneous_cooling
set Dimension = 2
subsection Particles
  set Number of particles = 50
  set Packing fraction = 0.1
  set Restitution = 0.9
end
subsection Run
  set End time = 2
  set Quiet = true
end
)");
  const auto r = run("run " + prm + " --output " + dir() + "provenance");
  ASSERT_EQ(r.exit_code, 0) << r.stderr_text;
  const auto s = summary("provenance");
  EXPECT_EQ(s.get<std::string>("provenance.version"), version);
  EXPECT_EQ(s.get<std::string>("provenance.commit"), commit);
  EXPECT_EQ(s.get<std::string>("provenance.build_type"), build_type);
  EXPECT_TRUE(std::regex_match(s.get<std::string>("provenance.date"),
                               std::regex("[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z")));
  const std::string command = s.get<std::string>("provenance.command_line");
  EXPECT_NE(command.find("run " + prm + " --output " + dir() + "provenance"), std::string::npos) << command;

  const granscale::Hdf5Reader h5(dir() + "provenance/output.h5");
  EXPECT_EQ(h5.text_attribute("/", "granscale_version"), version);
  EXPECT_EQ(h5.text_attribute("/", "granscale_commit"), commit);
  EXPECT_EQ(h5.text_attribute("/", "granscale_build_type"), build_type);
  EXPECT_EQ(h5.text_attribute("/", "granscale_command_line"), command);
  EXPECT_EQ(h5.text_attribute("/", "granscale_date").size(), 20u);

  std::ifstream in(dir() + "provenance/parameters.prm");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(second.rfind("# granscale " + version + " (commit " + commit + ", " + build_type + " build), run ", 0), 0u)
    << second;
  EXPECT_NE(second.find(command), std::string::npos) << second;
}
