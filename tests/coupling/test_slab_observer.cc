// Streaming coarse-graining of a running engine: the observed flights and
// impulses reproduce the engine's own exact window sums (kinetic integral,
// collisional virial, wall impulse), and the coarse-grained fields satisfy
// the momentum balance across the bed with the wall traction included.
#include "common/kinetic_theory.h"
#include "coupling/event_log.h"
#include "coupling/grid_observer.h"
#include "coupling/slab_observer.h"
#include "particles/dsmc.h"
#include "particles/engine.h"
#include "particles/initial_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

using namespace granscale;
using namespace granscale::particles;
using namespace granscale::coupling;

namespace
{
  struct Bed
  {
    static constexpr int n = 400;
    Vec<2> box{{20.0, 40.0}};
    WalledBox<2> geometry()
    {
      WalledBox<2> g;
      g.gravity[1] = -0.2;
      g.is_periodic[1] = false;
      g.lower[1] = ThermalWall(1.0);
      g.upper[1] = FlatWall(1.0);
      g.seed = 5;
      return g;
    }
    /// The grid across the bed's walls: cells of 0.5, extended 8 beyond each wall.
    static GridGeometry grid()
    {
      GridGeometry g;
      g.dim = 2;
      g.periodic = {{true, false, true}};
      g.box = {{20.0, 40.0 + 2 * 8.0, 1.0}};
      g.lower = {{0.0, -8.0, 0.0}};
      g.cells = {{40, 112, 1}};
      return g;
    }
    /// The bed (r = 0.9) from random positions, run to its steady state (t = 300), synchronised.
    std::unique_ptr<Engine<2, NoForcing, WalledBox<2>, true>> settled_engine()
    {
      auto engine = std::make_unique<Engine<2, NoForcing, WalledBox<2>, true>>(
        engine_settings(n, 1.0, 0.9, 0.0), box, NoForcing(), geometry());
      RandomStream rng(3, 0x1417ULL);
      Vec<2> inner = box;
      inner[1] -= 1.0;
      auto x = random_positions<2>(n, inner, 1.0, rng);
      for (auto &p : x)
        p[1] += 0.5;
      engine->set_state(x, maxwellian_velocities<2>(n, 1.0, rng));
      engine->run(300.0);
      engine->synchronize();
      return engine;
    }
  };
  /// A periodic 2D grid of cells x cells over `box`.
  GridGeometry square_grid(const Vec<2> &box, int cells)
  {
    GridGeometry g;
    g.dim = 2;
    g.box = {{box[0], box[1], 1.0}};
    g.cells = {{cells, cells, 1}};
    return g;
  }

  /// Run a synchronised engine or DSMC gas for `duration` with `cg` observing it, and weigh its bins.
  template <class Gas, class Observer>
  void observe(Gas &gas, Observer &cg, double duration)
  {
    gas.set_observer(&cg);
    gas.run(duration);
    gas.synchronize();
    gas.set_observer(nullptr);
    cg.bins().add_weight(duration);
  }

  /// A periodic 2D grid's fields of one width averaged over the box of sides `box`: the mass, the
  /// pressure with the mean flow's rho u^2 / 2 added back (window sums are about the global mean),
  /// its collisional part, and the lowest and highest local pressure.
  struct DomainAverages
  {
    double mass = 0, pressure = 0, collisional = 0, lowest = 1e300, highest = 0;
  };
  DomainAverages domain_averages(const GridFields &f, const Vec<2> &box)
  {
    const double cell = box[0] / f.cells[0] * box[1] / f.cells[1]; // wide kernels come on merged cells
    const double volume = box[0] * box[1];
    DomainAverages a;
    for (std::size_t c = 0; c < f.density.size(); ++c)
      {
        a.mass += f.density[c] * cell;
        const double total = f.pressure[c] + 0.5 * f.density[c] *
                                               (f.velocity[2 * c] * f.velocity[2 * c] +
                                                f.velocity[2 * c + 1] * f.velocity[2 * c + 1]);
        a.pressure += total * cell / volume;
        a.collisional += 0.5 * (f.collisional[4 * c] + f.collisional[4 * c + 3]) * cell / volume;
        a.lowest = std::min(a.lowest, f.pressure[c]);
        a.highest = std::max(a.highest, f.pressure[c]);
      }
    return a;
  }

