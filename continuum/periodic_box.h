// The continuum scene `periodic_box`: the 2D or 3D granular Navier-Stokes
// equations (navier_stokes.h) in a periodic box, from the homogeneous state
// with a seeded perturbation (a shear mode, the growing longitudinal mode, or
// random velocities), with the seeded mode's growth rate measured against the
// linear stability of the homogeneous cooling state (hcs_dispersion.h).
// Outputs: docs/outputs.md, "periodic_box".  No deal.II in this header.
#pragma once

#include "common/hdf5_file.h"
#include "common/json.h"
#include "common/name_table.h"
#include "continuum/navier_stokes.h"

#include <functional>
#include <string>

namespace granscale::continuum
{
  enum class Perturbation
  {
    none,
    shear_mode,        ///< u_y = A sqrt(T0) sin(k x)
    longitudinal_mode, ///< the eigenvector of the largest longitudinal rate at k (must be real)
    random,            ///< velocities from random Fourier modes up to a wavenumber, rms A sqrt(T0)
    particles          ///< the caller's initial state (a particle snapshot's coarse-grained fields)
  };

  inline const NameTable<Perturbation, 5> perturbation_names{"perturbation",
                                                             {{{Perturbation::none, "none"},
                                                               {Perturbation::shear_mode, "shear_mode"},
                                                               {Perturbation::longitudinal_mode, "longitudinal_mode"},
                                                               {Perturbation::random, "random"},
                                                               {Perturbation::particles, "particles"}}}};

  struct PeriodicBoxSettings
  {
    NavierStokesSettings flow; ///< its initial_state and wavevectors are set by the scene
    double packing_fraction = 0.1;
    double initial_temperature = 1;
    Perturbation perturbation = Perturbation::shear_mode;
    double amplitude = 1e-3;  ///< relative: A sqrt(T0) for velocities, A for n and T
    unsigned int mode = 1;    ///< k = 2 pi mode / L_x (shear and longitudinal modes); the largest |m| of random
    unsigned long seed = 1;   ///< random perturbation
    bool write_fields = true; ///< VTU files and their PVD series in fields/
  };

  /// Solve, measure and write summary.json, output.h5 and fields/ into output_dir (rank 0 writes;
  /// every rank solves).  Throws std::invalid_argument for settings the scene cannot run.
  JsonObject run_periodic_box(const PeriodicBoxSettings &s, const std::string &output_dir,
                              const SolutionAddition &addition = {});
} // namespace granscale::continuum
