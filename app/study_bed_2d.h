// The vibrated bed in two dimensions (`Study = vibrated_bed_2d`): the bed of
// the profile study (the same sections) at several widths, each with particle
// replicas that record their convection rolls (Statistics/Lateral modes) and
// a 2D Navier-Stokes run of the same width (continuum/bed_navier_stokes.h)
// from the 1D steady profile: laterally averaged profiles of particles, 2D and
// 1D continuum side by side, and the rolls' amplitude and mode per height,
// particles against the 2D continuum, with errors over replicas.
// docs/models.md, "The vibrated bed in 2D".
#pragma once

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  /// Section "Two dimensions" (the profile study's sections are declared with it).
  void declare_bed_2d_section(dealii::ParameterHandler &prm);
  /// Run a parsed vibrated_bed_2d study file (every rank calls it); returns the output directory.
  std::string run_bed_2d_study(dealii::ParameterHandler &prm, const std::string &file, const std::string &output_dir,
                               bool report, bool check = false);
} // namespace granscale::app
