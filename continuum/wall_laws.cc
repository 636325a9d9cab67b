// Names and geometry of the wall models of the 1D continuum problems; the
// wall laws themselves are templates in steady_1d.h.  No deal.II here.
#include "continuum/steady_1d.h"

#include <algorithm>
#include <cmath>

namespace granscale::continuum
{
  WallModel::Kind wall_kind_from_name(const std::string &name)
  {
    using K = WallModel::Kind;
    if (name == "thermal")
      return K::thermal;
    if (name == "vibrating")
      return K::vibrating;
    if (name == "stochastic")
      return K::stochastic;
    if (name == "flat")
      return K::flat;
    if (name == "open")
      return K::open;
    if (name == "bumpy")
      return K::bumpy;
    throw std::invalid_argument("unknown wall kind '" + name + "' (allowed: thermal|vibrating|stochastic|flat|open|bumpy)");
  }

  std::string name(WallModel::Kind kind)
  {
    using K = WallModel::Kind;
    switch (kind)
      {
        case K::thermal:
          return "thermal";
        case K::vibrating:
          return "vibrating";
        case K::stochastic:
          return "stochastic";
        case K::flat:
          return "flat";
        case K::open:
          return "open";
        case K::bumpy:
          return "bumpy";
      }
    return "";
  }

  double wall_friction_factor(const WallModel &wall, double sigma)
  {
    if (wall.kind == WallModel::Kind::bumpy)
      return (1.0 + wall.restitution) * bump_sin2(wall, sigma);
    if (wall.kind == WallModel::Kind::flat)
      return 1.0 - wall.tangential;
    return 0.0;
  }

  double bump_sin2(const WallModel &wall, double sigma)
  {
    const double s = std::min(1.0, wall.bump_spacing / (sigma + wall.bump_diameter));
    const double beta = std::asin(s);
    return 0.5 - std::sin(2.0 * beta) / (4.0 * beta);
  }

} // namespace granscale::continuum
