// The double well's parameter sections: declared once, parsed into scenes::DoubleWellSettings with
// their checks; see input_scenes.h.
#include "app/input_scenes.h"

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/prm_text.h"
#include "common/files.h"
#include "common/kinetic_theory.h"
#include "particles/initial_state.h"
#include "scenes/double_well.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace granscale::app::input_detail
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  void declare_double_well(ParameterHandler &prm)
  {
    prm.enter_subsection("Potential");
    prm.declare_entry("a", "0.5", Patterns::Double(0), "U(x) = -a x^2/2 + b x^4/4: a > 0.");
    prm.declare_entry("b", "0.01", Patterns::Double(0), "b > 0; the minima are at +-sqrt(a/b), the barrier a^2/4b.");
    prm.leave_subsection();
    prm.enter_subsection("Rods");
    prm.declare_entry("Length", "0.1", Patterns::Double(0), "Rod length d > 0.");
    prm.declare_entry("Restitution", "0.9", Patterns::Double(0, 1), "r in (0, 1].");
    prm.declare_entry("Start", "separate_wells", Patterns::Selection(scenes::double_well_start_names.pattern()),
                      "Where the rods start, at rest: separate_wells (one in each, the seed's set-up) or same_well "
                      "(both in the right well, in contact: a same-well state that lasts where the barrier is "
                      "high against T_b).");
    prm.leave_subsection();
    prm.enter_subsection("Bath");
    prm.declare_entry("Friction", "0.1", Patterns::Double(0), "gamma > 0.");
    prm.declare_entry("Temperature", "4", Patterns::Double(0), "T_b > 0.");
    prm.leave_subsection();
    prm.enter_subsection("Run");
    RunSection::declare(prm, {"100000", "100"});
    prm.declare_entry("Time step", "0.01", Patterns::Double(0), "BAOAB step h > 0 (omega_min = sqrt(2a) sets the scale).");
    prm.declare_entry("Hysteresis", "0.5", Patterns::Double(0, 1),
                      "A rod changes well when |x| passes this fraction of sqrt(a/b), in (0, 1).");
    prm.leave_subsection();
  }

  scenes::DoubleWellSettings parse_double_well(ParameterHandler &prm, const std::string &file)
  {
    Checker check{file};
    scenes::DoubleWellSettings s;
    prm.enter_subsection("Potential");
    s.a = prm.get_double("a");
    s.b = prm.get_double("b");
    prm.leave_subsection();
    prm.enter_subsection("Rods");
    s.length = prm.get_double("Length");
    s.restitution = prm.get_double("Restitution");
    s.start = scenes::double_well_start_names.value(prm.get("Start"));
    prm.leave_subsection();
    prm.enter_subsection("Bath");
    s.friction = prm.get_double("Friction");
    s.bath_temperature = prm.get_double("Temperature");
    prm.leave_subsection();
    prm.enter_subsection("Run");
    RunSection::parse(prm, check, s);
    s.time_step = prm.get_double("Time step");
    s.hysteresis = prm.get_double("Hysteresis");
    prm.leave_subsection();
    check.positive("Potential/a", s.a);
    check.positive("Potential/b", s.b);
    check.positive("Rods/Length", s.length);
    check.positive("Rods/Restitution", s.restitution);
    check.positive("Bath/Friction", s.friction);
    check.positive("Bath/Temperature", s.bath_temperature);
    check.positive("Run/Time step", s.time_step);
    check.positive("Run/Hysteresis", s.hysteresis);
    if (s.hysteresis >= 1.0)
      check.fail("Run/Hysteresis", "= " + format(s.hysteresis) + " must be below 1");
    if (s.length >= 2.0 * std::sqrt(s.a / s.b))
      check.fail("Rods/Length", "= " + format(s.length) + " does not fit two rods into the wells (2 sqrt(a/b) = " +
                                  format(2.0 * std::sqrt(s.a / s.b)) + ")");
    return s;
  }
} // namespace granscale::app::input_detail
