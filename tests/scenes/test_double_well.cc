// Two rods in a double well with a Langevin bath (the seed's section VI).
#include "scenes/double_well.h"

#include <gtest/gtest.h>

#include "tests/scratch.h"

#include "common/binary_io.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <unistd.h>

using namespace granscale;
using namespace granscale::scenes;

namespace
{
  JsonObject run(double r, double t_bath)
  {
    DoubleWellSettings s;
    s.restitution = r;
    s.bath_temperature = t_bath;
    s.end_time = 2e5;
    s.quiet = true;
    const JsonObject j = run_double_well(s, "");
    std::printf("[ measured ] double well r = %g, T_b = %g: tau_1 %.4g +- %.2g (%g sojourns), tau_2 %.4g +- %.2g, "
                "T_1 %.4g +- %.2g, T_2 %.4g +- %.2g, seed's T_2 %.4g\n",
                r, t_bath, j.number("tau_single"), j.number("tau_single_error"), j.number("sojourns_single"),
                j.number("tau_double"), j.number("tau_double_error"), j.number("T_single"),
                j.number("T_single_error"), j.number("T_double"), j.number("T_double_error"),
                j.number("T_double_seed_estimate"));
    std::printf("[ measured ]   bath power %.5g +- %.2g, dissipated %.5g +- %.2g\n", j.number("power_injected"),
                j.number("power_injected_error"), j.number("power_dissipated"), j.number("power_dissipated_error"));
    // the steady state's energy balance: the bath's net power is what the collisions dissipate (none
    // for elastic rods)
    EXPECT_LT(std::abs(j.number("power_injected") - j.number("power_dissipated")),
              3 * std::hypot(j.number("power_injected_error"), j.number("power_dissipated_error")));
    if (r == 1.0)
      {
        // elastic rods at equilibrium with the bath: it puts in no net power (a bath off T_b, or a
        // kick that does not follow the Ornstein-Uhlenbeck law, would), whatever the bookkeeping says
        EXPECT_LT(std::abs(j.number("power_injected")), 3 * j.number("power_injected_error"));
      }
    return j;
  }
} // namespace

// Elastic rods: T_1 = T_2 = T_b; the lifetimes follow Arrhenius' law with the
// barrier Delta U = a^2 / 4b = 6.25, and tau_1 = tau_2 within the errors
// (the excluded-volume correction delta U = 0.00125 is far below T here).
// The slope of ln tau against 1/T between T_b = 2 and 1.5 is compared with
// Delta U within 15 %: at Delta U / T = 3-4 the Kramers prefactor's own
// temperature dependence moves the slope by about 10 % (measured 5.7-5.8),
// so this checks the law, not the next order.
TEST(DoubleWell, ElasticRodsFollowArrheniusAtTheBathTemperature)
{
  const JsonObject hot = run(1.0, 2.0), cold = run(1.0, 1.5);
  for (const JsonObject *j : {&hot, &cold})
    {
      const double t_bath = j->number("bath_temperature");
      EXPECT_LT(std::abs(j->number("T_single") - t_bath), 3 * j->number("T_single_error"));
      EXPECT_LT(std::abs(j->number("T_double") - t_bath), 3 * j->number("T_double_error"));
      EXPECT_LT(std::abs(j->number("tau_single") - j->number("tau_double")),
                3 * std::hypot(j->number("tau_single_error"), j->number("tau_double_error")));
    }
  for (const char *key : {"tau_single", "tau_double"})
    {
      const double slope = std::log(cold.number(key) / hot.number(key)) / (1.0 / 1.5 - 1.0 / 2.0);
      const double error = std::hypot(cold.number(std::string(key) + "_error") / cold.number(key),
                                      hot.number(std::string(key) + "_error") / hot.number(key)) /
                           (1.0 / 1.5 - 1.0 / 2.0);
      std::printf("[ measured ] Arrhenius slope of %s: %.3f +- %.2f, barrier %.3f\n", key, slope, error,
                  hot.number("barrier"));
      EXPECT_LT(std::abs(slope / hot.number("barrier") - 1.0), 0.15) << key;
    }
}

// Inelastic rods (r = 0.9): the granular temperature of the doubly occupied
// well is below that of the singly occupied ones (the seed's T_2 < T_1).
TEST(DoubleWell, InelasticRodsAreColderInTheSameWell)
{
  const JsonObject j = run(0.9, 2.0);
  EXPECT_GT(j.number("T_single") - j.number("T_double"),
            5 * std::hypot(j.number("T_single_error"), j.number("T_double_error")));
  EXPECT_GT(j.number("collisions"), 1000.0);
}

