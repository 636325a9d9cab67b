// Coarse-grained fields of point particles on a grid (coupling/point_fields.h): the sum rules (also next to walls),
// the fields of a uniform stream, the interpolation between cell centres, and the rms differences.
#include "coupling/point_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granscale::coupling;

namespace
{
  PointGrid grid2d(double L, int cells)
  {
    PointGrid g;
    g.dim = 2;
    g.box = {{L, 1.5 * L, 1.0}};
    g.cells = {{cells, 3 * cells / 2, 1}};
    return g;
  }
} // namespace

// 500 random particles, Gaussian kernel of width 1.5 on cells of 1: sum n dV = N and sum n u dV = total
// momentum to round-off (each particle's weights are normalised), and the kinetic energy splits exactly:
// sum n (|u|^2 + d T) dV = sum |v|^2 (the kernel's weights are the same for every moment).
TEST(PointFields, SumRulesHoldToRoundOff)
{
  const PointGrid g = grid2d(20.0, 20);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  std::normal_distribution<double> vel;
  std::vector<double> x, v;
  double px = 0, py = 0, e = 0;
  for (int i = 0; i < 500; ++i)
    {
      x.push_back(20.0 * pos(rng));
      x.push_back(30.0 * pos(rng));
      v.push_back(vel(rng) + 0.3);
      v.push_back(vel(rng));
      px += v[2 * i];
      py += v[2 * i + 1];
      e += v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1];
    }
  const GridFlow f = particle_fields(g, x, v, Kernel(KernelKind::gaussian, 1.5));
  double mass = 0, mx = 0, my = 0, energy = 0;
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      mass += f.n[c];
      mx += f.n[c] * f.u[2 * c];
      my += f.n[c] * f.u[2 * c + 1];
      energy += f.n[c] * (f.u[2 * c] * f.u[2 * c] + f.u[2 * c + 1] * f.u[2 * c + 1] + 2 * f.T[c]);
    }
  EXPECT_NEAR(mass, 500.0, 1e-10);
  EXPECT_NEAR(mx, px, 1e-10);
  EXPECT_NEAR(my, py, 1e-10);
  EXPECT_NEAR(energy, e, 1e-9);
}

// Particles on a lattice, all moving with the same velocity: u is that velocity and T = 0 in every cell;
// n is uniform up to the kernel's sampling of the lattice.
TEST(PointFields, UniformStreamHasItsVelocityAndNoTemperature)
{
  const PointGrid g = grid2d(10.0, 10);
  std::vector<double> x, v;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 30; ++j)
      {
        x.insert(x.end(), {0.5 * i + 0.1, 0.5 * j + 0.2});
        v.insert(v.end(), {0.7, -0.2});
      }
  const GridFlow f = particle_fields(g, x, v, Kernel(KernelKind::gaussian, 1.0));
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      EXPECT_NEAR(f.u[2 * c], 0.7, 1e-12);
      EXPECT_NEAR(f.u[2 * c + 1], -0.2, 1e-12);
      EXPECT_NEAR(f.T[c], 0.0, 1e-12);
      EXPECT_NEAR(f.n[c], 4.0, 1e-3);
    }
}

// Multilinear interpolation returns the cell values at the centres and is exact for a field linear
// between neighbouring centres; across the periodic seam it joins the last and the first cell.
TEST(PointFields, InterpolationBetweenCellCentres)
{
  const PointGrid g = grid2d(4.0, 4); // cells of 1, centres at 0.5, 1.5, ...
  std::vector<double> f(g.size());
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      const auto x = g.centre(c);
      f[c] = 2.0 * x[0] + 3.0 * x[1];
    }
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.5, 2.5, 0}}), 2 * 1.5 + 3 * 2.5, 1e-12);
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.2, 2.9, 0}}), 2 * 1.2 + 3 * 2.9, 1e-12);
  // x = 0: halfway between the centres 3.5 and 0.5 (= 4.5 periodically)
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{0.0, 0.5, 0}}), 0.5 * (2 * 3.5 + 2 * 0.5) + 3 * 0.5, 1e-12);
}

// Identical flows differ by 0; a temperature offset of 10 % of <T> reads 0.1, a velocity offset of
// 0.2 sqrt(<T>) reads 0.2, and a density offset of 5 % of <n> reads 0.05.
TEST(PointFields, RmsDifferencesAreRelativeToTheReference)
{
  GridFlow b;
  b.grid = grid2d(4.0, 4);
  const std::size_t cells = b.grid.size();
  b.n.assign(cells, 2.0);
  b.u.assign(2 * cells, 0.0);
  b.T.assign(cells, 4.0);
  GridFlow a = b;
  EXPECT_EQ(rms_difference(a, b).n, 0.0);
  for (auto &t : a.T)
    t += 0.4;
  for (std::size_t c = 0; c < cells; ++c)
    a.u[2 * c + 1] = 0.4;
  for (auto &n : a.n)
    n *= 1.05;
  const FlowDifference d = rms_difference(a, b);
  EXPECT_NEAR(d.T, 0.1, 1e-12);
  EXPECT_NEAR(d.u, 0.2, 1e-12);
  EXPECT_NEAR(d.n, 0.05, 1e-12);
}

