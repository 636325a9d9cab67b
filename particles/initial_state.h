// Initial configurations: non-overlapping positions and Maxwellian velocities.
#pragma once

#include "common/random.h"
#include "common/vec.h"

#include <cmath>
#include <string>
#include <vector>

namespace granscale::particles
{
  /// Solid fraction of close packing in d dimensions (rods, disks, spheres).
  double close_packing_fraction(int dim);

  /// Volume (length, area) of one particle of diameter sigma.
  double particle_volume(int dim, double diameter);

  /// Side lengths of the periodic cube that holds n particles of the given
  /// diameter at the given packing fraction.
  template <int dim>
  Vec<dim> periodic_cube(int n, double packing_fraction, double diameter = 1.0)
  {
    Vec<dim> box;
    const double side = std::pow(n * particle_volume(dim, diameter) / packing_fraction, 1.0 / dim);
    for (int k = 0; k < dim; ++k)
      box[k] = side;
    return box;
  }

  /// Random non-overlapping positions.  In 1D this is exact equilibrium
  /// sampling of hard rods on a ring (uniform gaps); in 2D and 3D random
  /// sequential addition with a cell grid, which fails with
  /// std::runtime_error if a particle cannot be placed in 1000 attempts
  /// (use a lattice at such densities). Errors are std::invalid_argument.
  template <int dim>
  std::vector<Vec<dim>> random_positions(int n, const Vec<dim> &box, double diameter, RandomStream &rng);

  /// Sites of the densest of a few lattices that fit the box (hypercubic;
  /// rows of offset sites in 2D; face-centred cubic in 3D), a random subset
  /// of n of them.  Throws std::runtime_error if no lattice fits.
  template <int dim>
  std::vector<Vec<dim>> lattice_positions(int n, const Vec<dim> &box, double diameter, RandomStream &rng);

  /// Maxwellian velocities at temperature T (m = 1), with zero total momentum
  /// and rescaled so that the kinetic temperature is exactly T.
  template <int dim>
  std::vector<Vec<dim>> maxwellian_velocities(int n, double temperature, RandomStream &rng);
} // namespace granscale::particles
