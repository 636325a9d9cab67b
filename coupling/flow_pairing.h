// A Navier-Stokes continuum run paired with a particle run, the arithmetic without files or deal.II:
// the particles' fields over a window of snapshots with their standard errors, a bed's rows and
// Knudsen bands, the continuum's start built from the fields (a bed's dilute top replaced, empty and
// cold cells lifted), and the comparison at each output time with the times at which the two part.
// app/particle_pairing.cc reads the entries and the snapshots and writes what this computes.
// docs/models.md, "Paired runs with particles"; docs/outputs.md, the `pairing_*` keys.
#pragma once

#include "coupling/point_fields.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace granscale::coupling
{
  /// A flow as the continuum's grid records lay it out: cells x (n, u_0 .. u_(d-1), T).
  std::vector<double> packed(const GridFlow &f);
  /// The inverse of `packed` on `grid`.
  GridFlow unpacked(const PointGrid &grid, const std::vector<double> &values);

  /// The particles' fields over a window of snapshots, with the standard error of each cell's value.
  struct WindowFields
  {
    GridFlow mean;             ///< PointFieldSums over the window's snapshots
    std::vector<double> error; ///< cells x (d + 2): n, u, T; NaN for fewer than two snapshots
    int snapshots = 0;
  };

  /// WindowFields summed snapshot by snapshot: the mean is the kernel sums' over all of them, the error
  /// of a cell's value the standard error of the snapshots' own fields there (sample variance over
  /// their number).
  class WindowFieldSums
  {
  public:
    WindowFieldSums(const PointGrid &grid, const Kernel &kernel);
    /// One snapshot's N particles (positions x and velocities v, N x dim).
    void add(const std::vector<double> &x, const std::vector<double> &v);
    WindowFields fields() const;

  private:
    PointGrid grid_;
    Kernel kernel_;
    PointFieldSums sums_;
    std::vector<double> s1_, s2_;
  };

  /// Per row of a walled grid (the last axis, 2D): the particles' Knudsen number from their lateral
  /// profile (knudsen_number, derivatives one kernel width apart), and the cells of each band.
  struct RowBands
  {
    std::vector<double> y, n, T, knudsen;   ///< per row: height, <n>_x, <n T>_x / <n>_x, Kn
    std::array<std::vector<bool>, 3> cells; ///< per band of knudsen_bands, one flag per cell
  };
  RowBands row_bands(const GridFlow &particles, double sigma, double width);

  /// A bed's start above the particles' dilute top: from the first row above the densest whose Kn
  /// reaches kinetic_knudsen_limit (a particle or none per cell), the state is `shape` (the
  /// continuum's own 1D steady profile in the grid's coordinates) scaled to the row below in n and in
  /// T, at rest and laterally uniform; without a shape (or where it is not positive), isothermal and
  /// hydrostatic under `gravity`.  Such rows are no initial state for a continuum: a hot near-empty
  /// cell beside a floored one runs away at once, and in a near vacuum a state off the closure's own
  /// balance does too.
  struct DiluteTop
  {
    std::vector<double> y, n, T; ///< the shape; empty: isothermal and hydrostatic
    double gravity = 0;
  };
  struct TopExtension
  {
    int rows = 0;                ///< rows replaced, at the top of the grid
    std::string kind = "none";   ///< none, steady_1d or isothermal
  };
  TopExtension extend_dilute_top(GridFlow &initial, const RowBands &bands, const DiluteTop &top);

  /// Cells before `cells` (those the particles give, below an extended top) with n below 1e-3 of the
  /// mean n are lifted to that floor at the mean temperature, cold ones (T below 1e-3 of the
  /// mass-weighted mean) to that floor temperature, so that ln n and ln T exist; how many were lifted.
  int lift_empty_cells(GridFlow &initial, std::size_t cells);

  /// The continuum against the particles at each compared output time: rms differences (all cells; a
  /// bed also per Knudsen band of the particles' rows, with the fraction of cells where some field's
  /// |z| exceeds 3), the mean temperature ratio, z per cell, and a bed's lateral profiles and rolls of
  /// both, measured alike (continuum::lateral_profiles).
  class FlowPairingSeries
  {
  public:
    FlowPairingSeries(const PointGrid &grid, double sigma, double width);
    /// The continuum's grid record `continuum` (packed) and mean temperature at time t (record index
    /// `record`), against the particles' window fields at t.
    void add(double t, std::size_t record, const std::vector<double> &continuum, double continuum_mean_temperature,
             const WindowFields &particles);
    /// The first compared time minus t0 at which `rms` exceeds `threshold`; NaN if it never does.
    double parting_time(const std::vector<double> &rms, double threshold, double t0) const;

    std::vector<double> times, record_index, rms_n, rms_u, rms_T, temperature_ratio;
    std::vector<double> particle_grid, z_grid; ///< per time, cells x (d + 2)
    // a bed only
    std::vector<double> band_rows, knudsen; ///< the rows' heights; per time, the rows' Kn
    std::array<std::vector<double>, 3> band_n, band_u, band_T, band_failing; ///< per band of knudsen_bands
    std::vector<double> roll_particles, roll_continuum;
    std::vector<double> profile_n_particles, profile_T_particles, profile_n_continuum, profile_T_continuum;

  private:
    PointGrid grid_;
    double sigma_, width_;
  };
} // namespace granscale::coupling
