// The pointwise terms of the Navier-Stokes weak form (continuum/flow_terms.h) without a mesh: the
// near vacuum's drift vanishes in a hydrostatic ideal gas, is a diffusion with D = L sqrt(T) where
// the mean free path l is far beyond L, advects momentum and energy with the mass, and is off where
// l is far below L.
#include "continuum/flow_terms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace granscale::continuum;
using namespace granscale::continuum::flow_terms;

namespace
{
  constexpr int dim = 2, n_vars = (dim + 2) * (dim + 2);

  /// Local variables of a gas at rest with ln n, ln T and their vertical gradients given.
  std::array<double, n_vars> at_rest(double n, double T, double grad_ln_n, double grad_ln_T)
  {
    std::array<double, n_vars> w{};
    w[value_var<dim>(0)] = std::log(n);
    w[value_var<dim>(dim + 1)] = std::log(T);
    w[grad_var<dim>(0, 1)] = grad_ln_n;
    w[grad_var<dim>(dim + 1, 1)] = grad_ln_T;
    return w;
  }

  ClosureSettings disks()
  {
    ClosureSettings c;
    c.kind = ClosureKind::sonine;
    c.restitution = 0.9;
    return c;
  }
} // namespace

TEST(FlowTerms, TheVacuumDriftVanishesAtHydrostaticEquilibriumAndDiffusesAwayFromIt)
{
  const ClosureSettings c = disks();
  BodyForces gravity;
  gravity.gravity = {{0.0, -0.1, 0.0}};
  const double n = 1e-6, T = 0.5, L = 60.0, g = 0.1;
  // hydrostatic in p = n T: d ln n / dy + d ln T / dy = -g / T
  const double grad_ln_T = 0.02, hydrostatic = -g / T - grad_ln_T;
  const auto off = point_terms<dim>(c, gravity, 0.0, at_rest(n, T, hydrostatic, grad_ln_T));
  const auto on = point_terms<dim>(c, gravity, L, at_rest(n, T, hydrostatic, grad_ln_T));
  const double scale = n * L * std::sqrt(T) * g / T; // the drift's mass flux at a unit excess
  EXPECT_NEAR(on.G[0][1], off.G[0][1], 1e-12 * scale);
  EXPECT_NEAR(on.G[dim + 1][1], off.G[dim + 1][1], 1e-12 * scale * T);

  // away from it, the mass flux is -D (grad(n T) - n g) / T with D = L sqrt(T) (l = 3.5e5 >> L)
  const double excess = 0.3; // d ln n / dy beyond the hydrostatic
  const auto w = at_rest(n, T, hydrostatic + excess, grad_ln_T);
  const auto drifted = point_terms<dim>(c, gravity, L, w), plain = point_terms<dim>(c, gravity, 0.0, w);
  const double D = L * std::sqrt(T), drift = -D * excess; // u_d
  std::printf("mass flux %.6e against n u_d = %.6e\n", -(drifted.G[0][1] - plain.G[0][1]), n * drift);
  EXPECT_NEAR(-(drifted.G[0][1] - plain.G[0][1]) / (n * drift), 1.0, 1e-9);
  // the energy moves with the mass: E u_d, E = (d/2) n T at rest
  EXPECT_NEAR(-(drifted.G[dim + 1][1] - plain.G[dim + 1][1]) / (0.5 * dim * n * T * drift), 1.0, 1e-9);
  // the time-derivative and source terms are untouched
  for (int k = 0; k < dim + 2; ++k)
    EXPECT_EQ(drifted.F[k], plain.F[k]);
}

TEST(FlowTerms, TheVacuumDriftCarriesMomentumAndIsOffInADenseGas)
{
  const ClosureSettings c = disks();
  BodyForces none;
  auto w = at_rest(1e-5, 1.0, -0.4, 0.0);
  w[value_var<dim>(1)] = 0.3; // u_x
  const auto drifted = point_terms<dim>(c, none, 20.0, w), plain = point_terms<dim>(c, none, 0.0, w);
  const double mass_flux = -(drifted.G[0][1] - plain.G[0][1]);
  // the x momentum crosses y with the drifted mass: n u_x u_d
  EXPECT_NEAR(-(drifted.G[1][1] - plain.G[1][1]) / (0.3 * mass_flux), 1.0, 1e-9);

  // n = 0.5 (l = 0.44): with L = 6000 the drift is below 1e-15 of L sqrt(T) |grad ln n|
  const auto dense = at_rest(0.5, 1.0, -0.4, 0.0);
  const double L = 6000.0;
  const double flux = -(point_terms<dim>(c, none, L, dense).G[0][1] - point_terms<dim>(c, none, 0.0, dense).G[0][1]);
  std::printf("dense: drift flux %.3e of n L sqrt(T) |grad ln n|\n", std::abs(flux) / (0.5 * L * 0.4));
  EXPECT_LT(std::abs(flux) / (0.5 * L * 0.4), 1e-15);
}
