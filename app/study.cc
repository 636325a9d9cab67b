// The paired studies; see study.h.
#include "app/study.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/study_common.h"
#include "app/study_profiles.h"
#include "app/study_bed_2d.h"
#include "app/study_regime_map.h"
#include "app/study_hcs.h"
#include "app/study_sweep.h"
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
#include <filesystem>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <tuple>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  using namespace study_detail;

  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();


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
                        Patterns::List(Patterns::Selection(continuum::closure_names.pattern() + "|sonine_no_mu"), 1),
                        "Closures to solve with, comma separated: jenkins_richman (Enskog, Fourier heat flux), "
                        "sonine (first-Sonine with a2 and the mu grad n heat flux), sonine_no_mu (the same "
                        "without the mu term).");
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
      if (!st.channel &&
          (p.bottom.kind == particles::Wall::Kind::vibrating || p.bottom.kind == particles::Wall::Kind::vibrating_limit))
        {
          const std::string motion = prm.get("Floor motion");
          if (motion == "finite_amplitude")
            p.bottom.kind = particles::Wall::Kind::sinusoidal;
          else if (motion == "amplitude_limit")
            p.bottom.kind = particles::Wall::Kind::vibrating_limit;
          else if (motion == "zero_amplitude")
            p.bottom.kind = particles::Wall::Kind::vibrating;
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
          if (!particles::bump_spacing_divides(p.bottom, p.width))
            check.fail("Physics/Bumps/Spacing", "= " + format(c.bottom.bump_spacing) + " must divide Particles/Length = " +
                                                  format(p.width));
          const double widest = particles::widest_bump_spacing(p.bottom, sigma);
          if (c.bottom.bump_spacing > widest)
            check.fail("Physics/Bumps/Spacing", "= " + format(c.bottom.bump_spacing) +
                                                  " lets particles fall between the bumps; at most " + format(widest));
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
            run.settings.closure.kind = continuum::closure_names.value(name == "sonine_no_mu" ? "sonine" : name);
            run.settings.closure.heat_flux_mu = name != "sonine_no_mu";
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

  namespace
  {
    // ---------------------------------------------------------------- replicas

    using Replica = Summary;

    /// A combined field of every width, on the coarse-graining points.
    struct Fields
    {
      std::vector<double> y;
      coupling::Series density, temperature, pressure, pressure_yy, velocity, shear_stress;
      coupling::Series collisional_share; ///< C_yy / (K_yy + C_yy): the collisional part of the normal stress
    };

    struct Combined
    {
      std::vector<Fields> widths; ///< in the order of the Widths entry
      std::vector<double> profile_y;
      coupling::Series sonine_a2, flatness;
      std::vector<double> wall_seconds;
      double simulated_time = 0;
      std::uint64_t collisions = 0;
      std::vector<Replica> replicas;
      std::vector<coupling::LocalProfiles> local; ///< each replica's fields at the comparison width
    };

    /// Components of a row-major dim x dim tensor field.
    std::vector<double> component(const std::vector<double> &t, int stride, int k)
    {
      std::vector<double> out(t.size() / stride);
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = t[i * stride + k];
      return out;
    }

    std::vector<double> add(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> s(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        s[i] = a[i] + b[i];
      return s;
    }

    /// Errors of a sum of two fields, combined in quadrature point by point.
    std::vector<double> in_quadrature(const std::vector<double> &a, const std::vector<double> &b)
    {
      std::vector<double> s(a.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        s[i] = std::hypot(a[i], b[i]);
      return s;
    }

    Combined combine(const Study &st)
    {
      Combined c;
      const auto &widths = st.particles.cg_widths;
      // per width, per quantity: the replicas' values and errors
      struct Sets
      {
        std::vector<std::vector<double>> v, e;
      };
      std::vector<std::array<Sets, 7>> sets(widths.size());
      Sets a2, flat;
      for (int k = 0; k < st.replicas; ++k)
        {
          const std::string dir = st.dir + "/particles/replica_" + three_digits(k);
          const Replica rep(dir + "/summary.json");
          c.wall_seconds.push_back(rep.number(scenes::keys::wall_seconds));
          c.simulated_time += rep.number(scenes::keys::simulated_time);
          c.collisions += static_cast<std::uint64_t>(rep.number(scenes::keys::collisions));
          c.replicas.push_back(rep);
          const Hdf5Reader h5(dir + "/output.h5");
          for (std::size_t w = 0; w < widths.size(); ++w)
            {
              const std::string g = "/coarse_grained/w" + std::to_string(w) + "/";
              if (k == 0)
                c.widths.push_back(Fields{h5.read(g + "y"), {}, {}, {}, {}, {}, {}, {}});
              auto &s = sets[w];
              s[0].v.push_back(h5.read(g + "density"));
              s[0].e.push_back(h5.read(g + "density_error"));
              s[1].v.push_back(h5.read(g + "temperature"));
              s[1].e.push_back(h5.read(g + "temperature_error"));
              s[2].v.push_back(add(h5.read(g + "pressure_kinetic"), h5.read(g + "pressure_collisional")));
              s[2].e.push_back(in_quadrature(h5.read(g + "pressure_kinetic_error"), h5.read(g + "pressure_collisional_error")));
              const auto K = h5.read(g + "kinetic_stress"), C = h5.read(g + "collisional_stress");
              const auto Ke = h5.read(g + "kinetic_stress_error"), Ce = h5.read(g + "collisional_stress_error");
              s[3].v.push_back(add(component(K, 4, 3), component(C, 4, 3)));
              {
                const auto kyy = component(K, 4, 3), cyy = component(C, 4, 3);
                std::vector<double> share(kyy.size(), nan);
                for (std::size_t i = 0; i < share.size(); ++i)
                  if (kyy[i] + cyy[i] > 0)
                    share[i] = cyy[i] / (kyy[i] + cyy[i]);
                s[6].v.push_back(share);
                s[6].e.push_back(std::vector<double>(share.size(), nan)); // the replicas' scatter
              }
              s[3].e.push_back(in_quadrature(component(Ke, 4, 3), component(Ce, 4, 3)));
              s[4].v.push_back(component(h5.read(g + "velocity"), 2, 0));
              s[4].e.push_back(component(h5.read(g + "velocity_error"), 2, 0));
              s[5].v.push_back(add(component(K, 4, 1), component(C, 4, 1)));
              s[5].e.push_back(in_quadrature(component(Ke, 4, 1), component(Ce, 4, 1)));
            }
          {
            const std::size_t w = std::find(widths.begin(), widths.end(), st.comparison_width) - widths.begin();
            const std::string g = "/coarse_grained/w" + std::to_string(w) + "/";
            coupling::LocalProfiles l;
            l.y = h5.read(g + "y");
            l.density = sets[w][0].v.back();
            l.temperature = sets[w][1].v.back();
            l.pressure = sets[w][2].v.back();
            l.dissipation = h5.read(g + "dissipation");
            if (st.channel)
              {
                l.velocity = sets[w][4].v.back();
                l.shear_stress = sets[w][5].v.back();
              }
            c.local.push_back(std::move(l));
          }
          if (k == 0)
            c.profile_y = h5.read("/profiles/position");
          a2.v.push_back(h5.read("/profiles/sonine_a2"));
          flat.v.push_back(h5.read("/profiles/flatness_x"));
          // a2 and the flatness per slab have no in-run errors: their error is the replica scatter
          a2.e.push_back(std::vector<double>(a2.v.back().size(), 0.0));
          flat.e.push_back(std::vector<double>(flat.v.back().size(), 0.0));
        }
      for (std::size_t w = 0; w < widths.size(); ++w)
        {
          auto &f = c.widths[w];
          auto &s = sets[w];
          f.density = coupling::combine_replicas(s[0].v, s[0].e);
          f.temperature = coupling::combine_replicas(s[1].v, s[1].e);
          f.pressure = coupling::combine_replicas(s[2].v, s[2].e);
          f.pressure_yy = coupling::combine_replicas(s[3].v, s[3].e);
          f.velocity = coupling::combine_replicas(s[4].v, s[4].e);
          f.shear_stress = coupling::combine_replicas(s[5].v, s[5].e);
          f.collisional_share = coupling::combine_replicas(s[6].v, s[6].e);
        }
      c.sonine_a2 = coupling::combine_replicas(a2.v, a2.e);
      c.flatness = coupling::combine_replicas(flat.v, flat.e);
      return c;
    }

    /// Mean and standard error of a scalar over the replicas: scatter for R >= 3, else the pooled
    /// in-run error (as combine_replicas).
    std::pair<double, double> replica_scalar(const Combined &c, const std::string &key)
    {
      std::vector<std::vector<double>> v, e;
      for (const auto &r : c.replicas)
        {
          v.push_back({r.number(key)});
          e.push_back({r.optional_number(key + "_error")});
        }
      const auto s = coupling::combine_replicas(v, e);
      return {s.mean[0], s.error[0]};
    }

    // ---------------------------------------------------------------- comparison

    JsonObject estimate(double mean, double error)
    {
      JsonObject j;
      j.set("value", mean);
      j.set("error", error);
      return j;
    }

    JsonObject estimate(const std::pair<double, double> &e) { return estimate(e.first, e.second); }

    /// A profile's temperature minimum over the compared points: where, how low, the local Knudsen
    /// number there and the rise above it (docs/outputs.md, "temperature_minimum").
    JsonObject minimum_json(const coupling::ProfileMinimum &m, const std::vector<double> &knudsen)
    {
      JsonObject j;
      j.set("interior", m.interior);
      j.set("y", m.y);
      j.set("temperature", m.value);
      j.set("temperature_error", m.error);
      j.set("knudsen", m.index < knudsen.size() ? knudsen[m.index] : std::numeric_limits<double>::quiet_NaN());
      j.set("rise", m.rise);
      j.set("rise_z", m.rise_z);
      return j;
    }

    /// The figures of a comparison over a set of points, and its verdict.
    JsonObject figures_json(const coupling::Discrepancy &d, double failing_fraction)
    {
      JsonObject j;
      j.set("compared_points", d.compared);
      j.set("max_abs_z", d.max_abs_z);
      j.set("failing_fraction", d.failing_fraction);
      j.set("rms_relative_difference", d.rms_relative);
      j.set("rms_relative_error", d.rms_relative_error);
      j.set("verdict", coupling::verdict(d, failing_fraction));
      return j;
    }

    JsonObject discrepancy_json(const coupling::Discrepancy &d, double failing_fraction,
                                const std::vector<double> &y, const std::vector<double> &knudsen)
    {
      JsonObject j = figures_json(d, failing_fraction);
      std::vector<double> lo, hi, kn_lo, kn_hi;
      for (const auto &f : d.failing)
        {
          lo.push_back(f.first);
          hi.push_back(f.second);
          double a = std::numeric_limits<double>::infinity(), b = 0;
          for (std::size_t i = 0; i < y.size(); ++i)
            if (y[i] >= f.first && y[i] <= f.second && std::isfinite(knudsen[i]))
              {
                a = std::min(a, knudsen[i]);
                b = std::max(b, knudsen[i]);
              }
          kn_lo.push_back(std::isfinite(a) ? a : nan);
          kn_hi.push_back(b > 0 ? b : nan);
        }
      j.set("failing_from", lo);
      j.set("failing_to", hi);
      j.set("failing_knudsen_min", kn_lo);
      j.set("failing_knudsen_max", kn_hi);
      return j;
    }

    /// A profile comparison over all compared points (the top-level figures and `verdict_all_points`)
    /// and per Knudsen band of the particle data (`bands`); the headline `verdict` is the hydrodynamic
    /// band's (docs/outputs.md).
    JsonObject quantity_json(const std::vector<double> &y, const coupling::Series &particles,
                             const std::vector<double> &model, double threshold, const std::vector<bool> &use,
                             const std::vector<double> &knudsen, const std::vector<bool> &outside_wall_layers,
                             double failing_fraction, std::vector<double> &z)
    {
      const auto all = coupling::compare(y, particles, model, threshold, use);
      z = all.z;
      JsonObject j = discrepancy_json(all, failing_fraction, y, knudsen);
      j.set("verdict_all_points", verdict(all, failing_fraction));
      JsonObject bands;
      for (const coupling::KnudsenBand band : coupling::knudsen_bands)
        {
          const auto d = coupling::compare_in_band(y, particles, model, threshold, use, knudsen, band);
          bands.set(coupling::name(band), figures_json(d, failing_fraction));
          if (band == coupling::KnudsenBand::hydrodynamic)
            {
              j.set("verdict", verdict(d, failing_fraction));
              std::vector<bool> outside(use.size());
              for (std::size_t i = 0; i < use.size(); ++i)
                outside[i] = use[i] && outside_wall_layers[i];
              bands.set("hydrodynamic_outside_wall_layers",
                        figures_json(coupling::compare_in_band(y, particles, model, threshold, outside, knudsen, band),
                                     failing_fraction));
            }
        }
      j.set("bands", bands);
      return j;
    }

    void write_series(Hdf5File &h5, const std::string &name, const coupling::Series &s)
    {
      h5.write(name, s.mean);
      h5.write(name + "_error", s.error);
    }

    /// The particle side of the comparison at the comparison width: which points are compared,
    /// their wall layers and local Knudsen numbers, the reference height of the resolution table
    /// and the measured floor data.
    struct Compared
    {
      std::size_t width_index = 0;
      const Fields *fields = nullptr;
      std::vector<bool> use;
      coupling::WallLayers layers;
      std::vector<double> knudsen; ///< of the particle data, differentiated over the kernel width
      double y_reference = 0;      ///< the centre of mass of the bed (or channel)
      std::pair<double, double> floor_flux; ///< the floor's power per unit width, and its error
      coupling::MeasuredFloor measured;
      std::size_t first = 0, last = 0; ///< the first and the last compared point (points: none)

      const Fields &f() const { return *fields; }
      std::size_t points() const { return use.size(); }
    };

    Compared compared_points(const Study &st, const Combined &c)
    {
      Compared cmp;
      const auto &widths = st.particles.cg_widths;
      cmp.width_index = std::find(widths.begin(), widths.end(), st.comparison_width) - widths.begin();
      cmp.fields = &c.widths[cmp.width_index];
      const Fields &f = cmp.f();
      const std::size_t points = f.y.size();
      const double area = M_PI * 0.25 * st.particles.diameter * st.particles.diameter;
      cmp.use.resize(points);
      for (std::size_t i = 0; i < points; ++i)
        cmp.use[i] = f.y[i] >= st.pairing.y_floor && f.y[i] <= st.pairing.y_top && std::isfinite(f.density.mean[i]) &&
                     f.density.mean[i] * area >= st.minimum_solid_fraction;
      cmp.first = cmp.last = points;
      for (std::size_t i = 0; i < points; ++i)
        if (cmp.use[i])
          {
            cmp.first = std::min(cmp.first, i);
            cmp.last = i;
          }
      cmp.layers = coupling::wall_layers(f.y, f.pressure_yy, f.pressure, cmp.use, coupling::wall_layer_anisotropy);
      cmp.knudsen = coupling::knudsen_number(2, st.particles.diameter, f.y, f.density.mean, f.temperature.mean,
                                             st.channel ? f.velocity.mean : std::vector<double>{}, st.comparison_width);
      double m0 = 0, m1 = 0;
      for (std::size_t i = 0; i < points; ++i)
        if (std::isfinite(f.density.mean[i]))
          {
            m0 += f.density.mean[i];
            m1 += f.density.mean[i] * f.y[i];
          }
      cmp.y_reference = m1 / m0;
      const auto power = replica_scalar(c, scenes::keys::floor_power);
      cmp.floor_flux = {power.first / st.particles.width, power.second / st.particles.width};
      const double tau = st.channel ? -replica_scalar(c, scenes::keys::wall_shear_force).first / st.particles.width : 0.0;
      cmp.measured = coupling::measured_floor(st.pairing, cmp.floor_flux.first, tau, f.velocity.mean, cmp.use);
      return cmp;
    }

    /// /particles (the compared fields) and /resolution (pressure, density and temperature against
    /// the width at the reference height) of study.h5.
    void write_particle_fields(Hdf5File &h5, const Study &st, const Combined &c, const Compared &cmp)
    {
      const Fields &f = cmp.f();
      h5.write("/particles/y", f.y);
      write_series(h5, "/particles/density", f.density);
      write_series(h5, "/particles/temperature", f.temperature);
      write_series(h5, "/particles/pressure", f.pressure);
      write_series(h5, "/particles/pressure_yy", f.pressure_yy);
      if (st.channel)
        {
          write_series(h5, "/particles/velocity", f.velocity);
          write_series(h5, "/particles/shear_stress", f.shear_stress);
        }
      h5.write("/particles/compared", std::vector<double>(cmp.use.begin(), cmp.use.end()));
      h5.write("/particles/knudsen", cmp.knudsen);
      write_series(h5, "/particles/collisional_share", f.collisional_share);
      h5.write("/particles/profile_y", c.profile_y);
      write_series(h5, "/particles/sonine_a2", c.sonine_a2);
      write_series(h5, "/particles/flatness_x", c.flatness);
      h5.write("/particles/replica_wall_seconds", c.wall_seconds);
      h5.attribute("/particles", "comparison_width", st.comparison_width);
      h5.attribute("/particles", "kernel", std::string(coupling::kernel_names.name(st.particles.cg_kernel)));
      h5.attribute("/particles", "replicas", std::int64_t(st.replicas));
      h5.attribute("/particles", "y_floor", st.pairing.y_floor);
      h5.attribute("/particles", "y_top", st.pairing.y_top);

      std::vector<double> p_w, p_w_err, n_w, n_w_err, T_w, T_w_err;
      for (const auto &fw : c.widths)
        {
          std::size_t best = 0;
          for (std::size_t i = 0; i < fw.y.size(); ++i)
            if (std::abs(fw.y[i] - cmp.y_reference) < std::abs(fw.y[best] - cmp.y_reference))
              best = i;
          p_w.push_back(fw.pressure.mean[best]);
          p_w_err.push_back(fw.pressure.error[best]);
          n_w.push_back(fw.density.mean[best]);
          n_w_err.push_back(fw.density.error[best]);
          T_w.push_back(fw.temperature.mean[best]);
          T_w_err.push_back(fw.temperature.error[best]);
        }
      h5.write("/resolution/widths", st.particles.cg_widths);
      h5.write("/resolution/pressure", p_w);
      h5.write("/resolution/pressure_error", p_w_err);
      h5.write("/resolution/density", n_w);
      h5.write("/resolution/density_error", n_w_err);
      h5.write("/resolution/temperature", T_w);
      h5.write("/resolution/temperature_error", T_w_err);
      h5.attribute("/resolution", "y_reference", cmp.y_reference);
    }

    /// summary.json particle_walls: the measured wall data, the state next to the floor and the wall
    /// laws at the particles' own state.
    JsonObject particle_walls_json(const Study &st, const Combined &c, const Compared &cmp)
    {
      const Fields &f = cmp.f();
      const double width = st.particles.width;
      JsonObject walls;
      walls.set("floor_energy_flux", estimate(cmp.floor_flux));
      walls.set("floor_fluctuation_energy_flux", cmp.measured.fluctuation_energy_flux);
      if (st.channel)
        walls.set("floor_friction_coefficient", cmp.measured.friction);
      const auto lid_power = replica_scalar(c, scenes::keys::lid_power);
      walls.set("lid_energy_flux", estimate(-lid_power.first / width, lid_power.second / width)); // out of the gas
      walls.set("floor_pressure", estimate(replica_scalar(c, scenes::keys::floor_pressure)));
      if (st.channel)
        {
          const auto shear = replica_scalar(c, scenes::keys::wall_shear_force);
          walls.set("wall_shear_traction", estimate(-shear.first / width, shear.second / width));
          walls.set("mean_flow_velocity", estimate(replica_scalar(c, scenes::keys::flow_velocity)));
        }
      const std::size_t i = cmp.first;
      if (i == cmp.points())
        return walls;
      // the state next to the floor: the first compared point
      walls.set("floor_point", f.y[i]);
      walls.set("floor_temperature", estimate(f.temperature.mean[i], f.temperature.error[i]));
      if (std::isfinite(st.pairing.floor_wall_temperature))
        walls.set("floor_temperature_jump",
                  estimate(f.temperature.mean[i] - st.pairing.floor_wall_temperature, f.temperature.error[i]));
      walls.set("floor_density", estimate(f.density.mean[i], f.density.error[i]));
      if (st.channel)
        walls.set("slip_velocity", estimate(f.velocity.mean[i], f.velocity.error[i]));
      if (!st.closures.empty())
        {
          const continuum::Steady1dSettings &s = st.closures.front().settings;
          const std::size_t j = cmp.last;
          JsonObject laws;
          for (const auto level : {continuum::WallModel::Level::maxwellian, continuum::WallModel::Level::two_stream})
            {
              const auto at = coupling::wall_laws_at_particle_state(
                st.pairing, s.bottom, s.top, level, replica_scalar(c, scenes::keys::floor_pressure).first,
                replica_scalar(c, scenes::keys::lid_pressure).first, f.temperature.mean[i], f.velocity.mean[i],
                f.temperature.mean[j], f.velocity.mean[j]);
              JsonObject law;
              law.set("floor_fluctuation_energy_flux", at.floor_fluctuation_energy_flux);
              if (st.channel)
                law.set("wall_shear_traction", at.wall_shear_traction);
              if (st.pairing.lid_contacts)
                law.set("lid_energy_flux", at.lid_energy_flux);
              laws.set(continuum::wall_law_level_names.name(level), law);
            }
          walls.set("law_at_particle_state", laws);
        }
      return walls;
    }

    /// The local constitutive tests (coupling/local_terms.h): per closure family and test, the
    /// ratio particle / closure at the particles' own state, with its bands; written to study.h5
    /// (/particles/heat_flux, /particles/dissipation, /local/CLOSURE/TEST) and returned for summary.json.
    JsonObject local_tests(const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
    {
      // each replica's own floor flux; the slip work at the floor (channels) from the combined data
      std::vector<double> floor_fluxes;
      for (const auto &r : c.replicas)
        floor_fluxes.push_back(r.number(scenes::keys::floor_power) / st.particles.width +
                               (cmp.measured.fluctuation_energy_flux - cmp.floor_flux.first));
      const std::vector<double> &y = c.local.front().y;
      const auto no_errors = [](const std::vector<std::vector<double>> &v) {
        std::vector<std::vector<double>> e;
        for (const auto &x : v)
          e.push_back(std::vector<double>(x.size(), nan));
        return e;
      };
      const auto combined = [&](const std::vector<std::vector<double>> &v) {
        return coupling::combine_replicas(v, no_errors(v));
      };
      const double t = coupling::student_threshold(st.threshold, st.replicas - 1);
      const auto figures = [&](const coupling::LocalTermSets &s, const std::string &test, const std::vector<bool> &mask) {
        const auto sides = s.sides(test);
        const coupling::LocalTestFigures f = coupling::local_test_figures(*sides[0], *sides[1], mask, t);
        JsonObject b;
        b.set("compared_points", f.compared_points);
        b.set("factor", f.factor.value);
        b.set("factor_error", f.factor.error);
        b.set("verdict", f.verdict);
        return b;
      };
      JsonObject out;
      bool particles_written = false;
      std::vector<std::string> done; // each closure family once (its _measured and _layer_edges runs share it)
      for (const auto &run : st.closures)
        {
          const std::string &family = run.closure;
          if (std::find(done.begin(), done.end(), family) != done.end())
            continue;
          done.push_back(family);
          const coupling::LocalTermSets s =
            coupling::local_term_sets(c.local, run.settings.closure, floor_fluxes, st.comparison_width);
          if (!particles_written)
            {
              write_series(h5, "/particles/heat_flux", combined(s.heat_flux));
              write_series(h5, "/particles/dissipation", combined(s.dissipation));
              particles_written = true;
            }
          const std::string g = "/local/" + family + "/";
          write_series(h5, g + "fourier_flux", combined(s.fourier));
          write_series(h5, g + "fourier_mu_part", combined(s.fourier_mu));
          write_series(h5, g + "cooling_term", combined(s.cooling));
          JsonObject tests;
          for (const std::string test : coupling::local_test_names)
            {
              if (test == "newton" && !st.channel)
                continue;
              const auto sides = s.sides(test);
              write_series(h5, g + test, coupling::replica_ratio(*sides[0], *sides[1]));
              // the least-squares factor particle / closure over each band's compared points; it agrees
              // with 1 within Student's threshold for the replicas' scatter
              JsonObject bands;
              for (const coupling::KnudsenBand band : coupling::knudsen_bands)
                {
                  std::vector<bool> mask(y.size());
                  for (std::size_t i = 0; i < y.size(); ++i)
                    mask[i] = cmp.use[i] && coupling::in_band(band, cmp.knudsen[i]);
                  bands.set(coupling::name(band), figures(s, test, mask));
                }
              JsonObject j = figures(s, test, cmp.use);
              j.set("threshold", t);
              j.set("bands", bands);
              tests.set(test, j);
            }
          out.set(family, tests);
        }
      return out;
    }

    /// The study's header and the particle side of summary.json.
    void particle_summary(JsonObject &summary, const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
    {
      const Fields &f = cmp.f();
      summary.set("study", st.kind);
      summary.set("replicas", st.replicas);
      summary.set("N", st.particles.n);
      summary.set("restitution", st.particles.restitution);
      summary.set("comparison_width", st.comparison_width);
      summary.set("kernel", coupling::kernel_names.name(st.particles.cg_kernel));
      summary.set("threshold", st.threshold);
      double cpu = 0;
      for (double s : c.wall_seconds)
        cpu += s;
      summary.set("particle_wall_seconds", cpu);
      summary.set("particle_collisions", c.collisions);
      summary.set("particle_simulated_time", c.simulated_time); // summed over the replicas
      summary.set("y_reference", cmp.y_reference);
      summary.set("particle_walls", particle_walls_json(st, c, cmp));
      double kn_max = 0;
      for (std::size_t i = 0; i < cmp.points(); ++i)
        if (cmp.use[i] && std::isfinite(cmp.knudsen[i]))
          kn_max = std::max(kn_max, cmp.knudsen[i]);
      summary.set("particle_knudsen_max_compared", kn_max);
      // where the collisional part of the normal stress crosses one half (the seed's collisional
      // against ballistic transport; its flat channel's critical height near 6 sigma)
      summary.set("particle_collisional_share_crossings",
                  coupling::crossings(f.y, f.collisional_share.mean, 0.5, cmp.use));
      JsonObject wl;
      wl.set("anisotropy_level", coupling::wall_layer_anisotropy);
      wl.set("bottom_edge", cmp.layers.bottom_edge);
      wl.set("top_edge", cmp.layers.top_edge);
      summary.set("particle_wall_layers", wl);
      summary.set("particle_temperature_minimum",
                  minimum_json(coupling::profile_minimum(f.y, f.temperature.mean, f.temperature.error, cmp.use),
                               cmp.knudsen));
      summary.set("particle_sonine_a2", estimate(replica_scalar(c, scenes::keys::slab_sonine_a2)));
      summary.set("local_tests", local_tests(st, c, cmp, h5));
    }

    /// summary.json's `layer_edges` of a bulk run (docs/outputs.md).
    JsonObject layer_edges_json(const coupling::LayerEdgeProblem &b, double distance,
                                const continuum::Steady1dSolution &sol)
    {
      JsonObject e;
      e.set("bottom", b.pairing.y_floor);
      e.set("top", b.pairing.y_top);
      e.set("distance", distance);
      e.set("bottom_by_knudsen", b.bottom_by_knudsen);
      e.set("top_by_knudsen", b.top_by_knudsen);
      e.set("bottom_temperature", b.settings.bottom.prescribed_temperature);
      e.set("top_temperature", b.settings.top.prescribed_temperature);
      if (sol.converged)
        {
          // the heat flux the bulk carries at each edge (into it at the bottom, out at the top)
          e.set("bottom_heat_flux", sol.energy_in_bottom);
          e.set("top_heat_flux", sol.energy_out_top);
        }
      return e;
    }

    /// One closure run: solve (with the measured floor data, the bulk mass, or as the bulk between the
    /// layer edges, if asked), write its profiles to continuum/NAME/ and /continuum/NAME of study.h5,
    /// compare with the particles; returns its summary.json entry.
    JsonObject solve_and_compare(const Study &st, const ClosureRun &run, const Compared &cmp, Hdf5File &h5)
    {
      const Fields &f = cmp.f();
      continuum::Steady1dSettings s = run.settings;
      if (run.data == BoundaryData::measured)
        {
          s.bottom.prescribed_energy_flux = cmp.measured.fluctuation_energy_flux;
          s.bottom.prescribed_friction = cmp.measured.friction;
        }
      // the pairing and the compared points of this run: the whole domain, or the bulk between the layer edges
      coupling::ProfilePairing pairing = st.pairing;
      std::vector<bool> use = cmp.use;
      continuum::Steady1dSolution sol;
      JsonObject m;
      m.set("closure", run.name);
      m.set("boundary_data", boundary_data_names.name(run.data));
      if (run.data == BoundaryData::layer_edges)
        {
          coupling::LayerEdgeProblem b;
          try
            {
              b = coupling::layer_edge_problem(st.pairing, s, st.layer_edge_distance, f.y, f.density.mean,
                                               f.temperature.mean, cmp.knudsen, cmp.use, st.comparison_width);
            }
          catch (const std::invalid_argument &e)
            {
              // the particles leave no bulk to pose (a thin hydrodynamic band): said, not fatal
              m.set("converged", false);
              m.set("message", std::string("not posed: ") + e.what());
              std::cerr << "study: continuum " << run.name << " not posed: " << e.what() << "\n";
              return m;
            }
          pairing = b.pairing;
          use = b.inside;
          s = b.settings;
          sol = coupling::solve_with_bulk_mass(s, continuum::solve_steady_1d, pairing, f.y, f.density.mean, use,
                                               st.comparison_width);
          m.set("layer_edges", layer_edges_json(b, st.layer_edge_distance, sol));
        }
      else
        sol = st.bulk_mass ? coupling::solve_with_bulk_mass(s, continuum::solve_steady_1d, pairing, f.y,
                                                            f.density.mean, cmp.layers.inside, st.comparison_width)
                           : continuum::solve_steady_1d(s);
      const std::string out = st.dir + "/continuum/" + run.name;
      make_directories(out);
      continuum::write_steady_1d(s, sol, out);
      m.set("converged", sol.converged);
      m.set("message", sol.message);
      m.set("wall_seconds", sol.wall_seconds);
      m.set("sonine_a2", continuum::sonine_a2(s.closure));
      m.set("mass_per_width", s.mass_per_width);
      m.set("log_overshoot", sol.log_overshoot);
      if (sol.under_resolved())
        std::cerr << "study: continuum " << run.name << ": " << sol.resolution_warning() << "\n";
      if (!sol.converged)
        {
          std::cerr << "study: continuum " << run.name << " did not converge: " << sol.message << "\n";
          return m;
        }
      const std::string g = "/continuum/" + run.name + "/";
      const std::vector<double> y = coupling::particle_coordinates(pairing, sol);
      h5.write(g + "y", y);
      h5.write(g + "density", sol.n);
      h5.write(g + "temperature", sol.T);
      h5.write(g + "pressure", sol.p);
      if (st.channel)
        h5.write(g + "velocity", sol.u);
      h5.write(g + "knudsen", coupling::knudsen_number(2, st.particles.diameter, y, sol.n, sol.T,
                                                       st.channel ? sol.u : std::vector<double>{}));
      {
        std::vector<double> share(sol.y.size(), nan);
        for (std::size_t i = 0; i < share.size(); ++i)
          if (sol.p[i] > 0)
            share[i] = 1.0 - sol.n[i] * sol.T[i] / sol.p[i];
        h5.write(g + "collisional_share", share);
        m.set("collisional_share_crossings", coupling::crossings(y, share, 0.5));
      }
      const coupling::ModelOnParticles mp = coupling::smooth_model(pairing, sol, f.y, st.comparison_width);
      h5.write(g + "smoothed/density", mp.density);
      h5.write(g + "smoothed/temperature", mp.temperature);
      h5.write(g + "smoothed/pressure", mp.pressure);
      h5.write(g + "smoothed/pressure_yy", mp.pressure_yy);
      h5.write(g + "smoothed/knudsen", mp.knudsen);
      m.set("temperature_minimum", minimum_json(coupling::profile_minimum(f.y, mp.temperature, {}, use), mp.knudsen));
      std::vector<std::pair<std::string, std::pair<const coupling::Series *, const std::vector<double> *>>> q = {
        {"density", {&f.density, &mp.density}},
        {"temperature", {&f.temperature, &mp.temperature}},
        {"pressure", {&f.pressure, &mp.pressure}},
        {"pressure_yy", {&f.pressure_yy, &mp.pressure_yy}}};
      if (st.channel)
        {
          h5.write(g + "smoothed/velocity", mp.velocity);
          h5.write(g + "smoothed/shear_stress", mp.shear_stress);
          q.push_back({"velocity", {&f.velocity, &mp.velocity}});
          q.push_back({"shear_stress", {&f.shear_stress, &mp.shear_stress}});
        }
      JsonObject quantities;
      for (const auto &[name, pair] : q)
        {
          std::vector<double> z;
          quantities.set(name, quantity_json(f.y, *pair.first, *pair.second, st.threshold, use, cmp.knudsen,
                                             cmp.layers.inside, st.failing_fraction, z));
          h5.write(g + "z/" + name, z);
        }
      m.set("quantities", quantities);
      if (run.data == BoundaryData::layer_edges)
        return m; // no wall of its own, and its domain need not hold y_ref

      // walls: the continuum's side
      JsonObject walls;
      // total kinetic energy into the gas, as the particles measure it (see coupling::measured_floor)
      walls.set("floor_energy_flux",
                sol.energy_in_bottom - (st.channel ? sol.u.front() * sol.shear_traction_bottom : 0.0));
      walls.set("floor_fluctuation_energy_flux", sol.energy_in_bottom);
      walls.set("lid_energy_flux", sol.energy_out_top);
      walls.set("floor_pressure", sol.p.front());
      if (cmp.first < cmp.points())
        {
          walls.set("floor_temperature", mp.temperature[cmp.first]);
          if (std::isfinite(st.pairing.floor_wall_temperature))
            walls.set("floor_temperature_jump", mp.temperature[cmp.first] - st.pairing.floor_wall_temperature);
          walls.set("floor_density", mp.density[cmp.first]);
          if (st.channel)
            walls.set("slip_velocity", mp.velocity[cmp.first]);
        }
      if (st.channel)
        walls.set("wall_shear_traction", sol.shear_traction_bottom);
      m.set("walls", walls);
      // pressure against width at y_ref, the model smoothed at every width
      std::vector<double> pm;
      for (double w : st.particles.cg_widths)
        pm.push_back(coupling::smooth_model(st.pairing, sol, {cmp.y_reference}, w).pressure[0]);
      h5.write(g + "resolution/pressure", pm);
      h5.attribute(g.substr(0, g.size() - 1), "pressure_at_reference",
                   coupling::interpolate(y, sol.p, {cmp.y_reference})[0]);
      return m;
    }

    /// Run time against error: the particles' temperature error after each replica, the first
    /// closure's discretisation error on coarser meshes against 4 Cells, and its model error.
    JsonObject work_precision(const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5)
    {
      const Fields &f = cmp.f();
      std::vector<double> cpu_p, err_p;
      std::vector<std::vector<double>> v, e;
      double t = 0;
      for (int k = 0; k < st.replicas; ++k)
        {
          const std::string g = "/coarse_grained/w" + std::to_string(cmp.width_index) + "/";
          const Hdf5Reader r(st.dir + "/particles/replica_" + three_digits(k) + "/output.h5");
          v.push_back(r.read(g + "temperature"));
          e.push_back(r.read(g + "temperature_error"));
          t += c.wall_seconds[k];
          const auto s = coupling::combine_replicas(v, e);
          double sum = 0;
          int count = 0;
          for (std::size_t i = 0; i < cmp.points(); ++i)
            if (cmp.use[i] && std::isfinite(s.error[i]) && s.mean[i] > 0)
              {
                sum += std::pow(s.error[i] / s.mean[i], 2);
                ++count;
              }
          cpu_p.push_back(t);
          err_p.push_back(count ? std::sqrt(sum / count) : nan);
        }
      h5.write("/work_precision/particle_seconds", cpu_p);
      h5.write("/work_precision/particle_error", err_p);
      JsonObject wp;
      wp.set("particle_seconds", cpu_p);
      wp.set("particle_error", err_p);
      if (st.closures.empty())
        return wp;
      continuum::Steady1dSettings s = st.closures.front().settings;
      const int base = s.cells;
      s.cells = 4 * base;
      const auto reference = continuum::solve_steady_1d(s);
      std::vector<double> cells, cpu_c, err_c;
      if (reference.converged)
        {
          const auto Tref = coupling::interpolate(coupling::particle_coordinates(st.pairing, reference), reference.T, f.y);
          for (int l = st.refinement_levels; l >= 0; --l)
            {
              s.cells = base >> l;
              const auto sol = continuum::solve_steady_1d(s);
              if (!sol.converged)
                continue;
              cells.push_back(s.cells);
              cpu_c.push_back(sol.wall_seconds);
              err_c.push_back(coupling::rms_relative_difference(
                coupling::interpolate(coupling::particle_coordinates(st.pairing, sol), sol.T, f.y), Tref, cmp.use));
            }
          // the model error: the converged model (smoothed) against the particles
          const coupling::ModelOnParticles mp = coupling::smooth_model(st.pairing, reference, f.y, st.comparison_width);
          const auto d = coupling::compare(f.y, f.temperature, mp.temperature, st.threshold, cmp.use);
          wp.set("model_error", d.rms_relative);
          wp.set("model_error_resolution", d.rms_relative_error);
          wp.set("reference_cells", 4 * base);
          wp.set("reference_seconds", reference.wall_seconds);
          h5.attribute("/work_precision", "model_error", d.rms_relative);
          h5.attribute("/work_precision", "model_error_resolution", d.rms_relative_error);
        }
      h5.write("/work_precision/continuum_cells", cells);
      h5.write("/work_precision/continuum_seconds", cpu_c);
      h5.write("/work_precision/continuum_error", err_c);
      h5.attribute("/work_precision", "closure", st.closures.front().name);
      wp.set("closure", st.closures.front().name);
      wp.set("continuum_cells", cells);
      wp.set("continuum_seconds", cpu_c);
      wp.set("continuum_error", err_c);
      return wp;
    }

    /// Everything after the particle runs: combine, solve, compare, write (rank 0 only).
    void analyse(const Study &given)
    {
      const Combined c = combine(given);
      Study st = given;
      {
        // Sonine a2 = measured: the particles' pooled a2 (replica mean) in every closure that asks for it
        const double a2 = replica_scalar(c, scenes::keys::slab_sonine_a2).first;
        for (auto &run : st.closures)
          if (run.settings.closure.a2 == continuum::SonineA2::measured)
            run.settings.closure.measured_a2 = a2;
      }
      const Compared cmp = compared_points(st, c);
      Hdf5File h5(st.dir + "/study.h5");
      write_particle_fields(h5, st, c, cmp);
      JsonObject summary;
      particle_summary(summary, st, c, cmp, h5);
      JsonObject models;
      for (const auto &run : st.closures)
        models.set(run.name, solve_and_compare(st, run, cmp, h5));
      summary.set("continuum", models);
      summary.set("work_precision", work_precision(st, c, cmp, h5));
      h5.close();
      summary.write(st.dir + "/summary.json");
    }
  } // namespace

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

  void print_verdicts(const std::string &dir, std::ostream &out)
  {
    const Summary summary(dir + "/summary.json");
    const auto runs = summary.tree.get_child_optional("continuum");
    if (!runs)
      return;
    for (const auto &[name, run] : *runs)
      {
        out << "verdict " << name << ": ";
        if (run.get<std::string>("converged", "false") != "true")
          {
            out << run.get<std::string>("message", "not solved") << "\n";
            continue;
          }
        const auto quantities = run.get_child_optional("quantities");
        std::string line, points;
        if (quantities)
          for (const auto &[q, d] : *quantities)
            {
              const auto band = d.get_child_optional("bands.hydrodynamic");
              if (!band)
                continue;
              const std::string rms = band->get<std::string>("rms_relative_difference", "null");
              char figure[64];
              std::snprintf(figure, sizeof figure, "%.1f %%", rms == "null" ? std::nan("") : 100 * std::stod(rms));
              line += (line.empty() ? "" : ", ") + q + " " + band->get<std::string>("verdict", "?") + " (" + figure + ")";
              points = band->get<std::string>("compared_points", "?");
            }
        out << (line.empty() ? std::string("nothing compared") : line + " in the hydrodynamic band (" + points +
                                                                        " points, Kn < 0.1)")
            << "\n";
      }
  }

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

  std::string run_study_file(const std::string &file, const std::string &output_dir, bool report)
  {
    if (!file_exists(file))
      throw InputError(file + ": cannot open the parameter file (no such file)");
    const std::string kind = study_kind_of(file);
    ParameterHandler prm;
    declare_study_kind(prm, kind);
    read_parameter_file(file, prm, "granscale study-params " + kind);
    if (kind == "sweep")
      return run_sweep_study(prm, file, output_dir, report);
    if (kind == "hcs_instability")
      return run_hcs_study(prm, file, output_dir, report);
    if (kind == "regime_map")
      return run_regime_map_study(prm, file, output_dir, report);
    if (kind == "vibrated_bed_2d")
      return run_bed_2d_study(prm, file, output_dir, report);
    Study st;
    try
      {
        st = parse_study(prm, file, output_dir);
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file + ": " + e.what());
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
        const double t = seconds([&] { analyse(st); });
        std::cerr << "study " << st.kind << ": continuum solves and comparison in " << std::fixed
                  << std::setprecision(1) << t << " s\n"
                  << std::defaultfloat;
      },
      print_verdicts);
    return st.dir;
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
