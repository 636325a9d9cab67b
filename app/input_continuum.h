// Declarations and parsing of the continuum problems' parameters
// (homogeneous_0d, vibrated_bed_1d, inclined_channel_1d); see input.h.
#pragma once

#include <functional>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::continuum
{
  struct NavierStokesSettings;
}

namespace granscale::app
{
  /// Finalise the MPI (and PETSc) a periodic-box run started, if any: main calls it before it returns
  /// (deal.II's finalisation cannot run among the static destructors).
  void stop_mpi();

  /// True for the scenes of the continuum model.
  bool is_continuum_scene(const std::string &scene);
  /// Declare every entry of a continuum scene (the common entries are declared by the caller).
  void declare_continuum_scene(dealii::ParameterHandler &prm, const std::string &scene);
  /// Check a parsed continuum scene (InputError for bad values), call `before_run` (which writes
  /// parameters.prm), then run it into `dir`.
  struct EntryCheck;
  /// Section Numerics of the Navier-Stokes scenes (element degree, IDA tolerances, the residual
  /// budget), also in the 2D bed study.
  void declare_flow_numerics(dealii::ParameterHandler &prm);
  void parse_flow_numerics(dealii::ParameterHandler &prm, const EntryCheck &check, continuum::NavierStokesSettings &flow);

  void run_continuum_scene(dealii::ParameterHandler &prm, const std::string &scene, const std::string &file,
                           const std::string &dir, const std::function<void()> &before_run);
} // namespace granscale::app