  /// A 2D bed's grid of 13 components (mass, momentum, kinetic, collisional, traction) summed over
  /// its cells against the window sums of the dynamics observed for `duration`: the mass times the
  /// time, the kinetic integral, the collisional virial (less the walls' bonds half a diameter long)
  /// and the wall impulse.
  void expect_grid_sums_across_walls(const GridBins &bins, const WindowSums<2> &w, double duration)
  {
    const auto &data = bins.data();
    const int nc = bins.components();
    ASSERT_EQ(nc, 13);
    double kin[4] = {}, vir[4] = {}, traction[2] = {}, mass_time = 0;
    for (std::size_t c = 0; c < bins.size(); ++c)
      {
        const double *d = &data[c * nc];
        mass_time += d[0];
        for (int k = 0; k < 4; ++k)
          {
            kin[k] += d[3 + k];
            vir[k] += d[7 + k];
          }
        traction[0] += d[11];
        traction[1] += d[12];
      }
    EXPECT_NEAR(mass_time, Bed::n * duration, 1e-9 * Bed::n * duration);
    for (int c = 0; c < 2; ++c)
      for (int e = 0; e < 2; ++e)
        EXPECT_NEAR(kin[2 * c + e], w.kinetic_integral.c[c][e], 1e-9 * std::abs(w.kinetic_integral.c[0][0])) << c << e;
    const double wall_bonds = 0.5 * (w.wall_impulse[2] - w.wall_impulse[3]);
    EXPECT_NEAR(vir[3] - wall_bonds, w.collisional_virial.c[1][1], 1e-9 * std::abs(w.collisional_virial.c[1][1]));
    EXPECT_NEAR(vir[0], w.collisional_virial.c[0][0], 1e-9 * std::abs(w.collisional_virial.c[1][1]));
    EXPECT_NEAR(traction[1], w.wall_impulse[2] + w.wall_impulse[3], 1e-9 * std::abs(w.wall_impulse[2]));
  }
} // namespace

