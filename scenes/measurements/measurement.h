// What a scene measures on its particles, one concept per class, as ASPECT's postprocessors and
// DynamO's output plugins are: a measurement is fed the samples its runner gives it (the runner
// decides which: the production samples, or all), keeps its state in the runner's checkpoint, and
// at the end writes its keys into summary.json and its datasets into output.h5.  A runner holds the
// measurements its settings switch on, in the order their summary keys appear.
#pragma once

#include "common/binary_io.h"
#include "common/json.h"
#include "coupling/statistics.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace granscale
{
  class Hdf5File;
}

namespace granscale::scenes
{
  /// The particles at the end of a sample window: positions (with the box and which axes are
  /// periodic) and velocities, dim values per particle in the particles' storage order.
  struct ParticleSample
  {
    coupling::PointSet points;
    std::vector<double> velocities;

    int dim() const { return points.dim; }
    std::size_t size() const { return points.size(); }
    double position(std::size_t i, int axis) const { return points.x[i * points.dim + axis]; }
    double velocity(std::size_t i, int axis) const { return velocities[i * points.dim + axis]; }
  };

  /// The particles of `engine` (its position(i) and velocity(i), dim components each) at its present
  /// time, in a box of sides `box`, periodic along every axis but `wall_axis` (-1: none).
  template <int dim, class Engine>
  ParticleSample particle_sample(const Engine &engine, int n, const double *box, int wall_axis)
  {
    ParticleSample p;
    p.points.dim = dim;
    for (int k = 0; k < dim; ++k)
      p.points.box[k] = box[k];
    if (wall_axis >= 0)
      p.points.periodic[wall_axis] = false;
    p.points.x.reserve(std::size_t(n) * dim);
    p.velocities.reserve(std::size_t(n) * dim);
    for (int i = 0; i < n; ++i)
      {
        const auto x = engine.position(i), v = engine.velocity(i);
        for (int k = 0; k < dim; ++k)
          {
            p.points.x.push_back(x[k]);
            p.velocities.push_back(v[k]);
          }
      }
    return p;
  }

  class Measurement
  {
  public:
    virtual ~Measurement() = default;
    /// One sample.
    virtual void add(const ParticleSample &sample) = 0;
    /// The gathered state, into a checkpoint and back (the same order on writing and reading).
    virtual void save(BinaryWriter &put) const = 0;
    virtual void load(BinaryReader &get) = 0;
    /// summary.json keys (none if nothing was gathered).
    virtual void summarize(JsonObject &summary) const = 0;
    /// output.h5 datasets (none if nothing was gathered).
    virtual void write(Hdf5File &h5) const = 0;
  };

  using Measurements = std::vector<std::unique_ptr<Measurement>>;

  /// Every measurement's `add`, `save`, ... in turn.
  inline void add_to_all(Measurements &m, const ParticleSample &sample)
  {
    for (auto &p : m)
      p->add(sample);
  }
  inline void save_all(const Measurements &m, BinaryWriter &put)
  {
    for (const auto &p : m)
      p->save(put);
  }
  inline void load_all(Measurements &m, BinaryReader &get)
  {
    for (auto &p : m)
      p->load(get);
  }
  inline void summarize_all(const Measurements &m, JsonObject &summary)
  {
    for (const auto &p : m)
      p->summarize(summary);
  }
  inline void write_all(const Measurements &m, Hdf5File &h5)
  {
    for (const auto &p : m)
      p->write(h5);
  }
} // namespace granscale::scenes
