// The vibrated bed in two dimensions (study_bed_2d.h), private to its two files: the study's
// settings, the 2D continuum's set-up and the replica statistics both halves use (study_bed_2d.cc:
// the widths' particle runs and continuum, their rolls and profiles), and the pairing of the 2D
// continuum with the particles' fields (study_bed_2d_pairing.cc).  No deal.II.
#pragma once

#include "app/study_common.h"
#include "app/study_profiles.h"
#include "continuum/bed_navier_stokes.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace granscale
{
  class Hdf5File;
  class JsonObject;
} // namespace granscale

namespace granscale::app::bed_2d_study
{
  using namespace study_detail;

  struct Bed2dStudy
  {
    Study base; ///< the profile study's particles, pairing and 1D problems
    std::vector<double> widths;
    int lateral_modes = 4;
    double lateral_slab = 2, cell_size = 3.125, amplitude = 0.01, end_time = 2000, output_interval = 50;
    unsigned int vertical_cells = 32;
    continuum::NavierStokesSettings numerics; ///< degree and tolerances of the 2D runs
    /// The pairing: the 2D continuum started from the particles' fields of the bed of width
    /// `pairing_bed` (one of `widths`; 0: none) at each kernel width, from `pairing_starts` times of
    /// each of `pairing_replicas` particle runs, for `pairing_duration`.
    double pairing_bed = 0, pairing_duration = 50, pairing_window = 8, pairing_snapshot_interval = 2;
    std::vector<double> pairing_widths;
    int pairing_replicas = 2, pairing_starts = 3;
    std::string width_dir(std::size_t p) const { return base.dir + "/width_" + three_digits(int(p)); }
    std::string replica_dir(std::size_t p, int k) const { return width_dir(p) + "/replica_" + three_digits(k); }
    std::string pairing_particle_dir(int k) const { return base.dir + "/pairing/particles_" + three_digits(k); }
    std::string pairing_dir(std::size_t w, int k, int start) const
    {
      return base.dir + "/pairing/kernel_" + three_digits(int(w)) + "/replica_" + three_digits(k) + "_start_" +
             three_digits(start);
    }
    /// The particle time of a pairing's start: after the transient, a duration apart.
    double pairing_start(int start) const
    {
      return base.particles.transient + pairing_window + start * pairing_duration;
    }
    std::size_t pairing_bed_index() const
    {
      return std::size_t(std::find(widths.begin(), widths.end(), pairing_bed) - widths.begin());
    }
  };

  /// The 2D continuum of width p: the bed's continuum problem at that width on its mesh.
  continuum::BedNavierStokesSettings continuum_settings(const Bed2dStudy &st, std::size_t p);

  /// Mean and standard error over replicas, element by element (error NaN below 3 replicas).
  void mean_and_error(const std::vector<std::vector<double>> &sets, std::vector<double> &mean,
                      std::vector<double> &error);

  /// A pairing's particle run k: the bed of width pairing_bed with snapshots, long enough for the
  /// starts, their durations and the last window.
  std::string pairing_particle_text(const Bed2dStudy &st, int k);

  /// The pairing's particle runs, then the 2D continuum from each start's fields at each kernel
  /// width (one after the other on all ranks, each a collective solve).
  void run_pairing(const Bed2dStudy &st, const std::string &file);

  /// The pairing per kernel width over its completed runs, into the summary and study.h5: the
  /// parting times in the hydrodynamic band, the rms at the start and the end, the rolls at the end.
  void analyse_pairing(const Bed2dStudy &st, JsonObject &summary, Hdf5File &out);
} // namespace granscale::app::bed_2d_study
