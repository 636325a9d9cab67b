// The seed's snapshot statistics of a scene, gathered sample by sample and
// evaluated over any set of samples: the cluster-mass distribution P(m) over
// boxes (Poisson reference, power law with cut-off), the local temperature
// against box mass T_g(m) with its exponent beta, the correlation integral
// C(R) with the correlation dimension d2, and (optionally) the pooled
// velocity-component histogram with its tail fit.  Error bars come from 10
// blocks of the evaluated samples.
//
// One class for every scene: the periodic ones use boxes of a cube in one
// row; the walled ones use rows of boxes across the walled axis, so that
// P(m) of a stratified bed is compared with a mixture of the rows' Poisson
// laws and T_g(m) can be taken relative to each row's own temperature.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
#include "coupling/statistics.h"

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace granscale::coupling
{
  /// Arrays and attributes for a file, kept apart from the file format (the scenes write them to
  /// HDF5: scenes/field_output.h `write_datasets`).
  struct Datasets
  {
    struct Array
    {
      std::string name;
      std::vector<double> values;
      std::size_t rows = 0, cols = 0; ///< 0: one-dimensional
    };
    std::vector<Array> arrays;
    std::vector<std::pair<std::string, std::string>> text_attributes; ///< (object/name, value)
    std::vector<std::pair<std::string, double>> number_attributes;
    void add(const std::string &name, const std::vector<double> &values, std::size_t rows = 0, std::size_t cols = 0)
    {
      arrays.push_back({name, values, rows, cols});
    }
  };

  /// Where the boxes of P(m) and T_g(m) lie.  `space`: equal lengths, areas or volumes of the box.
  /// `free_length` (1D only): equal lengths of the free line, the rods' own lengths removed.  Hard
  /// rods of length sigma map exactly onto point particles on a line of length L - N sigma (each
  /// rod's position less sigma times its rank; the collisions are the same); these boxes are the
  /// point gas's, in which a box's occupation is not bounded by its length over sigma.
  enum class ClusterBoxes
  {
    space,
    free_length
  };
  inline const NameTable<ClusterBoxes, 2> cluster_box_names{
    "cluster boxes", {{{ClusterBoxes::space, "space"}, {ClusterBoxes::free_length, "free_length"}}}};

  /// The rods of `p` (1D, periodic, length `sigma`) and their velocities `v` on the free line:
  /// sorted, each less sigma times its rank from the leftmost, on a line of length L - N sigma.
  void map_rods_to_free_line(const PointSet &p, const std::vector<double> &v, double sigma, PointSet &free,
                             std::vector<double> &free_v);

  struct SeedStatisticsSettings
  {
    ClusterBoxes cluster_boxes = ClusterBoxes::space;
    double rod_length = 1.0; ///< sigma, for free_length boxes
    int dim = 2;
    std::array<int, 3> boxes{{0, 0, 0}}; ///< boxes per axis for P(m) and T_g(m); boxes[0] = 0: off
    int row_axis = -1;                   ///< rows of boxes across this axis (-1: one row)
    int cap = 0;                         ///< largest box occupation kept (above: counted as dropped)
    double r_min = 1.0, r_max = 0.0;     ///< C(R) radii, log-spaced; r_max = 0: off
    int radii = 16;
    double fit_min = 0.0, fit_max = 0.0; ///< d2 fit range (resolved by the scene)
    bool velocity_histogram = true;      ///< pooled component histogram and tail fit
    TailRange tail_range;                ///< |c| range of the tail fits
    /// With the boxes and the histogram on: the tails standardised inside each box holding at least
    /// this many particles (add_local_component_histogram) and their Gaussian reference; 0: off.
    int local_tails_from = 0;
    bool local_tails() const { return boxes[0] > 0 && velocity_histogram && local_tails_from > 0; }
    /// Whether anything is measured: the boxes or C(R).
    bool active() const { return boxes[0] > 0 || r_max > 0; }
  };
  /// What is wrong with a threshold of the local tails ("" if nothing): 0 (off) or at least
  /// local_tails_smallest_box.
  inline std::string local_tails_problem(int from)
  {
    return from == 0 || from >= local_tails_smallest_box
             ? ""
             : "must be 0 (off) or at least " + std::to_string(local_tails_smallest_box) +
                 " (a box's other particles give its scale)";
  }

  /// A tail fit's summary keys, `suffix` after each name: tail_exponent (null where no exponent
  /// describes the tail), tail_exponent_fit_error, tail_fit_chi2, tail_fit_dof and the deviance per
  /// degree of freedom with the exponent held at 2, 3/2 and 1, tail_chi2_{gaussian, stretched,
  /// exponential}.
  void set_tail_fit(JsonObject &j, const std::string &suffix, const TailFit &fit);

  class SeedStatistics
  {
  public:
    SeedStatistics() = default;
    explicit SeedStatistics(const SeedStatisticsSettings &settings);

    bool boxes_on() const { return s_.boxes[0] > 0; }
    bool correlation_on() const { return s_.r_max > 0; }
    bool active() const { return boxes_on() || correlation_on(); }
    std::size_t samples() const { return row_ > 0 ? rows_.size() / row_ : 0; }

    /// Add one snapshot: positions in `points` (its box and periodicity), velocities dim per point.
    void add(const PointSet &points, const std::vector<double> &v);

    /// summary.json keys and (if `out`) the /statistics datasets over the listed samples.
    void evaluate(const std::vector<std::size_t> &samples, JsonObject &j, Datasets *out) const;

    /// The gathered data, for checkpoints (the same order on writing and reading).
    template <class F>
    void for_each_vector(F &&f)
    {
      each_vector(*this, f);
    }
    template <class F>
    void for_each_vector(F &&f) const
    {
      each_vector(*this, f);
    }

  private:
    template <class Self, class F>
    static void each_vector(Self &self, F &f)
    {
      f(self.rows_);
      f(self.row_totals_.boxes);
      f(self.row_totals_.sum_t);
      f(self.row_totals_.sum_t_relative);
    }

    struct Result;
    Result evaluate_rows(const std::vector<std::size_t> &samples, std::size_t first, std::size_t last) const;

    SeedStatisticsSettings s_;
    std::size_t row_ = 0;        ///< doubles per sample
    std::vector<double> rows_;   ///< one row per sample (layout in seed_statistics.cc)
    BoxStatistics row_totals_;   ///< per row of boxes, over all samples added (walled scenes)
  };
} // namespace granscale::coupling
