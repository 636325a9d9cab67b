// The arithmetic of a continuum run paired with particles (coupling/flow_pairing.h): the records'
// layout, the window's standard errors, a bed's rows and bands, the start's dilute top and lifted
// cells, and the comparison series with its parting times.  The paired runs themselves are
// tests/app/test_cli.cc's `...PairedWithParticles...`.
#include "coupling/compare.h"
#include "coupling/flow_pairing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granscale::coupling;

namespace
{
  PointGrid walled_grid(double width, double height, int cols, int rows)
  {
    PointGrid g;
    g.dim = 2;
    g.box = {{width, height, 1.0}};
    g.cells = {{cols, rows, 1}};
    g.walled_last = true;
    return g;
  }

  /// A laterally uniform bed at rest: n = n0 exp(-y / H) per row, T = 1, u = 0.
  GridFlow hydrostatic(const PointGrid &g, double n0, double H)
  {
    GridFlow f;
    f.grid = g;
    for (std::size_t c = 0; c < g.size(); ++c)
      {
        const double y = g.centre(c)[1];
        f.n.push_back(n0 * std::exp(-y / H));
        f.T.push_back(1.0);
        f.u.push_back(0.0);
        f.u.push_back(0.0);
      }
    return f;
  }
} // namespace

// The records' layout is cells x (n, u_x, u_y, T), and unpacking inverts packing exactly.
TEST(FlowPairing, PackedIsTheRecordsLayoutAndUnpackedItsInverse)
{
  const PointGrid g = walled_grid(3.0, 4.0, 3, 4);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  GridFlow f;
  f.grid = g;
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      f.n.push_back(u(rng));
      f.u.push_back(u(rng));
      f.u.push_back(-u(rng));
      f.T.push_back(u(rng));
    }
  const std::vector<double> p = packed(f);
  ASSERT_EQ(p.size(), 4 * g.size());
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      EXPECT_EQ(p[4 * c], f.n[c]);
      EXPECT_EQ(p[4 * c + 1], f.u[2 * c]);
      EXPECT_EQ(p[4 * c + 2], f.u[2 * c + 1]);
      EXPECT_EQ(p[4 * c + 3], f.T[c]);
    }
  const GridFlow back = unpacked(g, p);
  EXPECT_EQ(back.n, f.n);
  EXPECT_EQ(back.u, f.u);
  EXPECT_EQ(back.T, f.T);
}

// Three snapshots of 300 random disks: the window's mean is the kernel sums' over the three, and each
// cell's error is the standard error of the three snapshots' own fields there (the sample standard
// deviation over sqrt(3), written out here in two passes); one snapshot has no error.
TEST(FlowPairing, WindowErrorsAreTheStandardErrorsOfTheSnapshotsFields)
{
  PointGrid g;
  g.dim = 2;
  g.box = {{10.0, 10.0, 1.0}};
  g.cells = {{5, 5, 1}};
  const Kernel kernel(KernelKind::gaussian, 2.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> where(0.0, 10.0);
  std::normal_distribution<double> speed;
  WindowFieldSums window(g, kernel);
  PointFieldSums sums(g, kernel);
  std::vector<GridFlow> each;
  for (int s = 0; s < 3; ++s)
    {
      std::vector<double> x, v;
      for (int i = 0; i < 600; ++i)
        {
          x.push_back(where(rng));
          v.push_back(speed(rng));
        }
      window.add(x, v);
      sums.add(x, v);
      each.push_back(particle_fields(g, x, v, kernel));
    }
  const WindowFields w = window.fields();
  const GridFlow mean = sums.fields();
  EXPECT_EQ(w.snapshots, 3);
  EXPECT_EQ(w.mean.n, mean.n);
  EXPECT_EQ(w.mean.T, mean.T);
  for (std::size_t c = 0; c < g.size(); ++c)
    for (int q = 0; q < 4; ++q)
      {
        const auto value = [&](const GridFlow &f) { return q == 0 ? f.n[c] : q <= 2 ? f.u[2 * c + q - 1] : f.T[c]; };
        double m = 0;
        for (const GridFlow &f : each)
          m += value(f) / 3.0;
        double ss = 0;
        for (const GridFlow &f : each)
          ss += (value(f) - m) * (value(f) - m);
        const double expected = std::sqrt(ss / 2.0 / 3.0);
        EXPECT_NEAR(w.error[4 * c + q], expected, 1e-10 * (expected + 1e-3)) << "cell " << c << " field " << q;
        EXPECT_GT(w.error[4 * c + q], 0.0);
      }
  WindowFieldSums single(g, kernel);
  single.add({5.0, 5.0}, {1.0, 0.0});
  for (double e : single.fields().error)
    EXPECT_TRUE(std::isnan(e));
}

// A bed's rows: n the lateral mean, T the mass-weighted one, Kn the profile's (knudsen_number of those
// rows, derivatives one width apart), and every cell of a row in its row's band.
TEST(FlowPairing, RowBandsAreTheLateralMeansAndTheirKnudsenBands)
{
  const PointGrid g = walled_grid(4.0, 30.0, 4, 30);
  GridFlow f = hydrostatic(g, 0.5, 8.0);
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      const bool odd = (c % 4) % 2;
      f.n[c] *= odd ? 1.5 : 0.5;
      f.T[c] = odd ? 2.0 : 1.0;
    }
  const RowBands b = row_bands(f, 1.0, 2.0);
  ASSERT_EQ(b.y.size(), 30u);
  std::vector<double> n(30), T(30);
  for (int j = 0; j < 30; ++j)
    {
      const double n0 = 0.5 * std::exp(-(j + 0.5) / 8.0);
      n[j] = n0;
      T[j] = (1.5 * 2.0 + 0.5 * 1.0) / 2.0; // mass-weighted: 1.75
      EXPECT_NEAR(b.y[j], j + 0.5, 1e-12);
      EXPECT_NEAR(b.n[j], n0, 1e-12 * n0);
      EXPECT_NEAR(b.T[j], 1.75, 1e-12);
    }
  const std::vector<double> kn = knudsen_number(2, 1.0, b.y, n, T, {}, 2.0);
  int kinetic = 0, hydrodynamic = 0;
  for (int j = 0; j < 30; ++j)
    {
      EXPECT_NEAR(b.knudsen[j], kn[j], 1e-9 * kn[j]);
      for (std::size_t k = 0; k < 3; ++k)
        for (int i = 0; i < 4; ++i)
          EXPECT_EQ(b.cells[k][j * 4 + i], in_band(knudsen_bands[k], kn[j])) << "row " << j << " band " << k;
      kinetic += in_band(KnudsenBand::kinetic, kn[j]);
      hydrodynamic += in_band(KnudsenBand::hydrodynamic, kn[j]);
    }
  EXPECT_GT(kinetic, 5); // the profile reaches from the dense floor into the kinetic top
  EXPECT_GT(hydrodynamic, 0);
}