TEST(SlabObserver, ReproducesTheEngineSumsAndTheMomentumBalance)
{
  Bed bed;
  const auto owner = bed.settled_engine();
  auto &engine = *owner;
  engine.reset_window();

  SlabGeometry g;
  g.dim = 2;
  g.axis = 1;
  g.lower = 0;
  g.upper = 40;
  g.cross_section = 20;
  g.bin = 0.1;
  g.padding = 8;
  SlabObserver<2> cg(g, 1.0);
  engine.set_observer(&cg);
  double momentum_start = engine.momentum()[1];
  const double duration = 2000.0;
  engine.run(duration);
  engine.synchronize();
  cg.bins().add_weight(duration);
  const double momentum_end = engine.momentum()[1];
  const WindowSums<2> &w = engine.window();

  // 1. sums over the bins = the engine's exact window sums
  const auto &data = cg.bins().data();
  const int nc = cg.bins().components();
  double kin[4] = {}, vir[4] = {}, wall = 0, mass_time = 0, dissipated = 0;
  for (int b = 0; b < cg.bins().bins(); ++b)
    {
      const double *d = &data[std::size_t(b) * nc];
      mass_time += d[0];
      dissipated += d[nc - 1];
      for (int c = 0; c < 4; ++c)
        {
          kin[c] += d[3 + c];
          vir[c] += d[7 + c];
        }
      wall += d[11 + 1];
    }
  EXPECT_NEAR(mass_time, Bed::n * duration, 1e-9 * Bed::n * duration);
  // under gravity the engine integrates sum v (x) v along each flight, as the bins do: equal to round-off
  for (int c = 0; c < 2; ++c)
    for (int e = 0; e < 2; ++e)
      EXPECT_NEAR(kin[2 * c + e], w.kinetic_integral.c[c][e], 1e-9 * std::abs(w.kinetic_integral.c[0][0])) << c << e;
  // (the bins hold the pair collisions plus the wall bonds dp (x) (x - x_contact): the engine's virial is the first)
  const double wall_bonds = 0.5 * (w.wall_impulse[2] - w.wall_impulse[3]); // r = +1/2 at the floor, -1/2 at the lid
  EXPECT_NEAR(vir[3] - wall_bonds, w.collisional_virial.c[1][1], 1e-9 * std::abs(w.collisional_virial.c[1][1]));
  EXPECT_NEAR(vir[0], w.collisional_virial.c[0][0], 1e-9 * std::abs(w.collisional_virial.c[1][1]));
  EXPECT_NEAR(wall, w.wall_impulse[2] + w.wall_impulse[3], 1e-9 * std::abs(w.wall_impulse[2]));
  // the dissipation booked at the contact points is the engine's, and in the steady bed (elastic lid)
  // it is what the thermal floor puts in, up to the change of the kinetic energy over the window
  EXPECT_NEAR(dissipated, w.energy_dissipated, 1e-9 * w.energy_dissipated);
  const SlabFields wide = smooth_slab(cg.bins(), KernelKind::gaussian, 1.0);
  double integral = 0;
  for (double d : wide.dissipation)
    integral += d * g.bin * g.cross_section * duration;
  EXPECT_NEAR(integral, w.energy_dissipated, 1e-9 * w.energy_dissipated);
  std::printf("[ measured ] dissipated %.6e in the bins, %.6e by the engine; floor input %.6e\n", dissipated,
              w.energy_dissipated, w.energy_injected);
  // Newton: the walls carry the weight, up to the change of the total momentum
  EXPECT_NEAR(wall - 0.2 * Bed::n * duration, momentum_end - momentum_start, 1e-6 * wall);

  // 2. the momentum balance of the coarse-grained fields, y component, integrated from below the floor:
  //    sigma_yy(y) = integral_{-inf}^{y} (t_y - n g) dy'  (time-averaged, steady), at every height
  for (double width : {0.5, 2.0})
    {
      const SlabFields f = smooth_slab(cg.bins(), KernelKind::gaussian, width);
      double integral = 0, worst = 0, worst_bulk = 0, scale = 0, previous = 0, t_max = 0;
      for (std::size_t b = 0; b < f.y.size(); ++b)
        {
          const double source = f.traction[2 * b + 1] - 0.2 * f.density[b];
          if (b > 0)
            integral += 0.5 * g.bin * (source + previous); // trapezoid between bin centres
          previous = source;
          t_max = std::max(t_max, std::abs(f.traction[2 * b + 1]));
          const double stress = f.kinetic[4 * b + 3] + f.density[b] * f.velocity[2 * b + 1] * f.velocity[2 * b + 1] +
                                f.collisional[4 * b + 3];
          scale = std::max(scale, std::abs(stress));
          worst = std::max(worst, std::abs(stress - integral));
          if (f.y[b] > 3 * width + 1.0) // more than three widths from the floor's contacts
            worst_bulk = std::max(worst_bulk, std::abs(stress - integral));
        }
      const double dp_term = std::abs(momentum_end - momentum_start) / (duration * g.cross_section);
      std::printf("[ measured ] momentum balance across the bed, w = %g, bin %g: max |sigma_yy - integral (t - n g)| "
                  "= %.3e (delta/2 max t = %.3e), %.3e beyond 3w from the floor, of max sigma_yy %.3e\n",
                  width, g.bin, worst, 0.5 * g.bin * t_max, worst_bulk, scale);
      // With the floor's plane at a bin centre the identity is exact up to the momentum change over
      // the window (with the plane on a bin edge it was off by delta/2 max t = 0.157 near the floor).
      EXPECT_LT(worst, 1e-3 * scale + 2 * dp_term);
      EXPECT_LT(worst_bulk, 1e-3 * scale + 2 * dp_term);
    }
}

