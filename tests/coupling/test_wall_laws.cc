// The continuum's wall laws (continuum/wall_laws.h) against Monte Carlo runs of the particle
// engine's own wall code, each at the particle wall the studies pair with it
// (coupling/wall_pairing.h) (particles/walls.h: plane_bounce, time_to_fixed_disk, bump_bounce, the
// functions the engine calls): arriving particles are drawn from the flux-weighted half of a
// Maxwellian at T about the slip u_s, each meets the wall as in the engine, and the means per
// arriving particle of the momentum taken along the wall and of the fluctuation energy given to
// the gas are held against the law's traction / F and energy flux / F (F the hit rate).  Every
// case must agree within 2 % of the measured value or 4 standard errors of it, whichever is
// larger (the acceptance); the figures are printed.  The arrivals here are a Maxwellian
// at the T given, which is what the Maxwellian level of the laws takes; the two-stream level reads
// a local T that mixes arrivals and returns, and is held against the particles' own wall state in
// Study.TwoStreamWallLawsMatchTheParticlesAtTheirState.
#include "common/random.h"
#include "continuum/dual.h"
#include "continuum/wall_laws.h"
#include "coupling/wall_pairing.h"
#include "particles/walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>

using namespace granscale;
using continuum::WallModel;
using particles::Wall;

namespace
{
  struct Measured
  {
    double traction = 0, traction_se = 0; ///< momentum taken along the wall per arriving particle
    double energy = 0, energy_se = 0;     ///< fluctuation energy into the gas per arriving particle
  };

  /// Mean and standard error of the two per-hit quantities over `samples` arrivals.  `meet(v, k)` is
  /// the velocity after the wall (of arrival k) for the arriving velocity v (v[1] < 0: towards the
  /// lower wall at y = 0).
  Measured monte_carlo(double T, double slip, int samples, std::uint64_t seed,
                       const std::function<Vec<2>(const Vec<2> &, int)> &meet)
  {
    RandomStream rng(seed, 0x77a1ULL);
    double st = 0, st2 = 0, se = 0, se2 = 0;
    for (int k = 0; k < samples; ++k)
      {
        Vec<2> v;
        v[0] = slip + std::sqrt(T) * rng.normal();
        v[1] = -std::sqrt(-2.0 * T * std::log(rng.uniform())); // flux-weighted normal speed
        const Vec<2> w = meet(v, k);
        const double taken = v[0] - w[0];
        const double gain = 0.5 * (norm_square(w) - norm_square(v)) + slip * taken;
        st += taken;
        st2 += taken * taken;
        se += gain;
        se2 += gain * gain;
      }
    Measured m;
    m.traction = st / samples;
    m.traction_se = std::sqrt((st2 / samples - m.traction * m.traction) / samples);
    m.energy = se / samples;
    m.energy_se = std::sqrt((se2 / samples - m.energy * m.energy) / samples);
    return m;
  }

  /// A vibrating floor's continuum model (kind vibrating or vibrating_limit).
  WallModel vibrating_model(WallModel::Kind kind, double restitution, double amplitude, double frequency)
  {
    WallModel model;
    model.kind = kind;
    model.restitution = restitution;
    model.amplitude = amplitude;
    model.frequency = frequency;
    return model;
  }

  /// The 2 % / 4 standard errors acceptance, with the figures printed.
  void expect_law_matches(const std::string &label, WallModel model, double T, double slip, const Measured &m)
  {
    model.level = WallModel::Level::maxwellian; // the arrivals are a Maxwellian at T
    const double p = 0.37; // any contact pressure: the laws are per hit
    const double rate = p / T * std::sqrt(T / (2.0 * M_PI));
    const auto f = continuum::wall_fluxes(model, 2, 1.0, p, T, slip);
    const double law_t = f.traction / rate, law_e = f.energy_into_gas / rate;
    std::printf("[ measured ] %s T = %g u_s = %g: traction/F %.5f (law) vs %.5f +- %.5f, energy/F %.5f (law) vs %.5f "
                "+- %.5f\n",
                label.c_str(), T, slip, law_t, m.traction, m.traction_se, law_e, m.energy, m.energy_se);
    EXPECT_LE(std::abs(law_t - m.traction), std::max(0.02 * std::abs(m.traction), 4 * m.traction_se))
      << label << ": the traction term fails at T = " << T << ", u_s = " << slip;
    EXPECT_LE(std::abs(law_e - m.energy), std::max(0.02 * std::abs(m.energy), 4 * m.energy_se))
      << label << ": the energy term fails at T = " << T << ", u_s = " << slip;
  }

