// Two inelastic hard rods in the double-well potential U(x) = -a x^2/2 +
// b x^4/4 with a Langevin bath (friction gamma, temperature T_b): the seed's
// section VI.  Free flight is not ballistic here, so this scene has its own
// integrator: the BAOAB splitting (Leimkuhler and Matthews 2013) with the
// rod-rod collisions resolved exactly inside each drift (A) stage, where the
// motion is straight: no overlap and no missed collision of the split
// dynamics.  m = 1.
#pragma once

#include "common/json.h"
#include "scenes/scene_settings.h"

#include <cstdint>
#include <string>

namespace granscale::scenes
{
  /// The scene's name in parameter files and outputs.
  inline constexpr const char *double_well_scene_name = "double_well";

  struct DoubleWellSettings : RunSettings
  {
    DoubleWellSettings()
    {
      end_time = 1e5;
      transient = 100.0;
    }
    double a = 0.5, b = 0.01;   ///< U(x) = -a x^2/2 + b x^4/4
    double length = 0.1;        ///< rod length d
    double restitution = 0.9;   ///< r
    double friction = 0.1;      ///< gamma
    double bath_temperature = 4.0;
    double time_step = 0.01;
    double hysteresis = 0.5; ///< a rod changes well when |x| passes this fraction of the minimum position
  };

  /// Run; writes summary.json (tau_single, tau_double, T_single, T_double with
  /// errors, the barriers and the seed's T_2 estimate), output.h5 (the
  /// sojourn durations) and checkpoint.bin (periodically and at the end) into
  /// `output_dir` unless it is empty.  A run restarted from a checkpoint
  /// (`restart_from`, same set-up, any later end time) ends bit-identical to
  /// the uninterrupted run.  The lifetimes
  /// use wells with hysteresis (a rod changes well when it passes
  /// +-hysteresis x_min), so that recrossings of the barrier top do not count
  /// as escapes; the temperatures use the instantaneous state (rods on the
  /// same side of x = 0 or not), which does not depend on the past and so
  /// gives T_1 = T_2 = T_b exactly in elastic equilibrium.
  JsonObject run_double_well(const DoubleWellSettings &settings, const std::string &output_dir);
} // namespace granscale::scenes
