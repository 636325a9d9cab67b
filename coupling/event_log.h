// A log of what the engine tells an observer (particles/observer.h), so that
// a run can be coarse-grained afterwards, with other kernels and widths, as
// exactly as while streaming: replaying a window's flights, collisions and
// wall hits into any observer repeats the calls the streaming observer got,
// in the same order.  The recorder forwards every call to a next observer
// (the streaming coarse-graining, if any), so one engine feeds both.
// Plain data, no HDF5 here (scenes/walled_scene.cc writes it to
// events.h5, app/cg.cc reads it back; docs/outputs.md).  No deal.II.
#pragma once

#include "particles/observer.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace granscale::coupling
{
  /// The block, of `blocks` consecutive ones, that window `index` of `count` belongs to: the one
  /// assignment of the scenes' error blocks and of `granscale cg`'s replay, so that both agree.
  inline int block_of(double index, double count, int blocks)
  {
    return std::min(blocks - 1, int(index * blocks / count));
  }

  /// Rows of doubles, row major: flights (x0, v0, a, dt), collisions (x_i, r_ij, dp_i, dissipated), wall hits
  /// (x, axis_code, dp), windows (end row of flights, of collisions, of wall hits, duration).
  struct EventLog
  {
    int dim = 2;
    std::vector<double> flights, collisions, wall_hits, windows;
    int flight_columns() const { return 3 * dim + 1; }
    int collision_columns() const { return 3 * dim + 1; }
    int wall_columns() const { return 2 * dim + 1; }
    std::size_t window_count() const { return windows.size() / 4; }
    double duration(std::size_t w) const { return windows[4 * w + 3]; }
  };

  /// What is wrong with a log read from a file, or an empty string: tables of their layout's
  /// columns and of the rows the last window names; window ends whole, non-decreasing and durations
  /// finite and positive; every value finite; positions within a box length `scale` of the box
  /// [0, scale] (along the walled last axis of a walled log the whole flight, its apex included,
  /// lies there: walls bound it); a flight's other coordinates move at most 1e6 box lengths (the
  /// replay walks every bin a flight crosses); collision separations in (0, 2 diameters]; wall
  /// codes 0 ... 2 dim - 1.  `granscale cg` refuses a log that fails, before replaying any of it.
  std::string check_event_log(const EventLog &log, double scale, double diameter, bool walled);

  template <int dim>
  class EventRecorder : public particles::EventObserver<dim>
  {
  public:
    EventRecorder() { log_.dim = dim; }
    /// Forward every call to `next` too (nullptr: record only).
    void set_next(particles::EventObserver<dim> *next) { next_ = next; }

    void flight(const Vec<dim> &x0, const Vec<dim> &v0, const Vec<dim> &a, double dt) override
    {
      auto &f = log_.flights;
      f.insert(f.end(), x0.c, x0.c + dim);
      f.insert(f.end(), v0.c, v0.c + dim);
      f.insert(f.end(), a.c, a.c + dim);
      f.push_back(dt);
      if (next_)
        next_->flight(x0, v0, a, dt);
    }
    void collision(const Vec<dim> &x_i, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double dissipated) override
    {
      auto &c = log_.collisions;
      c.insert(c.end(), x_i.c, x_i.c + dim);
      c.insert(c.end(), r_ij.c, r_ij.c + dim);
      c.insert(c.end(), dp_i.c, dp_i.c + dim);
      c.push_back(dissipated);
      if (next_)
        next_->collision(x_i, r_ij, dp_i, dissipated);
    }
    void wall_hit(const Vec<dim> &x, int axis_code, const Vec<dim> &dp) override
    {
      auto &w = log_.wall_hits;
      w.insert(w.end(), x.c, x.c + dim);
      w.push_back(axis_code);
      w.insert(w.end(), dp.c, dp.c + dim);
      if (next_)
        next_->wall_hit(x, axis_code, dp);
    }
    /// Close the window just observed (its duration is the weight of its averages).
    void end_window(double duration)
    {
      log_.windows.push_back(double(log_.flights.size() / log_.flight_columns()));
      log_.windows.push_back(double(log_.collisions.size() / log_.collision_columns()));
      log_.windows.push_back(double(log_.wall_hits.size() / log_.wall_columns()));
      log_.windows.push_back(duration);
    }
    const EventLog &log() const { return log_; }

  private:
    EventLog log_;
    particles::EventObserver<dim> *next_ = nullptr;
  };

  /// Replay window `w` of the log into `observer`: the calls the streaming observer received, in
  /// order within each kind.  (Flights, collisions and wall hits of a window commute in every
  /// coarse-graining: each is deposited independently.)
  template <int dim>
  void replay_window(const EventLog &log, std::size_t w, particles::EventObserver<dim> &observer)
  {
    if (log.dim != dim || w >= log.window_count())
      throw std::invalid_argument("replay_window: wrong dimension or window");
    const auto begin = [&](int kind) { return w == 0 ? std::size_t(0) : std::size_t(log.windows[4 * (w - 1) + kind]); };
    const auto end = [&](int kind) { return std::size_t(log.windows[4 * w + kind]); };
    const auto vec = [](const double *p) {
      Vec<dim> v;
      for (int k = 0; k < dim; ++k)
        v[k] = p[k];
      return v;
    };
    for (std::size_t i = begin(0); i < end(0); ++i)
      {
        const double *r = &log.flights[i * log.flight_columns()];
        observer.flight(vec(r), vec(r + dim), vec(r + 2 * dim), r[3 * dim]);
      }
    for (std::size_t i = begin(1); i < end(1); ++i)
      {
        const double *r = &log.collisions[i * log.collision_columns()];
        observer.collision(vec(r), vec(r + dim), vec(r + 2 * dim), r[3 * dim]);
      }
    for (std::size_t i = begin(2); i < end(2); ++i)
      {
        const double *r = &log.wall_hits[i * log.wall_columns()];
        observer.wall_hit(vec(r), int(r[dim]), vec(r + dim + 1));
      }
  }
} // namespace granscale::coupling
