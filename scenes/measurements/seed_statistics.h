// The seed's statistics of the samples (coupling/seed_statistics.h: P(m), T_g(m), C(R) and d2, the
// velocity tails) as a measurement over every sample it is given.  summary.json cluster_mass_*,
// beta, d2, ...; output.h5 /statistics.
#pragma once

#include "coupling/seed_statistics.h"
#include "scenes/measurements/measurement.h"

namespace granscale::scenes
{
  class SeedStatisticsMeasurement : public Measurement
  {
  public:
    explicit SeedStatisticsMeasurement(const coupling::SeedStatisticsSettings &settings);

    void add(const ParticleSample &sample) override;
    void save(BinaryWriter &put) const override;
    void load(BinaryReader &get) override;
    void summarize(JsonObject &summary) const override;
    void write(Hdf5File &h5) const override;

  private:
    std::vector<std::size_t> all_samples() const;
    coupling::SeedStatistics statistics_;
  };
} // namespace granscale::scenes
