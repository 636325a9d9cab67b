// The loop every scene runner drives its engine with: windows of the sample interval up to the end
// time (or a collision limit); after each window the scene samples, the storage is re-sorted every
// `sort_interval` windows, snapshots are written at their interval, checkpoints by wall-clock time,
// and one progress line is updated. What differs between scenes comes in as hooks.
#pragma once

#include "common/files.h"
#include "common/interrupt.h"
#include "common/progress.h"
#include "particles/engine.h"
#include "scenes/scene_settings.h"

#include <chrono>
#include <cstdio>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace granscale::scenes
{
  struct SamplingLoop
  {
    double end_time = 0;
    double sample_interval = 0;
    double snapshot_interval = 0;   ///< simulated time; 0: none
    double checkpoint_interval = 0; ///< wall-clock seconds; 0: only the runner's own
    std::uint64_t max_collisions = 0; ///< 0: no limit
    int sort_interval = 0;            ///< windows between spatial sorts; 0: never

    std::function<void(double window)> begin_window; ///< optional: before the engine runs a window
    std::function<void()> end_window;                ///< optional: after it ran and synchronised
    std::function<void()> sample;
    std::function<void()> write_snapshot;
    std::function<void()> write_checkpoint;
    /// The progress line: the fraction done and the text.
    std::function<std::pair<double, std::string>()> status;
  };

  /// The intervals and limits of an event-driven scene's Run section.
  inline SamplingLoop sampling_loop_for(const RunSettings &run, const SamplingSettings &sampling)
  {
    SamplingLoop loop;
    loop.end_time = run.end_time;
    loop.checkpoint_interval = run.checkpoint_interval;
    loop.sample_interval = sampling.sample_interval;
    loop.snapshot_interval = sampling.snapshot_interval;
    loop.max_collisions = sampling.max_collisions;
    loop.sort_interval = sampling.sort_interval;
    return loop;
  }

  /// The end of a run: the final checkpoint is written when asked (`Run/Keep checkpoint`) or when a
  /// signal or the watchdog ended the run early (it is how the run continues); otherwise the run is
  /// complete and a periodic checkpoint it left is removed.
  template <class Write>
  void final_checkpoint(bool keep, const std::string &dir, Write &&write)
  {
    if (dir.empty())
      return; // a run without an output directory writes no files
    if (keep || stop_requested())
      write();
    else
      std::remove(checkpoint_path(dir).c_str());
  }

  /// A restart continues a run: a checkpoint taken after the run's end time is refused
  /// (std::invalid_argument, which the command line reports as bad input), not run for no time.
  inline void check_restart_time(double checkpoint_time, double end_time, const std::string &file)
  {
    if (checkpoint_time > end_time * (1 + 1e-12))
      throw std::invalid_argument("entry 'Run/Restart from': the checkpoint " + file + " is at t = " +
                                  std::to_string(checkpoint_time) + ", after Run/End time = " +
                                  std::to_string(end_time) + " (the end time of a continued run must be later)");
  }

  /// Collisions the engine runs between two looks at a window that has not ended (a signal, a
  /// collapse): a few seconds of engine time at the speeds of docs/performance.md.
  inline constexpr std::uint64_t window_watch_collisions = std::uint64_t(1) << 22;

  /// Run the engine to the end of a window of length `window` (its clock starts at 0) or to the
  /// collision limit, in pieces of window_watch_collisions.  Between pieces: a window whose clock
  /// has not advanced by 1e-9 of its length over a whole piece is an inelastic collapse (the
  /// collisions pile up at one instant; without the TC model they never end), thrown as
  /// std::runtime_error with the figures; a signal inside a window that has not ended after a piece
  /// stops the run with Interrupted (no checkpoint: a window cut short is no state to continue from;
  /// the last periodic checkpoint is).  Checked only between pieces, so the engine's event loop is
  /// as it was.
  template <class EngineType>
  particles::StopReason run_window(EngineType &engine, double window, std::uint64_t limit)
  {
    while (true)
      {
        const std::uint64_t before = engine.counts().collisions;
        const double clock = engine.clock();
        const std::uint64_t piece = limit - before > window_watch_collisions ? before + window_watch_collisions : limit;
        const particles::StopReason reason = engine.run(window, piece);
        if (reason == particles::StopReason::time_reached || engine.counts().collisions >= limit)
          return reason;
        const double advanced = engine.clock() - clock;
        const auto number = [](double x) {
          char text[32];
          std::snprintf(text, sizeof text, "%.6g", x);
          return std::string(text);
        };
        if (!(advanced > 1e-9 * window))
          throw std::runtime_error("inelastic collapse at t = " + number(engine.time()) + ": " +
                                   std::to_string(engine.counts().collisions - before) + " collisions in " +
                                   number(advanced) + " time units, which a window of " + number(window) +
                                   " cannot get past; give Particles/Collapse time > 0 (the TC model, "
                                   "docs/models.md) or a larger restitution");
        if (interrupted())
          throw Interrupted("signal " + std::to_string(interrupt_signal()) + " inside a sampling window at t = " +
                            number(engine.time()) + " that had not ended after " +
                            std::to_string(window_watch_collisions) +
                            " collisions; no checkpoint of it is written (a periodic one, Run/Checkpoint interval, "
                            "is from the end of an earlier window)");
      }
  }

  /// The work watchdog: after a window of length `window` in which the engine did `window_events`
  /// collisions and kicks, the events up to `end_time` at that window's rate, added to the `done`
  /// ones; beyond scenes::event_budget (and below a collision limit `limit` that would end the run
  /// first) the reason to stop, with the figures (empty: go on).  The loop then asks the run to stop
  /// (request_stop), so that a run whose rate outgrows the estimate it was admitted with (a bed far
  /// denser than its box's mean density, a gas clustering) ends with its outputs within a window
  /// instead of running for days.
  inline std::string watch_work(double time, double end_time, double window, double window_events, double done,
                                std::uint64_t limit)
  {
    if (!(window > 0) || window_events <= 0 || double(limit) <= event_budget)
      return {};
    const double projected = done + window_events / window * std::max(0.0, end_time - time);
    if (projected > event_budget)
      {
        char text[400];
        std::snprintf(text, sizeof text,
                      "the work watchdog: at t = %.6g the gas did %.3g collisions and kicks per time unit, so "
                      "that Run/End time = %.6g would take about %.3g events, beyond the %.3g that can be "
                      "simulated; the estimate the run was admitted with assumed fewer (a denser or hotter gas "
                      "than its mean density and temperature scale say)",
                      time, window_events / window, end_time, projected, event_budget);
        return text;
      }
    return {};
  }

  /// State the loop advances; the runner keeps it (its checkpoints hold it).
  struct SamplingLoopState
  {
    std::uint64_t samples = 0;
    double next_snapshot = std::numeric_limits<double>::quiet_NaN();
  };

  template <class EngineType>
  void run_sampling_loop(EngineType &engine, const SamplingLoop &loop, SamplingLoopState &state, Progress &progress)
  {
    auto last_checkpoint = std::chrono::steady_clock::now();
    const std::uint64_t limit = loop.max_collisions > 0 ? loop.max_collisions : std::numeric_limits<std::uint64_t>::max();
    bool done = engine.time() >= loop.end_time * (1 - 1e-12) || engine.counts().collisions >= limit;
    while (!done)
      {
        const double window = std::min(loop.sample_interval, loop.end_time - engine.time());
        if (loop.begin_window)
          loop.begin_window(window);
        const auto events = [&engine] { return double(engine.counts().collisions + engine.counts().kicks); };
        const double events_before = events();
        const particles::StopReason reason = run_window(engine, window, limit);
        if (const std::string why =
              watch_work(engine.time(), loop.end_time, window, events() - events_before, events(), limit);
            !why.empty())
          request_stop(why);
        engine.synchronize();
        if (loop.end_window)
          loop.end_window();
        loop.sample();
        ++state.samples;
        if (loop.sort_interval > 0 && state.samples % loop.sort_interval == 0)
          engine.sort_spatially();
        if (loop.snapshot_interval > 0 && engine.time() + 1e-9 * loop.sample_interval >= state.next_snapshot)
          {
            loop.write_snapshot();
            state.next_snapshot += loop.snapshot_interval;
          }
        // a SIGTERM or SIGINT, or the watchdog, ends the run here, after a whole window (common/interrupt.h)
        done = reason == particles::StopReason::collision_limit || engine.time() >= loop.end_time * (1 - 1e-12) ||
               stop_requested();
        const auto now = std::chrono::steady_clock::now();
        if (loop.checkpoint_interval > 0 &&
            std::chrono::duration<double>(now - last_checkpoint).count() >= loop.checkpoint_interval)
          {
            loop.write_checkpoint();
            last_checkpoint = now;
          }
        const auto [fraction, text] = loop.status();
        progress.update(fraction, text);
      }
  }
} // namespace granscale::scenes
