// Instantaneous coarse-grained fields of point particles on a periodic grid
// (a snapshot's n, u and T at a kernel width), their interpolation between
// the cell centres, and the rms differences of two flows on one grid: the
// pieces of a paired run in a periodic box, where the continuum starts from
// the particles' fields and is compared with their later fields.
// docs/models.md, "Paired runs in a periodic box".  No deal.II here.
#pragma once

#include "coupling/kernel.h"

#include <array>
#include <vector>

namespace granscale::coupling
{
  /// A periodic grid of cells over a box with the origin at 0; values live at the cell centres,
  /// numbered with x fastest.
  struct PeriodicGrid
  {
    int dim = 2;
    std::array<double, 3> box{{1, 1, 1}};
    std::array<int, 3> cells{{1, 1, 1}};
    std::size_t size() const;
    double spacing(int axis) const { return box[axis] / cells[axis]; }
    /// The centre of cell `index`.
    std::array<double, 3> centre(std::size_t index) const;
  };

  /// n, u and T on a grid: n and T one value per cell, u dim values per cell.
  struct GridFlow
  {
    PeriodicGrid grid;
    std::vector<double> n, u, T;
  };

  /// The kernel fields of N particles (positions x and velocities v, N x dim) in the periodic box of
  /// `grid`: n = sum phi(x - x_i) (the product kernel), n u = sum v_i phi, and
  /// d n T = sum |v_i - u|^2 phi, at every cell centre.  Where n vanishes, u = 0 and T = 0.
  GridFlow particle_fields(const PeriodicGrid &grid, const std::vector<double> &x, const std::vector<double> &v,
                           const Kernel &kernel);

  /// Periodic multilinear interpolation between the cell centres of component c of a field with
  /// `components` values per cell.
  double interpolate(const PeriodicGrid &grid, const std::vector<double> &field, int components, int c,
                     const std::array<double, 3> &x);

  /// rms of a - b over the cells: n relative to the mean n of b, u relative to the thermal speed
  /// sqrt(<T>) of b (mass-weighted), T relative to <T>.
  struct FlowDifference
  {
    double n = 0, u = 0, T = 0;
  };
  FlowDifference rms_difference(const GridFlow &a, const GridFlow &b);
} // namespace granscale::coupling
