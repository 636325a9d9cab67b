// Parameter declarations and checks for every scene; see input.h.
#include "app/input.h"

#include "app/input_continuum.h"
#include "app/prm_text.h"
#include "app/parameter_sections.h"

#include "common/files.h"
#include "common/json.h"
#include "common/kinetic_theory.h"
#include "common/provenance.h"
#include "continuum/scene_names.h"
#include "scenes/homogeneous_scene.h"
#include "particles/initial_state.h"
#include "scenes/double_well.h"
#include "scenes/walled_scene.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  namespace
  {
    /// deal.II messages span several lines; users get one.
    std::string one_line(const std::string &text)
    {
      std::string out;
      bool space = false;
      for (char c : text)
        {
          if (c == '\n' || c == '\t' || c == ' ')
            space = true;
          else
            {
              if (space && !out.empty())
                out += ' ';
              out += c;
              space = false;
            }
        }
      return out;
    }

    std::string deal_message(const dealii::ExceptionBase &e)
    {
      std::ostringstream info;
      e.print_info(info);
      return one_line(info.str());
    }

    /// Every declared subsection and entry of `prm`, as its Text output lists them.
    std::string declared_text(const ParameterHandler &prm)
    {
      std::ostringstream out;
      prm.print_parameters(out, ParameterHandler::Text);
      return out.str();
    }

    std::string selection(const std::vector<std::string> &names)
    {
      std::string s;
      for (const auto &n : names)
        s += (s.empty() ? "" : "|") + n;
      return s;
    }

    /// A checked value: `where` is "file: entry 'Section/Name'".
    using Checker = EntryCheck;

    /// The comma-separated positive numbers of the current subsection's `entry`; messages name
    /// `section` + entry.
    std::vector<double> parse_positive_list(ParameterHandler &prm, const std::string &entry, const Checker &check,
                                            const std::string &section)
    {
      std::vector<double> values;
      for (const std::string &item : dealii::Utilities::split_string_list(prm.get(entry)))
        if (!item.empty())
          {
            const double w = std::stod(item);
            if (!(w > 0))
              check.fail(section + entry, "must be positive (one is " + format(w) + ")");
            values.push_back(w);
          }
      return values;
    }

    /// The comma-separated positive widths of the current subsection's 'Widths' entry.
    std::vector<double> parse_widths(ParameterHandler &prm, const Checker &check)
    {
      return parse_positive_list(prm, "Widths", check, "Coarse graining/");
    }

    void declare_common(ParameterHandler &prm)
    {
      prm.declare_entry("Scene", scenes::homogeneous_scene_names.name(scenes::HomogeneousScene::driven), Patterns::Selection(selection(scene_names())),
                        "Which scene to run. homogeneous_cooling: free cooling of a periodic gas (Haff's law). "
                        "homogeneous_driven: the seed paper's randomly driven gas in a Kramers bath. "
                        "dlk_thermal_wall: the Du-Li-Kadanoff 1D gas between a thermal and a reflecting wall. "
                        "vibrated_bed: a bed under gravity on a driving floor below a flat lid. "
                        "double_well: two inelastic rods in a double-well potential with a Langevin bath. "
                        "inclined_channel: 2D flow down a tilted channel with a bumpy floor and a flat lid. "
                        "Continuum model (granular Navier-Stokes): homogeneous_0d: the homogeneous gas, free or "
                        "in a Kramers bath (ARKODE); vibrated_bed_1d: steady profiles of a bed; "
                        "inclined_channel_1d: steady fully developed channel flow (deal.II, KINSOL); "
                        "periodic_box: 2D or 3D Navier-Stokes in a periodic box, a seeded mode against the linear "
                        "stability of the cooling state (deal.II with p4est and PETSc, IDA; mpirun -np K runs one "
                        "field on K ranks); vibrated_bed_navier_stokes: the bed of vibrated_bed_1d in 2D at a finite "
                        "width from its 1D steady profile, its convection rolls and lateral profiles.");
      prm.declare_entry("Output directory", "output", Patterns::Anything(),
                        "Directory for summary.json, output.h5, parameters.prm and checkpoints; "
                        "overridden by --output on the command line.");
    }

    void declare_homogeneous(ParameterHandler &prm, bool driven)
    {
      prm.declare_entry("Dimension", "2", Patterns::Integer(1, 3),
                        "Spatial dimension: 1 (rods), 2 (disks) or 3 (spheres).");
      prm.enter_subsection("Particles");
      ParticlesSection::declare(prm, {"1000", "1", "0"});
      prm.declare_entry("Packing fraction", "0.1", Patterns::Double(0, 1),
                        "Solid fraction nu = N V_d(sigma) / L^d, below close packing "
                        "(1 in 1D, 0.9069 in 2D, 0.7405 in 3D). The box is a periodic cube.");
      prm.declare_entry("Initial placement", "auto", Patterns::Selection(scenes::placement_names.pattern()),
                        "random: random sequential addition (exact uniform gaps in 1D); lattice: random subset of "
                        "the densest fitting lattice sites; auto: random up to packing 0.4 (2D) or 0.25 (3D), "
                        "lattice above, always random in 1D.");
      prm.declare_entry("Melting collisions per particle", "10", Patterns::Double(0),
                        "Elastic collisions per particle run before t = 0 to destroy the initial structure; the "
                        "velocities are then drawn afresh. 0 skips melting.");
      prm.leave_subsection();
      if (driven)
        {
          prm.enter_subsection("Bath");
          prm.declare_entry("Temperature", "1", Patterns::Double(0), "Bath temperature T_b > 0.");
          prm.declare_entry("Damping time", "100", Patterns::Double(0),
                            "Damping (decorrelation) time tau_b > 0 of the Kramers bath.");
          prm.declare_entry("Kick interval", "0", Patterns::Double(0),
                            "The bath acts as exact Ornstein-Uhlenbeck kicks every dt_kick, with free flights "
                            "and exact collisions between them. 0: the measured rule dt_kick = 0.02 sqrt(tau_b "
                            "t_mft), at most t_mft and tau_b / 4 (t_mft the Enskog mean free time at T_b), whose "
                            "splitting error was at most 0.4 % in T_g and 0.004 in a2 from tau_b = 0.05 to 100 "
                            "(docs/performance.md); > 0: this interval.");
          prm.leave_subsection();
        }
      prm.enter_subsection("Run");
      RunSection::declare(prm, {"100", "0"});
      SamplingEntries::declare(prm, "1");
      prm.leave_subsection();
      prm.enter_subsection("Statistics");
      prm.declare_entry("Cluster cells", "0", Patterns::Integer(0, 10000),
                        "Cells per side M^(1/d) for the cluster-mass distribution P(m) and the local temperature "
                        "T_g(m) of every sample (0: off). summary.json: cluster_mass_*, beta.");
      prm.declare_entry("Fourier modes", "false", Patterns::Bool(),
                        "homogeneous_cooling: record the lowest density, momentum and energy Fourier modes of every "
                        "sample (output.h5 /timeseries/fourier_modes; 2 d sines and cosines per particle and sample), "
                        "the input of the hcs_instability study.");
      CorrelationEntries::declare(prm, {"0", "16", "the correlation integral C(R)",
                                        "0: off; keep it well below the box: the cost per sample grows with the "
                                        "pairs within it. summary.json: d2, d2_error",
                                        "4 sigma, beyond the strongest pair correlations", "half the largest radius"});
      prm.leave_subsection();
      prm.enter_subsection("Coarse graining");
      prm.declare_entry("Widths", "", Patterns::List(Patterns::Double(0)),
                        "Kernel widths w (standard deviations, > 0), comma separated, for the pressure, temperature "
                        "and density against resolution (grid coarse-graining of every sample window; dimensions "
                        "2 and 3); empty: off. summary.json: pressure_mass_*, pressure_plateau*; output.h5 "
                        "/resolution.");
      prm.declare_entry("Kernel", "gaussian", Patterns::Selection(coupling::kernel_names.pattern()), "Kernel shape.");
      prm.declare_entry("Cells", "0", Patterns::Integer(0, 4096),
                        "Grid cells per side (0: box / (smallest width / 2)). The cost per sample is cells^d times "
                        "the kernel's reach in cells, per width.");
      prm.declare_entry("Field output", "false", Patterns::Bool(),
                        "Write the grid fields (density, velocity, temperature, pressure) of every width to output.h5 "
                        "/fields: production mean with block errors and the last window alone (not kept in "
                        "checkpoints: a restarted run writes the windows after its restart).");
      prm.declare_entry("Slab fields", "false", Patterns::Bool(),
                        "Also coarse-grain with one resolved direction: profiles across the last axis (periodic), "
                        "averaged over the others, at every width, from flights and collisions of the production "
                        "windows in 10 blocks; output.h5 /coarse_grained as in the walled scenes (kept in "
                        "checkpoints).");
      prm.leave_subsection();
    }

    /// The Particles and Run sections the walled scenes share; `defaults`
    /// holds the scene's default N, r, t_c, end time, transient, profile bin.
    struct WalledDefaults
    {
      const char *n, *restitution, *collapse_time, *end_time, *transient, *bin;
    };

    void declare_slab_coarse_graining(ParameterHandler &prm);

    void declare_walled_particles(ParameterHandler &prm, const WalledDefaults &d)
    {
      prm.enter_subsection("Particles");
      ParticlesSection::declare(prm, {d.n, d.restitution, d.collapse_time});
      prm.leave_subsection();
    }

    void declare_walled_run(ParameterHandler &prm, const WalledDefaults &d)
    {
      prm.enter_subsection("Run");
      RunSection::declare(prm, {d.end_time, d.transient});
      SamplingEntries::declare(prm, "2");
      prm.declare_entry("Profile bin", d.bin, Patterns::Double(0),
                        "Width of the bins of the profiles along the walled axis (> 0).");
      prm.leave_subsection();
      declare_slab_coarse_graining(prm);
      prm.enter_subsection("Statistics");
      prm.declare_entry("Slab positions", "", Patterns::List(Patterns::Double(0)),
                        "Heights y of the slabs of the seed's slab-conditioned correlation integral C_dy(y, R), "
                        "comma separated (empty: off; dimensions 2 and 3). summary.json: slab_d2 per slab; "
                        "output.h5 /statistics/slab_correlation.");
      prm.declare_entry("Slab thickness", "2", Patterns::Double(0),
                        "Thickness dy of each slab (> 0, below half the height): pairs with both points in it.");
      CorrelationEntries::declare(prm, {"8", "12", "C_dy and of the global C(R)", "at most a third of the periodic width",
                                        "2 sigma", "the largest radius"});
      prm.declare_entry("Velocity slab width", "0", Patterns::Double(0),
                        "Velocity distributions per slab of this width along the walled axis, rescaled by each "
                        "slab's mean velocity and temperature in every sample, with tail fits (0: off). "
                        "summary.json: tail_exponent_slabs, tail_*_pooled; output.h5 /statistics/velocity_slabs.");
      prm.declare_entry("Lateral modes", "0", Patterns::Integer(0, 256),
                        "Convection rolls: the lateral Fourier modes m = 1..this (k = 2 pi m / width, along the "
                        "first axis) of the walled velocity component in slabs of Lateral mode slab, their mean "
                        "power over the production samples beyond the particles' own noise, and the roll "
                        "amplitude per slab and mode (0: off). summary.json: lateral_roll_*; output.h5 "
                        "/lateral_modes.");
      prm.declare_entry("Lateral mode slab", "2", Patterns::Double(0),
                        "Height of the slabs of Lateral modes along the walled axis (> 0).");
      prm.declare_entry("Cluster box size", "0", Patterns::Double(0),
                        "Side of the boxes of the seed's cluster-mass distribution P(m) and local temperature "
                        "T_g(m) (rounded to a whole number of boxes per axis; 0: off). Boxes form rows across the "
                        "walls; P(m) is compared with the mixture of the rows' Poisson laws and T_g(m) is also "
                        "given relative to each row's temperature. summary.json: cluster_mass_*, beta, "
                        "beta_relative; output.h5 /statistics.");
      prm.declare_entry("Global correlation", "false", Patterns::Bool(),
                        "The correlation integral C(R) over the whole domain (walls not periodic) with the radii "
                        "and fit range above, and its slope d2. summary.json: d2, d2_error; output.h5 "
                        "/statistics/correlation_*.");
      prm.leave_subsection();
    }

    void declare_slab_coarse_graining(ParameterHandler &prm)
    {
      prm.enter_subsection("Coarse graining");
      prm.declare_entry("Widths", "", Patterns::List(Patterns::Double(0)),
                        "Kernel widths w (standard deviations, > 0) of the streaming coarse-graining across the "
                        "walled axis, comma separated, e.g. 0.5, 1, 2, 5; empty: off. Flights, collisions and wall "
                        "hits of the production windows, fields per width in output.h5 /coarse_grained.");
      prm.declare_entry("Kernel", "gaussian", Patterns::Selection(coupling::kernel_names.pattern()),
                        "Kernel shape: gaussian (truncated at 3 sigma, renormalised), lucy, heaviside.");
      prm.declare_entry("Bin", "0", Patterns::Double(0),
                        "Fine bin of the deposits (>= 0; 0: the smallest width / 5). The resolution is that of a "
                        "kernel of variance w^2 + bin^2/6.");
      prm.declare_entry("Blocks", "10", Patterns::Integer(2, 1000),
                        "Blocks of production windows for the standard errors of the fields (2 to 1000).");
      prm.declare_entry("Grid cell size", "0", Patterns::Double(0),
                        "Also coarse-grain on a grid, every direction resolved (dimensions 2 and 3): the cell side "
                        "(at most the smallest width / 2 for 1 % resolution); 0: off. The grid extends beyond the "
                        "walls by the widest kernel's reach; output.h5 /fields (mean, block errors, traction).");
      prm.leave_subsection();
    }

    void parse_walled_particles(ParameterHandler &prm, const Checker &check, scenes::WalledSceneSettings &s)
    {
      prm.enter_subsection("Particles");
      ParticlesSection::parse(prm, check, s);
      prm.leave_subsection();
    }

    void parse_slab_cg(ParameterHandler &prm, const Checker &check, scenes::WalledSceneSettings &s)
    {
      prm.enter_subsection("Coarse graining");
      s.cg_widths = parse_widths(prm, check);
      s.cg_kernel = coupling::kernel_names.value(prm.get("Kernel"));
      s.cg_bin = prm.get_double("Bin");
      s.cg_blocks = prm.get_integer("Blocks");
      s.cg_grid = prm.get_double("Grid cell size");
      prm.leave_subsection();
      if (s.cg_grid > 0 && s.cg_widths.empty())
        check.fail("Coarse graining/Grid cell size", "needs at least one width in 'Coarse graining/Widths'");
      if (s.cg_grid > 0 && s.dimension < 2)
        check.fail("Coarse graining/Grid cell size", "needs dimension 2 or 3 (a 1D scene has its slabs)");
    }

    /// The walled scenes' counterpart of check_event_budget: Enskog collisions at the mean density
    /// and the hottest temperature the walls can give (a thermal wall's T_w, a vibrating floor's
    /// (A w)^2, the initial temperature) over the run; more than 1e12 events is refused up front.
    void check_walled_event_budget(const Checker &check, const scenes::WalledSceneSettings &s)
    {
      using particles::Wall;
      double hottest = s.initial_temperature;
      const char *entry = "Particles/Initial temperature";
      for (const Wall *w : {&s.bottom, &s.top})
        {
          const bool floor = w == &s.bottom;
          if (w->kind == Wall::Kind::thermal && w->temperature > hottest)
            {
              hottest = w->temperature;
              entry = floor ? "Floor/Temperature" : "Lid/Temperature";
            }
          const bool moving = w->kind == Wall::Kind::vibrating || w->kind == Wall::Kind::sinusoidal ||
                              w->kind == Wall::Kind::vibrating_limit;
          const double v = w->amplitude * w->frequency;
          if (moving && v * v > hottest)
            {
              hottest = v * v;
              entry = "Floor/Amplitude";
            }
        }
      const double cross = s.dimension > 1 ? std::pow(s.width, s.dimension - 1) : 1.0;
      const double n = s.n / (cross * (s.height - s.diameter));
      const double nu = std::min(n * particles::particle_volume(s.dimension, s.diameter), 0.5);
      const double collisions =
        0.5 * s.n * kinetic_theory::collision_frequency(s.dimension, n, nu, hottest, s.diameter) * s.end_time;
      if (!(collisions <= 1e12))
        check.fail(entry, "gives the gas a temperature scale of " + format(hottest) + ": about " + format(collisions) +
                            " collisions up to Run/End time = " + format(s.end_time) +
                            "; at most 1e12 can be simulated");
    }

    void parse_walled_run(ParameterHandler &prm, const Checker &check, scenes::WalledSceneSettings &s)
    {
      prm.enter_subsection("Run");
      RunSection::parse(prm, check, s);
      SamplingEntries::parse(prm, check, s.end_time, s);
      s.profile_bin = prm.get_double("Profile bin");
      prm.leave_subsection();
      check.positive("Run/Profile bin", s.profile_bin);
      parse_slab_cg(prm, check, s);
      prm.enter_subsection("Statistics");
      s.slab_positions = parse_positive_list(prm, "Slab positions", check, "Statistics/");
      s.slab_thickness = prm.get_double("Slab thickness");
      CorrelationEntries::parse(prm, s.correlation);
      s.velocity_slab = prm.get_double("Velocity slab width");
      s.lateral_modes = prm.get_integer("Lateral modes");
      s.lateral_slab = prm.get_double("Lateral mode slab");
      if (s.lateral_modes > 0)
        check.positive("Statistics/Lateral mode slab", s.lateral_slab);
      s.cluster_box = prm.get_double("Cluster box size");
      s.global_correlation = prm.get_bool("Global correlation");
      prm.leave_subsection();
      if (s.cluster_box > 0 && s.cluster_box > s.height)
        check.fail("Statistics/Cluster box size", "= " + format(s.cluster_box) + " exceeds the height " +
                                                    format(s.height));
      if (s.cluster_box > 0 && s.dimension > 1 && s.cluster_box > s.width)
        check.fail("Statistics/Cluster box size", "= " + format(s.cluster_box) + " exceeds the periodic width " +
                                                    format(s.width));
      if (s.global_correlation)
        {
          if (!(s.correlation.r_min > 0) || !(s.correlation.r_max > s.correlation.r_min))
            check.fail("Statistics/Correlation radius max", "must exceed 'Correlation radius min' > 0");
          if (s.dimension > 1 && s.correlation.r_max > s.width / 3.0)
            check.fail("Statistics/Correlation radius max", "= " + format(s.correlation.r_max) +
                                                              " exceeds a third of the periodic width " + format(s.width));
        }
      if (!s.slab_positions.empty())
        {
          if (s.dimension < 2)
            check.fail("Statistics/Slab positions", "needs dimension 2 or 3");
          if (!(s.slab_thickness > 0) || !(s.slab_thickness < 0.5 * s.height))
            check.fail("Statistics/Slab thickness", "= " + format(s.slab_thickness) + " must lie in (0, height/2 = " +
                                                      format(0.5 * s.height) + ")");
          for (double y : s.slab_positions)
            if (!(y > 0 && y < s.height))
              check.fail("Statistics/Slab positions", "has " + format(y) + ", outside (0, " + format(s.height) + ")");
          if (!(s.correlation.r_min > 0) || !(s.correlation.r_max > s.correlation.r_min))
            check.fail("Statistics/Correlation radius max", "must exceed 'Correlation radius min' > 0");
          if (s.correlation.r_max > s.width / 3.0)
            check.fail("Statistics/Correlation radius max", "= " + format(s.correlation.r_max) +
                                                              " exceeds a third of the periodic width " + format(s.width));
        }
      check_walled_event_budget(check, s);
    }

    void declare_channel(ParameterHandler &prm)
    {
      const WalledDefaults d{"200", "0.9", "1e-4", "3000", "1000", "1"};
      declare_walled_particles(prm, d);
      prm.enter_subsection("Box");
      prm.declare_entry("Length", "20", Patterns::Double(0),
                        "Periodic length along the flow; a whole number of bump spacings (bumpy floor).");
      prm.declare_entry("Height", "30", Patterns::Double(0), "Distance from the floor plane (through the bump centres, for bumps) to the lid.");
      prm.leave_subsection();
      prm.enter_subsection("Gravity");
      prm.declare_entry("Acceleration", "0.1", Patterns::Double(0), "g >= 0.");
      prm.declare_entry("Inclination", "20", Patterns::Double(0, 90),
                        "Tilt phi of the channel in degrees: g_x = g sin(phi) along the flow, g_y = -g cos(phi).");
      prm.leave_subsection();
      prm.enter_subsection("Floor");
      prm.declare_entry("Kind", "bumpy", Patterns::Selection("bumpy|flat"),
                        "bumpy: fixed disks centred on the floor plane (they take up along-flow momentum by "
                        "their shape); flat: a plane with normal restitution r_w and tangential restitution r_t "
                        "(v_t' = r_t v_t; with r_t = 1 it cannot hold the flow back; the Bump entries do not apply).");
      prm.declare_entry("Bump diameter", "1", Patterns::Double(0), "Diameter of the fixed disks (> 0).");
      prm.declare_entry("Bump spacing", "1", Patterns::Double(0),
                        "Distance of the fixed disks; small enough that no particle falls between them.");
      prm.declare_entry("Restitution", "0.8", Patterns::Double(0, 1), "r_w of the bumps or of the flat floor, in (0, 1].");
      prm.declare_entry("Tangential restitution", "1", Patterns::Double(0, 1),
                        "Flat floor only: r_t in [0, 1], v_t' = r_t v_t at each hit.");
      prm.leave_subsection();
      prm.enter_subsection("Lid");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r_w of the flat lid, in (0, 1].");
      prm.declare_entry("Tangential restitution", "1", Patterns::Double(0, 1),
                        "r_t of the lid in [0, 1], v_t' = r_t v_t at each hit (1: smooth).");
      prm.leave_subsection();
      declare_walled_run(prm, d);
    }

    scenes::WalledSceneSettings parse_channel(ParameterHandler &prm, const std::string &file)
    {
      using particles::Wall;
      Checker check{file};
      scenes::WalledSceneSettings s;
      s.scene = scenes::WalledScene::inclined_channel;
      s.dimension = 2;
      parse_walled_particles(prm, check, s);
      prm.enter_subsection("Box");
      s.width = prm.get_double("Length");
      s.height = prm.get_double("Height");
      prm.leave_subsection();
      prm.enter_subsection("Gravity");
      const double g = prm.get_double("Acceleration"), phi = prm.get_double("Inclination") * M_PI / 180.0;
      prm.leave_subsection();
      s.gravity = g * std::cos(phi);
      s.gravity_along = g * std::sin(phi);
      prm.enter_subsection("Floor");
      const bool bumpy = prm.get("Kind") == "bumpy";
      const double r_floor = prm.get_double("Restitution");
      s.bottom = bumpy ? Wall::bumpy(r_floor, prm.get_double("Bump diameter"), prm.get_double("Bump spacing"))
                       : Wall::flat(r_floor);
      s.bottom.tangential = prm.get_double("Tangential restitution");
      prm.leave_subsection();
      check.positive("Floor/Restitution", s.bottom.restitution);
      if (bumpy && s.bottom.tangential != 1.0)
        check.fail("Floor/Tangential restitution", "applies to Floor/Kind = flat only (bumps act along the line of "
                                                   "centres)");
      double reach = 0.0; // a flat floor is the plane y = 0
      if (bumpy)
        {
          check.positive("Floor/Bump diameter", s.bottom.bump_diameter);
          check.positive("Floor/Bump spacing", s.bottom.spacing);
          if (!particles::bump_spacing_divides(s.bottom, s.width))
            check.fail("Floor/Bump spacing",
                       "= " + format(s.bottom.spacing) + " must divide Box/Length = " + format(s.width));
          reach = particles::bump_reach(s.bottom, s.diameter);
          const double widest = particles::widest_bump_spacing(s.bottom, s.diameter);
          if (s.bottom.spacing > widest)
            check.fail("Floor/Bump spacing", "= " + format(s.bottom.spacing) +
                                               " lets particles fall between the bumps; at most " + format(widest));
        }
      if (s.width < 3 * s.diameter)
        check.fail("Box/Length", "= " + format(s.width) + " must be at least 3 diameters");
      if (s.height <= reach + s.diameter)
        check.fail("Box/Height", "= " + format(s.height) + " leaves no room above the bumps");
      const double packing = s.n * particles::particle_volume(2, s.diameter) / (s.width * (s.height - reach - s.diameter));
      if (packing >= particles::close_packing_fraction(2))
        check.fail("Particles/Number of particles", "= " + std::to_string(s.n) + " particles do not fit into the channel");
      prm.enter_subsection("Lid");
      s.top = Wall::flat(prm.get_double("Restitution"), prm.get_double("Tangential restitution"));
      prm.leave_subsection();
      check.positive("Lid/Restitution", s.top.restitution);
      parse_walled_run(prm, check, s);
      return s;
    }

    void declare_walled(ParameterHandler &prm, bool bed)
    {
      if (bed)
        prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "Spatial dimension: 2 (disks) or 3 (spheres).");
      const WalledDefaults d = bed ? WalledDefaults{"500", "0.9", "1e-6", "1000", "200", "1"}
                                   : WalledDefaults{"20", "0.95", "1e-6", "100000", "5000", "5"};
      declare_walled_particles(prm, d);
      prm.enter_subsection("Box");
      if (bed)
        prm.declare_entry("Width", "20", Patterns::Double(0),
                          "Periodic extent of each horizontal axis, at least 3 diameters.");
      prm.declare_entry(bed ? "Height" : "Length", bed ? "50" : "200", Patterns::Double(0),
                        bed ? "Distance from the floor to the lid." : "Length L of the segment [0, L].");
      prm.leave_subsection();
      if (bed)
        {
          prm.enter_subsection("Gravity");
          prm.declare_entry("Acceleration", "1", Patterns::Double(0), "g >= 0.");
          prm.declare_entry("Inclination", "90", Patterns::Double(0, 90),
                            "Angle theta in degrees of the bed's plane to the horizontal: the effective gravity "
                            "along -y is g sin(theta) (90: upright).");
          prm.leave_subsection();
          prm.enter_subsection("Floor");
          prm.declare_entry("Kind", "vibrating",
                            Patterns::Selection("thermal|vibrating|vibrating_limit|sinusoidal|stochastic"),
                            "thermal: flux-weighted Maxwellian at Temperature. vibrating: the seed's zero-amplitude "
                            "wall v_n' = -r_w v_n + (1 + r_w) A w cos(w t). vibrating_limit: the A -> 0 limit at "
                            "fixed A w of the moving floor (random arrival phase, the bounces on the moving floor "
                            "resolved exactly; the seed's rule is not this limit). sinusoidal: a floor that moves, at "
                            "height A (1 + sin(w t)), hit at the true contact. stochastic: the seed's stochastic wall, "
                            "a thermal wall at T_w = (A w)^2 / 2.");
          prm.declare_entry("Temperature", "1", Patterns::Double(0), "T_w of a thermal floor (> 0).");
          prm.declare_entry("Amplitude", "0.1", Patterns::Double(0), "A of a vibrating or stochastic floor (> 0).");
          prm.declare_entry("Frequency", "10", Patterns::Double(0),
                            "Angular frequency w of a vibrating or stochastic floor (> 0).");
          prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r_w of a vibrating floor, in (0, 1].");
          prm.leave_subsection();
          prm.enter_subsection("Lid");
          prm.declare_entry("Kind", "flat", Patterns::Selection("flat|open|thermal"),
                            "flat: an inelastic lid at Height. open: an open top, modelled by a specular lid at "
                            "Height that should be out of reach (summary.json counts its hits in lid_hits; choose "
                            "Height so that they are few). thermal: a thermal wall at Temperature (a gas between "
                            "two thermal walls).");
          prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1),
                            "r_w of a flat lid, in (0, 1].");
          prm.declare_entry("Temperature", "1", Patterns::Double(0), "T_w of a thermal lid (> 0).");
          prm.leave_subsection();
        }
      else
        {
          prm.enter_subsection("Thermal wall");
          prm.declare_entry("Temperature", "1", Patterns::Double(0),
                            "T_w of the thermal wall at x = 0 (> 0); the wall at x = L reflects elastically.");
          prm.declare_entry("Rule", "flux_weighted", Patterns::Selection(particles::thermal_rule_names.pattern()),
                            "How the wall draws a leaving rod's speed u. flux_weighted: P(u) = (u / T_w) exp(-u^2 / "
                            "2 T_w), the flux of a Maxwellian at T_w (a thermostat at T_w). gaussian: |xi| "
                            "sqrt(T_w), xi standard normal, the rule of the Du-Li-Kadanoff paper and the seed "
                            "(docs/models.md: what each does to the energy concentration).");
          prm.leave_subsection();
        }
      declare_walled_run(prm, d);
    }

    void declare_double_well(ParameterHandler &prm)
    {
      prm.enter_subsection("Potential");
      prm.declare_entry("a", "0.5", Patterns::Double(0), "U(x) = -a x^2/2 + b x^4/4: a > 0.");
      prm.declare_entry("b", "0.01", Patterns::Double(0), "b > 0; the minima are at +-sqrt(a/b), the barrier a^2/4b.");
      prm.leave_subsection();
      prm.enter_subsection("Rods");
      prm.declare_entry("Length", "0.1", Patterns::Double(0), "Rod length d > 0.");
      prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r in (0, 1].");
      prm.declare_entry("Start", "separate_wells", Patterns::Selection(scenes::double_well_start_names.pattern()),
                        "Where the rods start, at rest: separate_wells (one in each, the seed's set-up) or same_well "
                        "(both in the right well, in contact: a same-well state that lasts where the barrier is "
                        "high against T_b).");
      prm.leave_subsection();
      prm.enter_subsection("Bath");
      prm.declare_entry("Friction", "0.1", Patterns::Double(0), "gamma > 0.");
      prm.declare_entry("Temperature", "4", Patterns::Double(0), "T_b > 0.");
      prm.leave_subsection();
      prm.enter_subsection("Run");
      RunSection::declare(prm, {"100000", "100"});
      prm.declare_entry("Time step", "0.01", Patterns::Double(0), "BAOAB step h > 0 (omega_min = sqrt(2a) sets the scale).");
      prm.declare_entry("Hysteresis", "0.5", Patterns::Double(0, 1),
                        "A rod changes well when |x| passes this fraction of sqrt(a/b), in (0, 1).");
      prm.leave_subsection();
    }

    scenes::DoubleWellSettings parse_double_well(ParameterHandler &prm, const std::string &file)
    {
      Checker check{file};
      scenes::DoubleWellSettings s;
      prm.enter_subsection("Potential");
      s.a = prm.get_double("a");
      s.b = prm.get_double("b");
      prm.leave_subsection();
      prm.enter_subsection("Rods");
      s.length = prm.get_double("Length");
      s.restitution = prm.get_double("Restitution");
      s.start = scenes::double_well_start_names.value(prm.get("Start"));
      prm.leave_subsection();
      prm.enter_subsection("Bath");
      s.friction = prm.get_double("Friction");
      s.bath_temperature = prm.get_double("Temperature");
      prm.leave_subsection();
      prm.enter_subsection("Run");
      RunSection::parse(prm, check, s);
      s.time_step = prm.get_double("Time step");
      s.hysteresis = prm.get_double("Hysteresis");
      prm.leave_subsection();
      check.positive("Potential/a", s.a);
      check.positive("Potential/b", s.b);
      check.positive("Rods/Length", s.length);
      check.positive("Rods/Restitution", s.restitution);
      check.positive("Bath/Friction", s.friction);
      check.positive("Bath/Temperature", s.bath_temperature);
      check.positive("Run/Time step", s.time_step);
      check.positive("Run/Hysteresis", s.hysteresis);
      if (s.hysteresis >= 1.0)
        check.fail("Run/Hysteresis", "= " + format(s.hysteresis) + " must be below 1");
      if (s.length >= 2.0 * std::sqrt(s.a / s.b))
        check.fail("Rods/Length", "= " + format(s.length) + " does not fit two rods into the wells (2 sqrt(a/b) = " +
                                    format(2.0 * std::sqrt(s.a / s.b)) + ")");
      return s;
    }

    /// Which runner and which parameter sections a scene name stands for.
    enum class Family
    {
      homogeneous,
      walled,
      channel,
      double_well,
      continuum
    };
    Family family(const std::string &scene)
    {
      if (scenes::homogeneous_scene_names.contains(scene))
        return Family::homogeneous;
      if (scene == scenes::walled_scene_names.name(scenes::WalledScene::inclined_channel))
        return Family::channel;
      if (scenes::walled_scene_names.contains(scene))
        return Family::walled;
      if (scene == scenes::double_well_scene_name)
        return Family::double_well;
      if (is_continuum_scene(scene))
        return Family::continuum;
      throw InputError("unknown scene '" + scene + "'; allowed: " + selection(scene_names()));
    }

    void declare_scene(ParameterHandler &prm, const std::string &scene)
    {
      declare_common(prm);
      switch (family(scene))
        {
          case Family::homogeneous:
            declare_homogeneous(prm, scenes::homogeneous_scene_names.value(scene) == scenes::HomogeneousScene::driven);
            break;
          case Family::walled:
            declare_walled(prm, scenes::walled_scene_names.value(scene) == scenes::WalledScene::vibrated_bed);
            break;
          case Family::channel:
            declare_channel(prm);
            break;
          case Family::double_well:
            declare_double_well(prm);
            break;
          case Family::continuum:
            declare_continuum_scene(prm, scene);
            break;
        }
    }

    /// A run that would take more events than any machine can do (more than 1e12: days at the
    /// engine's 1e6-1e7 events per second) is refused before it starts, with the estimate, instead of
    /// seeming to hang: Enskog collisions at the hottest temperature the gas is given, the bath's
    /// kicks, and the melting's collisions and the kicks during it (at the bath's temperature once it
    /// has acted for a damping time).
    void check_event_budget(const Checker &check, const scenes::HomogeneousSceneSettings &s)
    {
      constexpr double budget = 1e12;
      const double volume = s.n * particles::particle_volume(s.dimension, s.diameter) / s.packing_fraction;
      const double n = s.n / volume;
      const auto omega = [&](double T) {
        return kinetic_theory::collision_frequency(s.dimension, n, s.packing_fraction, T, s.diameter);
      };
      const bool driven = s.scene == scenes::HomogeneousScene::driven;
      const double hottest = driven ? std::max(s.initial_temperature, s.bath_temperature) : s.initial_temperature;
      const double kick = driven ? scenes::bath_kick_interval(s) : 0.0;
      const double collisions = 0.5 * s.n * omega(hottest) * s.end_time;
      const double kicks = driven ? s.n * s.end_time / kick : 0.0;
      if (!(collisions + kicks <= budget))
        check.fail("Run/End time", "= " + format(s.end_time) + " asks for about " + format(collisions + kicks) +
                                     " events (" + format(collisions) + " collisions at T = " + format(hottest) +
                                     (driven ? ", " + format(kicks) + " bath kicks every " + format(kick) : "") +
                                     "); at most 1e12 can be simulated");
      if (s.melting_collisions > 0 && s.n > 1)
        {
          // the bath heats (or cools) the melting gas to T_b within a damping time
          const double melting_time = s.melting_collisions / omega(hottest) + (driven ? s.damping_time : 0.0);
          const double events = 0.5 * s.n * s.melting_collisions + (driven ? s.n * melting_time / kick : 0.0);
          if (!(events <= budget && std::isfinite(melting_time)))
            check.fail("Particles/Melting collisions per particle",
                       "= " + format(s.melting_collisions) + ": melting this gas takes about " + format(events) +
                         " events (its mean free time at T = " + format(hottest) + " is " + format(1.0 / omega(hottest)) +
                         "); at most 1e12 can be simulated: set it to 0 for a gas that collides this rarely");
        }
    }

    scenes::HomogeneousSceneSettings parse_homogeneous(ParameterHandler &prm, const std::string &file)
    {
      Checker check{file};
      scenes::HomogeneousSceneSettings s;
      s.scene = scenes::homogeneous_scene_names.value(prm.get("Scene"));
      s.dimension = prm.get_integer("Dimension");
      prm.enter_subsection("Particles");
      ParticlesSection::parse(prm, check, s);
      s.packing_fraction = prm.get_double("Packing fraction");
      s.placement = scenes::placement_names.value(prm.get("Initial placement"));
      s.melting_collisions = prm.get_double("Melting collisions per particle");
      prm.leave_subsection();
      if (s.scene == scenes::HomogeneousScene::driven)
        {
          prm.enter_subsection("Bath");
          s.bath_temperature = prm.get_double("Temperature");
          s.damping_time = prm.get_double("Damping time");
          s.kick_interval = prm.get_double("Kick interval");
          prm.leave_subsection();
          check.positive("Bath/Temperature", s.bath_temperature);
          check.positive("Bath/Damping time", s.damping_time);
        }
      prm.enter_subsection("Run");
      RunSection::parse(prm, check, s);
      SamplingEntries::parse(prm, check, s.end_time, s);
      prm.leave_subsection();
      prm.enter_subsection("Coarse graining");
      s.cg_widths = parse_widths(prm, check);
      s.cg_kernel = coupling::kernel_names.value(prm.get("Kernel"));
      s.cg_cells = prm.get_integer("Cells");
      s.cg_fields = prm.get_bool("Field output");
      s.cg_slabs = prm.get_bool("Slab fields");
      prm.leave_subsection();
      if (s.cg_slabs && s.cg_widths.empty())
        check.fail("Coarse graining/Slab fields", "needs at least one width in 'Coarse graining/Widths'");
      prm.enter_subsection("Statistics");
      s.cluster_cells = prm.get_integer("Cluster cells");
      s.fourier_modes = prm.get_bool("Fourier modes");
      CorrelationEntries::parse(prm, s.correlation);
      prm.leave_subsection();
      if (s.correlation.r_max > 0 && !(s.correlation.r_max > s.correlation.r_min))
        check.fail("Statistics/Correlation radius max", "must exceed 'Correlation radius min' (" +
                                                          format(s.correlation.r_min) + ")");
      if (s.correlation.r_max > 0 && !(s.correlation.r_min > 0))
        check.fail("Statistics/Correlation radius min", "must be positive");

      // physical and logical checks that a pattern cannot express
      const double close = particles::close_packing_fraction(s.dimension);
      if (!(s.packing_fraction > 0) || s.packing_fraction >= close)
        {
          std::ostringstream o;
          o << "= " << s.packing_fraction << " is impossible: it must lie in (0, " << std::setprecision(4) << close
            << "), below close packing in " << s.dimension << "D";
          check.fail("Particles/Packing fraction", o.str());
        }
      const double side =
        std::pow(s.n * particles::particle_volume(s.dimension, s.diameter) / s.packing_fraction, 1.0 / s.dimension);
      if (!std::isfinite(side) || !(side > 0))
        check.fail("Particles/Diameter", "= " + format(s.diameter) + " makes the periodic box side N V(sigma) / nu "
                                         "overflow; lengths are in units of order sigma (the diameter is usually 1)");
      if (side < 3.0 * s.diameter)
        {
          std::ostringstream o;
          o << "= " << s.n << " gives a periodic box side of " << side / s.diameter
            << " diameters at this packing fraction; at least 3 are needed (more particles or a lower packing "
               "fraction)";
          check.fail("Particles/Number of particles", o.str());
        }
      check_event_budget(check, s);
      return s;
    }

    scenes::WalledSceneSettings parse_walled(ParameterHandler &prm, const std::string &file)
    {
      using particles::Wall;
      Checker check{file};
      scenes::WalledSceneSettings s;
      s.scene = scenes::walled_scene_names.value(prm.get("Scene"));
      const bool bed = s.scene == scenes::WalledScene::vibrated_bed;
      s.dimension = bed ? static_cast<int>(prm.get_integer("Dimension")) : 1; // the DLK gas is 1D
      parse_walled_particles(prm, check, s);
      prm.enter_subsection("Box");
      if (bed)
        s.width = prm.get_double("Width");
      s.height = prm.get_double(bed ? "Height" : "Length");
      prm.leave_subsection();
      const std::string height_entry = bed ? "Box/Height" : "Box/Length";
      if (bed && s.width < 3 * s.diameter)
        check.fail("Box/Width", "= " + format(s.width) + " must be at least 3 diameters");
      if (s.height <= s.diameter)
        check.fail(height_entry, "= " + format(s.height) + " must exceed one diameter");
      const double free_volume =
        std::pow(bed ? s.width : 1.0, s.dimension - 1) * (s.height - s.diameter);
      const double packing = s.n * particles::particle_volume(s.dimension, s.diameter) / free_volume;
      if (packing >= particles::close_packing_fraction(s.dimension))
        check.fail("Particles/Number of particles",
                   "= " + std::to_string(s.n) + " particles do not fit into the box (packing fraction " +
                     format(packing) + " above close packing)");
      if (bed)
        {
          prm.enter_subsection("Gravity");
          s.gravity = prm.get_double("Acceleration") * std::sin(prm.get_double("Inclination") * M_PI / 180.0);
          prm.leave_subsection();
          prm.enter_subsection("Floor");
          const std::string kind = prm.get("Kind");
          const double t_w = prm.get_double("Temperature"), a = prm.get_double("Amplitude"),
                       w = prm.get_double("Frequency"), r_w = prm.get_double("Restitution");
          prm.leave_subsection();
          if (kind == "thermal")
            {
              check.positive("Floor/Temperature", t_w);
              s.bottom = Wall::thermal(t_w);
            }
          else
            {
              check.positive("Floor/Amplitude", a);
              check.positive("Floor/Frequency", w);
              if (kind == "vibrating" || kind == "sinusoidal" || kind == "vibrating_limit")
                {
                  check.positive("Floor/Restitution", r_w);
                  const Wall::Kind k = kind == "vibrating"   ? Wall::Kind::vibrating
                                       : kind == "sinusoidal" ? Wall::Kind::sinusoidal
                                                              : Wall::Kind::vibrating_limit;
                  s.bottom = Wall::vibrating(k, r_w, a, w);
                }
              else
                s.bottom = Wall::thermal(particles::stochastic_wall_temperature(a, w));
            }
          prm.enter_subsection("Lid");
          const std::string lid = prm.get("Kind");
          const double r_lid = prm.get_double("Restitution"), t_lid = prm.get_double("Temperature");
          prm.leave_subsection();
          check.positive("Lid/Restitution", r_lid);
          if (lid == "thermal")
            {
              check.positive("Lid/Temperature", t_lid);
              s.top = Wall::thermal(t_lid);
            }
          else
            s.top = Wall::flat(lid == "open" ? 1.0 : r_lid);
        }
      else
        {
          prm.enter_subsection("Thermal wall");
          const double t_w = prm.get_double("Temperature");
          const auto rule = particles::thermal_rule_names.value(prm.get("Rule"));
          prm.leave_subsection();
          check.positive("Thermal wall/Temperature", t_w);
          s.bottom = Wall::thermal(t_w, rule);
          s.top = Wall::flat(1.0);
        }
      parse_walled_run(prm, check, s);
      return s;
    }

    /// Parse `file` completely for its scene; throws InputError.
    std::string read_scene(const std::string &file, ParameterHandler &prm)
    {
      if (!file_exists(file))
        throw InputError(file + ": cannot open the parameter file (no such file)");
      check_parameter_text(file);
      std::string scene;
      ParameterHandler first;
      try
        {
          declare_common(first);
          first.parse_input(file, "", true);
          scene = first.get("Scene");
          declare_scene(prm, scene);
          prm.parse_input(file);
        }
      catch (const dealii::ExceptionBase &e)
        {
          const std::string message = deal_message(e);
          throw InputError(message + did_you_mean(message, declared_text(scene.empty() ? first : prm)) +
                           " [allowed entries: granscale params " + (scene.empty() ? std::string("SCENE") : scene) +
                           "]");
        }
      return scene;
    }
  } // namespace

  const std::vector<std::string> &scene_names()
  {
    using scenes::HomogeneousScene;
    using scenes::WalledScene;
    const auto &homogeneous = scenes::homogeneous_scene_names;
    const auto &walled = scenes::walled_scene_names;
    static const std::vector<std::string> names = {homogeneous.name(HomogeneousScene::cooling),
                                                   homogeneous.name(HomogeneousScene::driven),
                                                   walled.name(WalledScene::dlk_thermal_wall),
                                                   walled.name(WalledScene::vibrated_bed),
                                                   scenes::double_well_scene_name,
                                                   walled.name(WalledScene::inclined_channel),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::homogeneous_0d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::vibrated_bed_1d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::inclined_channel_1d),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::periodic_box),
                                                   continuum::continuum_scene_names.name(continuum::ContinuumScene::vibrated_bed_navier_stokes)};
    return names;
  }

  namespace
  {
    /// ParameterHandler mangles names in its tree: "_XX" stands for the byte 0xXX.
    std::string demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() + 0 && std::isxdigit(s[i + 1]) && std::isxdigit(s[i + 2]))
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    void print_tree(const boost::property_tree::ptree &tree, const std::string &path, std::ostream &out)
    {
      for (const auto &child : tree)
        {
          const std::string name = demangle(child.first);
          const auto &node = child.second;
          if (node.get_child_optional("value"))
            {
              out << "  " << path << name << " = " << node.get<std::string>("default_value") << "\n"
                  << "      pattern: " << node.get<std::string>("pattern_description") << "\n"
                  << "      " << node.get<std::string>("documentation") << "\n";
            }
          else
            {
              out << "subsection " << path << name << "\n";
              print_tree(node, path + name + "/", out);
            }
        }
    }
  } // namespace

  void print_scene_parameters(const std::string &scene, std::ostream &out)
  {
    ParameterHandler prm;
    declare_scene(prm, scene);
    print_declared_parameters(prm, "Parameters of scene '" + scene + "'", out);
  }

  void print_scene_template(const std::string &scene, std::ostream &out)
  {
    ParameterHandler prm;
    declare_scene(prm, scene);
    prm.set("Scene", scene);
    out << "# A parameter file of scene '" << scene << "' with every entry at its default, each with its\n"
        << "# description and pattern (granscale params " << scene << " --template).  Change what you need and\n"
        << "# run it: granscale run FILE.prm [--output DIR].\n";
    prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM |
                                                            ParameterHandler::KeepDeclarationOrder));
  }

  namespace
  {
    /// A number in its shortest form that reads back as the same double.
    std::string exact(double x) { return shortest_text(x); }

    std::string exact_list(const std::vector<double> &values)
    {
      std::string s;
      for (double v : values)
        s += (s.empty() ? "" : ", ") + exact(v);
      return s;
    }

    /// `set NAME = VALUE` lines of one subsection.
    std::string section(const std::string &name, const std::vector<std::pair<std::string, std::string>> &entries)
    {
      std::string s = "subsection " + name + "\n";
      for (const auto &[entry, value] : entries)
        s += "  set " + entry + " = " + value + "\n";
      return s + "end\n";
    }
  } // namespace

  std::string walled_scene_file(const scenes::WalledSceneSettings &s, double acceleration, double inclination_degrees,
                                const std::string &output_dir)
  {
    using particles::Wall;
    const bool channel = s.scene == scenes::WalledScene::inclined_channel;
    if (s.scene == scenes::WalledScene::dlk_thermal_wall || s.dimension != 2)
      throw std::invalid_argument("walled_scene_file: a 2D bed or channel only");
    const auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
    std::string text = "# The particle scene of one replica of a study; `granscale run` on this file repeats it.\n";
    text += "set Scene = " + std::string(scenes::walled_scene_names.name(s.scene)) + "\n";
    if (!channel)
      text += "set Dimension = 2\n";
    text += "set Output directory = " + output_dir + "\n";
    text += section("Particles", {{"Number of particles", std::to_string(s.n)},
                                  {"Diameter", exact(s.diameter)},
                                  {"Restitution", exact(s.restitution)},
                                  {"Collapse time", exact(s.collapse_time)},
                                  {"Initial temperature", exact(s.initial_temperature)}});
    text += section("Box", {{channel ? "Length" : "Width", exact(s.width)}, {"Height", exact(s.height)}});
    text += section("Gravity", {{"Acceleration", exact(acceleration)}, {"Inclination", exact(inclination_degrees)}});
    const Wall &f = s.bottom, &l = s.top;
    if (channel)
      {
        if (f.kind != Wall::Kind::bumpy && f.kind != Wall::Kind::flat)
          throw std::invalid_argument("walled_scene_file: a channel's floor is bumpy or flat");
        text += section("Floor", {{"Kind", f.kind == Wall::Kind::bumpy ? "bumpy" : "flat"},
                                  {"Bump diameter", exact(f.bump_diameter)},
                                  {"Bump spacing", exact(f.spacing)},
                                  {"Restitution", exact(f.restitution)},
                                  {"Tangential restitution", exact(f.tangential)}});
        if (l.kind != Wall::Kind::flat)
          throw std::invalid_argument("walled_scene_file: a channel's lid is flat");
        text += section("Lid", {{"Restitution", exact(l.restitution)}, {"Tangential restitution", exact(l.tangential)}});
      }
    else
      {
        const char *kind = f.kind == Wall::Kind::thermal            ? "thermal"
                           : f.kind == Wall::Kind::vibrating       ? "vibrating"
                           : f.kind == Wall::Kind::vibrating_limit ? "vibrating_limit"
                           : f.kind == Wall::Kind::sinusoidal      ? "sinusoidal"
                                                                   : nullptr;
        if (!kind)
          throw std::invalid_argument("walled_scene_file: a bed's floor is thermal or vibrating");
        if (f.kind == Wall::Kind::thermal)
          text += section("Floor", {{"Kind", kind}, {"Temperature", exact(f.temperature)}});
        else
          text += section("Floor", {{"Kind", kind},
                                    {"Amplitude", exact(f.amplitude)},
                                    {"Frequency", exact(f.frequency)},
                                    {"Restitution", exact(f.restitution)}});
        if ((l.kind != Wall::Kind::flat && l.kind != Wall::Kind::thermal) || l.tangential != 1.0)
          throw std::invalid_argument("walled_scene_file: a bed's lid is flat and smooth, or thermal");
        if (l.kind == Wall::Kind::thermal)
          text += section("Lid", {{"Kind", "thermal"}, {"Temperature", exact(l.temperature)}});
        else
          text += section("Lid", {{"Kind", "flat"}, {"Restitution", exact(l.restitution)}});
      }
    text += section("Run", {{"End time", exact(s.end_time)},
                            {"Transient", exact(s.transient)},
                            {"Seed", std::to_string(s.seed)},
                            {"Quiet", flag(s.quiet)},
                            {"Checkpoint interval", exact(s.checkpoint_interval)},
                            {"Keep checkpoint", flag(s.keep_checkpoint)},
                            {"Sample interval", exact(s.sample_interval)},
                            {"Maximum collisions", std::to_string(s.max_collisions)},
                            {"Snapshot interval", exact(s.snapshot_interval)},
                            {"Event log", flag(s.event_log)},
                            {"Sort interval", std::to_string(s.sort_interval)},
                            {"Profile bin", exact(s.profile_bin)}});
    text += section("Coarse graining", {{"Widths", exact_list(s.cg_widths)},
                                        {"Kernel", coupling::kernel_names.name(s.cg_kernel)},
                                        {"Bin", exact(s.cg_bin)},
                                        {"Blocks", std::to_string(s.cg_blocks)},
                                        {"Grid cell size", exact(s.cg_grid)}});
    text += section("Statistics", {{"Slab positions", exact_list(s.slab_positions)},
                                   {"Slab thickness", exact(s.slab_thickness)},
                                   {"Correlation radius min", exact(s.correlation.r_min)},
                                   {"Correlation radius max", exact(s.correlation.r_max)},
                                   {"Correlation radii", std::to_string(s.correlation.radii)},
                                   {"Fit min", exact(s.correlation.fit_min)},
                                   {"Fit max", exact(s.correlation.fit_max)},
                                   {"Velocity slab width", exact(s.velocity_slab)},
                                   {"Lateral modes", std::to_string(s.lateral_modes)},
                                   {"Lateral mode slab", exact(s.lateral_slab)},
                                   {"Cluster box size", exact(s.cluster_box)},
                                   {"Global correlation", flag(s.global_correlation)}});
    return text;
  }

  namespace
  {
    /// A particle scene's settings as its family's parser reads them from `prm` (InputError on bad
    /// values); the one switch over the families that `check_parameter_file` and
    /// `run_parameter_file` share.
    struct ParticleScene
    {
      Family kind;
      scenes::HomogeneousSceneSettings homogeneous;
      scenes::WalledSceneSettings walled;
      scenes::DoubleWellSettings double_well;
    };

    ParticleScene parse_particle_scene(ParameterHandler &prm, const std::string &file, Family kind)
    {
      ParticleScene p{kind, {}, {}, {}};
      switch (kind)
        {
          case Family::channel:
            p.walled = parse_channel(prm, file);
            break;
          case Family::walled:
            p.walled = parse_walled(prm, file);
            break;
          case Family::double_well:
            p.double_well = parse_double_well(prm, file);
            break;
          default:
            p.homogeneous = parse_homogeneous(prm, file);
        }
      return p;
    }
  } // namespace

  void check_parameter_file(const std::string &file)
  {
    ParameterHandler prm;
    const std::string scene = read_scene(file, prm);
    const Family kind = family(scene);
    if (kind != Family::continuum) // a continuum scene's sections are checked as it starts
      parse_particle_scene(prm, file, kind);
  }

  std::string run_parameter_file(const std::string &file, const std::string &output_dir)
  {
    ParameterHandler prm;
    const std::string scene = read_scene(file, prm);
    const std::string dir = output_dir.empty() ? prm.get("Output directory") : output_dir;
    const Family kind = family(scene);
    if (kind == Family::continuum)
      {
        run_continuum_scene(prm, scene, file, dir, [&]() { write_parameters(prm, file, dir); });
        return dir;
      }
    const ParticleScene p = parse_particle_scene(prm, file, kind);
    write_parameters(prm, file, dir);
    try
      {
        if (kind == Family::channel || kind == Family::walled)
          scenes::run_walled_scene(p.walled, dir);
        else if (kind == Family::double_well)
          scenes::run_double_well(p.double_well, dir);
        else
          scenes::run_homogeneous_scene(p.homogeneous, dir);
      }
    catch (const std::invalid_argument &e)
      {
        throw InputError(file + ": " + e.what());
      }
    return dir;
  }

  void declare_particle_run(ParameterHandler &prm, const char *end_time, const char *transient, const char *bin)
  {
    declare_walled_run(prm, WalledDefaults{"", "", "", end_time, transient, bin});
  }

  void parse_particle_run(ParameterHandler &prm, const std::string &file, const std::string &prefix,
                          scenes::WalledSceneSettings &s)
  {
    parse_walled_run(prm, Checker{file, prefix}, s);
  }

  std::string read_parameter_file(const std::string &file, ParameterHandler &prm, const std::string &what)
  {
    if (!file_exists(file))
      throw InputError(file + ": cannot open the parameter file (no such file)");
    check_parameter_text(file);
    try
      {
        prm.parse_input(file);
      }
    catch (const dealii::ExceptionBase &e)
      {
        const std::string message = deal_message(e);
        throw InputError(message + did_you_mean(message, declared_text(prm)) + " [allowed entries: " + what + "]");
      }
    return file;
  }

  void write_parameters(ParameterHandler &prm, const std::string &file, const std::string &dir)
  {
    make_directories(dir);
    claim_output_directory(dir); // before anything is written into it
    // the directory actually written (--output wins over the file's entry), so that the file repeats
    // the run where it went (every scene, study and cg file declares the entry)
    prm.set("Output directory", dir);
    std::ofstream out(dir + "/parameters.prm");
    if (!out)
      throw FileSystemError("cannot write " + dir + "/parameters.prm");
    out << "# Complete parameters of this run as parsed from " << file << ", defaults included.\n"
        << "# " << build_line() << ", run " << utc_now() << ": " << command_line() << "\n";
    prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM |
                                                            ParameterHandler::KeepDeclarationOrder));
  }

  void print_declared_parameters(ParameterHandler &prm, const std::string &title, std::ostream &out)
  {
    std::stringstream json;
    prm.print_parameters(json, ParameterHandler::OutputStyle(ParameterHandler::JSON |
                                                             ParameterHandler::KeepDeclarationOrder));
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    out << title << ": entry = default, its pattern, its description.\n"
        << "(A .prm file sets them as 'set Name = value' inside 'subsection ... end'.)\n\n";
    print_tree(tree, "", out);
  }

  void declare_slab_coarse_graining_section(ParameterHandler &prm) { declare_slab_coarse_graining(prm); }

  void parse_slab_coarse_graining_section(ParameterHandler &prm, const std::string &file,
                                          scenes::WalledSceneSettings &s)
  {
    parse_slab_cg(prm, Checker{file}, s);
  }

  void EntryCheck::positive(const std::string &entry, double value) const
  {
    if (!(value > 0))
      fail(entry, "must be positive (it is " + format(value) + ")");
  }

  double EntryCheck::positive(ParameterHandler &prm, const std::string &section, const std::string &entry) const
  {
    const double v = prm.get_double(entry);
    positive(section + entry, v);
    return v;
  }
} // namespace granscale::app