// Grid coarse-graining of a periodic elastic gas streamed from the engine: for every kernel and width
// the domain integrals of the fields equal the engine's own exact sums (mass x time, kinetic integral,
// collisional virial), so the mean pressure does not depend on the resolution.
TEST(GridObserver, DomainAveragesEqualTheEngineSums)
{
  const int n = 2000;
  const Vec<2> box = periodic_cube<2>(n, 0.3);
  RandomStream rng(8, 0, 0);
  Engine<2, NoForcing, PeriodicBox<2>, true> engine(engine_settings(n, 1.0, 1.0, 0.0), box);
  engine.set_state(random_positions<2>(n, box, 1.0, rng), maxwellian_velocities<2>(n, 1.0, rng));
  engine.run(20.0);
  engine.synchronize();
  engine.reset_window();
  GridObserver<2> cg(square_grid(box, 200));
  const double duration = 30.0;
  observe(engine, cg, duration);
  const WindowSums<2> &w = engine.window();
  const double volume = box[0] * box[1];
  const double p_engine = (w.kinetic_integral.trace() + w.collisional_virial.trace()) / (2 * volume * duration);
  for (KernelKind k : {KernelKind::gaussian, KernelKind::lucy, KernelKind::heaviside})
    for (double width : {0.5, 2.0, 6.0})
      {
        const GridFields f = smooth_grid(cg.bins(), k, width);
        const DomainAverages a = domain_averages(f, box);
        EXPECT_NEAR(a.mass, n, 1e-9 * n) << kernel_names.name(k) << " " << width;
        // the engine's kinetic integral is about the global mean velocity, which is zero to round-off here
        EXPECT_NEAR(a.pressure, p_engine, 1e-6 * p_engine) << kernel_names.name(k) << " " << width;
        if (k == KernelKind::gaussian)
          std::printf("[ measured ] grid CG of elastic disks nu = 0.3, w = %g (%d x %d cells): mean pressure %.6f "
                      "(engine %.6f), local pressure from %.3f to %.3f\n",
                      width, f.cells[0], f.cells[1], a.pressure, p_engine, a.lowest, a.highest);
      }
}

// The same for the DSMC gas (particles/dsmc.h, partners within cells of one diameter, r = 0.9): its
// flights and its collisions' bonds, coarse-grained at every width, give back the mass and the
// pressure the gas books itself (its collisional virial sigma n (x) dp).
TEST(GridObserver, DomainAveragesEqualTheDsmcGassSums)
{
  const int n = 2000;
  const Vec<2> box = periodic_cube<2>(n, 0.3);
  DsmcSettings d;
  d.time_step = 0.01;
  d.cell = 1.0;
  d.contact_value = kinetic_theory::contact_value(2, 0.3);
  d.seed = 4;
  Dsmc<2> gas(engine_settings(n, 1.0, 0.9, 0.0), box, NoForcing(), d);
  RandomStream rng(8, 1, 0);
  std::vector<Vec<2>> x(n);
  for (auto &xi : x)
    xi = Vec<2>{{rng.uniform() * box[0], rng.uniform() * box[1]}};
  gas.set_state(x, maxwellian_velocities<2>(n, 1.0, rng));
  gas.run(5.0);
  gas.synchronize();
  gas.reset_window();
  GridObserver<2> cg(square_grid(box, 200));
  const double duration = 10.0;
  observe(gas, cg, duration);
  const WindowSums<2> &w = gas.window();
  ASSERT_GT(w.collisions, 5u * n);
  const double volume = box[0] * box[1];
  const double p_gas = (w.kinetic_integral.trace() + w.collisional_virial.trace()) / (2 * volume * duration);
  const double pc_gas = w.collisional_virial.trace() / (2 * volume * duration);
  for (KernelKind k : {KernelKind::gaussian, KernelKind::lucy, KernelKind::heaviside})
    for (double width : {0.5, 2.0, 6.0})
      {
        const DomainAverages a = domain_averages(smooth_grid(cg.bins(), k, width), box);
        EXPECT_NEAR(a.mass, n, 1e-9 * n) << kernel_names.name(k) << " " << width;
        EXPECT_NEAR(a.collisional, pc_gas, 1e-9 * pc_gas) << kernel_names.name(k) << " " << width;
        // the gas's kinetic integral is about the global mean velocity, zero to round-off here
        EXPECT_NEAR(a.pressure, p_gas, 1e-6 * p_gas) << kernel_names.name(k) << " " << width;
      }
  std::printf("[ measured ] grid CG of the DSMC gas (cells of 1, r = 0.9): pressure %.6f, collisional %.6f\n", p_gas,
              pc_gas);
}

