// A Navier-Stokes continuum run started from a particle run and paired with
// it: the continuum's initial n, u, T are the particles' coarse-grained fields
// at one kernel and width (the mean over the snapshots of a window around the
// start), and at every output the continuum is held against the particles'
// fields at the same time, coarse-grained alike: rms differences, and the time
// at which the two part.  Two scenes pair: `periodic_box` (Perturbation/Kind =
// particles, with a periodic particle run) and `vibrated_bed_navier_stokes`
// (Initial state/Kind = particles, with a walled bed), where every comparison
// is also made per Knudsen band of the particles' rows and the convection of
// both is measured alike.  docs/models.md, "Paired runs with particles".
#pragma once

#include "app/parameter_sections.h"
#include "continuum/navier_stokes.h"

#include <map>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  /// The pairing's entries, declared inside the current subsection (Perturbation of the periodic box,
  /// Initial state of the bed).
  void declare_particle_pairing(dealii::ParameterHandler &prm);

  /// What the continuum scene is, for the checks of the particle run against it.
  struct PairedScene
  {
    std::string section;   ///< the subsection of the pairing's entries, with its slash ("Perturbation/")
    bool walled = false;   ///< a bed: walls across the last axis, lateral profiles and Knudsen bands
    double mass_per_width = 0; ///< walled: the bed's N / W, which the snapshot must have
    double gravity = 0;        ///< walled: the bed's g, checked against the particle run's summary
    /// walled: the shape of the initial state above the particles' dilute top (the continuum's own 1D
    /// steady profile of the bed, in its coordinates); empty: isothermal and hydrostatic.
    std::vector<double> top_y, top_n, top_T;

    static PairedScene periodic(const std::string &section)
    {
      PairedScene s;
      s.section = section;
      return s;
    }
    static PairedScene bed(const std::string &section, double mass_per_width, double gravity)
    {
      PairedScene s;
      s.section = section;
      s.walled = true;
      s.mass_per_width = mass_per_width;
      s.gravity = gravity;
      return s;
    }
  };

  /// A study's pairing figures over its runs (key: the runs' values, NaN where a run has none): per key
  /// the mean over the finite values, its standard error (`_error`, from 3 values on) and, for the
  /// parting times, how many runs parted within the duration (`_runs`).
  void set_pairing_estimates(JsonObject &j, const std::map<std::string, std::vector<double>> &values);

  /// Read the pairing's entries (inside their subsection), set flow's initial state and sampling grid
  /// from the particles' fields, and return what adds the comparison to the outputs.  InputError
  /// naming the entry for a snapshot or a particle run that cannot be paired with this scene.
  continuum::SolutionAddition prepare_particle_pairing(dealii::ParameterHandler &prm, const EntryCheck &check,
                                                       const PairedScene &scene, continuum::NavierStokesSettings &flow);
} // namespace granscale::app
