// Granular Navier-Stokes in two (and three) dimensions: mass, momentum and
// energy of a granular gas with the closures of continuum/closures.h, on a
// p4est mesh (deal.II parallel::distributed::Triangulation) with PETSc
// vectors, integrated by SUNDIALS IDA (variable-order BDF) with the exact
// Jacobian, so that `mpirun -np K` runs one field on K ranks.
//
// The unknowns are ln n, u and ln T (n and T stay positive by construction);
// the equations are tested in conservation form, so that the discrete mass,
// momentum and energy (quadrature sums) change only by the fluxes, the
// energy sink and the integrator's truncation.  Equations, discretisation and
// stabilisation: docs/models.md, "Granular Navier-Stokes in 2D and 3D".
// Periodic boxes, or walls across the last axis with gravity (the wall laws of
// wall_laws.h, shared with the 1D solvers).  No deal.II in this header.
#pragma once

#include "continuum/closures.h"
#include "continuum/wall_laws.h"

#include <array>
#include <complex>
#include <functional>
#include <string>
#include <vector>

namespace granscale
{
  class JsonObject;
  class Hdf5File;
} // namespace granscale

namespace granscale::continuum
{
  /// The integration stops with a message when the lowest temperature falls below this fraction of
  /// the mean (a cluster whose temperature collapses: the closures no longer describe it).
  constexpr double temperature_collapse = 1e-8;
  /// ... and, by default, when the temperature at a quadrature point of a residual exceeds this
  /// multiple of the highest temperature of the initial state (a hot spot running away in a near
  /// vacuum, where n falls as T grows and no closure holds either).
  constexpr double temperature_runaway = 1e6;

  /// n, u (three entries; the first `dimension` used) and T at a point.
  struct FlowState
  {
    double n = 0;
    std::array<double, 3> u{};
    double T = 0;
  };

  struct NavierStokesSettings
  {
    int dimension = 2;
    ClosureSettings closure;                 ///< closure.dimension must equal dimension
    std::array<double, 3> box{{40, 40, 40}}; ///< side lengths (periodic in every direction without walls)
    std::array<unsigned int, 3> cells{{16, 16, 16}};
    /// Walls across the last axis instead of its periodicity: `bottom` at x_d = 0, `top` at
    /// x_d = box[d - 1]; impermeable (the normal velocity vanishes there), with the traction and the
    /// energy flux of the wall laws (wall_laws.h) at the gas state on the wall.  The other axes stay
    /// periodic.
    bool walls = false;
    WallModel bottom, top;
    /// With walls: ratio of the largest to the smallest cell along the last axis, graded
    /// geometrically toward both walls (toward the bottom only for an open top); 1: uniform.
    double grading = 1.0;
    /// Body force per mass (a bed's gravity is {0, -g} in 2D).
    std::array<double, 3> gravity{};
    unsigned int degree = 2; ///< FE_Q degree of every field
    /// The near vacuum's drift toward mechanical equilibrium (docs/models.md): mass, momentum and
    /// energy advected by u_d = -D (grad(n T) - n g) / (n T), D = L sqrt(T) x^4 / (1 + x^4),
    /// x = l / L, l the mean free path and L this number times the box length (the distance between
    /// the walls, or the largest side without walls).  It fills the density holes that the Galerkin
    /// mass equation, which has no diffusion of its own, digs where l exceeds the box many times
    /// over.  0: none.
    double vacuum_knudsen = 0;
    /// The Kramers bath of the driven gas as sources (continuous, as homogeneous_0d's): momentum
    /// -n u / tau_b, energy d n (T_b - T) / tau_b - n |u|^2 / tau_b.
    bool bath = false;
    double bath_temperature = 1.0;
    double damping_time = 100.0; ///< tau_b
    double end_time = 10;
    double output_interval = 1;
    double relative_tolerance = 1e-6;
    double absolute_tolerance = 1e-8;
    /// The integration stops with a message once a temperature exceeds this multiple of the initial
    /// state's highest (see temperature_runaway).
    double runaway_factor = temperature_runaway;
    /// The integration stops with a message once IDA has asked for this many residuals.
    unsigned long maximum_residual_evaluations = 200000;
    /// The initial fields, as functions of the position (box corner at the origin).
    std::function<FlowState(const std::array<double, 3> &)> initial_state;
    /// Optional volume sources (x, t) -> (mass, momentum x, y, z, energy), added to the equations'
    /// right-hand sides (a manufactured solution's forcing; empty for none).
    std::function<std::array<double, 5>(const std::array<double, 3> &, double)> source;
    /// Optional boundary data (x, t) -> (mass, momentum x, y, z, energy) at a wall point, subtracted
    /// from the wall terms (a manufactured solution's: the wall law at the exact state less the exact
    /// flux through the wall; empty for none).
    std::function<std::array<double, 5>(const std::array<double, 3> &, double)> boundary_source;
    /// Optional exact solution (x, t): every record then carries the L2 errors of the fields.
    std::function<FlowState(const std::array<double, 3> &, double)> exact;
    /// Wavevectors whose Fourier coefficients of n, u and T are recorded at every output.
    std::vector<std::array<double, 3>> wavevectors;
    /// Cells per axis of a periodic grid (box corner at the origin, values at the cell centres, x
    /// fastest) on which every record samples n, u and T; 0: none.
    std::array<unsigned int, 3> grid_cells{{0, 0, 0}};
    /// Where the VTU files and their PVD series go ("" for none).
    std::string vtu_directory;
    /// Where the checkpoint (the mesh, the state and checkpoint.json) is written at every output and
    /// when a SIGTERM or SIGINT stops the run ("" for none).
    std::string checkpoint_directory;
    /// A checkpoint directory to continue from (its time becomes the start; the mesh, degree and
    /// dimension must be those of these settings); "" to start from initial_state.
    std::string restart_from;
  };

