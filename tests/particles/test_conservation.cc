// Elastic hard particles: energy and momentum are conserved to round-off
// over at least 1e6 collisions, and no two particles ever overlap.
#include "particles/engine.h"
#include "particles/initial_state.h"
#include "particles/observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <cstdio>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  /// Stops a run at the first collision that breaks the collision rule's geometry: the impulse on i
  /// must push it away from j (dp_i . r_ij > 0), at contact, with a finite impulse and no energy
  /// gained.  A wrong rule (a sign flip) otherwise lets the pair run through each other and their
  /// speeds grow without bound, and the run never reaches its next check.
  template <int dim>
  class CollisionGuard : public EventObserver<dim>
  {
  public:
    void flight(const Vec<dim> &, const Vec<dim> &, const Vec<dim> &, double) override {}
    void collision(const Vec<dim> &, const Vec<dim> &r_ij, const Vec<dim> &dp_i, double dissipated) override
    {
      const double push = dot(dp_i, r_ij), distance = std::sqrt(norm_square(r_ij));
      if (!(push >= 0.0) || !std::isfinite(push) || !(std::abs(distance - 1.0) < 1e-6) || !(dissipated >= -1e-12))
        throw std::logic_error("collision " + std::to_string(count) + " breaks the rule: dp_i . r_ij = " +
                               std::to_string(push) + ", |r_ij| = " + std::to_string(distance) +
                               ", dissipated = " + std::to_string(dissipated));
      ++count;
    }
    void wall_hit(const Vec<dim> &, int, const Vec<dim> &) override {}
    std::uint64_t count = 0;
  };

  /// Elastic periodic gas: energy and momentum to round-off over `collisions`, invariants every
  /// fiftieth of the way; in 2D and 3D with the collision guard (the observed engine: the same
  /// collision code as the unobserved one).
  template <int dim>
  void check_conservation(int n, double packing, std::uint64_t collisions)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    RandomStream rng(11);
    EngineSettings settings;
    settings.n = n;
    using Observed = std::conditional_t<dim == 1, Engine<dim>, Engine<dim, NoForcing, PeriodicBox<dim>, true>>;
    Observed engine(settings, box);
    CollisionGuard<dim> guard;
    if constexpr (dim > 1)
      engine.set_observer(&guard);
    engine.set_state(lattice_positions<dim>(n, box, 1.0, rng), maxwellian_velocities<dim>(n, 1.0, rng));
    const double e0 = engine.kinetic_energy();
    const double p_scale = std::sqrt(2.0 * e0); // |P| scale: sqrt(sum v^2)
    ASSERT_EQ(engine.check_invariants(), "");
    const int chunks = 50;
    for (int c = 1; c <= chunks; ++c)
      {
        ASSERT_NO_THROW(engine.run(1e300, collisions * c / chunks));
        ASSERT_EQ(engine.check_invariants(), "") << "after " << engine.counts().collisions << " collisions";
        engine.synchronize();
        if (c % 10 == 0)
          engine.sort_spatially();
      }
    // the collisions the guard saw, one by one, are the ones the engine counted (the count run()
    // stops at is its own loop condition, not a check)
    if constexpr (dim > 1)
      {
        EXPECT_EQ(guard.count, engine.counts().collisions);
      }
    EXPECT_LT(std::abs(engine.kinetic_energy() - e0) / e0, 1e-10);
    const Vec<dim> p = engine.momentum();
    EXPECT_LT(std::sqrt(norm_square(p)) / p_scale, 1e-10);
  }
} // namespace

TEST(Conservation, ElasticDisks) { check_conservation<2>(2000, 0.4, 1000000); }
TEST(Conservation, ElasticSpheres) { check_conservation<3>(2000, 0.3, 1000000); }
TEST(Conservation, ElasticRods) { check_conservation<1>(500, 0.5, 200000); }

// The default cell occupancy is resolved at construction by the measured rule: 0.5 for small or
// dense systems, 1.5 for large dilute disk systems (docs/performance.md, "Cell width"); an explicit
// value is kept, a negative one refused.
TEST(CellOccupancy, DefaultFollowsTheMeasuredRule)
{
  auto occupancy = [](int n, double packing, double requested) {
    EngineSettings s;
    s.n = n;
    s.cell_occupancy = requested;
    return Engine<2>(s, periodic_cube<2>(n, packing)).settings().cell_occupancy;
  };
  EXPECT_EQ(occupancy(10000, 0.2, 0.0), 0.5);
  EXPECT_EQ(occupancy(100000, 0.2, 0.0), 1.5);
  EXPECT_EQ(occupancy(100000, 0.35, 0.0), 0.5);
  EXPECT_EQ(occupancy(100000, 0.2, 0.7), 0.7);
  EXPECT_THROW(occupancy(1000, 0.2, -1.0), std::invalid_argument);
  EngineSettings s3;
  s3.n = 100000;
  EXPECT_EQ(Engine<3>(s3, periodic_cube<3>(100000, 0.1)).settings().cell_occupancy, 0.5);
}

// Inelastic particles with the TC model (a collision within t_c of a partner's previous one is
// elastic): the energy the engine books as dissipated is exactly the kinetic energy lost, to
// round-off, collision by collision summed.  The model's elastic collisions are common here (a
// strongly inelastic gas, t_c near a mean free time), so booking them at the nominal restitution
// shows at once (that mistake raised the DLK gas's dissipation by 28 % while every statistical
// energy balance still passed).
template <int dim>
void check_tc_bookkeeping(int n, double packing, double collapse_time, double end_time)
{
  const Vec<dim> box = periodic_cube<dim>(n, packing);
  RandomStream rng(12);
  EngineSettings settings = engine_settings(n, 1.0, 0.5, collapse_time);
  Engine<dim> engine(settings, box);
  engine.set_state(lattice_positions<dim>(n, box, 1.0, rng), maxwellian_velocities<dim>(n, 1.0, rng));
  const double e0 = engine.kinetic_energy();
  engine.reset_window();
  engine.run(end_time);
  engine.synchronize();
  const double lost = e0 - engine.kinetic_energy(), booked = engine.window().energy_dissipated;
  std::printf("[ measured ] %dD, t_c = %g: %llu collisions, energy lost %.6g of %.6g, booked %.6g\n", dim,
              collapse_time, static_cast<unsigned long long>(engine.counts().collisions), lost, e0, booked);
  ASSERT_GT(lost, 0.5 * e0) << "the gas must cool for the test to mean anything";
  EXPECT_LT(std::abs(lost - booked), 1e-9 * e0);
  EXPECT_EQ(engine.check_invariants(), "");
}

TEST(Conservation, TcModelBooksExactlyTheEnergyLostByRods) { check_tc_bookkeeping<1>(300, 0.3, 0.05, 200.0); }
TEST(Conservation, TcModelBooksExactlyTheEnergyLostByDisks) { check_tc_bookkeeping<2>(500, 0.3, 0.05, 100.0); }
