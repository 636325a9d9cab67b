// The parameter sections the continuum scenes share, declared once each (app/input_continuum.cc)
// and used by the 1D problems there and by the Navier-Stokes scenes (app/input_navier_stokes.cc):
// the closure, the steady solver's numerics, the bath, the homogeneous state, the bed; and the
// Navier-Stokes scenes' declarations and parsers the dispatch calls.  Only those two files
// include this.
#pragma once

#include "app/input.h"
#include "continuum/bed_navier_stokes.h"
#include "continuum/closures.h"
#include "continuum/periodic_box.h"
#include "continuum/scene_names.h"
#include "continuum/steady_1d.h"

#include <functional>
#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app::continuum_input
{
  using Check = EntryCheck;

  /// Numerics/Element degree (inside the caller's section).
  void declare_element_degree(dealii::ParameterHandler &prm);
  /// Section Closure; `homogeneous` also allows Radial distribution = auto and the 3D closures.
  void declare_closure(dealii::ParameterHandler &prm, bool homogeneous);
  continuum::ClosureSettings parse_closure(dealii::ParameterHandler &prm, const Check &check, int dimension);
  /// Section Numerics of the steady 1D solver (inside the caller's section for the 2D bed's Profile 1D).
  void declare_numerics(dealii::ParameterHandler &prm);
  void parse_numerics(dealii::ParameterHandler &prm, const Check &check, continuum::Steady1dSettings &s);
  /// The entries of a Forcing section: the Kramers bath.
  void declare_bath(dealii::ParameterHandler &prm);
  void parse_bath(dealii::ParameterHandler &prm, const Check &check, bool &on, double &temperature,
                  double &damping_time);
  /// Sections Closure and State of a homogeneous gas.
  void declare_homogeneous_state(dealii::ParameterHandler &prm);
  void parse_homogeneous_state(dealii::ParameterHandler &prm, const Check &check, continuum::ClosureSettings &closure,
                               double &packing_fraction, double &initial_temperature);
  /// Section Bed (or Channel) of a 1D problem whose closure is parsed.
  void declare_bed_section(dealii::ParameterHandler &prm);
  void parse_bed_section(dealii::ParameterHandler &prm, const Check &check, continuum::Steady1dSettings &s);

  /// The Navier-Stokes scenes (app/input_navier_stokes.cc).
  void declare_periodic_box(dealii::ParameterHandler &prm);
  continuum::PeriodicBoxSettings parse_periodic_box(dealii::ParameterHandler &prm, const Check &check,
                                                    continuum::SolutionAddition &addition);
  void declare_bed_navier_stokes(dealii::ParameterHandler &prm);
  continuum::BedNavierStokesSettings parse_bed_navier_stokes(dealii::ParameterHandler &prm, const std::string &file,
                                                             continuum::SolutionAddition &addition);
  /// MPI (and PETSc) of a plain run, started by the periodic box (the other scenes need no MPI);
  /// stop_mpi (app/input_continuum.h) ends it.
  void start_mpi();
  /// Read, run and check a Navier-Stokes scene (`which`: periodic_box or vibrated_bed_navier_stokes):
  /// MPI started, `before_run` on rank 0, an integration that did not complete an error naming its
  /// message (summary.json written), a signal left to the command line to report.
  void run_navier_stokes_scene(dealii::ParameterHandler &prm, continuum::ContinuumScene which, const std::string &file,
                               const std::string &dir, const std::function<void()> &before_run);
} // namespace granscale::app::continuum_input