  /// A particle of diameter `sigma` arriving at the bumpy floor of the engine (bumps centred on
  /// y = 0 every `spacing`, contact at R): launched where it crosses y = R at a uniform point of one
  /// spacing, followed through the engine's contact search and bounce without gravity until it
  /// crosses y = R upwards.
  Vec<2> meet_bumps(const particles::BumpyFloor &wall, double sigma, const Vec<2> &v0, double x0)
  {
    const double R = wall.reach(sigma), s = wall.spacing;
    Vec<2> x{{x0, R}}, v = v0;
    const Vec<2> no_gravity = Vec<2>::zero();
    for (int bounce = 0; bounce < 100000; ++bounce)
      {
        const double exit = v[1] > 0 ? (R - x[1]) / v[1] : std::numeric_limits<double>::infinity();
        double best = exit;
        int hit = 0;
        const int mc = static_cast<int>(std::floor(x[0] / s)), reach = static_cast<int>(std::ceil(R / s)) + 1;
        for (int m = mc - reach; m <= mc + reach + 1; ++m)
          {
            Vec<2> d = x;
            d[0] -= m * s;
            bool settled = true;
            const double t = particles::time_to_fixed_disk(d, v, no_gravity, R, best, settled);
            if (t < best)
              {
                best = t;
                hit = m;
              }
          }
        if (best == exit)
          return v; // leaves the layer of the bumps
        x = axpy(x, best, v);
        Vec<2> normal = x;
        normal[0] -= hit * s;
        normal = (1.0 / std::sqrt(norm_square(normal))) * normal;
        v = wall.bump_bounce(normal, v, false);
      }
    ADD_FAILURE() << "a particle did not leave the bumps";
    return v;
  }
} // namespace

// Bumps: the shipped channel's (spacing 1 and diameter 1 under disks of diameter 1: s / R = 1) and a
// sparser floor (s / R = 1.6), over the states the channel studies reach (T 1 to 90, slip 0.1 to
// 11.6) and restitutions 0.8 and 0.5.  The uniform-angle law the project used before is printed
// beside it: (1 + r) <sin^2 beta> of the traction, contact angles uniform in |beta| < beta_max.
TEST(WallLawsAgainstTheEngine, BumpyFloor)
{
  struct Geometry
  {
    double diameter, spacing;
  };
  for (const Geometry g : {Geometry{1.0, 1.0}, Geometry{1.0, 1.6}})
    for (double r : {0.8, 0.5})
      for (double T : {1.0, 10.0, 90.0})
        for (double slip : {0.1, 2.0, 11.6})
          {
            WallModel model;
            model.kind = WallModel::Kind::bumpy;
            model.restitution = r;
            model.bump_diameter = g.diameter;
            model.bump_spacing = g.spacing;
            const auto wall = std::get<particles::BumpyFloor>(coupling::particle_wall(model));
            RandomStream place(7, 0x5151ULL);
            const Measured m = monte_carlo(T, slip, 200000, 11, [&](const Vec<2> &v, int) {
              return meet_bumps(wall, 1.0, v, g.spacing * place.uniform());
            });
            const double beta = std::asin(std::min(1.0, g.spacing / (1.0 + g.diameter)));
            const double sin2 = 0.5 - std::sin(2 * beta) / (4 * beta);
            std::printf("[ measured ] uniform-angle traction/F %.5f: the engine's is %.3f times it\n",
                        (1 + r) * sin2 * slip, m.traction / ((1 + r) * sin2 * slip));
            expect_law_matches("bumps s = " + std::to_string(g.spacing) + " r_w = " + std::to_string(r), model, T, slip,
                               m);
          }
}

