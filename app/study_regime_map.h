// Regime maps (`Study = regime_map`): one profile study (a bed or a channel)
// run at a list of points of one or more of its entries (restitution,
// inclination, ...), each point a whole paired study in its own directory;
// the map collects, per point, the hydrodynamic band's rms difference of every
// closure and quantity (with its resolution as error bar), the local tests'
// factors, and the scale-separation parameters: sqrt(1 - r^2), N (1 - r) and
// the bulk Knudsen number (the median over the compared points of the
// particles' local Kn).  See docs/models.md "Regime maps".
#pragma once

#include <string>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::app
{
  void declare_regime_map_study(dealii::ParameterHandler &prm);
  /// Run a parsed regime-map file (every rank calls it); returns the output directory.
  std::string run_regime_map_study(dealii::ParameterHandler &prm, const std::string &file,
                                   const std::string &output_dir, bool report, bool check = false);
} // namespace granscale::app
