// The paired studies; see study.h.
#include "app/study.h"

#include "app/input.h"
#include "app/scene_parameters.h"
#include "app/study_common.h"
#include "app/study_regime_map.h"
#include "app/study_sweep.h"
#include "common/files.h"
#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/steady_1d.h"
#include "coupling/wall_pairing.h"
#include "scenes/walled_scene.h"
#include "coupling/compare.h"
#include "coupling/local_terms.h"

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

    void declare_study(ParameterHandler &prm, const std::string &study)
    {
      const bool bed = study == "vibrated_bed";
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
                        Patterns::List(Patterns::Selection("jenkins_richman|sonine|sonine_no_mu"), 1),
                        "Closures to solve with, comma separated: jenkins_richman (Enskog, Fourier heat flux), "
                        "sonine (first-Sonine with a2 and the mu grad n heat flux), sonine_no_mu (the same "
                        "without the mu term).");
      prm.declare_entry("Radial distribution", "henderson", Patterns::Selection("henderson|torquato"),
                        "Contact value chi(nu) of every closure.");
      prm.declare_entry("Sonine a2", "cooling", Patterns::Selection("cooling|white_noise|zero|measured"),
                        "The a2 of the sonine closures: van Noije-Ernst of the cooling state, under white noise "
                        "(a driven gas), zero, or measured: the particles' pooled a2 of this study's runs (a "
                        "diagnostic, not a prediction: the closure is then fed what it should predict).");
      prm.declare_entry("Boundary data", "model", Patterns::Selection("model|measured|both"),
                        "model: the wall laws of docs/models.md; measured: the floor's energy flux into the gas is "
                        "the one measured in the particle run; both: one solve of each per closure.");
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

    struct ClosureRun
    {
      std::string name; ///< directory and key, e.g. "sonine" or "sonine_measured"
      continuum::Steady1dSettings settings;
      bool measured = false;
    };

    struct Study
    {
      std::string kind, file, dir;
      bool channel = false;
      bool lid_contacts = true; ///< false for an open top
      double floor_bond = 0.5;  ///< extent along y of the bonds from the floor contacts to the centres
      double floor_wall_temperature = std::numeric_limits<double>::quiet_NaN(); ///< thermal, stochastic floors
      double y_floor = 0, y_top = 0; ///< particle coordinates of the continuum's [0, H]
      int replicas = 1;
      scenes::WalledSceneSettings particles;
      std::vector<ClosureRun> closures;
      int refinement_levels = 0;
      double comparison_width = 0, threshold = 3, minimum_solid_fraction = 1e-3, failing_fraction = 0.01;
      bool bulk_mass = false; ///< Comparison/Continuum mass = bulk
    };

    Study parse_study(ParameterHandler &prm, const std::string &file, const std::string &output_dir)
    {
      const StudyCheck check{file};
      Study st;
      st.file = file;
      st.kind = prm.get("Study");
      st.channel = st.kind == "inclined_channel";
      st.dir = output_dir.empty() ? prm.get("Output directory") : output_dir;

      continuum::Steady1dSettings c;
      c.problem = st.channel ? continuum::Steady1dSettings::Problem::inclined_channel
                             : continuum::Steady1dSettings::Problem::vibrated_bed;
      prm.enter_subsection("Physics");
      const double sigma = check.positive(prm, "Physics/", "Diameter");
      const double r = check.positive(prm, "Physics/", "Restitution");
      const double mass = check.positive(prm, "Physics/", "Mass per width");
      const double height = check.positive(prm, "Physics/", "Height");
      const double g = check.positive(prm, "Physics/", "Acceleration");
      const double inclination = prm.get_double("Inclination");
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
      p.scene = st.channel ? "inclined_channel" : "vibrated_bed";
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
          const double reach = particles::bump_reach(p.bottom, sigma);
          if (!particles::bump_spacing_divides(p.bottom, p.width))
            check.fail("Physics/Bumps/Spacing", "= " + format(c.bottom.bump_spacing) + " must divide Particles/Length = " +
                                                  format(p.width));
          const double widest = particles::widest_bump_spacing(p.bottom, sigma);
          if (c.bottom.bump_spacing > widest)
            check.fail("Physics/Bumps/Spacing", "= " + format(c.bottom.bump_spacing) +
                                                  " lets particles fall between the bumps; at most " + format(widest));
          // mean height of the contact with a bump, contact angles uniform in |beta| < beta_max
          const double beta_max = std::asin(std::min(1.0, c.bottom.bump_spacing / (sigma + c.bottom.bump_diameter)));
          st.y_floor = reach * std::sin(beta_max) / beta_max;
          st.floor_bond = 0.5 * sigma * std::sin(beta_max) / beta_max;
        }
      else
        {
          st.y_floor = 0.5 * sigma;
          st.floor_bond = 0.5 * sigma;
        }
      st.y_top = height - 0.5 * sigma;
      st.lid_contacts = c.top.kind != continuum::WallModel::Kind::open;
      if (c.bottom.kind == continuum::WallModel::Kind::thermal)
        st.floor_wall_temperature = c.bottom.temperature;
      else if (c.bottom.kind == continuum::WallModel::Kind::stochastic)
        st.floor_wall_temperature = particles::stochastic_wall_temperature(c.bottom.amplitude, c.bottom.frequency);
      if (!(st.y_top - st.y_floor > sigma))
        check.fail("Physics/Height", "= " + format(height) + " leaves no room for the particles");
      const double packing = p.n * M_PI * 0.25 * sigma * sigma / (p.width * (st.y_top - st.y_floor));
      if (packing >= 0.9069)
        check.fail("Physics/Mass per width", "= " + format(mass) + " does not fit into the height (packing fraction " +
                                               format(packing) + " above close packing)");

      // the continuum problems
      c.closure.dimension = 2;
      c.closure.restitution = r;
      c.closure.diameter = sigma;
      c.gravity = g;
      c.inclination_degrees = inclination;
      c.height = st.y_top - st.y_floor;
      c.mass_per_width = p.n / p.width;
      std::vector<std::string> closures;
      prm.enter_subsection("Continuum");
      for (const std::string &name : dealii::Utilities::split_string_list(prm.get("Closures")))
        if (!name.empty())
          closures.push_back(name);
      c.closure.radial_distribution = continuum::radial_distribution_from_name(prm.get("Radial distribution"));
      c.closure.a2 = continuum::sonine_a2_from_name(prm.get("Sonine a2"));
      const std::string boundary = prm.get("Boundary data");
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
      for (const auto &name : closures)
        for (int m = 0; m < 2; ++m)
          {
            const bool measured = m == 1;
            if ((measured && boundary == "model") || (!measured && boundary == "measured"))
              continue;
            ClosureRun run;
            run.name = name + (measured ? "_measured" : "");
            run.measured = measured;
            run.settings = c;
            run.settings.closure.kind = continuum::closure_kind_from_name(name == "sonine_no_mu" ? "sonine" : name);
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
          c.wall_seconds.push_back(rep.number("wall_seconds"));
          c.simulated_time += rep.number("simulated_time");
          c.collisions += static_cast<std::uint64_t>(rep.number("collisions"));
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

    // ---------------------------------------------------------------- continuum

    struct ModelOnParticles
    {
      std::vector<double> density, temperature, pressure, pressure_yy, velocity, shear_stress; ///< smoothed, particle y
      std::vector<double> knudsen;                                              ///< on particle y (raw model)
    };

    /// The continuum solution in particle coordinates smoothed with the comparison kernel.
    ModelOnParticles smooth_model(const Study &st, const continuum::Steady1dSolution &sol,
                                  const std::vector<double> &at, double width)
    {
      const coupling::Kernel kernel(coupling::kernel_kind_from_name(st.particles.cg_kernel), width);
      std::vector<double> y(sol.y.size()), nT(sol.y.size()), momentum(sol.y.size());
      for (std::size_t i = 0; i < y.size(); ++i)
        {
          y[i] = sol.y[i] + st.y_floor;
          nT[i] = sol.n[i] * sol.T[i];
          momentum[i] = st.channel ? sol.n[i] * sol.u[i] : 0.0;
        }
      ModelOnParticles m;
      m.density = coupling::smooth_profile(y, sol.n, kernel, at);
      const auto snT = coupling::smooth_profile(y, nT, kernel, at);
      const auto smomentum = coupling::smooth_profile(y, momentum, kernel, at);
      // The particle stress includes the bonds from each wall contact point to the centre
      // (coupling/slab_observer.h); they carry the wall's force across the bond's extent beyond
      // the centres' reach: sigma/2 at a flat wall, (sigma/2) <cos beta> at the bumps.  Extend the
      // continuum stress by them so that both sides hold the same stress near a wall (an open top
      // has no contacts).  A flat wall's bonds are normal to it: p in the yy component, p / d in
      // the mean normal stress; the bumps' bonds also carry the wall's shear traction.
      const auto with_bonds = [&](const std::vector<double> &values, double share) {
        std::vector<double> ye{y.front() - st.floor_bond, y.front()}, ve{share * values.front(), share * values.front()};
        ye.insert(ye.end(), y.begin() + 1, y.end());
        ve.insert(ve.end(), values.begin() + 1, values.end());
        if (st.lid_contacts)
          {
            ve.back() = share * values.back();
            ye.push_back(y.back() + 0.5 * st.particles.diameter);
            ve.push_back(share * values.back());
          }
        return coupling::smooth_profile(ye, ve, kernel, at);
      };
      m.pressure_yy = with_bonds(sol.p, 1.0);
      m.pressure = with_bonds(sol.p, 0.5);
      m.temperature.resize(at.size());
      m.velocity.resize(at.size());
      for (std::size_t i = 0; i < at.size(); ++i)
        {
          m.temperature[i] = m.density[i] > 0 ? snT[i] / m.density[i] : nan;
          m.velocity[i] = m.density[i] > 0 ? smomentum[i] / m.density[i] : nan;
        }
      const auto kn = coupling::knudsen_number(2, st.particles.diameter, y, sol.n, sol.T, st.channel ? sol.u : std::vector<double>{});
      m.knudsen = coupling::interpolate(y, kn, at);
      if (st.channel)
        {
          // shear stress: fully developed flow carries the weight along the slope above y (the
          // smooth lid takes none); compressive-positive like the particle stress, so
          // sigma_xy = -eta du/dy = -(weight along the slope above y)
          const double gx = st.particles.gravity_along;
          std::vector<double> above(y.size(), 0.0);
          for (std::size_t i = y.size() - 1; i-- > 0;)
            above[i] = above[i + 1] - 0.5 * (sol.n[i] + sol.n[i + 1]) * (y[i + 1] - y[i]) * gx;
          m.shear_stress = with_bonds(above, 1.0);
        }
      return m;
    }

    JsonObject estimate(double mean, double error)
    {
      JsonObject j;
      j.set("value", mean);
      j.set("error", error);
      return j;
    }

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

    std::string verdict(const coupling::Discrepancy &d, double failing_fraction)
    {
      return d.compared == 0 ? "not compared" : d.failing_fraction <= failing_fraction ? "agrees" : "fails";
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
      j.set("verdict", verdict(d, failing_fraction));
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

    /// The local constitutive tests (coupling/local_terms.h): per closure family and test, the
    /// ratio particle / closure at the particles' own state, with its bands; written to study.h5
    /// (/particles/heat_flux, /particles/dissipation, /local/CLOSURE/TEST) and returned for summary.json.
    JsonObject local_tests(const Study &st, const Combined &c, Hdf5File &h5, const std::vector<bool> &use,
                           const std::vector<double> &knudsen, const std::vector<double> &floor_flux)
    {
      const std::vector<double> &y = c.local.front().y;
      JsonObject out;
      bool particles_written = false;
      std::vector<std::string> done; // each closure family once (a _measured run shares its closure)
      for (const auto &run : st.closures)
        {
          const std::string family = run.measured ? run.name.substr(0, run.name.size() - 9) : run.name;
          if (std::find(done.begin(), done.end(), family) != done.end())
            continue;
          done.push_back(family);
          std::vector<std::vector<double>> q, fourier, mu_part, D, cooling, p, eos, shear, newton;
          for (std::size_t k = 0; k < c.local.size(); ++k)
            {
              const auto t = coupling::local_terms(c.local[k], run.settings.closure, floor_flux[k], st.comparison_width);
              q.push_back(t.heat_flux);
              fourier.push_back(t.fourier);
              mu_part.push_back(t.fourier_mu);
              D.push_back(t.dissipation);
              cooling.push_back(t.cooling);
              p.push_back(t.pressure);
              eos.push_back(t.equation_of_state);
              shear.push_back(t.shear_stress);
              newton.push_back(t.newton);
            }
          const auto no_errors = [](const std::vector<std::vector<double>> &v) {
            std::vector<std::vector<double>> e;
            for (const auto &x : v)
              e.push_back(std::vector<double>(x.size(), nan));
            return e;
          };
          if (!particles_written)
            {
              write_series(h5, "/particles/heat_flux", coupling::combine_replicas(q, no_errors(q)));
              write_series(h5, "/particles/dissipation", coupling::combine_replicas(D, no_errors(D)));
              particles_written = true;
            }
          const std::string g = "/local/" + family + "/";
          write_series(h5, g + "fourier_flux", coupling::combine_replicas(fourier, no_errors(fourier)));
          write_series(h5, g + "fourier_mu_part", coupling::combine_replicas(mu_part, no_errors(mu_part)));
          write_series(h5, g + "cooling_term", coupling::combine_replicas(cooling, no_errors(cooling)));
          JsonObject tests;
          for (const std::string test : coupling::local_test_names)
            {
              if (test == "newton" && !st.channel)
                continue;
              const auto &[particle, model] = test == "fourier"   ? std::tie(q, fourier)
                                              : test == "cooling" ? std::tie(D, cooling)
                                              : test == "newton"  ? std::tie(shear, newton)
                                                                  : std::tie(p, eos);
              write_series(h5, g + test, coupling::replica_ratio(particle, model));
              // the least-squares factor particle / closure over each band's compared points; it agrees
              // with 1 within Student's threshold for the replicas' scatter
              const double t = coupling::student_threshold(st.threshold, st.replicas - 1);
              const auto summarise = [&](const std::vector<bool> &mask) {
                const coupling::Factor f = coupling::least_squares_factor(particle, model, mask);
                int points = 0;
                for (bool m : mask)
                  points += m;
                JsonObject b;
                b.set("compared_points", points);
                b.set("factor", f.value);
                b.set("factor_error", f.error);
                b.set("verdict", !(points > 0 && std::isfinite(f.value) && std::isfinite(f.error)) ? "not compared"
                                 : std::abs(f.value - 1.0) <= t * f.error                         ? "agrees"
                                                                                                    : "fails");
                return b;
              };
              JsonObject bands;
              for (const coupling::KnudsenBand band : coupling::knudsen_bands)
                {
                  std::vector<bool> mask(y.size());
                  for (std::size_t i = 0; i < y.size(); ++i)
                    mask[i] = use[i] && coupling::in_band(band, knudsen[i]);
                  bands.set(coupling::name(band), summarise(mask));
                }
              JsonObject j = summarise(use);
              j.set("threshold", t);
              j.set("bands", bands);
              tests.set(test, j);
            }
          out.set(family, tests);
        }
      return out;
    }

    /// Everything after the particle runs: combine, solve, compare, write (rank 0 only).
    void analyse(const Study &given)
    {
      const Combined c = combine(given);
      Study st = given;
      {
        // Sonine a2 = measured: the particles' pooled a2 (replica mean) in every closure that asks for it
        const double a2 = replica_scalar(c, "slab_sonine_a2").first;
        for (auto &run : st.closures)
          if (run.settings.closure.a2 == continuum::SonineA2::measured)
            run.settings.closure.measured_a2 = a2;
      }
      const auto &widths = st.particles.cg_widths;
      const std::size_t cw =
        std::find(widths.begin(), widths.end(), st.comparison_width) - widths.begin();
      const Fields &f = c.widths[cw];
      const std::size_t points = f.y.size();
      const double area = M_PI * 0.25 * st.particles.diameter * st.particles.diameter;
      std::vector<bool> use(points);
      for (std::size_t i = 0; i < points; ++i)
        use[i] = f.y[i] >= st.y_floor && f.y[i] <= st.y_top && std::isfinite(f.density.mean[i]) &&
                 f.density.mean[i] * area >= st.minimum_solid_fraction;
      // the wall layers of the particle data (each quantity's band outside them)
      const coupling::WallLayers layers =
        coupling::wall_layers(f.y, f.pressure_yy, f.pressure, use, coupling::wall_layer_anisotropy);

      // measured wall data per unit width
      const auto floor_power = replica_scalar(c, "floor_power"), lid_power = replica_scalar(c, "lid_power");
      const double floor_flux = floor_power.first / st.particles.width, floor_flux_error = floor_power.second / st.particles.width;
      // The floor's power is the change of the whole kinetic energy; the continuum's wall flux is
      // that of the fluctuation energy, which also receives the work of the wall traction on the
      // slipping gas: q_fluct = q_total + u_slip tau_wall (the same for a bed, where u = 0).
      // In a channel the measured slip is fed too, as the friction coefficient tau / u_s of the
      // bumps (the traction itself is fixed by the momentum balance).
      double fluctuation_flux = floor_flux, friction = nan;
      if (st.channel)
        {
          const double tau = -replica_scalar(c, "wall_shear_force").first / st.particles.width;
          for (std::size_t i = 0; i < points; ++i)
            if (use[i])
              {
                fluctuation_flux += f.velocity.mean[i] * tau;
                friction = tau / f.velocity.mean[i];
                break;
              }
        }

      Hdf5File h5(st.dir + "/study.h5");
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
      std::vector<double> used(points);
      for (std::size_t i = 0; i < points; ++i)
        used[i] = use[i];
      h5.write("/particles/compared", used);
      // the local Knudsen number of the particle data, differentiated over the kernel width
      const std::vector<double> knudsen = coupling::knudsen_number(
        2, st.particles.diameter, f.y, f.density.mean, f.temperature.mean,
        st.channel ? f.velocity.mean : std::vector<double>{}, st.comparison_width);
      h5.write("/particles/knudsen", knudsen);
      write_series(h5, "/particles/collisional_share", f.collisional_share);
      h5.write("/particles/profile_y", c.profile_y);
      write_series(h5, "/particles/sonine_a2", c.sonine_a2);
      write_series(h5, "/particles/flatness_x", c.flatness);
      h5.write("/particles/replica_wall_seconds", c.wall_seconds);
      h5.attribute("/particles", "comparison_width", st.comparison_width);
      h5.attribute("/particles", "kernel", st.particles.cg_kernel);
      h5.attribute("/particles", "replicas", std::int64_t(st.replicas));
      h5.attribute("/particles", "y_floor", st.y_floor);
      h5.attribute("/particles", "y_top", st.y_top);

      // pressure against width at the centre of mass of the bed (or channel)
      double m0 = 0, m1 = 0;
      for (std::size_t i = 0; i < points; ++i)
        if (std::isfinite(f.density.mean[i]))
          {
            m0 += f.density.mean[i];
            m1 += f.density.mean[i] * f.y[i];
          }
      const double y_ref = m1 / m0;
      std::vector<double> p_w, p_w_err, n_w, n_w_err, T_w, T_w_err;
      for (const auto &fw : c.widths)
        {
          std::size_t best = 0;
          for (std::size_t i = 0; i < fw.y.size(); ++i)
            if (std::abs(fw.y[i] - y_ref) < std::abs(fw.y[best] - y_ref))
              best = i;
          p_w.push_back(fw.pressure.mean[best]);
          p_w_err.push_back(fw.pressure.error[best]);
          n_w.push_back(fw.density.mean[best]);
          n_w_err.push_back(fw.density.error[best]);
          T_w.push_back(fw.temperature.mean[best]);
          T_w_err.push_back(fw.temperature.error[best]);
        }
      h5.write("/resolution/widths", widths);
      h5.write("/resolution/pressure", p_w);
      h5.write("/resolution/pressure_error", p_w_err);
      h5.write("/resolution/density", n_w);
      h5.write("/resolution/density_error", n_w_err);
      h5.write("/resolution/temperature", T_w);
      h5.write("/resolution/temperature_error", T_w_err);
      h5.attribute("/resolution", "y_reference", y_ref);

      JsonObject summary;
      summary.set("study", st.kind);
      summary.set("replicas", st.replicas);
      summary.set("N", st.particles.n);
      summary.set("restitution", st.particles.restitution);
      summary.set("comparison_width", st.comparison_width);
      summary.set("kernel", st.particles.cg_kernel);
      summary.set("threshold", st.threshold);
      double cpu = 0;
      for (double s : c.wall_seconds)
        cpu += s;
      summary.set("particle_wall_seconds", cpu);
      summary.set("particle_collisions", c.collisions);
      summary.set("particle_simulated_time", c.simulated_time); // summed over the replicas
      summary.set("y_reference", y_ref);
      {
        JsonObject walls;
        walls.set("floor_energy_flux", estimate(floor_flux, floor_flux_error));
        walls.set("floor_fluctuation_energy_flux", fluctuation_flux);
        if (st.channel)
          walls.set("floor_friction_coefficient", friction);
        walls.set("lid_energy_flux",
                  estimate(-lid_power.first / st.particles.width, lid_power.second / st.particles.width)); // out of the gas
        const auto fp = replica_scalar(c, "floor_pressure");
        walls.set("floor_pressure", estimate(fp.first, fp.second));
        if (st.channel)
          {
            const auto shear = replica_scalar(c, "wall_shear_force");
            walls.set("wall_shear_traction", estimate(-shear.first / st.particles.width, shear.second / st.particles.width));
            const auto u = replica_scalar(c, "flow_velocity");
            walls.set("mean_flow_velocity", estimate(u.first, u.second));
          }
        // state next to the floor: first compared point
        for (std::size_t i = 0; i < points; ++i)
          if (use[i])
            {
              walls.set("floor_point", f.y[i]);
              walls.set("floor_temperature", estimate(f.temperature.mean[i], f.temperature.error[i]));
              if (std::isfinite(st.floor_wall_temperature))
                walls.set("floor_temperature_jump",
                          estimate(f.temperature.mean[i] - st.floor_wall_temperature, f.temperature.error[i]));
              walls.set("floor_density", estimate(f.density.mean[i], f.density.error[i]));
              if (st.channel)
                walls.set("slip_velocity", estimate(f.velocity.mean[i], f.velocity.error[i]));
              break;
            }
        // the wall laws at the particles' own state at each wall (the wall's measured normal stress,
        // T and the slip at the first and the last compared point): the law itself against the
        // measured flux, free of the continuum's state there
        if (!st.closures.empty())
          {
            const continuum::Steady1dSettings &s = st.closures.front().settings;
            const auto law_at = [&](const continuum::WallModel &wall, std::size_t i, double pressure) {
              const double u = st.channel ? f.velocity.mean[i] : 0.0;
              return continuum::wall_fluxes(wall, 2, st.particles.diameter, pressure, f.temperature.mean[i], u);
            };
            std::size_t first = points, last = points;
            for (std::size_t i = 0; i < points; ++i)
              if (use[i])
                {
                  first = std::min(first, i);
                  last = i;
                }
            if (first < points)
              {
                JsonObject laws;
                for (const auto level : {continuum::WallModel::Level::maxwellian, continuum::WallModel::Level::two_stream})
                  {
                    continuum::WallModel bottom = s.bottom, top = s.top;
                    bottom.level = top.level = level;
                    JsonObject law;
                    const auto floor = law_at(bottom, first, replica_scalar(c, "floor_pressure").first);
                    law.set("floor_fluctuation_energy_flux", floor.energy_into_gas);
                    if (st.channel)
                      law.set("wall_shear_traction", floor.traction);
                    if (st.lid_contacts)
                      law.set("lid_energy_flux",
                              -law_at(top, last, replica_scalar(c, "lid_pressure").first).energy_into_gas);
                    laws.set(continuum::name(level), law);
                  }
                walls.set("law_at_particle_state", laws);
              }
          }
        summary.set("particle_walls", walls);
      }
      {
        double kn_max = 0;
        for (std::size_t i = 0; i < points; ++i)
          if (use[i] && std::isfinite(knudsen[i]))
            kn_max = std::max(kn_max, knudsen[i]);
        summary.set("particle_knudsen_max_compared", kn_max);
        // where the collisional part of the normal stress crosses one half (the seed's collisional
        // against ballistic transport; its flat channel's critical height near 6 sigma)
        summary.set("particle_collisional_share_crossings", coupling::crossings(f.y, f.collisional_share.mean, 0.5, use));
        JsonObject wl;
        wl.set("anisotropy_level", coupling::wall_layer_anisotropy);
        wl.set("bottom_edge", layers.bottom_edge);
        wl.set("top_edge", layers.top_edge);
        summary.set("particle_wall_layers", wl);
        summary.set("particle_temperature_minimum",
                    minimum_json(coupling::profile_minimum(f.y, f.temperature.mean, f.temperature.error, use), knudsen));
        const auto a2 = replica_scalar(c, "slab_sonine_a2");
        summary.set("particle_sonine_a2", estimate(a2.first, a2.second));
      }
      {
        // each replica's own floor flux; the slip work at the floor (channels) from the combined data
        std::vector<double> floor_fluxes;
        for (const auto &r : c.replicas)
          floor_fluxes.push_back(r.number("floor_power") / st.particles.width + (fluctuation_flux - floor_flux));
        summary.set("local_tests", local_tests(st, c, h5, use, knudsen, floor_fluxes));
      }

      // continuum solves
      JsonObject models;
      std::vector<std::string> names;
      std::size_t floor_index = points;
      for (std::size_t i = 0; i < points && floor_index == points; ++i)
        if (use[i])
          floor_index = i;
      for (const auto &run : st.closures)
        {
          continuum::Steady1dSettings s = run.settings;
          if (run.measured)
            {
              s.bottom.prescribed_energy_flux = fluctuation_flux;
              s.bottom.prescribed_friction = friction;
            }
          continuum::Steady1dSolution sol = continuum::solve_steady_1d(s);
          if (st.bulk_mass)
            {
              // Comparison/Continuum mass = bulk: rescale the mass until the smoothed continuum holds
              // the particles' mass on the compared points outside the wall layers
              double particle_mass = 0;
              for (std::size_t i = 0; i < points; ++i)
                if (layers.inside[i])
                  particle_mass += f.density.mean[i];
              if (!(particle_mass > 0))
                throw std::runtime_error("Comparison/Continuum mass = bulk: the particle data have no compared "
                                         "point outside the wall layers");
              double wall_seconds = sol.wall_seconds;
              for (int iteration = 0; iteration < 10 && sol.converged; ++iteration)
                {
                  const ModelOnParticles mp = smooth_model(st, sol, f.y, st.comparison_width);
                  double model_mass = 0;
                  for (std::size_t i = 0; i < points; ++i)
                    if (layers.inside[i])
                      model_mass += mp.density[i];
                  const double ratio = particle_mass / model_mass;
                  if (std::abs(ratio - 1.0) < 1e-7)
                    break;
                  s.mass_per_width *= ratio;
                  sol = continuum::solve_steady_1d(s);
                  wall_seconds += sol.wall_seconds;
                }
              sol.wall_seconds = wall_seconds;
            }
          const std::string out = st.dir + "/continuum/" + run.name;
          make_directories(out);
          continuum::write_steady_1d(s, sol, out);
          JsonObject m;
          m.set("closure", run.name);
          m.set("converged", sol.converged);
          m.set("message", sol.message);
          m.set("wall_seconds", sol.wall_seconds);
          m.set("sonine_a2", continuum::sonine_a2(s.closure));
          m.set("mass_per_width", s.mass_per_width);
          m.set("log_overshoot", sol.log_overshoot);
          if (sol.under_resolved())
            std::cout << "study: continuum " << run.name << ": " << sol.resolution_warning() << "\n";
          names.push_back(run.name);
          const std::string g = "/continuum/" + run.name + "/";
          if (!sol.converged)
            {
              std::cout << "study: continuum " << run.name << " did not converge: " << sol.message << "\n";
              models.set(run.name, m);
              continue;
            }
          std::vector<double> y(sol.y);
          for (double &v : y)
            v += st.y_floor;
          h5.write(g + "y", y);
          h5.write(g + "density", sol.n);
          h5.write(g + "temperature", sol.T);
          h5.write(g + "pressure", sol.p);
          if (st.channel)
            h5.write(g + "velocity", sol.u);
          h5.write(g + "knudsen",
                   coupling::knudsen_number(2, st.particles.diameter, y, sol.n, sol.T, st.channel ? sol.u : std::vector<double>{}));
          {
            std::vector<double> share(sol.y.size(), nan);
            for (std::size_t i = 0; i < share.size(); ++i)
              if (sol.p[i] > 0)
                share[i] = 1.0 - sol.n[i] * sol.T[i] / sol.p[i];
            h5.write(g + "collisional_share", share);
            m.set("collisional_share_crossings", coupling::crossings(y, share, 0.5));
          }
          const ModelOnParticles mp = smooth_model(st, sol, f.y, st.comparison_width);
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
              quantities.set(name, quantity_json(f.y, *pair.first, *pair.second, st.threshold, use, knudsen,
                                                 layers.inside, st.failing_fraction, z));
              h5.write(g + "z/" + name, z);
            }
          m.set("quantities", quantities);

          // walls: the continuum's side
          JsonObject walls;
          // total kinetic energy into the gas, as the particles measure it (see fluctuation_flux)
          walls.set("floor_energy_flux",
                    sol.energy_in_bottom - (st.channel ? sol.u.front() * sol.shear_traction_bottom : 0.0));
          walls.set("floor_fluctuation_energy_flux", sol.energy_in_bottom);
          walls.set("lid_energy_flux", sol.energy_out_top);
          walls.set("floor_pressure", sol.p.front());
          if (floor_index < points)
            {
              walls.set("floor_temperature", mp.temperature[floor_index]);
              if (std::isfinite(st.floor_wall_temperature))
                walls.set("floor_temperature_jump", mp.temperature[floor_index] - st.floor_wall_temperature);
              walls.set("floor_density", mp.density[floor_index]);
              if (st.channel)
                walls.set("slip_velocity", mp.velocity[floor_index]);
            }
          if (st.channel)
            walls.set("wall_shear_traction", sol.shear_traction_bottom);
          m.set("walls", walls);
          // pressure against width at y_ref, the model smoothed at every width
          std::vector<double> pm;
          for (double w : widths)
            pm.push_back(smooth_model(st, sol, {y_ref}, w).pressure[0]);
          h5.write(g + "resolution/pressure", pm);
          h5.attribute(g.substr(0, g.size() - 1), "pressure_at_reference", coupling::interpolate(y, sol.p, {y_ref})[0]);
          models.set(run.name, m);
        }
      summary.set("continuum", models);

      // run time against error (temperature profile, relative rms over the compared points)
      {
        std::vector<double> cpu_p, err_p;
        std::vector<std::vector<double>> v, e;
        double t = 0;
        for (int k = 0; k < st.replicas; ++k)
          {
            const std::string g = "/coarse_grained/w" + std::to_string(cw) + "/";
            const Hdf5Reader r(st.dir + "/particles/replica_" + three_digits(k) + "/output.h5");
            v.push_back(r.read(g + "temperature"));
            e.push_back(r.read(g + "temperature_error"));
            t += c.wall_seconds[k];
            const auto s = coupling::combine_replicas(v, e);
            double sum = 0;
            int count = 0;
            for (std::size_t i = 0; i < points; ++i)
              if (use[i] && std::isfinite(s.error[i]) && s.mean[i] > 0)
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
        if (!st.closures.empty())
          {
            continuum::Steady1dSettings s = st.closures.front().settings;
            const int base = s.cells;
            s.cells = 4 * base;
            const auto reference = continuum::solve_steady_1d(s);
            std::vector<double> cells, cpu_c, err_c;
            if (reference.converged)
              {
                std::vector<double> yr(reference.y);
                for (double &x : yr)
                  x += st.y_floor;
                const auto Tref = coupling::interpolate(yr, reference.T, f.y);
                for (int l = st.refinement_levels; l >= 0; --l)
                  {
                    s.cells = base >> l;
                    const auto sol = continuum::solve_steady_1d(s);
                    if (!sol.converged)
                      continue;
                    std::vector<double> ys(sol.y);
                    for (double &x : ys)
                      x += st.y_floor;
                    cells.push_back(s.cells);
                    cpu_c.push_back(sol.wall_seconds);
                    err_c.push_back(coupling::rms_relative_difference(coupling::interpolate(ys, sol.T, f.y), Tref, use));
                  }
                // the model error: the converged model (smoothed) against the particles
                const ModelOnParticles mp = smooth_model(st, reference, f.y, st.comparison_width);
                const auto d = coupling::compare(f.y, f.temperature, mp.temperature, st.threshold, use);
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
          }
        summary.set("work_precision", wp);
      }
      h5.close();
      summary.write(st.dir + "/summary.json");
    }
  } // namespace

  const std::vector<std::string> &study_names()
  {
    static const std::vector<std::string> names = {"vibrated_bed", "inclined_channel", "sweep", "regime_map"};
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
      else if (kind == "regime_map")
        declare_regime_map_study(prm);
      else
        declare_study(prm, kind);
    }
  } // namespace

  void print_study_parameters(const std::string &study, std::ostream &out)
  {
    if (std::find(study_names().begin(), study_names().end(), study) == study_names().end())
      throw InputError("unknown study '" + study + "'; allowed: " + study_name_pattern());
    ParameterHandler prm;
    declare_study_kind(prm, study);
    print_declared_parameters(prm, "Parameters of study '" + study + "'", out);
  }

  std::string run_study_file(const std::string &file, const std::string &output_dir, bool report)
  {
    if (!file_exists(file))
      throw InputError(file + ": cannot open the parameter file (no such file)");
    std::string kind;
    {
      ParameterHandler first;
      first.declare_entry("Study", "vibrated_bed", Patterns::Anything(), "");
      try
        {
          first.parse_input(file, "", true);
        }
      catch (const dealii::ExceptionBase &)
        {
          // reported with the full declarations below
        }
      kind = first.get("Study");
      if (std::find(study_names().begin(), study_names().end(), kind) == study_names().end())
        throw InputError(file + ": entry 'Study' is '" + kind + "'; allowed: " + study_name_pattern());
    }
    ParameterHandler prm;
    declare_study_kind(prm, kind);
    read_parameter_file(file, prm, "granscale study-params " + kind);
    if (kind == "sweep")
      return run_sweep_study(prm, file, output_dir, report);
    if (kind == "regime_map")
      return run_regime_map_study(prm, file, output_dir, report);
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
    on_all_ranks(
      [&] {
        for (int k = int(rank); k < st.replicas; k += int(ranks))
          {
            scenes::WalledSceneSettings s = st.particles;
            s.seed = st.particles.seed + std::uint64_t(k);
            s.quiet = true;
            const std::string dir = st.dir + "/particles/replica_" + three_digits(k);
            make_directories(dir);
            JsonObject j;
            const double wall = seconds([&] { j = scenes::run_walled_scene(s, dir); });
            std::cout << "study " << st.kind << ": particle replica " << k + 1 << "/" << st.replicas << " (rank "
                      << rank << ") done in " << std::fixed << std::setprecision(1) << wall << " s, "
                      << std::defaultfloat << j.number("collisions") << " collisions\n"
                      << std::flush;
            stop_if_interrupted("particle replica " + std::to_string(k + 1), dir);
          }
      },
      "a particle replica");
    on_all_ranks(
      [&] {
        if (rank != 0)
          return;
        const double t = seconds([&] { analyse(st); });
        std::cout << "study " << st.kind << ": continuum solves and comparison in " << std::fixed
                  << std::setprecision(1) << t << " s\n"
                  << std::defaultfloat;
        if (report)
          write_report(st.dir);
      },
      "the analysis");
    return st.dir;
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
