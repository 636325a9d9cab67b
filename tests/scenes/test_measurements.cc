// Each measurement of scenes/measurements/ keeps all of its state in its checkpoint: a measurement
// saved after some samples, loaded into a fresh one, and fed the same further samples says and
// writes exactly what the uninterrupted one says.  And the composition's bookkeeping: the walled
// profiles count every particle once.
#include "common/hdf5_file.h"
#include "common/random.h"
#include "coupling/statistics.h"
#include "scenes/measurements/fourier_modes.h"
#include "scenes/measurements/intermittency.h"
#include "scenes/measurements/lateral_rolls.h"
#include "scenes/measurements/seed_statistics.h"
#include "scenes/measurements/slab_correlations.h"
#include "scenes/measurements/slab_profiles.h"
#include "scenes/measurements/velocity_slabs.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <unistd.h>
#include <memory>
#include <sstream>

using namespace granscale;
using namespace granscale::scenes;

namespace
{
  /// A stratified 2D gas: N points in a 20 x 30 box (walls along y), denser and colder low down.
  ParticleSample stratified_sample(RandomStream &rng, int n = 400)
  {
    ParticleSample s;
    s.points.dim = 2;
    s.points.box = {{20.0, 30.0, 1.0}};
    s.points.periodic = {{true, false, true}};
    for (int i = 0; i < n; ++i)
      {
        const double y = 30.0 * std::pow(rng.uniform(), 2.0);
        s.points.x.push_back(20.0 * rng.uniform());
        s.points.x.push_back(y);
        const double t = 0.2 + y / 30.0;
        s.velocities.push_back(std::sqrt(t) * rng.normal() + 0.1 * std::sin(2 * M_PI * s.points.x[2 * i] / 20.0));
        s.velocities.push_back(std::sqrt(t) * rng.normal());
      }
    return s;
  }

  std::string summary_text(const Measurement &m)
  {
    JsonObject j;
    m.summarize(j);
    return j.str();
  }

  /// The `datasets` `m` writes, read back, each as its values' text to the last bit (NaN as nan).
  std::map<std::string, std::string> written(const Measurement &m, const std::string &path,
                                             const std::vector<std::string> &datasets)
  {
    {
      Hdf5File h5(path);
      m.write(h5);
      h5.close();
    }
    Hdf5Reader in(path);
    std::map<std::string, std::string> out;
    for (const auto &name : datasets)
      {
        EXPECT_TRUE(in.exists(name)) << name;
        std::ostringstream text;
        text.precision(17);
        if (in.exists(name))
          for (double v : in.read(name))
            text << v << ' ';
        out[name] = text.str();
      }
    return out;
  }

