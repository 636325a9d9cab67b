// The particle scenes' parameter sections, one file per family (input_homogeneous.cc,
// input_walled.cc, input_double_well.cc): each family declares its entries once and parses them
// into its library's settings struct with its checks (InputError naming the file and the entry);
// input.cc reads a scene file, picks the family from its Scene entry and dispatches.  Only app/
// includes this.
#pragma once

#include "app/parameter_sections.h"

#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace granscale::scenes
{
  struct HomogeneousSceneSettings;
  struct WalledSceneSettings;
  struct DoubleWellSettings;
} // namespace granscale::scenes

namespace granscale::app::input_detail
{
  /// A checked value: `where` is "file: entry 'Section/Name'".
  using Checker = EntryCheck;

  /// The comma-separated positive numbers of the current subsection's `entry`; messages name
  /// `section` + entry.
  std::vector<double> parse_positive_list(dealii::ParameterHandler &prm, const std::string &entry, const Checker &check,
                                          const std::string &section);
  /// The comma-separated positive widths of the current subsection's 'Widths' entry.
  std::vector<double> parse_widths(dealii::ParameterHandler &prm, const Checker &check);

  /// Section Coarse graining's slab entries (walled and homogeneous scenes alike).
  void declare_slab_coarse_graining(dealii::ParameterHandler &prm);

  void declare_homogeneous(dealii::ParameterHandler &prm, bool driven);
  scenes::HomogeneousSceneSettings parse_homogeneous(dealii::ParameterHandler &prm, const std::string &file);

  /// A bed (`bed`) or the Du-Li-Kadanoff gas.
  void declare_walled(dealii::ParameterHandler &prm, bool bed);
  scenes::WalledSceneSettings parse_walled(dealii::ParameterHandler &prm, const std::string &file);
  void declare_channel(dealii::ParameterHandler &prm);
  scenes::WalledSceneSettings parse_channel(dealii::ParameterHandler &prm, const std::string &file);

  void declare_double_well(dealii::ParameterHandler &prm);
  scenes::DoubleWellSettings parse_double_well(dealii::ParameterHandler &prm, const std::string &file);
} // namespace granscale::app::input_detail