// Above the first row over the densest whose Kn reaches 1, the start is isothermal and hydrostatic from
// the row below (no shape), or the shape scaled to that row in n and T; at rest, laterally uniform;
// below, untouched.  A bed without a kinetic row keeps its fields.
TEST(FlowPairing, ADiluteTopIsReplacedByTheHydrostaticOrTheScaledShape)
{
  const PointGrid g = walled_grid(3.0, 30.0, 3, 30);
  GridFlow particles = hydrostatic(g, 0.3, 4.0);
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      particles.u[2 * c] = 0.1; // a flow the top loses
      particles.T[c] = 1.0 + 0.01 * (c % 3);
    }
  const RowBands b = row_bands(particles, 1.0, 2.0);
  int edge = -1;
  for (int j = 1; j < 30 && edge < 0; ++j)
    if (!(b.knudsen[j] < kinetic_knudsen_limit))
      edge = j;
  ASSERT_GT(edge, 1);
  const double y_edge = b.y[edge - 1], n_edge = b.n[edge - 1], T_edge = b.T[edge - 1];

  GridFlow flat = particles;
  const TopExtension iso = extend_dilute_top(flat, b, {{}, {}, {}, 0.5});
  EXPECT_EQ(iso.kind, "isothermal");
  EXPECT_EQ(iso.rows, 30 - edge);
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      const int j = int(c / 3);
      if (j < edge)
        {
          EXPECT_EQ(flat.n[c], particles.n[c]);
          EXPECT_EQ(flat.T[c], particles.T[c]);
          EXPECT_EQ(flat.u[2 * c], 0.1);
          continue;
        }
      EXPECT_NEAR(flat.n[c], n_edge * std::exp(-0.5 * (b.y[j] - y_edge) / T_edge), 1e-12 * n_edge);
      EXPECT_EQ(flat.T[c], T_edge);
      EXPECT_EQ(flat.u[2 * c], 0.0);
    }

  DiluteTop shape{{0.0, 40.0}, {2.0, 1.0}, {1.0, 3.0}, 0.5}; // linear in y
  GridFlow shaped = particles;
  const TopExtension steady = extend_dilute_top(shaped, b, shape);
  EXPECT_EQ(steady.kind, "steady_1d");
  EXPECT_EQ(steady.rows, 30 - edge);
  const auto line = [](double a, double z, double y) { return a + (z - a) * y / 40.0; };
  for (int j = edge; j < 30; ++j)
    for (int i = 0; i < 3; ++i)
      {
        const std::size_t c = std::size_t(j) * 3 + i;
        EXPECT_NEAR(shaped.n[c], n_edge * line(2.0, 1.0, b.y[j]) / line(2.0, 1.0, y_edge), 1e-12);
        EXPECT_NEAR(shaped.T[c], T_edge * line(1.0, 3.0, b.y[j]) / line(1.0, 3.0, y_edge), 1e-12);
      }
  // a shape that is not positive over the top is no shape: hydrostatic instead
  GridFlow bad = particles;
  EXPECT_EQ(extend_dilute_top(bad, b, {{0.0, 40.0}, {1.0, -1.0}, {1.0, 1.0}, 0.5}).kind, "isothermal");

  const PointGrid low = walled_grid(3.0, 4.0, 3, 4);
  GridFlow dense = hydrostatic(low, 0.3, 100.0);
  const GridFlow before = dense;
  const TopExtension none = extend_dilute_top(dense, row_bands(dense, 1.0, 2.0), {});
  EXPECT_EQ(none.kind, "none");
  EXPECT_EQ(none.rows, 0);
  EXPECT_EQ(dense.n, before.n);
}

