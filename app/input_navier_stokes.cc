// Parameters of the Navier-Stokes scenes (periodic_box, vibrated_bed_navier_stokes; the 2D bed
// study uses the Numerics section too): their Run, Numerics, Box, Perturbation and Initial state
// sections, and the MPI a plain run starts.  The sections they share with the 1D problems
// (closure, bed, walls, bath): input_continuum_sections.h.
#include "app/input_continuum.h"

#include "app/input.h"
#include "app/input_continuum_sections.h"
#include "app/particle_pairing.h"
#include "continuum/bed_navier_stokes.h"
#include "continuum/periodic_box.h"
#include "continuum/steady_1d.h"
#include "common/files.h"
#include "common/interrupt.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <memory>

namespace granscale::app
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  using namespace continuum_input;

  /// Section Numerics of the Navier-Stokes scenes.
  void declare_flow_numerics(ParameterHandler &prm)
  {
    prm.enter_subsection("Numerics");
    declare_element_degree(prm);
    prm.declare_entry("Relative tolerance", "1e-7", Patterns::Double(0, 1), "IDA relative tolerance.");
    prm.declare_entry("Absolute tolerance", "1e-9", Patterns::Double(0), "IDA absolute tolerance (> 0).");
    prm.declare_entry("Maximum residual evaluations", "200000", Patterns::Integer(100),
                      "Work budget: the integration stops with a message (summary message) once IDA has "
                      "evaluated the residual this many times.");
    prm.declare_entry("Vacuum Knudsen number", "100", Patterns::Double(0),
                      "K of the near vacuum's drift toward mechanical equilibrium: mass, momentum and energy advected "
                      "by u_d = -D (grad(n T) - n g) / (n T), D = L sqrt(T) x^4 / (1 + x^4), x = mean free path / L, "
                      "L = K times the box length (the distance between the walls, else the largest side). It keeps "
                      "the density's equation from digging holes where the mean free path exceeds K box lengths, and "
                      "changes nothing measurable where the continuum can hold (docs/models.md); 0: none.");
    prm.leave_subsection();
  }

  void parse_flow_numerics(ParameterHandler &prm, const EntryCheck &check, continuum::NavierStokesSettings &flow)
  {
    prm.enter_subsection("Numerics");
    flow.degree = prm.get_integer("Element degree");
    flow.relative_tolerance = check.positive(prm, "Numerics/", "Relative tolerance");
    flow.absolute_tolerance = check.positive(prm, "Numerics/", "Absolute tolerance");
    flow.maximum_residual_evaluations = prm.get_integer("Maximum residual evaluations");
    flow.vacuum_knudsen = prm.get_double("Vacuum Knudsen number");
    prm.leave_subsection();
  }

  namespace continuum_input
  {
    /// The entries of section Run of the Navier-Stokes scenes (the caller enters the section);
    /// `grid_default` and `grid_zero` say what Field grid cells defaults to and what 0 means.
    void declare_flow_run(ParameterHandler &prm, const std::string &grid_default, const std::string &grid_zero)
    {
      prm.declare_entry("End time", "100", Patterns::Double(0), "Final time (> 0).");
      prm.declare_entry("Output interval", "5", Patterns::Double(0), "Time between outputs (> 0).");
      prm.declare_entry("Write fields", "true", Patterns::Bool(),
                        "Write the fields at every output as VTU files with a PVD series (fields/fields.pvd, "
                        "for ParaView).");
      prm.declare_entry("Field grid cells", grid_default, Patterns::List(Patterns::Integer(0, 100000), 1, 3),
                        "Cells per axis (one per dimension) of a grid over the box at whose cell centres the fields "
                        "are written to output.h5 (/fields) at every output; " + grid_zero + ".");
      prm.declare_entry("Restart from", "", Patterns::Anything(),
                        "The checkpoint directory (DIR/checkpoint, written at every output and on SIGTERM) of an "
                        "earlier run of the same discretisation (dimension, degree, cells, box, walls) to continue "
                        "from; its time is the start, and the outputs of the continued run start there (give it its "
                        "own output directory). Empty: start from the scene's initial state.");
    }

    /// Section Run's entries of declare_flow_run (the caller enters the section); the grid's cells
    /// stay 0 for a Field grid cells of 0.
    void parse_flow_run(ParameterHandler &prm, const Check &check, continuum::NavierStokesSettings &flow,
                        bool &write_fields)
    {
      const int dim = flow.dimension;
      flow.end_time = check.positive(prm, "Run/", "End time");
      flow.output_interval = check.positive(prm, "Run/", "Output interval");
      write_fields = prm.get_bool("Write fields");
      flow.restart_from = prm.get("Restart from");
      std::vector<long> cells_per_axis;
      for (const auto &c : dealii::Utilities::split_string_list(prm.get("Field grid cells")))
        cells_per_axis.push_back(std::stol(c));
      if (!(cells_per_axis.size() == 1 && cells_per_axis[0] == 0))
        {
          if (int(cells_per_axis.size()) != dim)
            check.fail("Run/Field grid cells", "has " + std::to_string(cells_per_axis.size()) +
                                                 " values; give 0 or one per axis");
          long total = 1;
          for (int k = 0; k < dim; ++k)
            {
              if (cells_per_axis[k] < 1)
                check.fail("Run/Field grid cells", "must be positive");
              total *= cells_per_axis[k];
              flow.grid_cells[k] = unsigned(cells_per_axis[k]);
            }
          if (total > 1000000)
            check.fail("Run/Field grid cells", "asks for more than 1e6 cells per output");
        }
      if (!flow.restart_from.empty() && !file_exists(flow.restart_from + "/checkpoint.json"))
        check.fail("Run/Restart from", "names no checkpoint directory (no " + flow.restart_from + "/checkpoint.json)");
      if (!(flow.end_time / flow.output_interval <= 1e6))
        check.fail("Run/Output interval", "gives more than 1e6 outputs up to the end time");
    }

    void declare_periodic_box(ParameterHandler &prm)
    {
      declare_homogeneous_state(prm);
      prm.enter_subsection("Perturbation");
      prm.declare_entry("Kind", continuum::perturbation_names.name(continuum::Perturbation::shear_mode),
                        Patterns::Selection(continuum::perturbation_names.pattern()),
                        "What is added to the homogeneous state. shear_mode: u_y = A sqrt(T0) sin(k x); "
                        "longitudinal_mode: the eigenvector (density, u_x, T) of the largest longitudinal rate of "
                        "the linearised equations at k, which must be real; random: velocities of random phases "
                        "and amplitudes on every wavevector with integer indices up to Mode, rms A sqrt(T0); none. "
                        "particles: the coarse-grained fields of a particle snapshot, and the continuum compared with "
                        "the particles' later snapshots (entries below). k = 2 pi Mode / L_x. The seeded mode's growth "
                        "rate is measured against the dispersion relation (docs/models.md).");
      prm.declare_entry("Amplitude", "1e-3", Patterns::Double(0), "Relative amplitude A (> 0).");
      prm.declare_entry("Mode", "1", Patterns::Integer(1, 1000), "Wavenumber index: k = 2 pi Mode / L_x.");
      prm.declare_entry("Seed", "1", Patterns::Integer(0), "Seed of the random perturbation.");
      declare_particle_pairing(prm);
      prm.leave_subsection();
      prm.enter_subsection("Forcing");
      declare_bath(prm);
      prm.leave_subsection();
      prm.enter_subsection("Box");
      prm.declare_entry("Lengths", "60, 60", Patterns::List(Patterns::Double(0), 2, 3),
                        "Side lengths L_x, L_y (, L_z), one per dimension, in particle diameters; periodic.");
      prm.declare_entry("Cells", "16, 16", Patterns::List(Patterns::Integer(1, 100000), 2, 3),
                        "Cells per side, one per dimension.");
      prm.leave_subsection();
      declare_flow_numerics(prm);
      prm.enter_subsection("Run");
      declare_flow_run(prm, "0", "0: none (Perturbation/Kind = particles writes them on its own grid)");
      prm.leave_subsection();
    }

    /// A list entry of the current subsection with one value per dimension.
    std::vector<double> per_dimension(ParameterHandler &prm, const Check &check, const std::string &section,
                                      const std::string &entry, int dimension)
    {
      std::vector<double> v;
      for (const auto &x : dealii::Utilities::split_string_list(prm.get(entry)))
        v.push_back(std::stod(x));
      if (static_cast<int>(v.size()) != dimension)
        check.fail(section + entry, "has " + std::to_string(v.size()) + " values; Dimension = " +
                                      std::to_string(dimension) + " needs " + std::to_string(dimension));
      for (double x : v)
        if (!(x > 0) || !std::isfinite(x))
          check.fail(section + entry, "must be positive and finite");
      return v;
    }

    continuum::PeriodicBoxSettings parse_periodic_box(ParameterHandler &prm, const Check &check,
                                                      continuum::SolutionAddition &addition)
    {
      continuum::PeriodicBoxSettings s;
      const int dim = prm.get_integer("Dimension");
      s.flow.dimension = dim;
      parse_homogeneous_state(prm, check, s.flow.closure, s.packing_fraction, s.initial_temperature);
      if (s.flow.closure.kind == continuum::ClosureKind::sonine && dim == 3)
        check.fail("Closure/Kind", "sonine is for disks (Dimension = 2); allowed in 3D: jenkins_richman");
      prm.enter_subsection("Forcing");
      parse_bath(prm, check, s.flow.bath, s.flow.bath_temperature, s.flow.damping_time);
      prm.leave_subsection();
      prm.enter_subsection("Box");
      const auto lengths = per_dimension(prm, check, "Box/", "Lengths", dim);
      const auto cells = per_dimension(prm, check, "Box/", "Cells", dim);
      prm.leave_subsection();
      for (int i = 0; i < dim; ++i)
        {
          s.flow.box[i] = lengths[i];
          s.flow.cells[i] = static_cast<unsigned int>(cells[i]);
        }
      prm.enter_subsection("Perturbation");
      s.perturbation = continuum::perturbation_names.value(prm.get("Kind"));
      s.amplitude = check.positive(prm, "Perturbation/", "Amplitude");
      s.mode = prm.get_integer("Mode");
      s.seed = prm.get_integer("Seed");
      if (s.perturbation == continuum::Perturbation::particles)
        addition = prepare_particle_pairing(prm, check, PairedScene::periodic("Perturbation/"), s.flow);
      prm.leave_subsection();
      parse_flow_numerics(prm, check, s.flow);
      prm.enter_subsection("Run");
      if (s.perturbation == continuum::Perturbation::particles &&
          dealii::Utilities::trim(prm.get("Field grid cells")) != "0")
        check.fail("Run/Field grid cells", "must be 0 with Perturbation/Kind = particles, which writes the "
                                           "fields on its own grid (Perturbation/Grid cells)");
      parse_flow_run(prm, check, s.flow, s.write_fields);
      prm.leave_subsection();
      return s;
    }

    namespace
    {
      /// MPI (and PETSc) of a plain run, started by the periodic box (the other scenes need no MPI).
      std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> run_mpi;
    } // namespace

    void start_mpi()
    {
      int initialised = 0;
      MPI_Initialized(&initialised);
      if (initialised)
        return;
      static int argc = 1;
      static char name[] = "granscale";
      static char *args[] = {name, nullptr};
      static char **argv = args;
      run_mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc, argv, 1);
      install_interrupt_handlers(); // after MPI's own
    }

    /// The bed of vibrated_bed_1d as a 2D Navier-Stokes problem: the same sections for the bed,
    /// the 1D reference's numerics in section Profile 1D, and the 2D problem's.
    void declare_bed_navier_stokes(ParameterHandler &prm)
    {
      declare_closure(prm, false);
      declare_bed_section(prm);
      declare_bed_walls(prm);
      prm.enter_subsection("Profile 1D");
      declare_numerics(prm);
      prm.leave_subsection();
      prm.enter_subsection("Box");
      prm.declare_entry("Width", "50", Patterns::Double(0), "Width W of the bed (periodic in x), in diameters (> 0).");
      prm.declare_entry("Cells", "16, 32", Patterns::List(Patterns::Integer(1, 100000), 2, 2),
                        "Cells across the width and up the height.");
      prm.declare_entry("Grading", "4", Patterns::Double(1),
                        "Ratio of the largest to the smallest cell up the height (>= 1), graded toward the walls "
                        "(toward the floor only for an open top), as the 1D mesh.");
      prm.leave_subsection();
      prm.enter_subsection("Initial state");
      prm.declare_entry("Kind", continuum::bed_start_names.name(continuum::BedStart::steady_1d),
                        Patterns::Selection(continuum::bed_start_names.pattern()),
                        "steady_1d: the 1D steady solution (section Profile 1D), laterally uniform; isothermal: "
                        "at rest at Temperature, hydrostatic. Both with the seeded velocities below. particles: the "
                        "coarse-grained fields of a walled particle bed's snapshot, unseeded, and the continuum "
                        "compared with the particles' later snapshots (the entries below, docs/models.md).");
      prm.declare_entry("Temperature", "1", Patterns::Double(0), "T of the isothermal start (> 0).");
      prm.declare_entry("Amplitude", "0.01", Patterns::Double(0),
                        "rms of the seeded velocities over sqrt(T(y)): random modes cos(2 pi a x / W + phase) x "
                        "sin(pi b y / H) for u_y (cos(pi b y / H) for u_x), a, b = 1..Modes; 0 for none.");
      prm.declare_entry("Modes", "3", Patterns::Integer(1, 100), "Largest mode index a, b of the seed.");
      prm.declare_entry("Seed", "1", Patterns::Integer(0), "Seed of the random coefficients.");
      declare_particle_pairing(prm);
      prm.leave_subsection();
      declare_flow_numerics(prm);
      prm.enter_subsection("Run");
      declare_flow_run(prm, "0", "0: 2 per cell and element degree along each axis");
      prm.declare_entry("Steady tolerance", "1e-5", Patterns::Double(0),
                        "The bed is steady once the largest relative change of its lateral profiles (n, T) and the "
                        "change of the roll amplitude, per unit time, stay below this from one output to the end "
                        "(summary steady_time).");
      prm.leave_subsection();
    }

    continuum::BedNavierStokesSettings parse_bed_navier_stokes(ParameterHandler &prm, const std::string &file,
                                                               continuum::SolutionAddition &addition)
    {
      const Check check{file};
      continuum::BedNavierStokesSettings s;
      continuum::Steady1dSettings &bed = s.bed;
      bed.problem = continuum::Steady1dSettings::Problem::vibrated_bed;
      bed.closure = parse_closure(prm, check, 2);
      parse_bed_section(prm, check, bed);
      parse_bed_walls(prm, file, "", bed);
      prm.enter_subsection("Profile 1D");
      parse_numerics(prm, Check{file, "Profile 1D/"}, bed);
      prm.leave_subsection();
      s.flow.dimension = 2;
      prm.enter_subsection("Box");
      s.flow.box[0] = check.positive(prm, "Box/", "Width");
      const auto cells = dealii::Utilities::split_string_list(prm.get("Cells"));
      s.flow.cells = {{unsigned(std::stoul(cells[0])), unsigned(std::stoul(cells[1])), 1}};
      s.flow.grading = prm.get_double("Grading");
      prm.leave_subsection();
      prm.enter_subsection("Initial state");
      s.start = continuum::bed_start_names.value(prm.get("Kind"));
      s.initial_temperature = check.positive(prm, "Initial state/", "Temperature");
      s.amplitude = prm.get_double("Amplitude");
      s.modes = prm.get_integer("Modes");
      s.seed = prm.get_integer("Seed");
      if (s.start == continuum::BedStart::particles)
        {
          s.flow.box[1] = bed.height;
          s.flow.closure = bed.closure;
          PairedScene scene = PairedScene::bed("Initial state/", bed.mass_per_width, bed.gravity);
          const continuum::Steady1dSolution steady = continuum::solve_steady_1d(bed);
          if (steady.converged)
            {
              scene.top_y = steady.y;
              scene.top_n = steady.n;
              scene.top_T = steady.T;
            }
          addition = prepare_particle_pairing(prm, check, scene, s.flow);
        }
      prm.leave_subsection();
      parse_flow_numerics(prm, check, s.flow);
      prm.enter_subsection("Run");
      if (s.start == continuum::BedStart::particles && dealii::Utilities::trim(prm.get("Field grid cells")) != "0")
        check.fail("Run/Field grid cells", "must be 0 with Initial state/Kind = particles, which writes the fields "
                                           "on its own grid (Initial state/Grid cells)");
      parse_flow_run(prm, check, s.flow, s.write_fields);
      s.steady_tolerance = check.positive(prm, "Run/", "Steady tolerance");
      prm.leave_subsection();
      return s;
    }

    void run_navier_stokes_scene(ParameterHandler &prm, continuum::ContinuumScene which, const std::string &file,
                                 const std::string &dir, const std::function<void()> &before_run)
    {
      continuum::SolutionAddition addition;
      std::function<JsonObject()> solve;
      if (which == continuum::ContinuumScene::periodic_box)
        {
          const continuum::PeriodicBoxSettings s = parse_periodic_box(prm, Check{file}, addition);
          solve = [s, &dir, &addition] { return continuum::run_periodic_box(s, dir, addition); };
        }
      else
        {
          const continuum::BedNavierStokesSettings s = parse_bed_navier_stokes(prm, file, addition);
          solve = [s, &dir, &addition] { return continuum::run_bed_navier_stokes(s, dir, addition); };
        }
      start_mpi();
      if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        before_run();
      const JsonObject summary = solve();
      if (interrupted())
        return; // the command line reports the signal and the checkpoint
      if (summary.text("message") != "completed")
        throw std::runtime_error("the integration stopped: " + summary.text("message") + " (summary.json written)");
    }
  } // namespace continuum_input

  void stop_mpi() { continuum_input::run_mpi.reset(); }
} // namespace granscale::app
