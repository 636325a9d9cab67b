// Names of the closures and the a2 models; see closures.h.
#include "continuum/closures.h"

#include "common/kinetic_theory.h"

namespace granscale::continuum
{
  ClosureKind closure_kind_from_name(const std::string &name)
  {
    if (name == "jenkins_richman")
      return ClosureKind::jenkins_richman;
    if (name == "sonine")
      return ClosureKind::sonine;
    throw std::invalid_argument("unknown closure '" + name + "' (allowed: jenkins_richman|sonine)");
  }

  RadialDistribution radial_distribution_from_name(const std::string &name)
  {
    if (name == "henderson")
      return RadialDistribution::henderson;
    if (name == "carnahan_starling")
      return RadialDistribution::carnahan_starling;
    if (name == "torquato")
      return RadialDistribution::torquato;
    throw std::invalid_argument("unknown radial distribution '" + name +
                                "' (allowed: henderson|carnahan_starling|torquato)");
  }

  SonineA2 sonine_a2_from_name(const std::string &name)
  {
    if (name == "cooling")
      return SonineA2::cooling;
    if (name == "white_noise")
      return SonineA2::white_noise;
    if (name == "zero")
      return SonineA2::zero;
    if (name == "measured")
      return SonineA2::measured;
    throw std::invalid_argument("unknown a2 model '" + name + "' (allowed: cooling|white_noise|zero|measured)");
  }

  std::string name(ClosureKind kind) { return kind == ClosureKind::jenkins_richman ? "jenkins_richman" : "sonine"; }

  std::string name(RadialDistribution g)
  {
    switch (g)
      {
        case RadialDistribution::henderson:
          return "henderson";
        case RadialDistribution::carnahan_starling:
          return "carnahan_starling";
        case RadialDistribution::torquato:
          return "torquato";
      }
    return "";
  }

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
