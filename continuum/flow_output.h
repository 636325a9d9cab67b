// What the Navier-Stokes scenes (periodic_box, vibrated_bed_navier_stokes)
// write alike: their output directories, the solver's figures, output.h5 with
// a caller's addition, and the fields on the grid of the output points at
// every output, into output.h5's /fields.  No deal.II here.
#pragma once

#include "common/hdf5_file.h"
#include "common/json.h"
#include "continuum/navier_stokes.h"

#include <memory>
#include <string>

namespace granscale::continuum
{
  /// The scenes' output directory `dir` (nothing if empty): created by rank 0, the VTU series into
  /// DIR/fields (with `write_fields`) and the checkpoint into DIR/checkpoint.
  void direct_outputs(NavierStokesSettings &flow, const std::string &dir, bool write_fields);

  /// The scenes' common end: the solver's cost and refused residuals into the summary, then
  /// `addition` (if any; called on every rank) adds to the summary and to rank 0's output.h5 in
  /// `dir`, then rank 0 writes DIR/summary.json. Returns that output.h5 for the scene's own
  /// datasets (null on the other ranks or without a directory).
  std::unique_ptr<Hdf5File> write_summary_and_open_output(const std::string &dir, const NavierStokesSolution &sol,
                                                          JsonObject &j, const SolutionAddition &addition);

  /// /fields/{time, number_density, velocity, temperature, cells, box} of the records' grid
  /// samples (rows: outputs; cells with x fastest), with `description` as the group's attribute.
  /// Nothing without grid samples.
  void write_grid_fields(Hdf5File &h5, const NavierStokesSettings &flow, const NavierStokesSolution &sol,
                         const std::string &description);
} // namespace granscale::continuum