  /// What is recorded at each output time (integrals over the box, summed over the ranks).
  struct NavierStokesRecord
  {
    double time = 0;
    double mass = 0;                  ///< integral of n
    std::array<double, 3> momentum{}; ///< integral of n u
    double energy = 0;                ///< integral of n |u|^2/2 + (d/2) n T
    double energy_rate = 0;           ///< integral of dE/dt (from IDA's y')
    double dissipation = 0;           ///< integral of (d/2) n T zeta
    double bath_power = 0;            ///< integral of the bath's energy source (0 without a bath)
    double gravity_power = 0;         ///< integral of n u . g
    /// Energy into the gas through the bottom and the top wall per unit time (the wall law's flux
    /// of fluctuation energy less the traction's work on the slip): dE/dt = gravity_power +
    /// wall_power[0] + wall_power[1] + bath_power - dissipation.
    std::array<double, 2> wall_power{};
    double mean_temperature = 0;      ///< integral of n T over the mass
    double min_n = 0, max_n = 0, min_T = 0, max_T = 0; ///< over the quadrature points
    /// With an exact solution: the L2 norms of n, u_0, u_1, u_2 and T minus their exact values.
    std::array<double, 5> l2_error{};
    /// Per wavevector k: (1/V) integral of f exp(-i k.x) for f = n, u_0, u_1, u_2, T.
    std::vector<std::array<std::complex<double>, 5>> modes;
    /// With grid_cells: per grid cell n, u_0 .. u_(d-1), T (d + 2 values, cells with x fastest).
    std::vector<double> grid;
  };

  struct NavierStokesSolution
  {
    bool completed = false;
    bool interrupted = false; ///< a SIGTERM or SIGINT stopped the run at an output (its checkpoint written)
    double start_time = 0;    ///< 0, or the time of the checkpoint the run continued from
    std::string message;
    std::vector<NavierStokesRecord> records; ///< at t = 0 and every output interval
    unsigned long residual_evaluations = 0;
    unsigned long jacobian_setups = 0;
    /// Residuals refused (IDA then cuts its step): at or above the closure's maximum solid
    /// fraction at a quadrature point, or with terms that are not finite.
    unsigned long refused_dense = 0, refused_nonfinite = 0;
    unsigned long dofs = 0;
    unsigned int ranks = 1;
    double wall_seconds = 0;
  };

  /// What a caller adds to a scene's outputs after the solve (a pairing with particles): called on
  /// every rank with the solution and the summary; `h5` is output.h5 on rank 0 and null elsewhere.
  using SolutionAddition = std::function<void(const NavierStokesSolution &, JsonObject &, Hdf5File *h5)>;

  /// Largest difference, relative to the column's largest entry, between the assembled Jacobian
  /// dF/dy + alpha dF/dy' and central differences of the residual, over the unconstrained rows and
  /// columns, at the initial state with y' = 0.1 y (a test of the exact Jacobian; one rank).
  double navier_stokes_jacobian_error_against_finite_differences(const NavierStokesSettings &s, double alpha);

  /// The discretisation a checkpoint belongs to (dimension, degree, cells, box), as text.
  std::string discretisation_text(const NavierStokesSettings &s);

  /// Integrate on MPI_COMM_WORLD (MPI and PETSc must be initialised, e.g. by deal.II's
  /// MPI_InitFinalize).  Never throws for a failing integration (completed = false, the message says
  /// why); throws std::invalid_argument for impossible settings.
  NavierStokesSolution solve_navier_stokes(const NavierStokesSettings &s);
} // namespace granscale::continuum