// The per-window scalars of p(w) and the probe tensors from grid_scalars (only mass, momentum and the
// stress traces smoothed; probes by direct kernel sums) equal the reduction of smooth_grid's full
// fields to round-off, for every kernel, narrow and merged widths, in 2D and 3D.
template <int dim>
void check_grid_scalars()
{
  const int n = dim == 2 ? 1500 : 1200;
  const Vec<dim> box = periodic_cube<dim>(n, 0.25);
  RandomStream rng(9, dim, 0);
  Engine<dim, NoForcing, PeriodicBox<dim>, true> engine(engine_settings(n, 1.0, 0.9, 0.0), box);
  engine.set_state(random_positions<dim>(n, box, 1.0, rng), maxwellian_velocities<dim>(n, 1.0, rng));
  engine.run(5.0);
  engine.synchronize();
  GridGeometry g;
  g.dim = dim;
  for (int k = 0; k < dim; ++k)
    {
      g.box[k] = box[k];
      g.cells[k] = dim == 2 ? 128 : 32;
    }
  GridObserver<dim> cg(g);
  engine.set_observer(&cg);
  engine.run(engine.clock() + 4.0);
  engine.synchronize();
  cg.bins().add_weight(4.0);
  const std::vector<std::array<double, 3>> probes = {{{0.0, 0.0, 0.0}}, {{0.5, 0.5, 0.5}}, {{0.25, 0.75, 0.5}}};
  for (KernelKind k : {KernelKind::gaussian, KernelKind::lucy, KernelKind::heaviside})
    for (double width : dim == 2 ? std::vector<double>{0.6, 1.5, 5.0} : std::vector<double>{0.6, 1.5})
      {
        // (w = 5 in 2D is smoothed on merged cells)
        const GridFields f = smooth_grid(cg.bins(), k, width);
        const GridScalars s = grid_scalars(cg.bins(), k, width, probes);
        double mass = 0, p_v = 0, p_m = 0, pk_m = 0, pc_m = 0, t_m = 0, n_m = 0;
        for (std::size_t c = 0; c < f.density.size(); ++c)
          {
            const double rho = f.density[c];
            double tk = 0, tc = 0;
            for (int a = 0; a < dim; ++a)
              {
                tk += f.kinetic[(c * dim + a) * dim + a];
                tc += f.collisional[(c * dim + a) * dim + a];
              }
            mass += rho;
            p_v += f.pressure[c];
            p_m += rho * f.pressure[c];
            pk_m += rho * tk / dim;
            pc_m += rho * tc / dim;
            t_m += rho * f.temperature[c];
            n_m += rho * rho;
          }
        const double cells = double(f.density.size());
        const std::string what = std::string(kernel_names.name(k)) + " w = " + std::to_string(width);
        EXPECT_NEAR(s.pressure_volume, p_v / cells, 1e-12 * std::abs(p_v / cells)) << what;
        EXPECT_NEAR(s.pressure_mass, p_m / mass, 1e-12 * std::abs(p_m / mass)) << what;
        EXPECT_NEAR(s.pressure_kinetic_mass, pk_m / mass, 1e-12 * std::abs(pk_m / mass)) << what;
        EXPECT_NEAR(s.pressure_collisional_mass, pc_m / mass, 1e-12 * std::abs(pc_m / mass)) << what;
        EXPECT_NEAR(s.temperature_mass, t_m / mass, 1e-12 * std::abs(t_m / mass)) << what;
        EXPECT_NEAR(s.density_mass, n_m / mass, 1e-12 * std::abs(n_m / mass)) << what;
        ASSERT_EQ(s.probe_tensors.size(), probes.size());
        for (std::size_t q = 0; q < probes.size(); ++q)
          {
            std::size_t c = 0;
            for (int a = dim - 1; a >= 0; --a)
              c = c * f.cells[a] + std::size_t(probes[q][a] * f.cells[a]);
            for (int a = 0; a < dim * dim; ++a)
              {
                const double full = f.kinetic[c * dim * dim + a] + f.collisional[c * dim * dim + a];
                EXPECT_NEAR(s.probe_tensors[q][a], full, 1e-11 * (1.0 + std::abs(full))) << what << " probe " << q;
              }
          }
      }
}

TEST(GridObserver, ScalarsOfAWindowEqualTheReducedFields)
{
  check_grid_scalars<2>();
  check_grid_scalars<3>();
}

