// The cooling gas's instability study (`Study = hcs_instability`): free
// cooling particle runs in boxes across the critical size that the linear
// stability of the cooling state predicts (continuum/hcs_dispersion.h), for
// several restitutions; the shear mode's growth rate measured from the
// particles' Fourier modes (coupling/mode_rates.h) in each box, its fit
// against k^2 (cooling term and viscous term separately), and the critical
// box size measured from particles beside the prediction, with errors over
// replicas.  Replicas and points are spread over the MPI ranks.
// docs/models.md, "Mode growth rates from particles".
#pragma once

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  void declare_hcs_study(dealii::ParameterHandler &prm);
  /// Run a parsed hcs_instability study file (every rank calls it); returns the output directory.
  std::string run_hcs_study(dealii::ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                            bool report, bool check = false);
} // namespace granscale::app
