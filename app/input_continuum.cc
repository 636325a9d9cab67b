// Parameters of the continuum problems; see input_continuum.h: the sections the 0D and 1D
// problems share with the Navier-Stokes scenes (input_continuum_sections.h), the 0D and 1D
// problems' own, and the dispatch of every continuum scene.  The Navier-Stokes scenes' own
// sections: input_navier_stokes.cc.  Each entry is declared once with its pattern and description.
#include "app/input_continuum.h"

#include "app/input_continuum_sections.h"

#include "app/input.h"
#include "app/particle_pairing.h"
#include "app/parameter_sections.h"
#include "continuum/bed_navier_stokes.h"
#include "continuum/homogeneous.h"
#include "continuum/periodic_box.h"
#include "continuum/scene_names.h"
#include "continuum/steady_1d.h"
#include "continuum/transient_1d.h"
#include "common/files.h"
#include "common/interrupt.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <memory>
#include <cmath>
#include <sstream>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  using namespace continuum_input;

  namespace continuum_input
  {
    void declare_element_degree(ParameterHandler &prm)
    {
      prm.declare_entry("Element degree", "2", Patterns::Integer(1, 4), "Degree k of the FE_Q elements (1 to 4).");
    }
  } // namespace



  namespace continuum_input
  {
    void declare_closure(ParameterHandler &prm, bool homogeneous)
    {
      prm.enter_subsection("Closure");
      prm.declare_entry("Kind", "jenkins_richman", Patterns::Selection(continuum::closure_names.pattern()),
                        "Closure family. jenkins_richman: 2D Enskog transport coefficients (alpha -> 1), "
                        "Maxwellian cooling rate, Fourier heat flux. sonine: first-Sonine inelastic coefficients "
                        "with a2 and the extra heat flux -mu grad n. Formulas: docs/models.md.");
      prm.declare_entry("Radial distribution", homogeneous ? "auto" : "henderson",
                        Patterns::Selection(homogeneous ? "auto|" + continuum::radial_distribution_names.pattern()
                                                        : continuum::radial_distribution_names.pattern(
                                                            {continuum::RadialDistribution::henderson,
                                                             continuum::RadialDistribution::torquato})),
                        std::string("Pair correlation at contact chi(nu): henderson (disks), ") +
                          (homogeneous ? "carnahan_starling (spheres), auto (henderson in 2D, carnahan_starling "
                                         "in 3D), "
                                       : "") +
                          "torquato (the above up to freezing, then diverging at random close packing).");
      prm.declare_entry("Sonine a2", "cooling", Patterns::Selection(continuum::sonine_a2_names.pattern(
                          {continuum::SonineA2::cooling, continuum::SonineA2::white_noise, continuum::SonineA2::zero})),
                        "sonine only: the a2 in the coefficients, van Noije-Ernst of the cooling state, under "
                        "white noise, or zero.");
      prm.declare_entry("Heat flux mu", "dilute", Patterns::Selection(continuum::heat_flux_mu_names.pattern()),
                        "sonine only: the -mu grad n heat flux (docs/models.md): none (Fourier only), dilute (the "
                        "kinetic coefficient with the Enskog chi in its rates), dense (Garzo-Dufty's Enskog mu: "
                        "chi's density slope and the collisional transfer).");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "Normal restitution alpha, in (0, 1].");
      prm.declare_entry("Diameter", "1", Patterns::Double(0), "Particle diameter sigma (> 0); the mass is 1.");
      prm.leave_subsection();
    }

    continuum::ClosureSettings parse_closure(ParameterHandler &prm, const Check &check, int dimension)
    {
      continuum::ClosureSettings c;
      prm.enter_subsection("Closure");
      c.kind = continuum::closure_names.value(prm.get("Kind"));
      const std::string g = prm.get("Radial distribution");
      c.dimension = dimension;
      c.radial_distribution = g == "auto" ? (dimension == 2 ? continuum::RadialDistribution::henderson
                                                            : continuum::RadialDistribution::carnahan_starling)
                                          : continuum::radial_distribution_names.value(g);
      c.a2 = continuum::sonine_a2_names.value(prm.get("Sonine a2"));
      c.heat_flux_mu = continuum::heat_flux_mu_names.value(prm.get("Heat flux mu"));
      c.restitution = check.positive(prm, "Closure/", "Restitution");
      c.diameter = check.positive(prm, "Closure/", "Diameter");
      prm.leave_subsection();
      if ((c.radial_distribution == continuum::RadialDistribution::henderson && dimension != 2) ||
          (c.radial_distribution == continuum::RadialDistribution::carnahan_starling && dimension != 3))
        check.fail("Closure/Radial distribution", "'" + g + "' is for " +
                                                    (dimension == 2 ? std::string("spheres") : "disks") +
                                                    "; allowed in dimension " + std::to_string(dimension) + ": " +
                                                    (dimension == 2 ? "auto|henderson|torquato"
                                                                    : "auto|carnahan_starling|torquato"));
      return c;
    }


    void declare_numerics(ParameterHandler &prm)
    {
      prm.enter_subsection("Numerics");
      declare_element_degree(prm);
      prm.declare_entry("Cells", "64", Patterns::Integer(2, 100000), "Number of cells of the 1D mesh (>= 2).");
      prm.declare_entry("Grading", "4", Patterns::Double(1), "Ratio of the largest to the smallest cell (>= 1); "
                        "cells shrink geometrically toward the walls (toward the floor only for an open top).");
      prm.declare_entry("Tolerance", "1e-10", Patterns::Double(0, 1),
                        "Newton stops when every equation's residual is below this fraction of its size.");
      prm.declare_entry("Maximum Newton iterations", "60", Patterns::Integer(1),
                        "KINSOL iterations per nonlinear solve.");
      prm.declare_entry("Continuation", "auto", Patterns::Selection(continuum::continuation_names.pattern()),
                        "auto: Newton from the isothermal guess; then, if wall data are prescribed (a study's "
                        "Boundary data = measured), continuation in the boundary data from the wall law's fluxes to "
                        "the prescribed ones; then continuation in the mass from a dilute state, then in the "
                        "restitution from 0.99. none: Newton only; mass, restitution or boundary: continuation in "
                        "that parameter.");
      prm.declare_entry("Continuation start", "0", Patterns::Double(0),
                        "Start value of the continuation parameter (0: 5 % of the mass, r = 0.99, or the weight 0 "
                        "of the prescribed wall data against the law's; a boundary start is clamped to [0, 1]).");
      prm.declare_entry("Output points per cell", "4", Patterns::Integer(1, 100),
                        "Equally spaced profile points per cell in profiles.h5.");
      prm.declare_entry("Quiet", "false", Patterns::Bool(), "Suppress the one-line solver report.");
      prm.leave_subsection();
    }

    void declare_transient(ParameterHandler &prm)
    {
      prm.enter_subsection("Transient");
      prm.declare_entry("Run", "false", Patterns::Bool(),
                        "Also relax the problem in time (method of lines, SUNDIALS IDA) from rest, isothermal at "
                        "the initial temperature, and compare its final state with the steady solution: "
                        "transient.h5 and the summary's transient_* keys. A cross-check of the steady solver and a "
                        "test of the steady state's stability.");
      prm.declare_entry("Initial temperature", "1", Patterns::Double(0), "T of the initial state at rest (> 0).");
      prm.declare_entry("End time", "3000", Patterns::Double(0), "Time to integrate to (> 0).");
      prm.declare_entry("Output interval", "100", Patterns::Double(0), "Time between outputs (> 0).");
      prm.declare_entry("Relative tolerance", "1e-7", Patterns::Double(0, 1), "IDA relative tolerance.");
      prm.declare_entry("Maximum residual evaluations", "400000", Patterns::Integer(1000),
                        "Work budget: the integration stops with a message (transient_message) once IDA has "
                        "evaluated the residual this many times. It also stops when its steps collapse (a window "
                        "of " + std::to_string(continuum::transient_stall_window) +
                          " evaluations advancing less than " + [] {
                            std::ostringstream o;
                            o << continuum::transient_stall_collapse;
                            return o.str();
                          }() +
                          " times the best window's; docs/models.md).");
      prm.leave_subsection();
    }

    void parse_numerics(ParameterHandler &prm, const Check &check, continuum::Steady1dSettings &s)
    {
      prm.enter_subsection("Numerics");
      s.degree = prm.get_integer("Element degree");
      s.cells = prm.get_integer("Cells");
      s.grading = prm.get_double("Grading");
      s.tolerance = check.positive(prm, "Numerics/", "Tolerance");
      s.max_newton_iterations = prm.get_integer("Maximum Newton iterations");
      s.continuation = continuum::continuation_names.value(prm.get("Continuation"));
      s.continuation_start = prm.get_double("Continuation start");
      s.output_points_per_cell = prm.get_integer("Output points per cell");
      s.quiet = prm.get_bool("Quiet");
      prm.leave_subsection();
    }

    /// Section Forcing's bath entries of the homogeneous and the periodic-box problems.
    void declare_bath(ParameterHandler &prm)
    {
      prm.declare_entry("Kind", "none", Patterns::Selection("none|kramers"),
                        "none: free cooling (Haff's law); kramers: the Langevin bath of the seed paper.");
      prm.declare_entry("Temperature", "1", Patterns::Double(0), "Bath temperature T_b > 0.");
      prm.declare_entry("Damping time", "100", Patterns::Double(0), "Bath damping time tau_b > 0.");
    }

    /// The bath entries of section Forcing: whether there is one, T_b and tau_b.
    void parse_bath(ParameterHandler &prm, const Check &check, bool &on, double &temperature, double &damping_time)
    {
      on = prm.get("Kind") == "kramers";
      temperature = check.positive(prm, "Forcing/", "Temperature");
      damping_time = check.positive(prm, "Forcing/", "Damping time");
    }

    /// Dimension, the closure and section State of the homogeneous state (homogeneous_0d and
    /// periodic_box).
    void declare_homogeneous_state(ParameterHandler &prm)
    {
      prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "Spatial dimension: 2 (disks) or 3 (spheres).");
      declare_closure(prm, true);
      prm.enter_subsection("State");
      prm.declare_entry("Packing fraction", "0.1", Patterns::Double(0, 1),
                        "Solid fraction nu of the homogeneous state, below the closure's maximum (1, or random "
                        "close packing for torquato).");
      prm.declare_entry("Initial temperature", "1", Patterns::Double(0), "T(0) > 0 of the homogeneous state.");
      prm.leave_subsection();
    }

    /// The closure, packing fraction and initial temperature of declare_homogeneous_state.
    void parse_homogeneous_state(ParameterHandler &prm, const Check &check, continuum::ClosureSettings &closure,
                                 double &packing_fraction, double &initial_temperature)
    {
      closure = parse_closure(prm, check, prm.get_integer("Dimension"));
      prm.enter_subsection("State");
      packing_fraction = check.positive(prm, "State/", "Packing fraction");
      initial_temperature = check.positive(prm, "State/", "Initial temperature");
      prm.leave_subsection();
      const double numax = continuum::maximum_solid_fraction(closure);
      if (!(packing_fraction < numax))
        check.fail("State/Packing fraction", "must be below " + format(numax) + " for this closure");
    }








    void declare_homogeneous(ParameterHandler &prm)
    {
      declare_homogeneous_state(prm);
      prm.enter_subsection("Forcing");
      declare_bath(prm);
      prm.declare_entry("Kick interval", "0", Patterns::Double(0),
                        "0: continuous bath (rate 2/tau_b); > 0: the particle scene's kicks every dt, rate "
                        "(1 - exp(-2 dt/tau_b))/dt.");
      prm.leave_subsection();
      prm.enter_subsection("Run");
      prm.declare_entry("End time", "100", Patterns::Double(0), "Final time (> 0).");
      prm.declare_entry("Output interval", "1", Patterns::Double(0), "Time between outputs of T (> 0).");
      prm.declare_entry("Relative tolerance", "1e-8", Patterns::Double(0, 1), "ARKODE relative tolerance.");
      prm.declare_entry("Absolute tolerance", "1e-12", Patterns::Double(0), "ARKODE absolute tolerance.");
      prm.leave_subsection();
    }

    /// How the gas's state at a wall enters the wall laws: one entry for beds and channels.
    void declare_wall_law(ParameterHandler &prm)
    {
      prm.declare_entry("Wall law", continuum::wall_law_level_names.name(continuum::WallModel{}.level),
                        Patterns::Selection(continuum::wall_law_level_names.pattern()),
                        "How the gas's state at a wall enters the wall laws (docs/models.md, Wall laws): "
                        "two_stream, the local n and T are the mixture of the arriving half-Maxwellian and the "
                        "stream the wall's rule returns (thermal, stochastic and smooth flat walls; the "
                        "others as maxwellian); maxwellian, one Maxwellian at the local T arrives.");
    }

    void parse_wall_law(ParameterHandler &prm, continuum::Steady1dSettings &s)
    {
      s.bottom.level = s.top.level = continuum::wall_law_level_names.value(prm.get("Wall law"));
    }

    void declare_walls_bed_impl(ParameterHandler &prm)
    {
      declare_wall_law(prm);
      prm.enter_subsection("Floor");
      prm.declare_entry("Kind", "vibrating", Patterns::Selection(continuum::wall_kind_names.pattern(
                          {continuum::WallModel::Kind::thermal, continuum::WallModel::Kind::vibrating, continuum::WallModel::Kind::vibrating_limit, continuum::WallModel::Kind::stochastic})),
                        "Energy input at y = 0: thermal wall at T_w; the seed's zero-amplitude vibrating wall "
                        "v' = -r_w v + (1 + r_w) A w cos(w t); vibrating_limit: the A -> 0 limit at fixed A w of a "
                        "floor moving as A (1 + sin(w t)), every bounce on it resolved (docs/models.md); the seed's "
                        "stochastic wall (thermal at (A w)^2/2).");
      prm.declare_entry("Temperature", "1", Patterns::Double(0), "T_w of a thermal floor (> 0).");
      prm.declare_entry("Amplitude", "0.1", Patterns::Double(0), "A of a vibrating or stochastic floor (> 0).");
      prm.declare_entry("Frequency", "20", Patterns::Double(0), "Angular frequency w of the floor (> 0).");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r_w of a vibrating floor (either kind), in (0, 1].");
      prm.leave_subsection();
      prm.enter_subsection("Lid");
      prm.declare_entry("Kind", "flat", Patterns::Selection(continuum::wall_kind_names.pattern(
                          {continuum::WallModel::Kind::flat, continuum::WallModel::Kind::open, continuum::WallModel::Kind::thermal})),
                        "flat: inelastic lid at y = Height; open: no lid, zero heat flux at y = Height (choose "
                        "Height well above the bed); thermal: a thermal wall at Temperature (a gas between two "
                        "thermal walls: the Fourier test of the local constitutive tests).");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r_w of a flat lid, in (0, 1].");
      prm.declare_entry("Temperature", "1", Patterns::Double(0), "T_w of a thermal lid (> 0).");
      prm.leave_subsection();
    }

    void declare_bed_section(ParameterHandler &prm)
    {
      prm.enter_subsection("Bed");
      prm.declare_entry("Height", "60", Patterns::Double(0), "Domain height H (> 0): the lid, or the top of the "
                        "domain for an open bed.");
      prm.declare_entry("Mass per width", "8", Patterns::Double(0),
                        "Particles per unit width, the integral of n over y (> 0); the particle scene's N / width.");
      prm.declare_entry("Acceleration", "0.1", Patterns::Double(0), "g > 0.");
      prm.declare_entry("Inclination", "90", Patterns::Double(0, 90),
                        "Tilt theta of the plane in degrees: effective gravity g sin(theta) (90: vertical).");
      prm.leave_subsection();
    }

    void declare_bed(ParameterHandler &prm)
    {
      declare_closure(prm, false);
      declare_bed_section(prm);
      declare_bed_walls(prm);
      declare_numerics(prm);
      declare_transient(prm);
    }


    void declare_channel(ParameterHandler &prm)
    {
      declare_closure(prm, false);
      prm.enter_subsection("Channel");
      prm.declare_entry("Height", "30", Patterns::Double(0), "Distance from the bumps to the lid (> 0).");
      prm.declare_entry("Mass per width", "10", Patterns::Double(0),
                        "Particles per unit length along the flow (> 0); the particle scene's N / length.");
      prm.declare_entry("Acceleration", "0.1", Patterns::Double(0), "g > 0.");
      prm.declare_entry("Inclination", "20", Patterns::Double(0, 90),
                        "Inclination phi in degrees: g_x = g sin(phi), g_y = -g cos(phi).");
      prm.leave_subsection();
      declare_channel_walls(prm);
      declare_numerics(prm);
      declare_transient(prm);
    }
  } // namespace

  namespace continuum_input
  {
    /// Section Bed (or Channel) of a 1D problem whose closure is parsed.
    void parse_bed_section(ParameterHandler &prm, const Check &check, continuum::Steady1dSettings &s)
    {
      const bool channel = s.problem == continuum::Steady1dSettings::Problem::inclined_channel;
      const std::string sec = channel ? "Channel" : "Bed";
      prm.enter_subsection(sec);
      s.height = check.positive(prm, sec + "/", "Height");
      s.mass_per_width = check.positive(prm, sec + "/", "Mass per width");
      s.gravity = check.positive(prm, sec + "/", "Acceleration");
      s.inclination_degrees = prm.get_double("Inclination");
      prm.leave_subsection();
      if (!channel && !(s.inclination_degrees > 0))
        check.fail("Bed/Inclination", "must be positive: a bed needs gravity across it");
      if (channel && !(s.inclination_degrees > 0 && s.inclination_degrees < 90))
        check.fail("Channel/Inclination", "must lie strictly between 0 and 90 degrees");
      const double nu_mean = s.mass_per_width / s.height * continuum::particle_volume(2, s.closure.diameter);
      if (!(nu_mean < continuum::maximum_solid_fraction(s.closure)))
        check.fail(sec + "/Mass per width", "gives a mean solid fraction " + std::to_string(nu_mean) +
                                              " at or above the closure's maximum");
    }

  } // namespace


  bool is_continuum_scene(const std::string &scene)
  {
    return continuum::continuum_scene_names.contains(scene);
  }

  void declare_continuum_scene(ParameterHandler &prm, const std::string &scene)
  {
    switch (continuum::continuum_scene_names.value(scene))
      {
        case continuum::ContinuumScene::homogeneous_0d:
          declare_homogeneous(prm);
          break;
        case continuum::ContinuumScene::vibrated_bed_1d:
          declare_bed(prm);
          break;
        case continuum::ContinuumScene::inclined_channel_1d:
          declare_channel(prm);
          break;
        case continuum::ContinuumScene::periodic_box:
          declare_periodic_box(prm);
          break;
        case continuum::ContinuumScene::vibrated_bed_navier_stokes:
          declare_bed_navier_stokes(prm);
          break;
      }
  }

  void run_continuum_scene(ParameterHandler &prm, const std::string &scene, const std::string &file,
                           const std::string &dir, const std::function<void()> &before_run)
  {
    const Check check{file};
    try
      {
        const continuum::ContinuumScene which = continuum::continuum_scene_names.value(scene);
        if (which == continuum::ContinuumScene::periodic_box ||
            which == continuum::ContinuumScene::vibrated_bed_navier_stokes)
          {
            run_navier_stokes_scene(prm, which, file, dir, before_run);
            return;
          }
        if (which == continuum::ContinuumScene::homogeneous_0d)
          {
            continuum::HomogeneousProblemSettings s;
            parse_homogeneous_state(prm, check, s.closure, s.packing_fraction, s.initial_temperature);
            prm.enter_subsection("Forcing");
            parse_bath(prm, check, s.bath, s.bath_temperature, s.damping_time);
            s.kick_interval = prm.get_double("Kick interval");
            prm.leave_subsection();
            prm.enter_subsection("Run");
            s.end_time = check.positive(prm, "Run/", "End time");
            s.output_interval = check.positive(prm, "Run/", "Output interval");
            s.relative_tolerance = check.positive(prm, "Run/", "Relative tolerance");
            s.absolute_tolerance = check.positive(prm, "Run/", "Absolute tolerance");
            prm.leave_subsection();
            before_run();
            continuum::run_homogeneous_problem(s, dir);
            return;
          }
        continuum::Steady1dSettings s;
        const bool channel = which == continuum::ContinuumScene::inclined_channel_1d;
        s.problem = channel ? continuum::Steady1dSettings::Problem::inclined_channel
                            : continuum::Steady1dSettings::Problem::vibrated_bed;
        s.closure = parse_closure(prm, check, 2);
        parse_bed_section(prm, check, s);
        if (channel)
          {
            parse_channel_walls(prm, file, "", s);
          }
        else
          {
            parse_bed_walls(prm, file, "", s);
          }
        parse_numerics(prm, check, s);
        prm.enter_subsection("Transient");
        const bool transient = prm.get_bool("Run");
        continuum::Transient1dSettings ts;
        ts.initial_temperature = check.positive(prm, "Transient/", "Initial temperature");
        ts.end_time = check.positive(prm, "Transient/", "End time");
        ts.output_interval = check.positive(prm, "Transient/", "Output interval");
        ts.relative_tolerance = check.positive(prm, "Transient/", "Relative tolerance");
        ts.maximum_residual_evaluations = prm.get_integer("Maximum residual evaluations");
        prm.leave_subsection();
        before_run();
        const continuum::Steady1dSolution sol = continuum::solve_steady_1d(s);
        JsonObject summary = continuum::write_steady_1d(s, sol, dir);
        if (transient)
          {
            ts.problem = s;
            const continuum::Transient1dSolution r = continuum::solve_transient_1d(ts);
            continuum::write_transient_1d(r, sol, summary, dir);
          }
        if (summary.text("message") != "converged")
          throw std::runtime_error("the steady solver did not converge: " + summary.text("message") +
                                   " (summary.json written)");
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file + ": " + e.what());
      }
  }

  void declare_bed_walls(ParameterHandler &prm) { declare_walls_bed_impl(prm); }

  void parse_bed_walls(ParameterHandler &prm, const std::string &file, const std::string &prefix,
                       continuum::Steady1dSettings &s)
  {
    const Check check{file, prefix};
    parse_wall_law(prm, s);
    prm.enter_subsection("Floor");
    s.bottom.kind = continuum::wall_kind_names.value(prm.get("Kind"));
    if (s.bottom.kind == continuum::WallModel::Kind::thermal)
      s.bottom.temperature = check.positive(prm, "Floor/", "Temperature");
    else
      {
        s.bottom.amplitude = check.positive(prm, "Floor/", "Amplitude");
        s.bottom.frequency = check.positive(prm, "Floor/", "Frequency");
      }
    s.bottom.restitution = check.positive(prm, "Floor/", "Restitution");
    prm.leave_subsection();
    prm.enter_subsection("Lid");
    s.top.kind = continuum::wall_kind_names.value(prm.get("Kind"));
    s.top.restitution = check.positive(prm, "Lid/", "Restitution");
    if (s.top.kind == continuum::WallModel::Kind::thermal)
      s.top.temperature = check.positive(prm, "Lid/", "Temperature");
    prm.leave_subsection();
  }

  void declare_channel_walls(ParameterHandler &prm)
  {
    declare_wall_law(prm);
    prm.enter_subsection("Floor");
    prm.declare_entry("Kind", "bumpy", Patterns::Selection(continuum::wall_kind_names.pattern({continuum::WallModel::Kind::bumpy, continuum::WallModel::Kind::flat})),
                      "bumpy: fixed disks (section Bumps); flat: a flat floor of normal restitution r_w and "
                      "tangential restitution r_t (v_t' = r_t v_t, r_t < 1 to take up the shear).");
    prm.declare_entry("Restitution", "0.8", Patterns::Double(0, 1), "r_w of a flat floor, in (0, 1].");
    prm.declare_entry("Tangential restitution", "0.5", Patterns::Double(0, 1),
                      "r_t of a flat floor, in [0, 1): the wall's traction is (1 - r_t) F u_s.");
    prm.leave_subsection();
    prm.enter_subsection("Bumps");
    prm.declare_entry("Diameter", "1", Patterns::Double(0), "Diameter d_w of the fixed disks (> 0).");
    prm.declare_entry("Spacing", "1", Patterns::Double(0), "Centre-to-centre spacing s of the bumps (> 0).");
    prm.declare_entry("Restitution", "0.8", Patterns::Double(0, 1), "r_w of the bumps, in (0, 1].");
    prm.leave_subsection();
    prm.enter_subsection("Lid");
    prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r_w of the flat, smooth lid, in (0, 1].");
    prm.leave_subsection();
  }

  void parse_channel_walls(ParameterHandler &prm, const std::string &file, const std::string &prefix,
                           continuum::Steady1dSettings &s)
  {
    const Check check{file, prefix};
    parse_wall_law(prm, s);
    prm.enter_subsection("Floor");
    const bool flat = prm.get("Kind") == "flat";
    if (flat)
      {
        s.bottom.kind = continuum::WallModel::Kind::flat;
        s.bottom.restitution = check.positive(prm, "Floor/", "Restitution");
        s.bottom.tangential = prm.get_double("Tangential restitution");
        if (!(s.bottom.tangential < 1.0))
          check.fail("Floor/Tangential restitution",
                     "= 1 makes a smooth floor, which takes up no shear: the channel has no steady flow");
      }
    prm.leave_subsection();
    if (!flat)
      {
        s.bottom.kind = continuum::WallModel::Kind::bumpy;
        prm.enter_subsection("Bumps");
        s.bottom.bump_diameter = check.positive(prm, "Bumps/", "Diameter");
        s.bottom.bump_spacing = check.positive(prm, "Bumps/", "Spacing");
        s.bottom.restitution = check.positive(prm, "Bumps/", "Restitution");
        prm.leave_subsection();
      }
    prm.enter_subsection("Lid");
    s.top.kind = continuum::WallModel::Kind::flat;
    s.top.restitution = check.positive(prm, "Lid/", "Restitution");
    prm.leave_subsection();
  }

  void declare_steady_numerics(ParameterHandler &prm) { declare_numerics(prm); }

  void parse_steady_numerics(ParameterHandler &prm, const std::string &file, const std::string &prefix,
                             continuum::Steady1dSettings &s)
  {
    parse_numerics(prm, Check{file, prefix}, s);
  }
} // namespace granscale::app
