// The time series of a homogeneous scene, one row per sample window: the temperature (at the end
// and averaged over the window), the pressure and its kinetic and collisional parts, the collision
// frequency, the velocity moments, the energy the bath puts in and the collisions take out; the
// pressure tensor; and what summary.json says of them over the production, beside the kinetic
// theory's values at the measured state.  output.h5 /timeseries and the global pressure's
// /intermittency; the columns of statistics.txt.
#pragma once

#include "common/binary_io.h"
#include "common/json.h"
#include "scenes/homogeneous_scene.h"
#include "scenes/statistics_file.h"

#include <array>
#include <vector>

namespace granscale
{
  class Hdf5File;
}

namespace granscale::scenes
{
  class HomogeneousSeries
  {
  public:
    /// The columns, in the order of columns().
    enum class Column
    {
      time,
      window,
      temperature,
      temperature_mean,
      pressure,
      pressure_kinetic,
      pressure_collisional,
      collisions,
      collision_frequency,
      sonine_a2,
      flatness,
      energy_injected,
      energy_dissipated,
      kinetic_energy,
      collisions_per_particle
    };
    static constexpr int column_count = 15;
    using Row = std::array<double, column_count>;
    /// Name and description (reduced units: sigma = m = k_B = 1) of each column: output.h5
    /// /timeseries and statistics.txt (docs/outputs.md).
    static const StatisticsFile::Columns &columns();

    HomogeneousSeries(const HomogeneousSceneSettings &s, int dim);

    /// One window: its row (indexed by Column) and its pressure tensor (dim x dim, row major).
    void add(const Row &row, const std::vector<double> &pressure_tensor);
    std::size_t size() const { return columns_[0].size(); }
    const std::vector<double> &col(Column c) const { return columns_[int(c)]; }
    /// The samples of the production (the windows that start after the transient).
    std::vector<std::size_t> production() const;
    std::vector<double> last_line() const;

    /// What the summary compares with: the scene's number density, the bath's kick interval (driven
    /// scenes), the critical box sizes of the cooling state and the box's side.
    struct Theory
    {
      double number_density = 0;
      double kick_interval = 0;
      double critical_shear = 0, critical_longitudinal = 0;
      double box_length = 0;
    };
    void summarize(JsonObject &j, const Theory &theory) const;

    void save(BinaryWriter &put) const;
    void load(BinaryReader &get);
    /// /timeseries and the global pressure's /intermittency.
    void write(Hdf5File &h5) const;

  private:
    std::vector<double> pick(Column c, const std::vector<std::size_t> &k) const;

    HomogeneousSceneSettings s_;
    int dim_;
    std::vector<std::vector<double>> columns_;
    std::vector<double> pressure_tensor_; ///< per sample, dim x dim
  };

  /// The windows of the intermittency: 1, 2, 4, ... samples, at least 8 windows of the production.
  std::vector<int> intermittency_levels(std::size_t production_samples);
} // namespace granscale::scenes
