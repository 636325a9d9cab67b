// Initial configurations: no overlaps up to high packing fractions, exact
// temperature and zero momentum, and a clear error where nothing fits.
#include "common/kinetic_theory.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace granscale;
using namespace granscale::particles;

namespace
{
  template <int dim>
  Vec<dim> cube(int n, double nu)
  {
    return periodic_cube<dim>(n, nu);
  }

  template <int dim>
  void expect_valid(int n, double nu, bool lattice)
  {
    RandomStream rng(21);
    const Vec<dim> box = cube<dim>(n, nu);
    const auto x = lattice ? lattice_positions<dim>(n, box, 1.0, rng) : random_positions<dim>(n, box, 1.0, rng);
    const auto v = maxwellian_velocities<dim>(n, 1.7, rng);
    EngineSettings settings;
    settings.n = n;
    Engine<dim> engine(settings, box);
    engine.set_state(x, v); // throws on overlap
    EXPECT_EQ(engine.check_invariants(), "") << dim << "D nu=" << nu;
    EXPECT_NEAR(engine.temperature(), 1.7, 1e-12);
    EXPECT_LT(std::sqrt(norm_square(engine.momentum())), 1e-10 * n);
    // and the dynamics runs from it
    engine.run(1e300, 20 * n);
    EXPECT_EQ(engine.check_invariants(), "") << dim << "D nu=" << nu << " after melting";
  }
} // namespace

TEST(InitialState, RandomPlacementAtModeratePacking)
{
  expect_valid<1>(1000, 0.8, false);
  expect_valid<2>(2000, 0.4, false);
  expect_valid<3>(2000, 0.25, false);
}

TEST(InitialState, LatticePlacementUpToDensePacking)
{
  expect_valid<2>(2000, 0.85, true); // above square-lattice packing 0.785: needs the triangular lattice
  expect_valid<3>(2000, 0.60, true); // above simple-cubic packing 0.524: needs fcc
  expect_valid<2>(1000, 0.3, true);
  expect_valid<3>(1000, 0.3, true);
}

TEST(InitialState, ImpossiblePackingIsAnInputError)
{
  RandomStream rng(1);
  EXPECT_THROW(lattice_positions<2>(1000, cube<2>(1000, 0.92), 1.0, rng), std::invalid_argument);
  EXPECT_THROW(random_positions<1>(100, Vec<1>{{99.0}}, 1.0, rng), std::invalid_argument);
  EXPECT_NEAR(close_packing_fraction(2), 0.9069, 1e-4);
  EXPECT_NEAR(close_packing_fraction(3), 0.7405, 1e-4);
}
