// Writing coarse-grained fields to HDF5, shared by the scenes (streaming) and
// `granscale cg` (replay of an event log): slab fields (coupling/slab_fields.h)
// as /coarse_grained, grid fields (coupling/grid_fields.h) as /fields, one
// subgroup per width, means over all blocks and standard errors over the
// blocks (docs/outputs.md).  Also the event log's file format (events.h5).
#pragma once

#include "coupling/event_log.h"
#include "coupling/grid_fields.h"
#include "coupling/seed_statistics.h"
#include "coupling/slab_fields.h"

#include <cstdint>
#include <string>
#include <vector>

namespace granscale
{
  class Hdf5File;
}

namespace granscale::scenes
{
  /// /coarse_grained of `blocks` (blocks without weight are left out); nothing if none has weight.
  void write_slab_fields(Hdf5File &h5, const std::vector<const coupling::SlabBins *> &blocks, coupling::KernelKind kernel,
                         const std::vector<double> &widths);

  /// /fields of grid `blocks` (mean and block error) and of the `last` window (if not null), at every
  /// width; with walls also the traction.  Each field with its real shape (cells along the last axis
  /// first, x last; then the vector or tensor components), and beside the file an XDMF
  /// (`<stem>_fields.xdmf`) that shows every width's fields on its grid in ParaView or VisIt.
  void write_grid_fields(Hdf5File &h5, const std::vector<const coupling::GridBins *> &blocks,
                         const coupling::GridBins *last, coupling::KernelKind kernel, const std::vector<double> &widths,
                         double box_length);

  /// A snapshot of positions and velocities (snapshot_NNNNNN.h5, docs/outputs.md), written by every
  /// scene that is asked for snapshots and read by `granscale cg` for the seed's statistics.
  struct Snapshot
  {
    int dim = 2;
    double time = 0;
    double diameter = 1;
    std::vector<double> box;      ///< extent per axis
    std::vector<double> periodic; ///< 1 periodic, 0 walls at 0 and box, per axis
    std::vector<double> x, v;     ///< N x dim, by original particle index
  };
  void write_snapshot(const std::string &path, const Snapshot &s);
  /// DIR/snapshot_NNNNNN.h5, the k-th snapshot of a run.
  std::string snapshot_file(const std::string &dir, int k);

  /// The present state of `engine` (N particles) as a snapshot, by original particle index; the box
  /// is periodic but along `walled_axis` (-1: every axis periodic).
  template <int dim, class EngineType>
  Snapshot snapshot_of(const EngineType &engine, int n, double diameter, const double *box, int walled_axis)
  {
    Snapshot snap;
    snap.dim = dim;
    snap.time = engine.time();
    snap.diameter = diameter;
    snap.box.assign(box, box + dim);
    snap.periodic.assign(dim, 1.0);
    if (walled_axis >= 0)
      snap.periodic[walled_axis] = 0.0;
    snap.x.resize(std::size_t(n) * dim);
    snap.v.resize(std::size_t(n) * dim);
    for (int i = 0; i < n; ++i)
      {
        const std::uint64_t id = engine.id(i);
        const auto xi = engine.position(i), vi = engine.velocity(i);
        for (int k = 0; k < dim; ++k)
          {
            snap.x[id * dim + k] = xi[k];
            snap.v[id * dim + k] = vi[k];
          }
      }
    return snap;
  }
  /// std::runtime_error if `path` is not a snapshot.
  Snapshot read_snapshot(const std::string &path);

  /// Every array and attribute of `d` (attribute names are "object/name": the last component is the name).
  void write_datasets(Hdf5File &h5, const coupling::Datasets &d);

  /// What `granscale cg` needs besides the events to bin them as the run did.
  struct EventLogHeader
  {
    std::string scene;
    int dim = 2;
    double height = 1;        ///< extent along the last axis (the box side of a periodic scene)
    double cross_section = 1; ///< walled scenes: length or area across the walled axis
    double diameter = 1;
    bool periodic = false;    ///< a homogeneous (periodic cube) scene: replayed on a grid
  };

  void write_event_log(const std::string &path, const coupling::EventLog &log, const EventLogHeader &header);
  /// std::runtime_error if `path` is not an event log.
  coupling::EventLog read_event_log(const std::string &path, EventLogHeader &header);
} // namespace granscale::scenes
