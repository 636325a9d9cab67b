// The walled scenes' parameter sections (vibrated_bed, dlk_thermal_wall, inclined_channel): declared
// once and parsed into scenes::WalledSceneSettings with their checks; see input_scenes.h.  Written
// back as a scene file: walled_scene_file.cc.
#include "app/input_scenes.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/prm_text.h"
#include "common/files.h"
#include "common/kinetic_theory.h"
#include "particles/dsmc.h"
#include "particles/initial_state.h"
#include "scenes/walled_scene.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace granscale::app::input_detail
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  /// The Particles and Run sections the walled scenes share; `defaults`
  /// holds the scene's default N, r, t_c, end time, transient, profile bin.
  struct WalledDefaults
  {
    const char *n, *restitution, *collapse_time, *end_time, *transient, *bin;
  };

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
    prm.declare_entry("Profile minimum solid fraction", "1e-3", Patterns::Double(0, 1),
                      "The profiles' bins whose solid fraction is below this are left out of the temperature "
                      "minimum's analysis in summary.json (profile_temperature_minimum: where T is lowest and the "
                      "seed's T ~ n^(-beta) above it): the dilute top of a bed, where few particles pass.");
    prm.leave_subsection();
    DynamicsSection::declare(prm);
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
    TailRangeEntry::declare(prm);
    prm.declare_entry("Lateral modes", "0", Patterns::Integer(0, 256),
                      "Convection rolls: the lateral Fourier modes m = 1..this (k = 2 pi m / width, along the "
                      "first axis) of the walled velocity component in slabs of Lateral mode slab, their mean "
                      "power over the production samples beyond the particles' own noise, and the roll "
                      "amplitude per slab and mode (0: off). summary.json: lateral_roll_*; output.h5 "
                      "/lateral_modes.");
    prm.declare_entry("Lateral mode slab", "2", Patterns::Double(0),
                      "Height of the slabs of Lateral modes along the walled axis (> 0).");
    prm.declare_entry("Intermittency cell", "0", Patterns::Double(0),
                      "The seed's intermittent state: in square cells of about this side (a whole number across "
                      "each periodic axis), whether the denser cells of a height fall and the sparser rise, and "
                      "how the centre of mass fluctuates (0: off). summary.json: intermittency_*; output.h5 "
                      "/intermittency.");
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
  /// (A w)^2, the initial temperature) over the run; more than scenes::event_budget events is
  /// refused up front.
  void check_walled_event_budget(const Checker &check, const scenes::WalledSceneSettings &s)
  {
    double hottest = s.initial_temperature;
    const char *entry = "Particles/Initial temperature";
    for (const particles::Wall *w : {&s.bottom, &s.top})
      {
        const bool floor = w == &s.bottom;
        if (const auto *thermal = std::get_if<particles::ThermalWall>(w); thermal && thermal->temperature > hottest)
          {
            hottest = thermal->temperature;
            entry = floor ? "Floor/Temperature" : "Lid/Temperature";
          }
        if (const particles::FloorMotion *motion = particles::floor_motion(*w);
            motion && motion->speed() * motion->speed() > hottest)
          {
            hottest = motion->speed() * motion->speed();
            entry = "Floor/Amplitude";
          }
      }
    const double cross = s.dimension > 1 ? std::pow(s.width, s.dimension - 1) : 1.0;
    const double n = s.n / (cross * (s.height - s.diameter));
    const double nu = std::min(n * particles::particle_volume(s.dimension, s.diameter), 0.5);
    const double collisions =
      0.5 * s.n * kinetic_theory::collision_frequency(s.dimension, n, nu, hottest, s.diameter) * s.end_time;
    if (!(collisions <= scenes::event_budget))
      check.fail(entry, "gives the gas a temperature scale of " + format(hottest) + ": about " + format(collisions) +
                          " collisions up to Run/End time = " + format(s.end_time) +
                          "; at most " + format(scenes::event_budget) + " can be simulated");
  }

  void parse_walled_run(ParameterHandler &prm, const Checker &check, scenes::WalledSceneSettings &s)
  {
    prm.enter_subsection("Run");
    RunSection::parse(prm, check, s);
    SamplingEntries::parse(prm, check, s.end_time, s);
    s.profile_bin = prm.get_double("Profile bin");
    s.profile_minimum_solid_fraction = prm.get_double("Profile minimum solid fraction");
    prm.leave_subsection();
    check.positive("Run/Profile bin", s.profile_bin);
    DynamicsSection::parse(prm, check, true, s);
    parse_slab_cg(prm, check, s);
    if (s.dynamics == scenes::Dynamics::dsmc)
      {
        DynamicsSection::check_observers(check, s, true, !s.cg_widths.empty(), s.event_log);
        const double cells = std::pow(s.width / s.dsmc_cell, s.dimension - 1) * (s.height / s.dsmc_cell);
        if (cells > particles::dsmc_max_cells(s.n))
          check.fail("Dynamics/DSMC cell", "= " + format(s.dsmc_cell) + " gives more than " +
                                           particles::dsmc_max_cells_rule() + " in the box: give a larger cell");
        if (std::holds_alternative<particles::BumpyFloor>(s.bottom))
          check.fail("Floor/Kind", "= bumpy: the DSMC gas has no bumpy floor (its bumps are obstacles, not a "
                                   "rule of molecular chaos); allowed with Dynamics/Method = dsmc: flat");
      }
    prm.enter_subsection("Statistics");
    s.slab_positions = parse_positive_list(prm, "Slab positions", check, "Statistics/");
    s.slab_thickness = prm.get_double("Slab thickness");
    CorrelationEntries::parse(prm, s.correlation);
    s.velocity_slab = prm.get_double("Velocity slab width");
    TailRangeEntry::parse(prm, {check.file, "Statistics/"}, s.tail_range);
    s.lateral_modes = prm.get_integer("Lateral modes");
    s.lateral_slab = prm.get_double("Lateral mode slab");
    if (s.lateral_modes > 0)
      check.positive("Statistics/Lateral mode slab", s.lateral_slab);
    s.intermittency_cell = prm.get_double("Intermittency cell");
    if (s.intermittency_cell > 0 && !(s.intermittency_cell <= s.height))
      check.fail("Statistics/Intermittency cell", "= " + format(s.intermittency_cell) + " exceeds the height " +
                                                    format(s.height));
    if (s.intermittency_cell > 0 && s.dimension > 1 && !(s.intermittency_cell <= s.width))
      check.fail("Statistics/Intermittency cell", "= " + format(s.intermittency_cell) +
                                                    " exceeds the periodic width " + format(s.width));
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
    prm.declare_entry("Kind", "bumpy",
                      Patterns::Selection(particles::wall_kind_names.pattern(
                        {particles::wall_kind<particles::BumpyFloor>, particles::wall_kind<particles::FlatWall>})),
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
    const bool bumpy = particles::wall_kind_names.value(prm.get("Kind")) == particles::wall_kind<particles::BumpyFloor>;
    const double r_floor = prm.get_double("Restitution"), r_t = prm.get_double("Tangential restitution");
    const particles::BumpyFloor bumps(r_floor, prm.get_double("Bump diameter"), prm.get_double("Bump spacing"));
    prm.leave_subsection();
    check.positive("Floor/Restitution", r_floor);
    if (bumpy && r_t != 1.0)
      check.fail("Floor/Tangential restitution", "applies to Floor/Kind = flat only (bumps act along the line of "
                                                 "centres)");
    double reach = 0.0; // a flat floor is the plane y = 0
    if (bumpy)
      {
        s.bottom = bumps;
        check.positive("Floor/Bump diameter", bumps.bump_diameter);
        check.positive("Floor/Bump spacing", bumps.spacing);
        check_bump_spacing(check, bumps, s.width, s.diameter, "Floor/Bump spacing", "Box/Length");
        reach = bumps.reach(s.diameter);
      }
    else
      s.bottom = particles::FlatWall(r_floor, r_t);
    if (s.width < 3 * s.diameter)
      check.fail("Box/Length", "= " + format(s.width) + " must be at least 3 diameters");
    if (s.height <= reach + s.diameter)
      check.fail("Box/Height", "= " + format(s.height) + " leaves no room above the bumps");
    const double packing = s.n * particles::particle_volume(2, s.diameter) / (s.width * (s.height - reach - s.diameter));
    if (packing >= particles::close_packing_fraction(2))
      check.fail("Particles/Number of particles", "= " + std::to_string(s.n) + " particles do not fit into the channel");
    prm.enter_subsection("Lid");
    const double r_lid = prm.get_double("Restitution");
    s.top = particles::FlatWall(r_lid, prm.get_double("Tangential restitution"));
    prm.leave_subsection();
    check.positive("Lid/Restitution", r_lid);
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
                          Patterns::Selection(particles::wall_kind_names.pattern(
                                                {particles::wall_kind<particles::ThermalWall>,
                                                 particles::wall_kind<particles::VibratingWall>,
                                                 particles::wall_kind<particles::VibratingLimitFloor>,
                                                 particles::wall_kind<particles::SinusoidalFloor>}) +
                                              "|stochastic"),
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

  scenes::WalledSceneSettings parse_walled(ParameterHandler &prm, const std::string &file)
  {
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
        if (kind == "stochastic")
          {
            check.positive("Floor/Amplitude", a);
            check.positive("Floor/Frequency", w);
            s.bottom = particles::ThermalWall(particles::stochastic_wall_temperature(a, w));
          }
        else if (kind == particles::ThermalWall::name)
          {
            check.positive("Floor/Temperature", t_w);
            s.bottom = particles::ThermalWall(t_w);
          }
        else
          {
            check.positive("Floor/Amplitude", a);
            check.positive("Floor/Frequency", w);
            check.positive("Floor/Restitution", r_w);
            s.bottom = particles::wall_named(kind); // one of the driving floors (the entry's pattern)
            *particles::floor_motion(s.bottom) = particles::FloorMotion(r_w, a, w);
          }
        prm.enter_subsection("Lid");
        const std::string lid = prm.get("Kind");
        const double r_lid = prm.get_double("Restitution"), t_lid = prm.get_double("Temperature");
        prm.leave_subsection();
        check.positive("Lid/Restitution", r_lid);
        if (lid == "thermal")
          {
            check.positive("Lid/Temperature", t_lid);
            s.top = particles::ThermalWall(t_lid);
          }
        else
          s.top = particles::FlatWall(lid == "open" ? 1.0 : r_lid);
      }
    else
      {
        prm.enter_subsection("Thermal wall");
        const double t_w = prm.get_double("Temperature");
        const auto rule = particles::thermal_rule_names.value(prm.get("Rule"));
        prm.leave_subsection();
        check.positive("Thermal wall/Temperature", t_w);
        s.bottom = particles::ThermalWall(t_w, rule);
        s.top = particles::FlatWall(1.0);
      }
    parse_walled_run(prm, check, s);
    return s;
  }
} // namespace granscale::app::input_detail

namespace granscale::app
{
  using dealii::ParameterHandler;

  void declare_particle_run(ParameterHandler &prm, const char *end_time, const char *transient, const char *bin)
  {
    input_detail::declare_walled_run(prm, input_detail::WalledDefaults{"", "", "", end_time, transient, bin});
  }

  void parse_particle_run(ParameterHandler &prm, const std::string &file, const std::string &prefix,
                          scenes::WalledSceneSettings &s)
  {
    input_detail::parse_walled_run(prm, input_detail::Checker{file, prefix}, s);
  }

  void declare_slab_coarse_graining_section(ParameterHandler &prm) { input_detail::declare_slab_coarse_graining(prm); }

  void parse_slab_coarse_graining_section(ParameterHandler &prm, const std::string &file,
                                          scenes::WalledSceneSettings &s)
  {
    input_detail::parse_slab_cg(prm, input_detail::Checker{file}, s);
  }
} // namespace granscale::app
