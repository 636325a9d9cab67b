// SIGTERM and SIGINT (what a batch scheduler and Ctrl-C send): the first one asks the run to stop
// at the end of its current sampling window and to write everything it writes at its end (the
// checkpoint, output.h5, summary.json with "interrupted": true), or, inside a window that has not
// ended after 2^22 collisions, there without them (scenes::run_window); a second one kills as before.
// The command line installs the handlers (app/main.cc) and exits with 128 + the signal's number.
#pragma once

#include "common/json.h"

#include <stdexcept>

namespace granscale
{
  /// Install the handlers of SIGTERM and SIGINT (each resets to the default on delivery).
  void install_interrupt_handlers();

  /// The signal that asked the run to stop, 0 if none came.
  int interrupt_signal();

  inline bool interrupted() { return interrupt_signal() != 0; }

  /// The summary key that says whether a run stopped early on a signal (docs/outputs.md).
  inline void set_interrupted(JsonObject &summary) { summary.set("interrupted", interrupted()); }

  /// Thrown where work that cannot be written half-done (a study's next replica, its continuum
  /// solves) is skipped after a signal; the command line turns it into its exit code.
  class Interrupted : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };
} // namespace granscale
