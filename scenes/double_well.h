// Two inelastic hard rods in the double-well potential U(x) = -a x^2/2 +
// b x^4/4 with a Langevin bath (friction gamma, temperature T_b): the seed's
// section VI.  Free flight is not ballistic here, so this scene has its own
// integrator: the BAOAB splitting (Leimkuhler and Matthews 2013) with the
// rod-rod collisions resolved exactly inside each drift (A) stage, where the
// motion is straight: no overlap and no missed collision of the split
// dynamics.  m = 1.
#pragma once

#include "common/json.h"
#include "common/name_table.h"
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
    /// Where the rods start, at rest: one in each well (the seed's set-up), or both in the right
    /// well, in contact (a same-well state that lasts where escapes are rare, T_b << barrier).
    enum class Start
    {
      separate_wells,
      same_well
    };
    Start start = Start::separate_wells;
  };

  inline const NameTable<DoubleWellSettings::Start, 2> double_well_start_names{
    "start", {{{DoubleWellSettings::Start::separate_wells, "separate_wells"},
               {DoubleWellSettings::Start::same_well, "same_well"}}}};

  /// The same-well temperature of two rods in one harmonic well of frequency omega (the well's
  /// minimum, omega^2 = U''), point-like next to the amplitude, under a Langevin bath (gamma, T_b):
  /// the centre of mass never feels a collision and keeps T_b; the relative motion is an oscillator
  /// that reflects at contact once per half period pi / omega, where all its energy E is kinetic and
  /// becomes r^2 E; between reflections the bath relaxes E toward T_b at rate gamma.  Its mean E is
  /// the relative mode's temperature T_rel, and a rod's kinetic temperature is (T_b + T_rel) / 2
  /// (docs/models.md, "The double well").
  struct HarmonicPairEstimate
  {
    double relative = 0;    ///< T_rel = <mu g^2>, mu = 1/2, g = v_1 - v_2
    double rod = 0;         ///< (T_b + T_rel) / 2
  };
  HarmonicPairEstimate harmonic_pair_estimate(double omega, double friction, double bath_temperature, double restitution);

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
