// The units of every dataset granscale writes, in one table.  All quantities are in reduced units:
// lengths in particle diameters sigma, masses in particle masses m, energies in epsilon (k_B = 1,
// so temperatures are energies too; epsilon is the temperature a scene file's temperatures are
// given in: the initial, bath or wall temperature), times in tau = sigma sqrt(m / epsilon); d is the
// dimension (the file's root attribute `dimension`).  Hdf5File puts the units of each dataset it
// writes into the dataset's `units` attribute (docs/outputs.md, "Units").
#pragma once

#include <string_view>

namespace granscale
{
  /// The units of the dataset at `path` ("1" for pure numbers and counts), or nullptr if the table
  /// has no entry for it.  Matched on the last component of the path, after the dataset's own
  /// entries (a few names mean different things in different groups); "_error", "_mean", "_1d",
  /// "min_" and "max_" take the units of what they qualify.
  const char *dataset_units(std::string_view path);
} // namespace granscale
