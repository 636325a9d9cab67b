// Instantaneous coarse-grained fields of point particles on a grid of cells
// (a snapshot's n, u and T at a kernel width, or their mean over a few
// snapshots), their interpolation between the cell centres, and the rms
// differences of two flows on one grid: the pieces of a paired run, where the
// continuum starts from the particles' fields and is compared with their later
// fields (a periodic box, or a bed between walls).  docs/models.md, "Paired
// runs with particles".  No deal.II here.
#pragma once

#include "coupling/kernel.h"

#include <array>
#include <vector>

namespace granscale::coupling
{
  /// A grid of cells over a box with the origin at 0; values live at the cell centres, numbered with
  /// x fastest.  Periodic along every axis, or with walls at 0 and box across the last axis
  /// (`walled_last`): there the cells cover [0, box] and nothing wraps.
  struct PointGrid
  {
    int dim = 2;
    std::array<double, 3> box{{1, 1, 1}};
    std::array<int, 3> cells{{1, 1, 1}};
    bool walled_last = false;
    bool periodic(int axis) const { return !(walled_last && axis == dim - 1); }
    std::size_t size() const;
    double spacing(int axis) const { return box[axis] / cells[axis]; }
    /// The centre of cell `index`.
    std::array<double, 3> centre(std::size_t index) const;
  };

  /// n, u and T on a grid: n and T one value per cell, u dim values per cell.
  struct GridFlow
  {
    PointGrid grid;
    std::vector<double> n, u, T;
  };

  /// The kernel sums of particles on a grid, over one or more snapshots: per cell sum phi, sum v phi
  /// and sum |v|^2 phi (the product kernel, nearest image along periodic axes), each particle's
  /// weights normalised to 1 over the cells along each axis, so that the mass and momentum sum rules
  /// hold to round-off; across a wall the kernel is cut there and renormalised over the cells inside,
  /// so a particle near a wall keeps its whole mass in the box.
  class PointFieldSums
  {
  public:
    PointFieldSums(const PointGrid &grid, const Kernel &kernel);
    /// Add one snapshot's N particles (positions x and velocities v, N x dim).
    void add(const std::vector<double> &x, const std::vector<double> &v);
    int snapshots() const { return snapshots_; }
    /// The mean over the snapshots added: n = <sum phi>, n u = <sum v phi>, d n T = <sum |v|^2 phi>
    /// - n |u|^2 (a mass-weighted mean in time, as the time-averaged fields of the scenes).  Where n
    /// vanishes, u = 0 and T = 0.
    GridFlow fields() const;

  private:
    PointGrid grid_;
    Kernel kernel_;
    int snapshots_ = 0;
    std::vector<double> mass_, momentum_, energy_;
  };

  /// The kernel fields of one snapshot: PointFieldSums of it alone.
  GridFlow particle_fields(const PointGrid &grid, const std::vector<double> &x, const std::vector<double> &v,
                           const Kernel &kernel);

  /// Multilinear interpolation between the cell centres of component c of a field with `components`
  /// values per cell: periodic along periodic axes; across a wall constant between the wall and the
  /// first (last) centre.
  double interpolate(const PointGrid &grid, const std::vector<double> &field, int components, int c,
                     const std::array<double, 3> &x);

  /// rms of a - b over the cells where `use` holds (all if empty): n relative to the mean n of b
  /// there, u relative to the thermal speed sqrt(<T>) of b there (mass-weighted), T relative to <T>;
  /// `cells` of them.  NaN for no cell.
  struct FlowDifference
  {
    double n = 0, u = 0, T = 0;
    std::size_t cells = 0;
  };
  FlowDifference rms_difference(const GridFlow &a, const GridFlow &b, const std::vector<bool> &use = {});
} // namespace granscale::coupling
