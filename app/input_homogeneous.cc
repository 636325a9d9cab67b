// The homogeneous scenes' parameter sections (homogeneous_cooling, homogeneous_driven): declared
// once, parsed into scenes::HomogeneousSceneSettings with their checks; see input_scenes.h.
#include "app/input_scenes.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/prm_text.h"
#include "common/files.h"
#include "common/kinetic_theory.h"
#include "particles/dsmc.h"
#include "particles/initial_state.h"
#include "scenes/homogeneous_scene.h"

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
    DynamicsSection::declare(prm);
    prm.enter_subsection("Run");
    RunSection::declare(prm, {"100", "0"});
    SamplingEntries::declare(prm, "1");
    prm.leave_subsection();
    prm.enter_subsection("Statistics");
    prm.declare_entry("Cluster cells", "0", Patterns::Integer(0, 10000),
                      "Cells per side M^(1/d) for the cluster-mass distribution P(m) and the local temperature "
                      "T_g(m) of every sample (0: off). summary.json: cluster_mass_*, beta.");
    prm.declare_entry("Cluster boxes", "space", Patterns::Selection(coupling::cluster_box_names.pattern()),
                      "Where the boxes of P(m) and T_g(m) lie. space: equal parts of the box. free_length "
                      "(Dimension = 1): equal parts of the free line, the rods' lengths removed (hard rods map "
                      "exactly onto point particles on a line of length L - N sigma; the seed's 1D gas is one of "
                      "points). summary.json: cluster_boxes_in.");
    prm.declare_entry("Local tails from", "0", Patterns::Integer(0, 1000000),
                      "With Cluster cells: also fit the velocity tails inside the boxes holding at least this "
                      "many particles (>= 4; 0: off), each component standardised by the mean velocity and "
                      "temperature of its box's other particles, against the same estimator on Gaussian "
                      "velocities in the same boxes (Student t laws). summary.json: tail_exponent_local, "
                      "tail_exponent_local_null, tail_local_fraction.");
    TailRangeEntry::declare(prm);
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


  /// A run that would take more events than any machine can do (more than scenes::event_budget) is
  /// refused before it starts, with the estimate, instead of seeming to hang: Enskog collisions at the hottest temperature the gas is given, the bath's
  /// kicks, and the melting's collisions and the kicks during it (at the bath's temperature once it
  /// has acted for a damping time).
  void check_event_budget(const Checker &check, const scenes::HomogeneousSceneSettings &s)
  {
    constexpr double budget = scenes::event_budget;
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
                                   "); at most " + format(budget) + " can be simulated");
    if (s.melting_collisions > 0 && s.n > 1)
      {
        // the bath heats (or cools) the melting gas to T_b within a damping time
        const double melting_time = s.melting_collisions / omega(hottest) + (driven ? s.damping_time : 0.0);
        const double events = 0.5 * s.n * s.melting_collisions + (driven ? s.n * melting_time / kick : 0.0);
        if (!(events <= budget && std::isfinite(melting_time)))
          check.fail("Particles/Melting collisions per particle",
                     "= " + format(s.melting_collisions) + ": melting this gas takes about " + format(events) +
                       " events (its mean free time at T = " + format(hottest) + " is " + format(1.0 / omega(hottest)) +
                       "); at most " + format(budget) + " can be simulated: set it to 0 for a gas that collides this rarely");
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
    DynamicsSection::parse(prm, check, false, s);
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
    s.cluster_boxes = coupling::cluster_box_names.value(prm.get("Cluster boxes"));
    s.local_tails_from = prm.get_integer("Local tails from");
    TailRangeEntry::parse(prm, {file, "Statistics/"}, s.tail_range);
    s.fourier_modes = prm.get_bool("Fourier modes");
    CorrelationEntries::parse(prm, s.correlation);
    prm.leave_subsection();
    if (const std::string problem = coupling::local_tails_problem(s.local_tails_from); !problem.empty())
      check.fail("Statistics/Local tails from", problem);
    if (s.local_tails_from > 0 && s.cluster_cells == 0)
      check.fail("Statistics/Local tails from", "needs the boxes of 'Statistics/Cluster cells' (> 0)");
    if (s.cluster_boxes == coupling::ClusterBoxes::free_length && s.dimension != 1)
      check.fail("Statistics/Cluster boxes", "= free_length is for rods on a line (Dimension = 1); allowed here: space");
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
    if (s.dynamics == scenes::Dynamics::dsmc)
      {
        DynamicsSection::check_observers(check, s, false, !s.cg_widths.empty(), s.event_log);
        if (s.dsmc_cell > 0 && std::pow(side / s.dsmc_cell, s.dimension) > particles::dsmc_max_cells(s.n))
          check.fail("Dynamics/DSMC cell", "= " + format(s.dsmc_cell) + " gives more than " +
                                           particles::dsmc_max_cells_rule() + " in a box of side " + format(side) + ": give a larger cell (or 0, the whole box)");
        const double moves = double(s.n) * s.end_time / scenes::dsmc_time_step(s);
        if (!(moves <= scenes::event_budget))
          check.fail("Run/End time", "= " + format(s.end_time) + " asks for about " + format(moves) +
                                       " particle moves of the DSMC gas (time step " +
                                       format(scenes::dsmc_time_step(s)) + "); at most " +
                                       format(scenes::event_budget) + " can be simulated");
      }
    else
      check_event_budget(check, s);
    return s;
  }
} // namespace granscale::app::input_detail