  /// The values of `datasets` that `m` writes, from a scratch file of its own.
  std::map<std::string, std::vector<double>> values_written(const Measurement &m, const std::vector<std::string> &datasets)
  {
    const auto dir = std::filesystem::temp_directory_path() / ("granscale_measurement_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "m.h5").string();
    {
      Hdf5File h5(path);
      m.write(h5);
      h5.close();
    }
    std::map<std::string, std::vector<double>> out;
    {
      Hdf5Reader in(path);
      for (const auto &name : datasets)
        out[name] = in.read(name);
    }
    std::filesystem::remove_all(dir);
    return out;
  }

  void expect_checkpoint_complete(const std::function<std::unique_ptr<Measurement>()> &make, const char *what,
                                  const std::vector<std::string> &datasets)
  {
    SCOPED_TRACE(what);
    RandomStream rng(7, 1);
    std::vector<ParticleSample> samples;
    for (int k = 0; k < 24; ++k)
      samples.push_back(stratified_sample(rng));
    auto whole = make(), first = make(), second = make();
    for (int k = 0; k < 12; ++k)
      {
        whole->add(samples[k]);
        first->add(samples[k]);
      }
    std::stringstream bytes(std::ios::in | std::ios::out | std::ios::binary);
    BinaryWriter put{bytes};
    first->save(put);
    BinaryReader get{bytes};
    second->load(get);
    EXPECT_EQ(bytes.peek(), std::char_traits<char>::eof()) << "load reads what save wrote, no more, no less";
    for (int k = 12; k < 24; ++k)
      {
        whole->add(samples[k]);
        second->add(samples[k]);
      }
    EXPECT_EQ(summary_text(*whole), summary_text(*second));
    const auto dir = std::filesystem::temp_directory_path() / ("granscale_measurement_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto a = written(*whole, (dir / "a.h5").string(), datasets),
               b = written(*second, (dir / "b.h5").string(), datasets);
    std::filesystem::remove_all(dir);
    for (const auto &name : datasets)
      {
        EXPECT_FALSE(a.at(name).empty()) << name;
        EXPECT_TRUE(a.at(name) == b.at(name)) << name << " differs after the checkpoint";
      }
  }
} // namespace

TEST(Measurements, EachKeepsItsWholeStateInTheCheckpoint)
{
  CorrelationSettings c{1.0, 6.0, 10, 0.0, 0.0};
  expect_checkpoint_complete([] { return std::make_unique<SlabProfiles>(2, 1, 30.0, 1.0, 20.0, 0.0); }, "slab profiles",
                             {"/profiles/density", "/profiles/density_error", "/profiles/velocity",
                              "/profiles/temperature", "/profiles/kinetic_stress", "/profiles/sonine_a2"});
  expect_checkpoint_complete([&] { return std::make_unique<SlabCorrelations>(1, std::vector<double>{3, 10}, 2.0, c, 1.0); },
                             "slab correlations", {"/statistics/slab_correlation/C", "/statistics/slab_correlation/d2"});
  expect_checkpoint_complete([] { return std::make_unique<VelocitySlabs>(2, 1, 30.0, 5.0, coupling::TailRange{}); }, "velocity slabs",
                             {"/statistics/velocity_slabs/histograms", "/statistics/velocity_slabs/tail_exponent"});
  expect_checkpoint_complete([] { return std::make_unique<LateralRolls>(2, 3, 20.0, 30.0, 3.0, 0.5); }, "lateral rolls",
                             {"/lateral_modes/excess_power", "/lateral_modes/series", "/lateral_modes/correlation"});
  coupling::SeedStatisticsSettings s;
  s.dim = 2;
  s.boxes = {{4, 6, 1}};
  s.row_axis = 1;
  s.cap = 200;
  s.r_max = 6.0;
  s.radii = 10;
  s.fit_min = 2.0;
  s.fit_max = 6.0;
  s.velocity_histogram = false;
  expect_checkpoint_complete([&] { return std::make_unique<SeedStatisticsMeasurement>(s); }, "seed statistics",
                             {"/statistics/cluster_mass_histogram", "/statistics/correlation_integral",
                              "/statistics/temperature_by_mass_relative"});
  expect_checkpoint_complete([] { return std::make_unique<FourierModes>(2); }, "Fourier modes",
                             {"/timeseries/fourier_modes"});
  const double box[2] = {20.0, 30.0};
  expect_checkpoint_complete([&] { return std::make_unique<Intermittency>(2, 1, box, 30.0, 2.5, 0.5); },
                             "intermittency",
                             {"/intermittency/cell_velocity", "/intermittency/density_velocity_correlation",
                              "/intermittency/occupancy", "/intermittency/centre_of_mass",
                              "/intermittency/kinetic_energy", "/intermittency/energy_participation",
                              "/intermittency/column_centre_of_mass"});
}

namespace
{
  /// A 2D gas in a 20 x 30 box, uniform and with independent Gaussian velocities (as in
  /// equilibrium), or with `clustered` of its particles in clumps of 16 within a diameter that
  /// fall at 0.5 while the rest rise to keep the momentum zero; all shifted up by `lift`, those in
  /// the first column of cells (x < 2.5) by `column_lift` more, and the velocities times `heat`.
  ParticleSample gas(RandomStream &rng, int n, int clustered, double lift, double column_lift = 0, double heat = 1)
  {
    ParticleSample s;
    s.points.dim = 2;
    s.points.box = {{20.0, 30.0, 1.0}};
    s.points.periodic = {{true, false, true}};
    double cx = 0, cy = 0;
    for (int i = 0; i < n; ++i)
      {
        double x, y, v;
        if (i < clustered)
          {
            if (i % 16 == 0)
              {
                cx = 20.0 * rng.uniform();
                cy = 1.0 + 27.0 * rng.uniform();
              }
            x = cx + rng.uniform() - 0.5;
            y = cy + rng.uniform() - 0.5;
            v = -0.5;
          }
        else
          {
            x = 20.0 * rng.uniform();
            y = 1.0 + 28.0 * rng.uniform();
            v = 0.5 * clustered / double(n - clustered);
          }
        x -= 20.0 * std::floor(x / 20.0);
        s.points.x.push_back(x);
        s.points.x.push_back(std::min(29.9, y + lift + (x < 2.5 ? column_lift : 0.0)));
        s.velocities.push_back(heat * rng.normal());
        s.velocities.push_back(heat * (v + rng.normal()));
      }
    return s;
  }

  struct IntermittencyResult
  {
    double correlation, cell_velocity, flatness, cell_samples;
  };

  IntermittencyResult measure(Intermittency &m)
  {
    JsonObject j;
    m.summarize(j);
    const auto data = values_written(m, {"/intermittency/occupied_fraction", "/intermittency/centre_of_mass"});
    const std::vector<double> &occupied = data.at("/intermittency/occupied_fraction");
    const double samples = double(data.at("/intermittency/centre_of_mass").size());
    double cells = 0;
    for (double f : occupied)
      cells += f * samples * 8; // 8 cells of 2.5 across the width of 20
    return {j.number("intermittency_density_velocity_correlation"), j.number("intermittency_cell_velocity"),
            j.number("intermittency_increment_flatness"), cells};
  }
} // namespace

// The intermittency measurement sees what it is for and nothing where there is nothing: a gas whose
// positions and velocities are independent has a within-row density-velocity correlation and a mean
// cell velocity within 4 of their standard errors (1/sqrt(cell samples)) of 0 and centre-of-mass
// increments of flatness within 4 errors (sqrt(96/samples)) of the Gaussian 3; clumps that fall while
// the rest rises give a correlation and a cell velocity beyond 20 of those errors (measured -0.286
// and 0.218 against errors of 0.005), and a bed that now and then jumps as a whole a flatness beyond
// 20 of its errors (measured 16.2 against 3 +- 0.49).
TEST(Measurements, IntermittencySeesCoherentFallAndBurstsAndNothingWithoutThem)
{
  const double box[2] = {20.0, 30.0};
  RandomStream rng(11, 3);
  Intermittency independent(2, 1, box, 30.0, 2.5, 1.0), falling(2, 1, box, 30.0, 2.5, 1.0),
    bursts(2, 1, box, 30.0, 2.5, 1.0);
  const int samples = 400;
  for (int k = 0; k < samples; ++k)
    {
      independent.add(gas(rng, 400, 0, 0.0));
      falling.add(gas(rng, 400, 160, 0.0));
      bursts.add(gas(rng, 400, 0, k % 50 == 0 ? 5.0 : 0.0));
    }
  const IntermittencyResult a = measure(independent), b = measure(falling), c = measure(bursts);
  std::printf("[ measured ] independent: correlation %.4f (error %.4f), cell velocity %.4f, flatness %.3f (error "
              "%.3f); falling clumps: %.4f, %.4f; bursts: flatness %.2f\n",
              a.correlation, 1 / std::sqrt(a.cell_samples), a.cell_velocity, a.flatness, std::sqrt(96.0 / samples),
              b.correlation, b.cell_velocity, c.flatness);
  // the null within 4 of its errors; what is there beyond 20 of them (the velocity noise per
  // particle is 1, so a cell velocity's error is at most 1/sqrt(cell samples))
  const double correlation_error = 1 / std::sqrt(a.cell_samples), flatness_error = std::sqrt(96.0 / samples);
  EXPECT_LT(std::abs(a.correlation), 4 * correlation_error);
  EXPECT_LT(std::abs(a.cell_velocity), 4 * correlation_error);
  EXPECT_LT(std::abs(a.flatness - 3), 4 * flatness_error);
  EXPECT_LT(b.correlation, -20 * correlation_error);
  EXPECT_GT(b.cell_velocity, 20 * correlation_error);
  EXPECT_GT(c.flatness, 3 + 20 * flatness_error);
}

// The increments over longer lags: a bed that now and then (every 400 samples) rises over 8 samples
// and falls back shows it at the lag of 16 samples, hardly at one; the independent gas is Gaussian at every lag (flatness
// within 4 errors, sqrt(96 lag / samples), of 3).
TEST(Measurements, IntermittencySeesSlowRisesAtTheirLag)
{
  const double box[2] = {20.0, 30.0};
  RandomStream rng(12, 3);
  Intermittency independent(2, 1, box, 30.0, 2.5, 1.0), rises(2, 1, box, 30.0, 2.5, 1.0);
  const int samples = 1600;
  for (int k = 0; k < samples; ++k)
    {
      independent.add(gas(rng, 400, 0, 0.0));
      rises.add(gas(rng, 400, 0, 5.0 * std::max(0.0, 1.0 - std::abs(k % 400 - 8.0) / 8.0)));
    }
  const auto lag_values = [](Intermittency &m, const std::string &key) {
    JsonObject j;
    m.summarize(j);
    return j.numbers(key);
  };
  const auto lags = lag_values(independent, "intermittency_increment_lags");
  const auto a = lag_values(independent, "intermittency_increment_flatness_lags");
  const auto b = lag_values(rises, "intermittency_increment_flatness_lags");
  ASSERT_EQ(lags, (std::vector<double>{1, 4, 16, 64}));
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  std::printf("[ measured ] increments' flatness at lags 1, 4, 16, 64: independent %.2f %.2f %.2f %.2f, slow rises "
              "%.2f %.2f %.2f %.2f\n",
              a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LT(std::abs(a[k] - 3), 4 * std::sqrt(96.0 * lags[k] / samples)) << lags[k];
  EXPECT_GT(b[2], 3 + 4 * std::sqrt(96.0 * 16 / samples));
  EXPECT_GT(b[2], b[0]);
}

// Explosions of part of the bed and bursts of energy: every 50 samples the first of the 8 columns
// jumps up by 12 (a fortieth of the increments; the whole bed's centre of mass moves by an eighth of
// that, within its noise), or every velocity triples, or one particle is shot up at 40 (tripling
// the energy too).  The columns' increments and the energy's show them (flatness beyond 20 errors
// of 3, the error sqrt(96 lag / increments)); the independent gas has flatness within 4 errors of 3
// in both at every lag.  Who carries a burst: the participation (sum e)^2 / (N sum e^2) of the
// particles' energies is 1/2 for Maxwellian disks, in the gas and in its collective bursts, and
// (1200)^2 / (400 (800 + 800^2)) = 0.0056 in the single shots.
TEST(Measurements, IntermittencySeesExplosionsOfAColumnAndBurstsOfEnergy)
{
  const double box[2] = {20.0, 30.0};
  RandomStream rng(13, 3);
  Intermittency independent(2, 1, box, 30.0, 2.5, 1.0), column(2, 1, box, 30.0, 2.5, 1.0),
    energy(2, 1, box, 30.0, 2.5, 1.0), shot(2, 1, box, 30.0, 2.5, 1.0);
  const int samples = 800;
  for (int k = 0; k < samples; ++k)
    {
      independent.add(gas(rng, 400, 0, 0.0));
      column.add(gas(rng, 400, 0, 0.0, k % 50 == 0 ? 12.0 : 0.0));
      energy.add(gas(rng, 400, 0, 0.0, 0.0, k % 50 == 0 ? 3.0 : 1.0));
      ParticleSample s = gas(rng, 400, 0, 0.0);
      if (k % 50 == 0)
        {
          s.velocities[0] = 0;
          s.velocities[1] = 40;
        }
      shot.add(s);
    }
  const auto values = [](Intermittency &m, const std::string &key) {
    JsonObject j;
    m.summarize(j);
    return j.numbers(key);
  };
  JsonObject j;
  independent.summarize(j);
  ASSERT_EQ(j.number("intermittency_columns"), 8);
  const auto lags = values(independent, "intermittency_increment_lags");
  const auto a_column = values(independent, "intermittency_column_increment_flatness_lags");
  const auto a_energy = values(independent, "intermittency_energy_increment_flatness_lags");
  const auto b_column = values(column, "intermittency_column_increment_flatness_lags");
  const auto b_whole = values(column, "intermittency_increment_flatness_lags");
  const auto c_energy = values(energy, "intermittency_energy_increment_flatness_lags");
  ASSERT_EQ(lags.size(), 4u);
  for (const auto *v : {&a_column, &a_energy, &b_column, &b_whole, &c_energy})
    ASSERT_EQ(v->size(), 4u);
  std::printf("[ measured ] flatness at lag 1: independent columns %.2f, energy %.2f; a column's explosions: "
              "columns %.2f, whole bed %.2f; energy bursts %.2f\n",
              a_column[0], a_energy[0], b_column[0], b_whole[0], c_energy[0]);
  for (std::size_t k = 0; k < 4; ++k)
    {
      EXPECT_LT(std::abs(a_column[k] - 3), 4 * std::sqrt(96.0 * lags[k] / (8 * samples))) << lags[k];
      EXPECT_LT(std::abs(a_energy[k] - 3), 4 * std::sqrt(96.0 * lags[k] / samples)) << lags[k];
    }
  EXPECT_GT(b_column[0], 3 + 20 * std::sqrt(96.0 / (8 * samples)));
  EXPECT_GT(c_energy[0], 3 + 20 * std::sqrt(96.0 / samples));
  EXPECT_LT(std::abs(b_whole[0] - 3), 4 * std::sqrt(96.0 / samples)); // the whole bed does not see it
  // the participation: 1/2 within 4 of its errors (one sample's, about sqrt(5 / 400) relative: the
  // variance 20 <e>^4 of e^2 for an exponential energy, over 400 particles, against <e^2> = 2 <e>^2;
  // the mean over the samples, the bursts' over 16 of them); a burst of one particle far below
  JsonObject je, js;
  energy.summarize(je);
  shot.summarize(js);
  const double relative = std::sqrt(5.0 / 400);
  EXPECT_NEAR(j.number("intermittency_energy_participation"), 0.5, 4 * 0.5 * relative / std::sqrt(samples));
  EXPECT_EQ(j.number("intermittency_energy_bursts"), 0.0);
  EXPECT_NEAR(je.number("intermittency_energy_bursts"), 16.0 / samples, 1e-12);
  EXPECT_NEAR(je.number("intermittency_energy_burst_participation"), 0.5, 4 * 0.5 * relative / std::sqrt(16.0));
  EXPECT_NEAR(js.number("intermittency_energy_bursts"), 16.0 / samples, 1e-12);
  EXPECT_LT(js.number("intermittency_energy_burst_participation"), 0.01);
  std::printf("[ measured ] energy participation: gas %.4f, collective bursts %.4f, single shots %.4f\n",
              j.number("intermittency_energy_participation"), je.number("intermittency_energy_burst_participation"),
              js.number("intermittency_energy_burst_participation"));
  // the energy per particle of 400 Gaussian disks at T = 1 fluctuates by sqrt(1 / 400) of its mean;
  // an rms from 800 samples has a relative error of 1 / sqrt(1600): 4 of them
  EXPECT_NEAR(j.number("intermittency_energy_relative_rms") / std::sqrt(1.0 / 400), 1.0, 0.1);
}

// Velocity slabs rescale each component by its own temperature: a Maxwellian slab whose walled
// component is four times hotter (as next to a vibrating floor) has Gaussian tails across the walls
// and along them, where one temperature for both components makes a mixture of two widths with
// heavy tails.
TEST(Measurements, VelocitySlabsRescaleEachComponentByItsOwnTemperature)
{
  RandomStream rng(3, 0, 0);
  VelocitySlabs slabs(2, 1, 30.0, 30.0, coupling::TailRange{});
  std::vector<double> one_temperature;
  for (int sample = 0; sample < 500; ++sample)
    {
      ParticleSample s;
      s.points.dim = 2;
      s.points.box = {{20.0, 30.0, 1.0}};
      s.points.periodic = {{true, false, true}};
      for (int i = 0; i < 400; ++i)
        {
          s.points.x.push_back(20.0 * rng.uniform());
          s.points.x.push_back(30.0 * rng.uniform());
          s.velocities.push_back(rng.normal());
          s.velocities.push_back(2.0 * rng.normal());
        }
      slabs.add(s);
      coupling::add_component_histogram(s.velocities, 2, one_temperature);
    }
  const auto data =
    values_written(slabs, {"/statistics/velocity_slabs/pooled", "/statistics/velocity_slabs/pooled_vertical"});
  const auto across = coupling::fit_tails(data.at("/statistics/velocity_slabs/pooled"), 1.0, 4.0);
  const auto along = coupling::fit_tails(data.at("/statistics/velocity_slabs/pooled_vertical"), 1.0, 4.0);
  const auto mixed = coupling::fit_tails(one_temperature, 1.0, 4.0);
  std::printf("[ measured ] anisotropic Maxwellian slab: across %.3f +- %.3f, along %.3f +- %.3f; one temperature for "
              "both: %.3f\n",
              across.exponent, across.exponent_error, along.exponent, along.exponent_error, mixed.exponent);
  EXPECT_NEAR(across.exponent, 2.0, 4 * across.exponent_error);
  EXPECT_NEAR(along.exponent, 2.0, 4 * along.exponent_error);
  EXPECT_LT(mixed.exponent + 4 * mixed.exponent_error, 2.0);
}

TEST(Measurements, SlabProfilesCountEveryParticleOnce)
{
  // the profile's density integrated over the height is the number of particles per unit cross
  // section, sample by sample (no particle lost at the walls or counted twice)
  RandomStream rng(3, 2);
  SlabProfiles profiles(2, 1, 30.0, 1.5, 20.0, 0.0);
  for (int k = 0; k < 40; ++k)
    profiles.add(stratified_sample(rng, 400));
  const std::vector<double> n = values_written(profiles, {"/profiles/density"}).at("/profiles/density");
  ASSERT_EQ(n.size(), 20u);
  double total = 0;
  for (double v : n)
    total += v * 1.5 * 20.0;
  EXPECT_NEAR(total, 400.0, 1e-9);
}

namespace
{
  /// A 2D gas in a 20 x 100 box (walls along y) with n(y) uniform up to `y0` and exp(-(y - y0) / 20)
  /// above, T falling linearly from 2 to 0.5 below y0 and T = 0.5 (n / n(y0))^(-beta) above.
  ParticleSample law_sample(RandomStream &rng, double y0, double beta, int n = 2000)
  {
    ParticleSample s;
    s.points.dim = 2;
    s.points.box = {{20.0, 100.0, 1.0}};
    s.points.periodic = {{true, false, true}};
    const double below = y0 / (y0 + 20.0 * (1.0 - std::exp(-(100.0 - y0) / 20.0))); // the mass below y0
    for (int i = 0; i < n; ++i)
      {
        double y;
        if (rng.uniform() < below)
          y = y0 * rng.uniform();
        else
          y = y0 - 20.0 * std::log(1.0 - rng.uniform() * (1.0 - std::exp(-(100.0 - y0) / 20.0)));
        const double t = y < y0 ? 2.0 - 1.5 * y / y0 : 0.5 * std::exp(beta * (y - y0) / 20.0);
        s.points.x.push_back(20.0 * rng.uniform());
        s.points.x.push_back(std::min(y, 100.0 - 1e-9));
        s.velocities.push_back(std::sqrt(t) * rng.normal());
        s.velocities.push_back(std::sqrt(t) * rng.normal());
      }
    return s;
  }
} // namespace

// The temperature minimum of the profiles (summary.json profile_temperature_minimum): a gas built
// with its minimum at y = 20 and T = T_min (n / n_min)^(-0.1) above it gives the minimum in its bin
// and beta within 4 of its fit's errors; the same law from the floor up (y0 = 0) puts the minimum in
// the first bin and fits the law above it.  Bins below the density threshold (0.15) are left out.
TEST(Measurements, SlabProfilesFindTheTemperatureMinimumAndTheSeedsLawAboveIt)
{
  for (const double y0 : {20.0, 0.0})
    {
      SCOPED_TRACE("y0 = " + std::to_string(y0));
      RandomStream rng(11, int(y0));
      SlabProfiles profiles(2, 1, 100.0, 2.5, 20.0, 0.15);
      // 10 samples per block: the top bins' temperature (about the bin's mean velocity over a block)
      // is low by 1 / count, about 2 % with 50 particles
      for (int k = 0; k < 200; ++k)
        profiles.add(law_sample(rng, y0, 0.1, 4000));
      JsonObject j;
      profiles.summarize(j);
      const boost::property_tree::ptree t = [&] {
        std::stringstream in(j.str());
        boost::property_tree::ptree tree;
        boost::property_tree::read_json(in, tree);
        return tree.get_child("profile_temperature_minimum");
      }();
      const double beta = t.get<double>("beta_above"), error = t.get<double>("beta_above_error");
      std::printf("[ measured ] profile minimum at y = %.2f (built at %.0f), beta above %.4f +- %.4f (built 0.1) "
                  "over %d bins, chi2 %.1f on %d\n",
                  t.get<double>("y"), y0, beta, error, t.get<int>("beta_above_points"), t.get<double>("beta_above_chi2"),
                  t.get<int>("beta_above_dof"));
      EXPECT_EQ(t.get<bool>("interior"), y0 > 0);
      EXPECT_EQ(t.get<bool>("at_first_bin"), y0 == 0);
      EXPECT_NEAR(t.get<double>("y"), y0 + 1.25, y0 > 0 ? 2.5 : 0.0); // its bin or the one below
      EXPECT_NEAR(beta, 0.1, 4 * error);
      EXPECT_LT(error, 0.02);
      // the bins analysed are those of n >= 0.15 (n falls to about 0.1 and 0.07 at the top)
      const std::vector<double> n = values_written(profiles, {"/profiles/density"}).at("/profiles/density");
      const int dense = int(std::count_if(n.begin(), n.end(), [](double v) { return v >= 0.15; }));
      EXPECT_LT(dense, 38);
      EXPECT_EQ(t.get<int>("bins"), dense);
      EXPECT_GT(t.get<double>("rise"), 1.2);
    }
}