// A grid across the walls (GridWallObserver: parabolic flights cut at every cell face, wall hits as
// traction plus the contact bond): the cell sums reproduce the engine's exact window sums as the
// slabs do, and the smoothed fields keep the mass and the wall force at every kernel and width (the
// grid extends beyond the walls by the kernels' reach).
TEST(GridWallObserver, ReproducesTheEngineSumsAcrossWalls)
{
  Bed bed;
  const auto owner = bed.settled_engine();
  auto &engine = *owner;
  engine.reset_window();
  GridWallObserver<2> cg(Bed::grid(), 1.0, 1);
  const double duration = 500.0;
  observe(engine, cg, duration);
  const WindowSums<2> &w = engine.window();
  expect_grid_sums_across_walls(cg.bins(), w, duration);
  // the fields: mass and wall force kept by every kernel and width (merged cells included)
  for (KernelKind k : {KernelKind::gaussian, KernelKind::lucy, KernelKind::heaviside})
    for (double width : {0.5, 1.0, 2.5})
      {
        const GridFields f = smooth_grid(cg.bins(), k, width);
        const double cell = 20.0 / f.cells[0] * 56.0 / f.cells[1];
        double mass = 0, force = 0;
        for (std::size_t c = 0; c < f.density.size(); ++c)
          {
            mass += f.density[c] * cell;
            force += f.traction[2 * c + 1] * cell;
          }
        EXPECT_NEAR(mass, Bed::n, 1e-9 * Bed::n) << kernel_names.name(k) << " " << width;
        EXPECT_NEAR(force, (w.wall_impulse[2] + w.wall_impulse[3]) / duration, 1e-9 * std::abs(force))
          << kernel_names.name(k) << " " << width;
      }
  std::printf("[ measured ] grid across the walls (40 x 112 cells of 0.5): floor + lid force %.4f, weight %.1f\n",
              (w.wall_impulse[2] + w.wall_impulse[3]) / duration, 0.2 * Bed::n);
}

// The same for the walled DSMC gas (its flights' pieces under gravity between wall hits, the hits as
// the walls' traction, its collisions' bonds): the grid gives back the gas's own window sums.
TEST(GridWallObserver, ReproducesTheDsmcGassSumsAcrossWalls)
{
  Bed bed;
  DsmcSettings d;
  d.time_step = 0.01;
  d.cell = 1.0;
  d.seed = 6;
  Dsmc<2, NoForcing, WalledBox<2>> gas(engine_settings(Bed::n, 1.0, 0.9, 0.0), bed.box, NoForcing(), d,
                                       bed.geometry());
  RandomStream rng(3, 0x1417ULL);
  std::vector<Vec<2>> x(Bed::n);
  for (auto &xi : x)
    xi = Vec<2>{{rng.uniform() * bed.box[0], 0.5 + rng.uniform() * (bed.box[1] - 1.0)}};
  gas.set_state(x, maxwellian_velocities<2>(Bed::n, 1.0, rng));
  gas.run(100.0);
  gas.synchronize();
  gas.reset_window();
  GridWallObserver<2> cg(Bed::grid(), 1.0, 1);
  const double duration = 100.0;
  observe(gas, cg, duration);
  const WindowSums<2> &w = gas.window();
  ASSERT_GT(gas.counts().wall_hits, 1000u);
  ASSERT_GT(w.collisions, 10000u);
  expect_grid_sums_across_walls(cg.bins(), w, duration);
  std::printf("[ measured ] grid across the walls of a DSMC bed: floor + lid force %.4f, weight %.1f\n",
              (w.wall_impulse[2] + w.wall_impulse[3]) / duration, 0.2 * Bed::n);
}