// An empty cell is lifted to 1e-3 of the mean n at the mass-weighted mean T, a cold one to 1e-3 of
// that T; cells from `cells` on are not touched.
TEST(FlowPairing, EmptyAndColdCellsAreLiftedToTheFloors)
{
  const PointGrid g = walled_grid(4.0, 1.0, 4, 1);
  GridFlow f;
  f.grid = g;
  f.n = {1.0, 0.0, 2.0, 0.0};
  f.T = {2.0, 5.0, 1e-5, 7.0};
  f.u.assign(8, 0.0);
  const double mean_n = 3.0 / 4.0, mean_T = (1.0 * 2.0 + 2.0 * 1e-5) / 3.0;
  EXPECT_EQ(lift_empty_cells(f, 3), 2);
  EXPECT_DOUBLE_EQ(f.n[1], 1e-3 * mean_n);
  EXPECT_NEAR(f.T[1], mean_T, 1e-15);
  EXPECT_NEAR(f.T[2], 1e-3 * mean_T, 1e-18);
  EXPECT_EQ(f.n[2], 2.0);
  EXPECT_EQ(f.n[3], 0.0); // beyond `cells`: an extended top's
  EXPECT_EQ(f.n[0], 1.0);
  EXPECT_EQ(f.T[0], 2.0);
}

// The series: a continuum equal to the particles' window mean has zero rms and z and never parts;
// one 10 % hotter everywhere has rms_T 0.1, the mean temperature ratio it is given, and parts at the
// first time the rms exceeds the threshold.  A bed's bands and rolls come per time.
TEST(FlowPairing, TheSeriesMeasuresTheDifferenceAndItsPartingTime)
{
  const PointGrid g = walled_grid(4.0, 30.0, 4, 30);
  WindowFields p;
  p.mean = hydrostatic(g, 0.5, 8.0);
  p.snapshots = 3;
  p.error.assign(4 * g.size(), 0.01);
  FlowPairingSeries s(g, 1.0, 2.0);
  const std::vector<double> same = packed(p.mean);
  s.add(10.0, 0, same, 1.0, p);
  GridFlow hot = p.mean;
  for (double &T : hot.T)
    T *= 1.1;
  s.add(12.0, 3, packed(hot), 1.1, p);
  ASSERT_EQ(s.times.size(), 2u);
  EXPECT_EQ(s.record_index[1], 3.0);
  EXPECT_EQ(s.rms_n[0], 0.0);
  EXPECT_EQ(s.rms_T[0], 0.0);
  EXPECT_NEAR(s.rms_T[1], 0.1, 1e-12);
  EXPECT_NEAR(s.rms_n[1], 0.0, 1e-15);
  EXPECT_NEAR(s.temperature_ratio[1], 1.1, 1e-12);
  EXPECT_TRUE(std::isnan(s.parting_time(s.rms_n, 0.05, 10.0)));
  EXPECT_DOUBLE_EQ(s.parting_time(s.rms_T, 0.05, 10.0), 2.0);
  EXPECT_TRUE(std::isnan(s.parting_time({0.0, 0.05}, 0.05, 10.0))); // parting is beyond the threshold
  ASSERT_EQ(s.z_grid.size(), 2 * 4 * g.size());
  for (std::size_t c = 0; c < g.size(); ++c)
    {
      EXPECT_EQ(s.z_grid[4 * c + 3], 0.0);
      EXPECT_NEAR(s.z_grid[4 * g.size() + 4 * c + 3], 0.1 * p.mean.T[c] / 0.01, 1e-9);
    }
  ASSERT_EQ(s.band_T[0].size(), 2u);
  EXPECT_NEAR(s.band_T[0][1], 0.1, 1e-12);
  EXPECT_EQ(s.band_failing[0][1], 1.0); // every hydrodynamic cell is 10 standard errors off in T
  EXPECT_EQ(s.band_failing[0][0], 0.0);
  EXPECT_EQ(s.roll_particles[0], 0.0); // at rest
  EXPECT_EQ(s.profile_n_continuum.size(), 2 * 30u);
  EXPECT_EQ(s.knudsen.size(), 2 * 30u);
}
