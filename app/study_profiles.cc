// The profile studies (`Study = vibrated_bed | inclined_channel`): their sections, the particle
// replicas and the verdict lines; the analysis after the runs is study_profile_analysis.cc.
#include "app/study_profiles.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/study.h"
#include "app/study_common.h"
#include "app/summary_reader.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/steady_1d.h"
#include "coupling/profile_pairing.h"
#include "coupling/wall_pairing.h"
#include "scenes/summary_keys.h"
#include "scenes/walled_scene.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <tuple>

namespace granscale::app
{
  namespace
  {
    /// The closures a profile study solves with: a closure of continuum/closures.h and its mu term.
    struct StudyClosure
    {
      const char *name;
      continuum::ClosureKind kind;
      continuum::HeatFluxMu mu;
    };
    constexpr std::array<StudyClosure, 4> study_closures{
      {{"jenkins_richman", continuum::ClosureKind::jenkins_richman, continuum::HeatFluxMu::none},
       {"sonine", continuum::ClosureKind::sonine, continuum::HeatFluxMu::dilute},
       {"sonine_no_mu", continuum::ClosureKind::sonine, continuum::HeatFluxMu::none},
       {"sonine_dense_mu", continuum::ClosureKind::sonine, continuum::HeatFluxMu::dense}}};

    std::string study_closure_pattern()
    {
      std::string pattern;
      for (const StudyClosure &c : study_closures)
        pattern += (pattern.empty() ? "" : "|") + std::string(c.name);
      return pattern;
    }

    const StudyClosure &study_closure(const std::string &name)
    {
      for (const StudyClosure &c : study_closures)
        if (name == c.name)
          return c;
      throw std::invalid_argument("no study closure '" + name + "'"); // the entry's pattern admits only these
    }
  } // namespace

  using namespace study_detail;

  namespace
  {
    using StudyCheck = EntryCheck;
  } // namespace

