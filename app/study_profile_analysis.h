// The particle side of a profile study's analysis (app/study_profile_replicas.cc), shared with the
// comparison (app/study_profile_analysis.cc): the replicas' fields combined per width, the points
// compared with their Knudsen numbers and wall layers, the particle fields, walls and local tests
// in study.h5 and summary.json, and the JSON helpers both use.  Only those two files include this.
#pragma once

#include "app/study_profiles.h"
#include "app/summary_reader.h"
#include "common/json.h"
#include "coupling/compare.h"
#include "coupling/local_terms.h"
#include "coupling/profile_pairing.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace granscale
{
  class Hdf5File;
}

namespace granscale::app::profile_analysis
{
  using study_detail::Study;
  using Replica = study_detail::Summary;

  /// A combined field of every width, on the coarse-graining points.
  struct Fields
  {
    std::vector<double> y;
    coupling::Series density, temperature, pressure, pressure_yy, velocity, shear_stress;
    coupling::Series collisional_share; ///< C_yy / (K_yy + C_yy): the collisional part of the normal stress
  };

  struct Combined
  {
    std::vector<Fields> widths; ///< in the order of the Widths entry
    std::vector<double> profile_y;
    coupling::Series sonine_a2, flatness;
    std::vector<double> wall_seconds;
    double simulated_time = 0;
    std::uint64_t collisions = 0;
    std::vector<Replica> replicas;
    std::vector<coupling::LocalProfiles> local; ///< each replica's fields at the comparison width
  };

  /// The particle side of the comparison at the comparison width: which points are compared,
  /// their wall layers and local Knudsen numbers, the reference height of the resolution table
  /// and the measured floor data.
  struct Compared
  {
    std::size_t width_index = 0;
    const Fields *fields = nullptr;
    std::vector<bool> use;
    coupling::WallLayers layers;
    std::vector<double> knudsen; ///< of the particle data, differentiated over the kernel width
    double y_reference = 0;      ///< the centre of mass of the bed (or channel)
    std::pair<double, double> floor_flux; ///< the floor's power per unit width, and its error
    coupling::MeasuredFloor measured;
    std::size_t first = 0, last = 0; ///< the first and the last compared point (points: none)

    const Fields &f() const { return *fields; }
    std::size_t points() const { return use.size(); }
  };

  /// The replicas of `st` read and combined, every width.
  Combined combine(const Study &st);
  /// A summary key over the replicas: mean and standard error.
  std::pair<double, double> replica_scalar(const Combined &c, const std::string &key);
  /// {"mean", "error"} of an estimate.
  JsonObject estimate(double mean, double error);
  JsonObject estimate(const std::pair<double, double> &e);
  /// A temperature minimum as summary.json writes it.
  JsonObject minimum_json(const coupling::ProfileMinimum &m, const std::vector<double> &knudsen,
                          const coupling::DensityPowerLaw &above, double replica_error);
  /// NAME and NAME_error of a series.
  void write_series(Hdf5File &h5, const std::string &name, const coupling::Series &s);
  /// The particle side of the comparison at the comparison width.
  Compared compared_points(const Study &st, const Combined &c);
  /// study.h5 /particles: the combined particle fields.
  void write_particle_fields(Hdf5File &h5, const Study &st, const Combined &c, const Compared &cmp);
  /// summary.json's particle figures, walls and local tests (study.h5 /local).
  void particle_summary(JsonObject &summary, const Study &st, const Combined &c, const Compared &cmp, Hdf5File &h5);
} // namespace granscale::app::profile_analysis
