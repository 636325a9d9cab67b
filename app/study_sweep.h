// Sweep studies (`Study = sweep`): one particle scene file run over
// independent replicas and over the values of one of its entries, its
// headline figures (summary.json keys) combined over the replicas and held
// against references: the scene's own kinetic-theory keys, numbers, or the
// zero-dimensional continuum (homogeneous scenes).  Replicas and points are
// spread over the MPI ranks.  See app/study.h; docs/models.md "Paired studies".
#pragma once

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  void declare_sweep_study(dealii::ParameterHandler &prm);
  /// Run a parsed sweep study file (every rank calls it); returns the output directory.
  std::string run_sweep_study(dealii::ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                              bool report, bool check = false);
} // namespace granscale::app
