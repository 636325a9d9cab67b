// The cooling gas's instability study (study_hcs.h), private to its two files: the study's
// settings and the linear theory it is held against (study_hcs.cc: the particle runs, the rates
// and the critical box sizes), and the pairing of the periodic-box continuum with the particles'
// fields (study_hcs_pairing.cc).  No deal.II.
#pragma once

#include "app/study_common.h"
#include "continuum/hcs_dispersion.h"

#include <cstdint>
#include <string>
#include <vector>

namespace granscale
{
  class Hdf5File;
  class JsonObject;
} // namespace granscale

namespace granscale::app::hcs_study
{
  using namespace study_detail;

  struct HcsStudy
  {
    std::string file, dir, overrides_text;
    int dimension = 2;
    double packing_fraction = 0.1, diameter = 1.0;
    std::vector<double> restitutions, box_sizes;
    double scaled_duration = 3, lag = 5;
    int samples_per_lag = 4, replicas = 10;
    std::uint64_t seed = 1;
    double threshold = 3;
    /// The pairing: the periodic-box continuum started from the particles' fields at each kernel
    /// width, in boxes of `pairing_boxes` critical sizes at restitution `pairing_restitution` (0: none),
    /// from `pairing_start` to `pairing_start + pairing_duration` (Enskog collisions per particle at T = 1).
    double pairing_restitution = 0, pairing_start = 5, pairing_duration = 40;
    std::vector<double> pairing_boxes, pairing_widths;
    int pairing_replicas = 3, pairing_outputs = 20;
    int points() const { return int(restitutions.size() * box_sizes.size()); }
    std::string pairing_particle_dir(std::size_t b, int k) const
    {
      return dir + "/pairing/box_" + three_digits(int(b)) + "/particles_" + three_digits(k);
    }
    std::string pairing_dir(std::size_t b, std::size_t w, int k) const
    {
      return dir + "/pairing/box_" + three_digits(int(b)) + "/kernel_" + three_digits(int(w)) + "/replica_" +
             three_digits(k);
    }
    std::string point_dir(int p) const { return dir + "/point_" + three_digits(p); }
    std::string replica_dir(int p, int k) const { return point_dir(p) + "/replica_" + three_digits(k); }
  };

  /// What the linear theory and the run set-up need at one restitution.
  struct Theory
  {
    continuum::HcsCoefficients hcs;
    double critical_size = 0; ///< 2 pi / k_perp
    double heat_critical_size = 0; ///< 2 pi / k_h of the heat mode (NaN if it grows at no k)
    double collision_rate = 0; ///< Enskog collisions per particle per unit tau
  };

  /// The linear theory at `restitution`: the cooling state's coefficients, the shear and heat modes'
  /// critical box sizes, the Enskog collision rate at T = 1.
  Theory theory(const HcsStudy &st, double restitution);

  /// Particles for a box of side `size` at the study's packing fraction (at least 16).
  int particles_for(const HcsStudy &st, double size);

  /// The pairing's time scale: the mean free time at T = 1 (1 / the Enskog collision frequency).
  double pairing_time_unit(const HcsStudy &st);

  /// A pairing's particle run: a cooling gas in a box of `pairing_boxes[b]` critical sizes, sampled
  /// and with snapshots at the continuum's outputs (snapshots are written at the ends of samples).
  std::string pairing_particle_text(const HcsStudy &st, std::size_t b, int k);

  /// The pairing's particle runs, then the periodic-box continuum from each one's start at each
  /// kernel width (one after the other on all ranks, each a collective solve).
  void run_pairing(const HcsStudy &st);

  /// The pairing's figures over its runs into the summary and study.h5.
  void analyse_pairing(const HcsStudy &st, JsonObject &summary, Hdf5File &h5);
} // namespace granscale::app::hcs_study