// Flat walls, smooth and with tangential restitution, with and without slip.
TEST(WallLawsAgainstTheEngine, FlatWall)
{
  for (double r : {0.5, 0.9})
    for (double rt : {1.0, 0.5})
      for (double slip : {0.0, 1.5})
        {
          WallModel model;
          model.kind = WallModel::Kind::flat;
          model.restitution = r;
          model.tangential = rt;
          const Wall wall = coupling::particle_wall(model);
          const double T = 1.7;
          const Measured m = monte_carlo(T, slip, 400000, 12, [&](const Vec<2> &v, int k) {
            return particles::plane_bounce(wall, 1, +1, v, particles::WallDraw{0, std::uint64_t(k), 0}, false, 0.0);
          });
          expect_law_matches("flat r_w = " + std::to_string(r) + " r_t = " + std::to_string(rt), model, T, slip, m);
        }
}

// Thermal walls (and the stochastic floor, a thermal wall at (A w)^2 / 2 on both sides), hotter and
// colder than the gas, with and without slip: the slip's momentum is taken and its energy heats.
TEST(WallLawsAgainstTheEngine, ThermalAndStochasticWalls)
{
  for (double t_w : {0.5, 3.0})
    for (double slip : {0.0, 1.5})
      {
        const double T = 1.2;
        WallModel model;
        model.kind = WallModel::Kind::thermal;
        model.temperature = t_w;
        const Wall wall = coupling::particle_wall(model);
        const Measured m = monte_carlo(T, slip, 400000, 13, [&](const Vec<2> &v, int k) {
          return particles::plane_bounce(wall, 1, +1, v, particles::WallDraw{99, std::uint64_t(k), 0}, false, 0.0);
        });
        expect_law_matches("thermal T_w = " + std::to_string(t_w), model, T, slip, m);
      }
  const double A = 0.1, w = 12.0; // T_w = 0.72
  WallModel stochastic;
  stochastic.kind = WallModel::Kind::stochastic;
  stochastic.amplitude = A;
  stochastic.frequency = w;
  const Wall wall = coupling::particle_wall(stochastic);
  ASSERT_TRUE(std::holds_alternative<particles::ThermalWall>(wall));
  EXPECT_NEAR(std::get<particles::ThermalWall>(wall).temperature, 0.72, 1e-12);
  const Measured m = monte_carlo(2.0, 0.0, 400000, 14, [&](const Vec<2> &v, int k) {
    return particles::plane_bounce(wall, 1, +1, v, particles::WallDraw{5, std::uint64_t(k), 0}, false, 0.0);
  });
  expect_law_matches("stochastic A w = 1.2", stochastic, 2.0, 0.0, m);
}

// The seed's zero-amplitude vibrating floor: the phase at the hit uniform (the engine's rule takes
// it from the absolute time), from a slow wall (A w well below the thermal speed) to a fast one.
TEST(WallLawsAgainstTheEngine, VibratingFloor)
{
  for (double r : {1.0, 0.9, 0.5})
    for (double V_over_c : {0.1, 1.0, 3.0})
      {
        const double T = 1.3, w = 10.0, A = V_over_c * std::sqrt(T) / w;
        const WallModel model = vibrating_model(WallModel::Kind::vibrating, r, A, w);
        const Wall wall = coupling::particle_wall(model);
        RandomStream phase(3, 0x1234ULL);
        const Measured m = monte_carlo(T, 0.0, 400000, 15, [&](const Vec<2> &v, int k) {
          return particles::plane_bounce(wall, 1, +1, v, particles::WallDraw{0, std::uint64_t(k), 0}, false, 2.0 * M_PI * phase.uniform() / w);
        });
        expect_law_matches("vibrating r_w = " + std::to_string(r) + " A w / sqrt(T) = " + std::to_string(V_over_c),
                           model, T, 0.0, m);
      }
}

