// The continuum scenes the tests share: the bed of scenes/prm/vibrated_bed_2d.prm and the channel of
// scenes/prm/inclined_channel.prm, as steady-solver settings.
#pragma once

#include "continuum/steady_1d.h"

namespace granscale::continuum::test_scenes
{
  inline Steady1dSettings bed()
  {
    // the particle scene scenes/prm/vibrated_bed_2d.prm: 8 particles per unit width, g = 0.1, A w = 2
    Steady1dSettings s;
    s.closure.restitution = 0.9;
    s.gravity = 0.1;
    s.height = 60;
    s.mass_per_width = 8;
    s.bottom.kind = WallModel::Kind::vibrating;
    s.bottom.amplitude = 0.1;
    s.bottom.frequency = 20;
    s.bottom.restitution = 0.9;
    s.top.kind = WallModel::Kind::flat;
    s.top.restitution = 0.9;
    s.grading = 4;
    return s;
  }

  inline Steady1dSettings channel()
  {
    Steady1dSettings s;
    s.problem = Steady1dSettings::Problem::inclined_channel;
    s.closure.kind = ClosureKind::sonine;
    s.closure.restitution = 0.9;
    s.gravity = 0.1;
    s.inclination_degrees = 20;
    s.height = 30;
    s.mass_per_width = 10;
    s.bottom.kind = WallModel::Kind::bumpy;
    s.bottom.restitution = 0.8;
    s.bottom.bump_diameter = 1;
    s.bottom.bump_spacing = 1;
    s.top.kind = WallModel::Kind::flat;
    s.top.restitution = 0.9;
    s.grading = 4;
    return s;
  }

} // namespace granscale::continuum::test_scenes
