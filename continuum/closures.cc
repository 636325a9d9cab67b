// The a2 of the Sonine closures; see closures.h.
#include "continuum/closures.h"

#include "common/kinetic_theory.h"

namespace granscale::continuum
{
  double sonine_a2(const ClosureSettings &s)
  {
    // Jenkins-Richman is Maxwellian throughout.
    if (s.kind == ClosureKind::jenkins_richman)
      return 0.0;
    switch (s.a2)
      {
        case SonineA2::cooling:
          return kinetic_theory::sonine_a2_cooling(s.dimension, s.restitution);
        case SonineA2::white_noise:
          return kinetic_theory::sonine_a2_white_noise(s.dimension, s.restitution);
        case SonineA2::zero:
          return 0.0;
        case SonineA2::measured:
          if (!std::isfinite(s.measured_a2))
            throw std::invalid_argument("Sonine a2 = measured needs the measured value (a paired study provides it)");
          return s.measured_a2;
      }
    return 0.0;
  }
} // namespace granscale::continuum
