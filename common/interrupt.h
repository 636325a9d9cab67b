// SIGTERM and SIGINT (what a batch scheduler and Ctrl-C send): the first one asks the run to stop
// at the end of its current sampling window and to write everything it writes at its end (the
// checkpoint, output.h5, summary.json with "interrupted": true), or, inside a window that has not
// ended after 2^22 collisions, there without them (scenes::run_window); a second one kills as before.
// The command line installs the handlers (app/main.cc) and exits with 128 + the signal's number.
#pragma once

#include "common/json.h"

#include <stdexcept>
#include <string>

namespace granscale
{
  /// Install the handlers of SIGTERM and SIGINT (each resets to the default on delivery).
  void install_interrupt_handlers();

  /// The signal that asked the run to stop, 0 if none came.
  int interrupt_signal();

  inline bool interrupted() { return interrupt_signal() != 0; }

  /// A run that stops itself ends as on a signal, at the end of its sampling window with all its
  /// outputs, and says why: the work watchdog (scenes/sampling_loop.h) when the measured collision
  /// rate projects beyond what can be simulated.  The command line prints the reason and exits with 1.
  void request_stop(const std::string &reason);
  /// Why the run stopped itself; empty if it did not.
  const std::string &stop_reason();
  /// A signal came or the run stopped itself: end at the end of this window, outputs written.
  inline bool stop_requested() { return interrupted() || !stop_reason().empty(); }

  /// The summary keys that say whether a run stopped early (docs/outputs.md): `interrupted`, on a
  /// signal, and `stopped`, the reason of a run that stopped itself (only then).
  inline void set_interrupted(JsonObject &summary)
  {
    summary.set("interrupted", interrupted());
    if (!stop_reason().empty())
      summary.set("stopped", stop_reason());
  }

  /// Thrown where work that cannot be written half-done (a study's next replica, its continuum
  /// solves) is skipped after a signal; the command line turns it into its exit code.
  class Interrupted : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };
} // namespace granscale