// The A -> 0 limit of a moving floor (vibrating_limit): the engine's rule draws the entry phase and
// follows every bounce on the moving floor; the law integrates its tabulated phase average over the
// arrivals. From a cold gas (T = 0.05 (A w)^2, slow arrivals bounce many times) to a hot one. The
// zero-amplitude law at the same state is printed beside it (the rule a bed used to be paired with).
TEST(WallLawsAgainstTheEngine, VibratingLimitFloor)
{
  for (double r : {1.0, 0.9, 0.5})
    for (double theta : {0.05, 0.4, 1.5, 6.0})
      {
        const double w = 20.0, A = 0.1, V = A * w, T = theta * V * V;
        const WallModel model = vibrating_model(WallModel::Kind::vibrating_limit, r, A, w);
        const Wall wall = coupling::particle_wall(model);
        ASSERT_TRUE(std::holds_alternative<particles::VibratingLimitFloor>(wall));
        const Measured m = monte_carlo(T, 0.0, 100000, 21, [&](const Vec<2> &v, int k) {
          return particles::plane_bounce(wall, 1, +1, v, particles::WallDraw{9, std::uint64_t(k), 0}, false, 0.0);
        });
        std::printf("[ measured ] zero-amplitude law at the same state: %.5f per hit\n",
                    continuum::vibrating_wall_energy_per_hit(T, r, V));
        expect_law_matches("vibrating_limit r_w = " + std::to_string(r) + " T / (A w)^2 = " + std::to_string(theta),
                           model, T, 0.0, m);
      }
}

// The derived bump law's derivatives (the solvers' exact Jacobian) against central differences in
// T and in the slip.
TEST(WallLawsAgainstTheEngine, BumpLawDerivatives)
{
  WallModel model;
  model.kind = WallModel::Kind::bumpy;
  model.restitution = 0.8;
  using D = continuum::Dual<2>;
  const double T = 7.0, u = 3.0, p = 0.5, h = 1e-5;
  const auto f = continuum::wall_fluxes(model, 2, 1.0, D(p), D::variable(T, 0), D::variable(u, 1));
  auto at = [&](double t, double s) { return continuum::wall_fluxes(model, 2, 1.0, p, t, s); };
  const double dt_T = (at(T + h, u).traction - at(T - h, u).traction) / (2 * h);
  const double dt_u = (at(T, u + h).traction - at(T, u - h).traction) / (2 * h);
  const double de_T = (at(T + h, u).energy_into_gas - at(T - h, u).energy_into_gas) / (2 * h);
  const double de_u = (at(T, u + h).energy_into_gas - at(T, u - h).energy_into_gas) / (2 * h);
  EXPECT_NEAR(f.traction.d[0], dt_T, 1e-6 * std::abs(dt_T) + 1e-9);
  EXPECT_NEAR(f.traction.d[1], dt_u, 1e-6 * std::abs(dt_u) + 1e-9);
  EXPECT_NEAR(f.energy_into_gas.d[0], de_T, 1e-6 * std::abs(de_T) + 1e-9);
  EXPECT_NEAR(f.energy_into_gas.d[1], de_u, 1e-6 * std::abs(de_u) + 1e-9);
}

// The vibrating_limit law's derivative in T (the solvers' exact Jacobian) against a central
// difference, from a cold to a hot gas.
TEST(WallLawsAgainstTheEngine, VibratingLimitLawDerivative)
{
  const WallModel model = vibrating_model(WallModel::Kind::vibrating_limit, 0.9, 0.1, 20.0);
  using D = continuum::Dual<1>;
  for (double T : {0.05, 0.6, 4.0, 40.0})
    {
      const double p = 0.5, h = 1e-6 * T;
      const auto f = continuum::wall_fluxes(model, 2, 1.0, D(p), D::variable(T, 0), D(0.0));
      auto at = [&](double t) { return continuum::wall_fluxes(model, 2, 1.0, p, t, 0.0).energy_into_gas; };
      const double fd = (at(T + h) - at(T - h)) / (2 * h);
      EXPECT_NEAR(f.energy_into_gas.d[0], fd, 1e-6 * std::abs(fd) + 1e-9) << "T = " << T;
      EXPECT_NEAR(f.energy_into_gas.v, at(T), 1e-13 * std::abs(at(T))) << "T = " << T;
    }
}
