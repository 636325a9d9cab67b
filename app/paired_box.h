// A periodic-box continuum run started from a particle snapshot and paired
// with the particles (Perturbation/Kind = particles of `periodic_box`): the
// continuum's initial n, u, T are the snapshot's coarse-grained fields at one
// kernel and width (the continuum's fields are then fields at that
// resolution); at every output they are held against the particles' snapshot
// at the same time, coarse-grained alike, with the rms differences and the
// time at which the two part.  docs/models.md,
// "Paired runs in a periodic box".
#pragma once

#include "app/parameter_sections.h"
#include "continuum/periodic_box.h"

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  /// The pairing's entries, declared inside subsection Perturbation.
  void declare_particle_pairing(dealii::ParameterHandler &prm);

  /// Read the pairing's entries (inside subsection Perturbation), set the settings' initial state and
  /// sampling grid from the snapshot, and return what adds the comparison to the outputs.
  /// InputError naming the entry for a snapshot that cannot be used.
  continuum::PeriodicBoxAddition prepare_particle_pairing(dealii::ParameterHandler &prm, const EntryCheck &check,
                                                          continuum::PeriodicBoxSettings &s);
} // namespace granscale::app
