// The laterally averaged rows of a walled 2D flow on a grid of cells, and its convection rolls: how
// the 2D bed (bed_navier_stokes.h) measures its own state and how its pairing with particles measures
// both alike (coupling/flow_pairing.h).  No deal.II here.
#pragma once

#include <vector>

namespace granscale::continuum
{
  /// Laterally averaged fields of a walled 2D grid sample (NavierStokesRecord::grid on
  /// cells_x x cells_y cells): per row of cells n = <n>_x, T = <n T>_x / <n>_x, and the convection:
  /// rms_uy = sqrt(<u_y^2>_x) / sqrt(T); roll amplitude = the largest rms_uy, at the height of
  /// roll_height, whose lateral Fourier index of u_y with the most power is roll_mode (0 without flow).
  struct LateralProfiles
  {
    std::vector<double> y, n, T, rms_uy;
    double roll_amplitude = 0, roll_height = 0;
    unsigned int roll_mode = 0;
  };
  LateralProfiles lateral_profiles(const std::vector<double> &grid, unsigned int cells_x, unsigned int cells_y,
                                   double height);
} // namespace granscale::continuum
