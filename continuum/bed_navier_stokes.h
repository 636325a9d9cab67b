// The continuum scene `vibrated_bed_navier_stokes`: the vibrated bed of the
// 1D solvers (the same closure, floor, lid, gravity and mass per width) as a
// 2D Navier-Stokes problem of a given width (navier_stokes.h, walls across y,
// periodic in x), started from the 1D steady profile (or the isothermal one)
// with a small seeded velocity field, run to its steady state: laterally
// averaged profiles against the 1D solution, and the convection rolls (their
// amplitude and lateral wavelength) as they grow or decay.
// Outputs: docs/outputs.md, "vibrated_bed_navier_stokes".  No deal.II here.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
#include "continuum/lateral_profiles.h"
#include "continuum/navier_stokes.h"
#include "continuum/steady_1d.h"

#include <string>
#include <vector>

namespace granscale::continuum
{
  enum class BedStart
  {
    steady_1d,  ///< the 1D steady solver's profiles, laterally uniform
    isothermal, ///< at rest, isothermal at the initial temperature, hydrostatic
    particles   ///< the caller's flow.initial_state (a walled particle run's coarse-grained fields), unseeded
  };
  inline const NameTable<BedStart, 3> bed_start_names{"initial state",
                                                      {{{BedStart::steady_1d, "steady_1d"},
                                                        {BedStart::isothermal, "isothermal"},
                                                        {BedStart::particles, "particles"}}}};

  struct BedNavierStokesSettings
  {
    /// The bed (closure, height, mass per width, gravity, floor, lid) and the numerics of its 1D
    /// steady reference.
    Steady1dSettings bed;
    /// The 2D numerics (box[0] is the width, cells, grading, degree, tolerances, times, grid); the
    /// scene sets the dimension, the closure, the walls, the gravity and the height from `bed`.
    NavierStokesSettings flow;
    BedStart start = BedStart::steady_1d;
    double initial_temperature = 1.0; ///< of the isothermal start
    /// The seeded velocities: random modes cos/sin(2 pi a x / W) x sin(pi b y / H) (u_y; cos for u_x)
    /// for a, b = 1..modes, rms amplitude sqrt(T(y)), Gaussian coefficients of `seed`.
    double amplitude = 1e-2;
    unsigned int modes = 3;
    unsigned long seed = 1;
    /// The bed is steady once the largest relative change of its lateral profiles and the change of
    /// the roll amplitude, per unit time, stay below this.
    double steady_tolerance = 1e-5;
    bool write_fields = true;
  };

  /// Solve and write summary.json, output.h5 and fields/ into output_dir (rank 0 writes; every rank
  /// solves); `addition` (a pairing with particles) adds to both before they are written.  Throws
  /// std::invalid_argument for settings the scene cannot run (also when the 1D steady start does not
  /// converge, or when start = particles comes without flow.initial_state and flow.grid_cells).
  JsonObject run_bed_navier_stokes(const BedNavierStokesSettings &s, const std::string &output_dir,
                                   const SolutionAddition &addition = {});
} // namespace granscale::continuum