// A log the engine wrote passes the checks a log read from a file gets (`check_event_log`); each
// kind of corruption `granscale cg` must refuse before its replay (which would walk bins forever on
// a NaN flight, index past a table on a window beyond its rows, or drop hits of an unknown wall) is
// named, and the log of a periodic gas passes too.
TEST(EventLog, TheEnginesLogPassesAndEachCorruptionIsNamed)
{
  Bed bed;
  const auto owner = bed.settled_engine();
  auto &engine = *owner;
  EventRecorder<2> recorder;
  engine.set_observer(&recorder);
  for (int w = 0; w < 3; ++w)
    {
      engine.run(20.0);
      engine.synchronize();
      recorder.end_window(20.0);
    }
  const EventLog good = recorder.log();
  ASSERT_GT(good.wall_hits.size(), 0u);
  ASSERT_GT(good.collisions.size(), 0u);
  const double scale = 40.0, diameter = 1.0;
  EXPECT_EQ(check_event_log(good, scale, diameter, true), "");

  struct Case
  {
    const char *name;
    void (*corrupt)(EventLog &);
    const char *must_name;
  };
  const Case cases[] = {
    {"nan flight", [](EventLog &l) { l.flights[5 * l.flight_columns() + 1] = std::nan(""); }, "flights row 5"},
    {"infinite speed", [](EventLog &l) { l.flights[2 * l.flight_columns() + 3] = HUGE_VAL; }, "not finite"},
    {"a flight through the lid", [](EventLog &l) { l.flights[4 * l.flight_columns() + 3] = 1e10; },
     "leaves the walls' box"},
    {"a lateral flight too long", [](EventLog &l) { l.flights[4 * l.flight_columns() + 2] = 1e15; },
     "moves more than 1e6 box lengths"},
    {"a negative flight time", [](EventLog &l) { l.flights[3 * l.flight_columns() + 6] = -1.0; }, "negative duration"},
    {"a flight from far away", [](EventLog &l) { l.flights[0] = 1e5; }, "starts outside the box"},
    {"a window beyond its rows", [](EventLog &l) { l.windows[4 * 2] += 10; }, "/events/flights has"},
    {"decreasing windows", [](EventLog &l) { l.windows[4 * 1 + 1] = l.windows[1] - 1; }, "windows row 1"},
    {"a fractional row", [](EventLog &l) { l.windows[0] += 0.5; }, "not a whole number"},
    {"a zero duration", [](EventLog &l) { l.windows[4 * 0 + 3] = 0; }, "duration"},
    {"a NaN duration", [](EventLog &l) { l.windows[4 * 2 + 3] = std::nan(""); }, "duration"},
    {"a ragged window table", [](EventLog &l) { l.windows.pop_back(); }, "4 columns"},
    {"a missing column", [](EventLog &l) { l.collisions.pop_back(); }, "/events/collisions has"},
    {"a pair apart", [](EventLog &l) { l.collisions[2 * l.collision_columns() + 2] = 3.0; }, "not at contact"},
    {"a collision outside", [](EventLog &l) { l.collisions[1] = -50.0; }, "collisions row 0"},
    {"an unknown wall", [](EventLog &l) { l.wall_hits[l.wall_columns() + 2] = 7; }, "wall code 7"},
    {"a fractional wall", [](EventLog &l) { l.wall_hits[2] = 1.5; }, "wall code"},
    {"a wrong dimension", [](EventLog &l) { l.dim = 3; }, "has"},
    {"dimension four", [](EventLog &l) { l.dim = 4; }, "dimension 4"},
  };
  for (const Case &c : cases)
    {
      EventLog bad = good;
      c.corrupt(bad);
      const std::string problem = check_event_log(bad, scale, diameter, true);
      EXPECT_NE(problem.find(c.must_name), std::string::npos) << c.name << ": '" << problem << "'";
    }
  EXPECT_NE(check_event_log(good, std::nan(""), diameter, true), "");
  EXPECT_NE(check_event_log(good, scale, 0.0, true), "");

  // a periodic gas: positions wrap lazily, flights are long; the engine's log passes
  Engine<2, NoForcing, PeriodicBox<2>, true> gas(engine_settings(200, 1.0, 1.0, 0.0), Vec<2>{{30.0, 30.0}});
  RandomStream rng(4, 0x51ULL);
  gas.set_state(random_positions<2>(200, Vec<2>{{30.0, 30.0}}, 1.0, rng), maxwellian_velocities<2>(200, 1.0, rng));
  EventRecorder<2> periodic;
  gas.set_observer(&periodic);
  gas.run(50.0);
  gas.synchronize();
  periodic.end_window(50.0);
  EXPECT_EQ(check_event_log(periodic.log(), 30.0, 1.0, false), "");
}
