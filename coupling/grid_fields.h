// Coarse-graining with every direction resolved, on a periodic grid (2D or
// 3D homogeneous scenes), at many widths from one pass: the analogue of
// slab_fields.h.  Straight flights deposit the exact time spent in each cell
// (grid traversal), collisions their dp_i (x) r_ij along the bond by the
// length in each cell; smoothing is the separable product kernel
// phi(x) phi(y) (phi(z)) of the chosen shape and width, one discrete
// convolution per axis.  Sum rules hold to round-off as for slabs.  No deal.II.
#pragma once

#include "coupling/kernel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace granscale::coupling
{
  struct GridGeometry
  {
    int dim = 2;
    std::array<double, 3> box{{1.0, 1.0, 1.0}}; ///< extent of the grid per axis
    std::array<int, 3> cells{{1, 1, 1}};
    /// Periodic per axis; a walled axis is not (its grid should extend beyond the walls by the
    /// largest kernel support, so that smoothing loses nothing: `lower` < 0 and box > the height).
    std::array<bool, 3> periodic{{true, true, true}};
    std::array<double, 3> lower{{0.0, 0.0, 0.0}}; ///< grid origin per axis
    bool walls() const
    {
      for (int k = 0; k < dim; ++k)
        if (!periodic[k])
          return true;
      return false;
    }
  };

  class GridBins
  {
  public:
    explicit GridBins(const GridGeometry &g);
    /// Straight flight from x0 with velocity v for dt (periodic).
    void add_flight(const double *x0, const double *v, double dt);
    /// Flight under the constant acceleration a (walled scenes): split at every cell face it crosses
    /// (roots of the quadratic per axis, monotone pieces split at the apex), with the exact time
    /// integrals of 1, v and v (x) v in each piece.
    void add_flight(const double *x0, const double *v, const double *a, double dt);
    /// Wall hit (grids with walls): the impulse dp given to the particle at the contact point x_c,
    /// booked as boundary traction.
    void add_wall_hit(const double *x_c, const double *dp);
    /// Collision at contact: particle i at x_i, r_ij = x_i - x_j, impulse dp on i.
    void add_collision(const double *x_i, const double *r_ij, const double *dp);
    void add_weight(double w) { weight_ += w; }
    /// Add the sums and the weight of `other` (same geometry).
    void accumulate(const GridBins &other);
    /// Empty the cells and the weight (a new window).
    void clear();
    /// Replace the sums and the weight (a checkpoint's); std::invalid_argument for a wrong size.
    void restore(const std::vector<double> &data, double weight);
    /// The same sums on cells merged by factor[k] along each axis (cells[k] divisible by it).
    GridBins coarsened(const std::array<int, 3> &factor) const;

    const GridGeometry &geometry() const { return g_; }
    std::size_t size() const { return cells_; }
    /// mass, momentum[d], sum v (x) v [d x d], collisional [d x d], and with walls traction [d]
    int components() const { return 1 + g_.dim + 2 * g_.dim * g_.dim + (g_.walls() ? g_.dim : 0); }
    const std::vector<double> &data() const { return data_; }
    double weight() const { return weight_; }
    double cell_volume() const;

  private:
    template <class F>
    void traverse(const double *x0, const double *direction, double length, F &&deposit) const;
    std::size_t index(const long *c) const;

    GridGeometry g_;
    std::size_t cells_ = 1;
    double h_[3] = {1, 1, 1};
    double weight_ = 0;
    std::vector<double> data_;
  };

  struct GridFields
  {
    double width = 0;
    std::array<int, 3> cells{{1, 1, 1}}; ///< the grid of the fields (merged cells for wide kernels)
    std::vector<double> density;     ///< per cell
    std::vector<double> velocity;    ///< cells x dim
    std::vector<double> kinetic;     ///< cells x dim x dim (K - rho u u)
    std::vector<double> collisional; ///< cells x dim x dim
    std::vector<double> pressure;    ///< (tr kinetic + tr collisional) / dim
    std::vector<double> temperature; ///< tr kinetic / (dim rho)
    std::vector<double> traction;    ///< cells x dim, grids with walls only: the walls' force density
  };

  /// The grid of a walled scene: walls across the last axis at 0 and `height`, periodic sides of
  /// `width`, cells of about `cell` (a whole number along each periodic side), extended beyond each
  /// wall by `padding` (at least the widest kernel's support: then smoothing loses nothing).
  inline GridGeometry walled_grid_geometry(int dim, double height, double width, double padding, double cell)
  {
    GridGeometry g;
    g.dim = dim;
    for (int k = 0; k < dim; ++k)
      if (k == dim - 1)
        {
          g.cells[k] = std::max(1, int(std::ceil((height + 2.0 * padding) / cell)));
          g.box[k] = g.cells[k] * cell;
          g.lower[k] = -padding;
          g.periodic[k] = false;
        }
      else
        {
          g.cells[k] = std::max(1, int(std::lround(width / cell)));
          g.box[k] = width;
        }
    return g;
  }

  /// Throws std::invalid_argument naming 'Coarse graining/Widths' unless every kernel's support is
  /// within half of each periodic side of the grid (the convolution wraps once at most).
  inline void check_grid_widths(const GridGeometry &g, KernelKind kind, const std::vector<double> &widths)
  {
    for (int k = 0; k < g.dim; ++k)
      if (g.periodic[k])
        for (double w : widths)
          if (!(w > 0) || Kernel(kind, w).support() > 0.5 * g.box[k])
            throw std::invalid_argument(
              "entry 'Coarse graining/Widths' has " + std::to_string(w) + ", whose kernel support " +
              std::to_string(w > 0 ? Kernel(kind, w).support() : 0.0) + " exceeds half the periodic side " +
              std::to_string(g.box[k]) + " of the grid (use smaller widths or a wider box)");
  }

  /// The default cells per side of a periodic box for kernels from `w_min` on: cells of at most
  /// w_min / 2, at most 512 per side, a multiple of 16 (so that wide kernels can merge cells).
  inline int default_grid_cells(double box, double w_min)
  {
    const int n = std::min(512, std::max(16, int(std::ceil(box / (0.5 * w_min)))));
    return 16 * ((n + 15) / 16);
  }

  /// Fields of one kernel and width; kernels wider than 4 cells are applied on merged cells of size
  /// at most w/4 (so the returned grid may be coarser than the bins').
  GridFields smooth_grid(const GridBins &bins, KernelKind kernel, double w);

  /// The scalars of p(w) for one window and width, as volume and mass averages over the (merged)
  /// cells of smooth_grid's fields, and the full stress tensor (kinetic + collisional) at probe
  /// points (fractions of the box; the cell holding each).  Equal to reducing smooth_grid's fields
  /// (to round-off), but only mass, momentum and the two stress traces are smoothed on the grid
  /// (d + 3 components instead of 1 + d + 2 d^2) and the probes are direct kernel sums.
  struct GridScalars
  {
    double pressure_volume = 0, pressure_mass = 0, pressure_kinetic_mass = 0, pressure_collisional_mass = 0,
           temperature_mass = 0, density_mass = 0;
    std::vector<std::vector<double>> probe_tensors; ///< dim x dim per probe, row major
  };
  GridScalars grid_scalars(const GridBins &bins, KernelKind kernel, double w,
                           const std::vector<std::array<double, 3>> &probes);
  /// The same for several widths at once: the merged grids and their trace fields are made once per
  /// merge factor, not per width.
  std::vector<GridScalars> grid_scalars(const GridBins &bins, KernelKind kernel, const std::vector<double> &widths,
                                        const std::vector<std::array<double, 3>> &probes);
} // namespace granscale::coupling
