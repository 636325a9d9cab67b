#include "scenes/measurements/seed_statistics.h"

#include "scenes/field_output.h"

namespace granscale::scenes
{
  SeedStatisticsMeasurement::SeedStatisticsMeasurement(const coupling::SeedStatisticsSettings &settings)
    : statistics_(settings)
  {}

  void SeedStatisticsMeasurement::add(const ParticleSample &sample)
  {
    statistics_.add(sample.points, sample.velocities);
  }

  void SeedStatisticsMeasurement::save(BinaryWriter &put) const { statistics_.for_each_vector(put); }

  void SeedStatisticsMeasurement::load(BinaryReader &get) { statistics_.for_each_vector(get); }

  std::vector<std::size_t> SeedStatisticsMeasurement::all_samples() const
  {
    std::vector<std::size_t> k(statistics_.samples());
    for (std::size_t i = 0; i < k.size(); ++i)
      k[i] = i;
    return k;
  }

  void SeedStatisticsMeasurement::summarize(JsonObject &j) const { statistics_.evaluate(all_samples(), j, nullptr); }

  void SeedStatisticsMeasurement::write(Hdf5File &h5) const
  {
    JsonObject unused;
    coupling::Datasets datasets;
    statistics_.evaluate(all_samples(), unused, &datasets);
    write_datasets(h5, datasets);
  }
} // namespace granscale::scenes
