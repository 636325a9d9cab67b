// The translation between a continuum wall model (continuum/wall_laws.h) and
// the particle wall whose rule it averages (particles/walls.h), written once:
// the paired studies build their particle scenes' walls through it, and the
// wall laws' Monte Carlo tests hold each law against the wall it returns.
// Header only, no deal.II.
#pragma once

#include "continuum/wall_laws.h"
#include "particles/walls.h"

namespace granscale::coupling
{
  /// The particle wall of a continuum wall model.  The stochastic floor is a thermal wall at
  /// (A w)^2 / 2; an open top is a specular lid (out of reach, its hits counted); the vibrating
  /// floor is the seed's zero-amplitude rule, the vibrating_limit floor the engine's limit rule (a
  /// study may replace either by a floor that really moves, `Particles/Floor motion`).
  inline particles::Wall particle_wall(const continuum::WallModel &m)
  {
    using namespace particles;
    using K = continuum::WallModel::Kind;
    switch (m.kind)
      {
        case K::thermal:
        case K::stochastic:
          return ThermalWall(continuum::wall_temperature(m));
        case K::vibrating:
          return VibratingWall(m.restitution, m.amplitude, m.frequency);
        case K::vibrating_limit:
          return VibratingLimitFloor(m.restitution, m.amplitude, m.frequency);
        case K::flat:
          return FlatWall(m.restitution, m.tangential);
        case K::open:
          return FlatWall(1.0);
        case K::bumpy:
          return BumpyFloor(m.restitution, m.bump_diameter, m.bump_spacing);
      }
    return FlatWall(1.0);
  }
} // namespace granscale::coupling
