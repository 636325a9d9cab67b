// Elastic hard particles: energy and momentum are conserved to round-off
// over at least 1e6 collisions, and no two particles ever overlap.
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  template <int dim>
  void check_conservation(int n, double packing, std::uint64_t collisions)
  {
    const Vec<dim> box = periodic_cube<dim>(n, packing);
    RandomStream rng(11);
    EngineSettings settings;
    settings.n = n;
    Engine<dim> engine(settings, box);
    engine.set_state(lattice_positions<dim>(n, box, 1.0, rng), maxwellian_velocities<dim>(n, 1.0, rng));
    const double e0 = engine.kinetic_energy();
    const double p_scale = std::sqrt(2.0 * e0); // |P| scale: sqrt(sum v^2)
    ASSERT_EQ(engine.check_invariants(), "");
    const int chunks = 50;
    for (int c = 1; c <= chunks; ++c)
      {
        engine.run(1e300, collisions * c / chunks);
        ASSERT_EQ(engine.check_invariants(), "") << "after " << engine.counts().collisions << " collisions";
        engine.synchronize();
        if (c % 10 == 0)
          engine.sort_spatially();
      }
    EXPECT_GE(engine.counts().collisions, collisions);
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
