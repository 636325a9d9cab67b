// The bump table (the engine's bump rule traced exactly over the launch points
// of each direction of arrival) and the vibrating-limit table (the engine's own
// bounce sequence on the moving floor).
// No deal.II here.
#include "continuum/wall_laws.h"

#include "particles/walls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace granscale::continuum
{
  double wall_friction_factor(const WallModel &wall, double sigma)
  {
    switch (wall.kind)
      {
        case WallModel::Kind::bumpy:
          {
            // the traction is odd in the slip (the bumps are symmetric): its linear response at T = 1
            const double slip = 1e-6;
            const double rate = 1.0 / std::sqrt(2.0 * M_PI);
            return wall_fluxes(wall, 2, sigma, 1.0, 1.0, slip).traction / (rate * slip);
          }
        case WallModel::Kind::flat:
          return 1.0 - wall.tangential;
        case WallModel::Kind::thermal:
        case WallModel::Kind::stochastic:
          return 1.0;
        default:
          return 0.0;
      }
  }

  namespace
  {
    // Lengths in units of R, the bumps' contact radius; bump m centred at (m q, 0).
    struct Outcome
    {
      double dvx = 0, dvy = 0, dv2 = 0, hits = 0;
    };

    Outcome trace(double x0, double theta, double q, double r)
    {
      double px = x0, py = 1.0, vx = std::cos(theta), vy = -std::sin(theta);
      const double vx0 = vx, vy0 = vy;
      int hits = 0;
      const int reach = static_cast<int>(std::ceil(1.0 / q)) + 1;
      for (int bounce = 0; bounce < 100000; ++bounce)
        {
          // a ray below the tops passes over a bump's centre, inside its circle, within one spacing:
          // the bumps within one spacing plus R either side hold its next contact
          const int mc = static_cast<int>(std::floor(px / q));
          double best = std::numeric_limits<double>::infinity();
          int hit = 0;
          for (int m = mc - reach; m <= mc + reach + 1; ++m)
            {
              const double dx = px - m * q, dy = py;
              const double b = dx * vx + dy * vy;
              if (b >= 0.0)
                continue;
              const double c = dx * dx + dy * dy - 1.0, v2 = vx * vx + vy * vy;
              const double disc = b * b - v2 * c;
              if (disc < 0.0)
                continue;
              const double t = c <= 0.0 ? 0.0 : c / (-b + std::sqrt(disc));
              if (t < best)
                {
                  best = t;
                  hit = m;
                }
            }
          const double exit = vy > 0.0 ? (1.0 - py) / vy : std::numeric_limits<double>::infinity();
          if (!(best < exit))
            {
              if (!(vy > 0.0))
                throw std::logic_error("bump table: a particle fell between the bumps");
              break;
            }
          px += vx * best;
          py += vy * best;
          double nx = px - hit * q, ny = py;
          const double d = std::sqrt(nx * nx + ny * ny);
          nx /= d;
          ny /= d;
          const double vn = vx * nx + vy * ny;
          vx -= (1.0 + r) * vn * nx;
          vy -= (1.0 + r) * vn * ny;
          ++hits;
          const double shift = std::floor(px / q) * q; // keep px in one period
          px -= shift;
        }
      return Outcome{vx - vx0, vy - vy0, vx * vx + vy * vy - 1.0, double(hits)};
    }

    BumpTable make_bump_table(double q, double r)
    {
      // composite 8-point Gauss-Legendre in theta over (0, pi); launch points at the midpoints of
      // equal parts of one spacing (the outcome jumps where the first bump hit changes)
      static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
      static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
      const int panels = 48, launches = 1024;
      BumpTable t;
      const double h = M_PI / panels;
      for (int p = 0; p < panels; ++p)
        for (int side = -1; side <= 1; side += 2)
          for (int k = 0; k < 4; ++k)
            {
              const double theta = h * (p + 0.5 + 0.5 * side * x[k]);
              Outcome mean;
              for (int j = 0; j < launches; ++j)
                {
                  const Outcome o = trace(q * (j + 0.5) / launches, theta, q, r);
                  mean.dvx += o.dvx;
                  mean.dvy += o.dvy;
                  mean.dv2 += o.dv2;
                  mean.hits += o.hits;
                }
              t.theta.push_back(theta);
              t.weight.push_back(0.5 * h * w[k]);
              t.dvx.push_back(mean.dvx / launches);
              t.dvy.push_back(mean.dvy / launches);
              t.dv2.push_back(mean.dv2 / launches);
              t.hits.push_back(mean.hits / launches);
            }
      return t;
    }
  } // namespace

  const BumpTable &bump_table(double spacing_over_reach, double restitution)
  {
    // below 0.05 R the bumps are a flat wall for every purpose, and the trace would scan 40 / q bumps
    if (!(spacing_over_reach >= 0.05 && spacing_over_reach < 2.0 && restitution > 0 && restitution <= 1))
      throw std::invalid_argument("bumpy wall: the spacing must lie in [0.05 R, 2 R), R = (sigma + d_w) / 2, and "
                                  "the restitution in (0, 1]");
    static std::mutex lock;
    static std::map<std::pair<double, double>, std::unique_ptr<BumpTable>> tables;
    const std::lock_guard<std::mutex> guard(lock);
    auto &slot = tables[{spacing_over_reach, restitution}];
    if (!slot)
      slot = std::make_unique<BumpTable>(make_bump_table(spacing_over_reach, restitution));
    return *slot;
  }

  namespace
  {
    VibratingLimitTable make_vibrating_limit_table(double r)
    {
      VibratingLimitTable t;
      t.restitution = r;
      t.x_single = (2.0 + r) / r;
      // nodes denser at slow arrivals (many bounces, g rising steeply from g(0) = 0)
      const int nodes = 160, phases = 2048;
      for (int i = 0; i <= nodes; ++i)
        {
          const double x = t.x_single * std::pow(double(i) / nodes, 1.5);
          double sum = 0.0;
          if (x > 0.0)
            for (int j = 0; j < phases; ++j)
              {
                int bounces = 0;
                const double u = particles::vibrating_limit_bounce(x, r, 2.0 * M_PI * (j + 0.5) / phases, bounces);
                sum += u * u;
              }
          t.x.push_back(x);
          t.g.push_back(x > 0.0 ? 0.5 * sum / phases - 0.5 * x * x : 0.0);
        }
      return t;
    }
  } // namespace

  const VibratingLimitTable &vibrating_limit_table(double restitution)
  {
    if (!(restitution > 0 && restitution <= 1))
      throw std::invalid_argument("vibrating_limit floor: the restitution must lie in (0, 1]");
    static std::mutex lock;
    static std::map<double, std::unique_ptr<VibratingLimitTable>> tables;
    const std::lock_guard<std::mutex> guard(lock);
    auto &slot = tables[restitution];
    if (!slot)
      slot = std::make_unique<VibratingLimitTable>(make_vibrating_limit_table(restitution));
    return *slot;
  }
} // namespace granscale::continuum