// Near the bottom of a well (T_b = 0.1 against the barrier 6.25, point-like rods d = 0.001, started
// together: no escape) the pair is the harmonic pair of harmonic_pair_estimate: the centre of mass
// keeps T_b, the relative mode has the estimate's temperature, and so has a rod; the seed's estimate
// does not.  The estimate is first order in gamma / omega: a plain harmonic-well simulation gave
// 0.5994 against its 0.6007 at r = 0.9 (0.2 %, held here below the runs' 0.8 % error), 0.323 against
// 0.318 at r = 0.7 (1.4 %, 4.5 times the runs' error: at r = 0.7 the test allows that excess).
TEST(DoubleWell, SameWellPairNearTheBottomIsTheHarmonicPair)
{
  for (const double r : {0.9, 0.7})
    {
      DoubleWellSettings s;
      s.restitution = r;
      s.bath_temperature = 0.1;
      s.length = 0.001;
      s.start = DoubleWellSettings::Start::same_well;
      s.end_time = 1e5;
      s.quiet = true;
      const JsonObject j = run_double_well(s, "");
      const double tb = s.bath_temperature;
      std::printf("[ measured ] harmonic pair r = %g: T_2 / T_b %.4f +- %.4f (harmonic %.4f, seed %.4f), centre of "
                  "mass %.4f +- %.4f, relative %.4f +- %.4f (harmonic %.4f)\n",
                  r, j.number("T_double") / tb, j.number("T_double_error") / tb,
                  j.number("T_double_harmonic_estimate") / tb, j.number("T_double_seed_estimate") / tb,
                  j.number("T_double_centre_of_mass") / tb, j.number("T_double_centre_of_mass_error") / tb,
                  j.number("T_double_relative") / tb, j.number("T_double_relative_error") / tb,
                  j.number("T_double_relative_harmonic_estimate") / tb);
      EXPECT_EQ(j.number("sojourns_double"), 0.0); // no escape: the same-well state lasts
      const double first_order = r == 0.9 ? 0.0 : 0.014; // the estimate's own error, measured as above
      const auto within = [&](const char *key, double reference) {
        const double error = std::hypot(j.number(std::string(key) + "_error"), first_order * reference);
        EXPECT_LT(std::abs(j.number(key) - reference), 3 * error) << key << " at r = " << r;
      };
      within("T_double_centre_of_mass", tb);
      within("T_double_relative", j.number("T_double_relative_harmonic_estimate"));
      within("T_double", j.number("T_double_harmonic_estimate"));
      EXPECT_GT(std::abs(j.number("T_double") - j.number("T_double_seed_estimate")), 5 * j.number("T_double_error"));
    }
}

// A run restarted from its checkpoint with a later end time ends exactly as the uninterrupted run
// (every summary figure bit for bit, the sojourns too); another set-up, or a state of overlapping
// rods, is refused.
TEST(DoubleWell, RestartMatchesTheUninterruptedRun)
{
  const std::string base = granscale_test::scratch_root() + "double_well";
  DoubleWellSettings s;
  s.quiet = true;
  s.end_time = 6000;
  const JsonObject whole = run_double_well(s, base + "/whole");
  s.end_time = 2500;
  s.keep_checkpoint = true;
  run_double_well(s, base + "/first");
  s.keep_checkpoint = false;
  s.end_time = 6000;
  s.restart_from = base + "/first/checkpoint.bin";
  const JsonObject continued = run_double_well(s, base + "/continued");
  for (const char *key : {"simulated_time", "collisions", "energy_dissipated", "tau_single", "tau_single_error",
                          "tau_double", "tau_double_error", "sojourns_single", "sojourns_double", "T_single",
                          "T_single_error", "T_double", "T_double_error", "power_injected",
                          "power_injected_error", "power_dissipated"})
    {
      const double a = whole.number(key), b = continued.number(key);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << key << ": " << a << " against " << b;
    }
  EXPECT_GT(whole.number("sojourns_single"), 10);
  // the statistics file of the continued run is the whole run's, but for the wall-clock column
  const auto lines = [&](const std::string &run) {
    std::ifstream in(base + "/" + run + "/statistics.txt");
    std::vector<std::string> rows;
    std::string line;
    while (std::getline(in, line))
      if (line.rfind('#', 0) != 0)
        rows.push_back(line.substr(0, line.rfind(' ')));
    return rows;
  };
  const auto whole_lines = lines("whole");
  EXPECT_EQ(whole_lines.size(), 60u); // every 100 time units (the fine block, 10 / friction) to 6000
  EXPECT_EQ(lines("continued"), whole_lines);
  // a checkpoint of another set-up is bad input of Run/Restart from (std::invalid_argument: exit code 2),
  // and so is one whose rods overlap (written by hand: the checkpoint's bytes are its state's)
  s.restitution = 0.8;
  EXPECT_THROW(run_double_well(s, base + "/other"), std::invalid_argument);
  s.restitution = 0.9;
  // the state follows the set-up's hash: x[0], x[1], ... (8-byte doubles); rod 2 put onto rod 1
  std::string bytes;
  {
    std::ifstream in(base + "/first/checkpoint.bin", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 40u);
  bytes.resize(bytes.size() - 8); // the checksum, recomputed below
  std::memcpy(&bytes[16], &bytes[8], 8);
  const std::uint64_t sum = text_hash(bytes);
  bytes.append(reinterpret_cast<const char *>(&sum), 8);
  std::ofstream(base + "/overlapping.bin", std::ios::binary) << bytes;
  s.restart_from = base + "/overlapping.bin";
  try
    {
      run_double_well(s, base + "/overlapping");
      ADD_FAILURE() << "a checkpoint of overlapping rods was run";
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find("the rods overlap"), std::string::npos) << e.what();
    }
}