// Walls across the last axis: particles within a kernel width of the floor and the lid keep their whole
// mass and momentum inside the box (the kernel is cut at the wall and renormalised), nothing wraps from
// the floor to the lid, and the cells beyond the particles' reach stay empty.
TEST(PointFields, AWallKeepsTheMassOfParticlesNextToIt)
{
  PointGrid g = grid2d(10.0, 10); // 10 x 15 cells of 1 over 10 x 15
  g.walled_last = true;
  EXPECT_TRUE(g.periodic(0));
  EXPECT_FALSE(g.periodic(1));
  std::vector<double> x, v;
  double px = 0, py = 0;
  for (int i = 0; i < 40; ++i)
    {
      x.insert(x.end(), {0.25 * i, i % 2 ? 0.1 : 0.6});
      v.insert(v.end(), {0.1 * i, -0.5});
      px += 0.1 * i;
      py -= 0.5;
    }
  x.insert(x.end(), {5.0, 14.95});
  v.insert(v.end(), {0.0, 1.0});
  py += 1.0;
  const GridFlow f = particle_fields(g, x, v, Kernel(KernelKind::gaussian, 1.5));
  double mass = 0, mx = 0, my = 0, top_row = 0, middle = 0;
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      mass += f.n[c];
      mx += f.n[c] * f.u[2 * c];
      my += f.n[c] * f.u[2 * c + 1];
      const int row = int(c) / g.cells[0];
      if (row == g.cells[1] - 1)
        top_row += f.n[c];
      if (row == 7)
        middle += f.n[c];
    }
  EXPECT_NEAR(mass, 41.0, 1e-10);
  EXPECT_NEAR(mx, px, 1e-10);
  EXPECT_NEAR(my, py, 1e-10);
  // the floor's 40 particles reach 7.5 cells up at most (support 5 w): nothing of them in the top row,
  // whose mass is the lid particle's share there
  EXPECT_EQ(middle, 0.0);
  EXPECT_GT(top_row, 0.2);
  EXPECT_LT(top_row, 1.0);
  // a periodic grid of the same cells would wrap the floor's particles onto the lid
  const GridFlow wrapped = particle_fields(grid2d(10.0, 10), x, v, Kernel(KernelKind::gaussian, 1.5));
  double wrapped_top = 0;
  for (int i = 0; i < g.cells[0]; ++i)
    wrapped_top += wrapped.n[(g.cells[1] - 1) * g.cells[0] + i];
  EXPECT_GT(wrapped_top, top_row + 1.0);
}

// Across a wall the interpolation is constant between the wall and the first centre, multilinear
// inside, and periodic along the other axis.
TEST(PointFields, InterpolationIsConstantBetweenAWallAndTheFirstCentre)
{
  PointGrid g = grid2d(4.0, 4); // 4 x 6 cells of 1
  g.walled_last = true;
  std::vector<double> f(g.size());
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      const auto x = g.centre(c);
      f[c] = 2.0 * x[0] + 3.0 * x[1];
    }
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.2, 2.9, 0}}), 2 * 1.2 + 3 * 2.9, 1e-12);
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.5, 0.0, 0}}), 2 * 1.5 + 3 * 0.5, 1e-12);
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.5, 0.2, 0}}), 2 * 1.5 + 3 * 0.5, 1e-12);
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{1.5, 6.0, 0}}), 2 * 1.5 + 3 * 5.5, 1e-12);
  EXPECT_NEAR(interpolate(g, f, 1, 0, {{0.0, 5.8, 0}}), 0.5 * (2 * 3.5 + 2 * 0.5) + 3 * 5.5, 1e-12);
}

// The mean over snapshots is the mean of the kernel sums: two snapshots of one particle each, at rest
// and moving, give half its mass and momentum in each, and a temperature from the two velocities'
// spread (the mass-weighted mean in time); one snapshot alone has none.
TEST(PointFields, TheMeanOverSnapshotsIsTheMeanOfTheSums)
{
  PointGrid g = grid2d(8.0, 8);
  const Kernel kernel(KernelKind::gaussian, 1.0);
  PointFieldSums sums(g, kernel);
  sums.add({4.0, 6.0}, {0.0, 0.0});
  sums.add({4.0, 6.0}, {2.0, 0.0});
  EXPECT_EQ(sums.snapshots(), 2);
  const GridFlow mean = sums.fields(), one = particle_fields(g, {4.0, 6.0}, {2.0, 0.0}, kernel);
  double mass = 0;
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      mass += mean.n[c];
      EXPECT_NEAR(mean.n[c], one.n[c], 1e-14);
      if (one.n[c] > 0)
        {
          EXPECT_NEAR(mean.u[2 * c], 1.0, 1e-12);
          EXPECT_NEAR(mean.T[c], 0.5, 1e-12); // ((0 - 1)^2 + (2 - 1)^2) / 2 over d = 2
          EXPECT_NEAR(one.T[c], 0.0, 1e-12);
        }
    }
  EXPECT_NEAR(mass, 1.0, 1e-12);
}

// A selection restricts the rms and its references to the selected cells; an empty one gives NaN.
TEST(PointFields, RmsDifferencesOverASelectionOfCells)
{
  GridFlow b;
  b.grid = grid2d(4.0, 4);
  const std::size_t cells = b.grid.size();
  b.n.assign(cells, 2.0);
  b.u.assign(2 * cells, 0.0);
  b.T.assign(cells, 4.0);
  GridFlow a = b;
  std::vector<bool> use(cells, false);
  for (std::size_t c = 0; c < cells; c += 2)
    {
      use[c] = true;
      a.T[c] += 0.4;
      b.n[c] = 1.0;
      a.n[c] = 1.1;
    }
  const FlowDifference d = rms_difference(a, b, use);
  EXPECT_EQ(d.cells, cells / 2);
  EXPECT_NEAR(d.T, 0.1, 1e-12);
  EXPECT_NEAR(d.n, 0.1, 1e-12); // relative to the selected cells' mean n of 1
  EXPECT_TRUE(std::isnan(rms_difference(a, b, std::vector<bool>(cells, false)).n));
  EXPECT_THROW(rms_difference(a, b, std::vector<bool>(3, true)), std::invalid_argument);
}