  void study_detail::declare_study(ParameterHandler &prm, const std::string &study)
    {
      const bool bed = study != "inclined_channel";
      declare_study_header(prm);
      prm.enter_subsection("Physics");
      prm.declare_entry("Diameter", "1", Patterns::Double(0), "Disk diameter sigma (> 0); the mass is 1.");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1),
                        "Normal restitution r of particle collisions, in (0, 1]: the particles' r and the "
                        "closures' alpha.");
      prm.declare_entry("Mass per width", bed ? "8" : "10", Patterns::Double(0),
                        "Particles per unit width (along the periodic direction), the integral of n over y; the "
                        "particle scene has N = this times its width, which must be a whole number.");
      prm.declare_entry("Height", bed ? "60" : "30", Patterns::Double(0),
                        bed ? "Distance from the floor to the lid (or to the top of the domain of an open bed)."
                            : "Distance from the bump centres to the lid.");
      prm.declare_entry("Acceleration", "0.1", Patterns::Double(0), "Gravity g > 0.");
      prm.declare_entry("Inclination", bed ? "90" : "20", Patterns::Double(0, 90),
                        bed ? "Tilt theta of the plane of the bed in degrees: effective gravity g sin(theta)."
                            : "Inclination phi in degrees, strictly between 0 and 90: g_x = g sin(phi) along the "
                              "flow, g_y = -g cos(phi).");
      if (bed)
        declare_bed_walls(prm);
      else
        declare_channel_walls(prm);
      prm.leave_subsection();

      prm.enter_subsection("Particles");
      prm.declare_entry(bed ? "Width" : "Length", bed ? "25" : "20", Patterns::Double(0),
                        bed ? "Periodic width of the particle bed (at least 3 diameters)."
                            : "Periodic length of the particle channel along the flow, a whole number of bump "
                              "spacings.");
      if (bed)
        prm.declare_entry("Floor motion", "paired",
                          Patterns::Selection("paired|zero_amplitude|amplitude_limit|finite_amplitude"),
                          "The vibrating floor of the particle run. paired: the rule whose average is the "
                          "continuum's law for Physics/Floor/Kind (vibrating: the seed's zero-amplitude rule; "
                          "vibrating_limit: the A -> 0 limit of a moving floor at fixed A w, flux-weighted phases "
                          "and repeated hits). zero_amplitude, amplitude_limit: that rule whatever the Kind. "
                          "finite_amplitude: a floor that really moves, at height A (1 + sin(w t)), whose A -> 0 "
                          "limit is vibrating_limit (is the idealisation good enough?). The continuum always takes "
                          "the law of Physics/Floor/Kind (with Boundary data = measured, the particles' floor flux).");
      prm.declare_entry("Collapse time", bed ? "1e-6" : "1e-4", Patterns::Double(0),
                        "TC model t_c of the particle run (0: off); docs/design.md.");
      prm.declare_entry("Initial temperature", "1", Patterns::Double(0), "Temperature of the initial Maxwellian (> 0).");
      prm.declare_entry("Replicas", "4", Patterns::Integer(1, 10000),
                        "Independent particle runs (seeds Seed, Seed + 1, ...), spread over the MPI ranks; the "
                        "error bars use their scatter from 3 replicas on (docs/models.md).");
      declare_particle_run(prm, bed ? "2000" : "3000", bed ? "300" : "1000", "1");
      prm.leave_subsection();

      prm.enter_subsection("Continuum");
      prm.declare_entry("Closures", "jenkins_richman, sonine",
                        Patterns::List(Patterns::Selection(study_closure_pattern()), 1),
                        "Closures to solve with, comma separated: jenkins_richman (Enskog, Fourier heat flux), "
                        "sonine (first-Sonine with a2 and the dilute-form mu grad n heat flux), sonine_no_mu (the "
                        "same without the mu term), sonine_dense_mu (the same with Garzo-Dufty's dense mu).");
      prm.declare_entry("Radial distribution", "henderson", Patterns::Selection(continuum::radial_distribution_names.pattern(
                          {continuum::RadialDistribution::henderson, continuum::RadialDistribution::torquato})),
                        "Contact value chi(nu) of every closure.");
      prm.declare_entry("Sonine a2", "cooling", Patterns::Selection(continuum::sonine_a2_names.pattern()),
                        "The a2 of the sonine closures: van Noije-Ernst of the cooling state, under white noise "
                        "(a driven gas), zero, or measured: the particles' pooled a2 of this study's runs (a "
                        "diagnostic, not a prediction: the closure is then fed what it should predict).");
      prm.declare_entry("Boundary data", "model",
                        Patterns::List(Patterns::Selection(boundary_data_names.pattern() + "|both"), 1),
                        "What each closure's continuum run takes at its ends, comma separated, one solve of each "
                        "per closure. model: the wall laws of docs/models.md; measured: the floor's energy flux "
                        "into the gas is the one measured in the particle run (run NAME_measured); both: model "
                        "and measured; layer_edges (beds only): the bulk alone, posed between heights Layer edge "
                        "distance inside the walls with the particles' temperatures held there and their mass "
                        "between, a test of the bulk closure free of every wall law (run NAME_layer_edges; its "
                        "profiles are compared a kernel support inside the edges).");
      prm.declare_entry("Layer edge distance", "6", Patterns::Double(0),
                        "Boundary data = layer_edges: distance in diameters from each end of the continuum's "
                        "domain (the centres' contact planes) to the edge where the bulk problem is posed; beyond "
                        "the walls' Knudsen layers (docs/validation.md measures them).");
      prm.declare_entry("Refinement levels", "3", Patterns::Integer(0, 10),
                        "Run time against error: the first closure is also solved on Cells / 2^k cells, k = 1 .. "
                        "this, and on 4 Cells (the reference for the discretisation error).");
      declare_steady_numerics(prm);
      prm.leave_subsection();

      prm.enter_subsection("Comparison");
      prm.declare_entry("Width", "0", Patterns::Double(0),
                        "Coarse-graining width w at which the profiles are compared, one of Particles/Coarse "
                        "graining/Widths (0: the smallest). The continuum profiles are smoothed with the same "
                        "kernel and width.");
      prm.declare_entry("Threshold", "3", Patterns::Double(0),
                        "A point fails when |continuum - particles| exceeds this many standard errors.");
      prm.declare_entry("Minimum solid fraction", "1e-3", Patterns::Double(0, 1),
                        "Points where the particles' solid fraction is below this are not compared (the "
                        "dilute top of a bed, where few particles pass).");
      prm.declare_entry("Failing fraction", "0.01", Patterns::Double(0, 1),
                        "Verdict per quantity: 'agrees' when at most this fraction of the compared points fails "
                        "(Gaussian noise alone fails 0.27 % of the points at 3 standard errors).");
      prm.declare_entry("Continuum mass", "particles", Patterns::Selection("particles|bulk"),
                        "The mass per width of the continuum problems. particles: the particles' N / width. "
                        "bulk: the mass that gives the continuum the particles' own mass on the compared points "
                        "outside the wall layers (summary.json particle_wall_layers), a diagnostic that takes out "
                        "the particles held in the layering at the walls (docs/models.md).");
      prm.leave_subsection();
    }

  Study study_detail::parse_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      const StudyCheck check{file};
      Study st;
      st.file = file;
      st.kind = prm.get("Study");
      st.channel = st.kind == "inclined_channel";
      st.dir = output_dir.empty() ? prm.get("Output directory") : output_dir;

      continuum::Steady1dSettings c;
      prm.enter_subsection("Physics");
      const double sigma = check.positive(prm, "Physics/", "Diameter");
      const double r = check.positive(prm, "Physics/", "Restitution");
      const double mass = check.positive(prm, "Physics/", "Mass per width");
      const double height = check.positive(prm, "Physics/", "Height");
      const double g = check.positive(prm, "Physics/", "Acceleration");
      const double inclination = prm.get_double("Inclination");
      st.acceleration = g;
      st.inclination = inclination;
      if (st.channel)
        parse_channel_walls(prm, file, "Physics/", c);
      else
        parse_bed_walls(prm, file, "Physics/", c);
      prm.leave_subsection();
      if (!st.channel && !(inclination > 0))
        check.fail("Physics/Inclination", "must be positive: a bed needs gravity across it");
      if (st.channel && !(inclination > 0 && inclination < 90))
        check.fail("Physics/Inclination", "must lie strictly between 0 and 90 degrees");

      // the particle scene
      scenes::WalledSceneSettings &p = st.particles;
      p.scene = st.channel ? scenes::WalledScene::inclined_channel : scenes::WalledScene::vibrated_bed;
      p.dimension = 2;
      p.diameter = sigma;
      p.restitution = r;
      p.height = height;
      const double phi = inclination * M_PI / 180.0;
      p.gravity = st.channel ? g * std::cos(phi) : g * std::sin(phi);
      p.gravity_along = st.channel ? g * std::sin(phi) : 0.0;
      p.bottom = coupling::particle_wall(c.bottom);
      p.top = coupling::particle_wall(c.top);
      prm.enter_subsection("Particles");
      const std::string width_entry = st.channel ? "Length" : "Width";
      p.width = check.positive(prm, "Particles/", width_entry);
      p.collapse_time = prm.get_double("Collapse time");
      if (const particles::FloorMotion *floor = particles::floor_motion(p.bottom); floor && !st.channel)
        {
          const particles::FloorMotion m = *floor;
          const std::string motion = prm.get("Floor motion");
          if (motion == "finite_amplitude")
            p.bottom = particles::SinusoidalFloor(m.restitution, m.amplitude, m.frequency);
          else if (motion == "amplitude_limit")
            p.bottom = particles::VibratingLimitFloor(m.restitution, m.amplitude, m.frequency);
          else if (motion == "zero_amplitude")
            p.bottom = particles::VibratingWall(m.restitution, m.amplitude, m.frequency);
        }
      p.initial_temperature = check.positive(prm, "Particles/", "Initial temperature");
      st.replicas = prm.get_integer("Replicas");
      parse_particle_run(prm, file, "Particles/", p);
      prm.leave_subsection();
      const double n_exact = mass * p.width;
      p.n = static_cast<int>(std::lround(n_exact));
      if (p.n < 1 || std::abs(n_exact - p.n) > 1e-9 * n_exact)
        check.fail("Physics/Mass per width", "= " + format(mass) + " times Particles/" + width_entry + " = " +
                                               format(p.width) + " must be a whole number of particles (it is " +
                                               format(n_exact) + ")");
      if (p.width < 3 * sigma)
        check.fail("Particles/" + width_entry, "= " + format(p.width) + " must be at least 3 diameters");
      if (p.cg_widths.empty())
        check.fail("Particles/Coarse graining/Widths", "must list at least one width for a study (e.g. 0.5, 1, 2, 4)");

      // where the continuum's [0, H] lies in particle coordinates: the region the centres reach
      if (st.channel && c.bottom.kind == continuum::WallModel::Kind::bumpy)
        {
          check_bump_spacing(check, std::get<particles::BumpyFloor>(p.bottom), p.width, sigma, "Physics/Bumps/Spacing",
                             "Particles/Length");
        }
      st.pairing = coupling::profile_pairing(st.channel, c.bottom, c.top, sigma, height, p.gravity_along,
                                             p.cg_kernel);
      if (!(st.pairing.height() > sigma))
        check.fail("Physics/Height", "= " + format(height) + " leaves no room for the particles");
      const double packing = p.n * M_PI * 0.25 * sigma * sigma / (p.width * st.pairing.height());
      if (packing >= 0.9069)
        check.fail("Physics/Mass per width", "= " + format(mass) + " does not fit into the height (packing fraction " +
                                               format(packing) + " above close packing)");

      // the continuum problems
      c = coupling::continuum_problem(st.pairing, c, r, g, inclination, p.n / p.width);
      std::vector<std::string> closures;
      prm.enter_subsection("Continuum");
      for (const std::string &name : dealii::Utilities::split_string_list(prm.get("Closures")))
        if (!name.empty())
          closures.push_back(name);
      c.closure.radial_distribution = continuum::radial_distribution_names.value(prm.get("Radial distribution"));
      c.closure.a2 = continuum::sonine_a2_names.value(prm.get("Sonine a2"));
      std::vector<BoundaryData> data;
      for (const std::string &d : dealii::Utilities::split_string_list(prm.get("Boundary data")))
        for (const std::string &one : d == "both" ? std::vector<std::string>{"model", "measured"}
                                                  : std::vector<std::string>{d})
          if (std::find(data.begin(), data.end(), boundary_data_names.value(one)) == data.end())
            data.push_back(boundary_data_names.value(one));
      st.layer_edge_distance = prm.get_double("Layer edge distance") * sigma;
      st.refinement_levels = prm.get_integer("Refinement levels");
      parse_steady_numerics(prm, file, "Continuum/", c);
      prm.leave_subsection();
      c.quiet = true;
      if ((c.cells >> st.refinement_levels) < 2)
        check.fail("Continuum/Refinement levels", "= " + std::to_string(st.refinement_levels) +
                                                    " leaves fewer than 2 cells on the coarsest mesh (Cells = " +
                                                    std::to_string(c.cells) + ")");
      const double nu_mean = c.mass_per_width / c.height * M_PI * 0.25 * sigma * sigma;
      if (!(nu_mean < continuum::maximum_solid_fraction(c.closure)))
        check.fail("Physics/Mass per width", "gives a mean solid fraction " + format(nu_mean) +
                                               " at or above the closure's maximum");
      if (std::find(data.begin(), data.end(), BoundaryData::layer_edges) != data.end())
        {
          if (st.channel)
            check.fail("Continuum/Boundary data", "= layer_edges is posed for beds only (the channel's bulk needs "
                                                  "its slip too)");
          if (!(2 * st.layer_edge_distance < st.pairing.height()))
            check.fail("Continuum/Layer edge distance", "= " + format(st.layer_edge_distance / sigma) +
                                                          " leaves no bulk between the edges (the continuum's "
                                                          "domain is " + format(st.pairing.height() / sigma) +
                                                          " diameters high)");
        }
      for (const auto &name : closures)
        for (const BoundaryData d : data)
          {
            ClosureRun run;
            run.closure = name;
            run.name = name + (d == BoundaryData::model ? "" : "_" + std::string(boundary_data_names.name(d)));
            run.data = d;
            run.settings = c;
            run.settings.closure.kind = study_closure(name).kind;
            run.settings.closure.heat_flux_mu = study_closure(name).mu;
            st.closures.push_back(run);
          }

      prm.enter_subsection("Comparison");
      st.comparison_width = prm.get_double("Width");
      st.threshold = check.positive(prm, "Comparison/", "Threshold");
      st.minimum_solid_fraction = prm.get_double("Minimum solid fraction");
      st.failing_fraction = prm.get_double("Failing fraction");
      st.bulk_mass = prm.get("Continuum mass") == "bulk";
      prm.leave_subsection();
      if (st.comparison_width == 0)
        st.comparison_width = *std::min_element(p.cg_widths.begin(), p.cg_widths.end());
      else if (std::find(p.cg_widths.begin(), p.cg_widths.end(), st.comparison_width) == p.cg_widths.end())
        check.fail("Comparison/Width", "= " + format(st.comparison_width) +
                                         " must be one of Particles/Coarse graining/Widths");
      return st;
    }

  void study_detail::print_profile_verdicts(const std::string &dir, std::ostream &out)
  {
    const Summary summary(dir + "/summary.json");
    if (!summary.has("continuum"))
      return;
    for (const Summary &run : summary.children("continuum"))
      {
        out << "verdict " << run.name << ": ";
        if (run.word("converged") != "true")
          {
            out << run.word("message") << "\n";
            continue;
          }
        std::string line, points;
        for (const Summary &d : run.children("quantities"))
          {
            const double rms = d.number("bands.hydrodynamic.rms_relative_difference");
            char figure[64];
            std::snprintf(figure, sizeof figure, "%.1f %%", 100 * rms);
            line += (line.empty() ? "" : ", ") + d.name + " " + d.word("bands.hydrodynamic.verdict") + " (" + figure + ")";
            points = d.word("bands.hydrodynamic.compared_points");
          }
        out << (line.empty() ? std::string("nothing compared") : line + " in the hydrodynamic band (" + points +
                                                                        " points, Kn < 0.1)")
            << "\n";
      }
  }
  std::string study_detail::run_profile_study(ParameterHandler &prm, const std::string &file,
                                              const std::string &output_dir, bool report, bool check)
  {
    Study st;
    try
      {
        st = parse_study(prm, file, output_dir);
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file + ": " + e.what());
      }
    if (check)
      {
        scenes::WalledSceneSettings s = st.particles;
        s.quiet = true;
        check_scene_texts(1, [&](int) { return walled_scene_file(s, st.acceleration, st.inclination, st.dir); });
        return st.dir;
      }

    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    if (rank == 0)
      write_parameters(prm, file, st.dir);

    // the particle replicas, round robin over the ranks
    RankProgress progress(st.replicas, rank, ranks);
    on_all_ranks(
      [&] {
        for (int k = int(rank); k < st.replicas; k += int(ranks))
          {
            scenes::WalledSceneSettings s = st.particles;
            s.seed = st.particles.seed + std::uint64_t(k);
            s.quiet = true;
            const std::string dir = st.dir + "/particles/replica_" + three_digits(k);
            make_directories(dir);
            // the replica's own scene file: `granscale run DIR/parameters.prm` repeats it alone
            write_file_atomically(dir + "/parameters.prm",
                                  walled_scene_file(s, st.acceleration, st.inclination, dir));
            JsonObject j;
            const double wall = seconds([&] { j = scenes::run_walled_scene(s, dir); });
            std::cerr << "study " << st.kind << ": particle replica " << k + 1 << "/" << st.replicas << " (rank "
                      << rank << ") done in " << std::fixed << std::setprecision(1) << wall << " s, "
                      << std::defaultfloat << j.number(scenes::keys::collisions) << " collisions"
                      << progress.done(wall) << "\n"
                      << std::flush;
            stop_if_interrupted("particle replica " + std::to_string(k + 1), dir);
          }
      },
      "a particle replica");
    finish_study(
      st.dir, "the analysis", report,
      [&] {
        const double t = seconds([&] { analyse_profile_study(st); });
        std::cerr << "study " << st.kind << ": continuum solves and comparison in " << std::fixed
                  << std::setprecision(1) << t << " s\n"
                  << std::defaultfloat;
      },
      print_profile_verdicts);
    return st.dir;
  }

} // namespace granscale::app
