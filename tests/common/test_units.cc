// The units table (common/units.h) and the writer's use of it: every dataset written gets its
// units attribute, qualified names take the units of what they qualify, a dataset's own entry wins
// over its name's, and (with GRANSCALE_STRICT_UNITS, as every test runs) a dataset the table does not
// know is refused, so that a new output without units fails the suite.
#include "common/hdf5_file.h"
#include "common/units.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

using granscale::dataset_units;

TEST(Units, QualifiedNamesTakeTheUnitsOfWhatTheyQualify)
{
  EXPECT_STREQ(dataset_units("/profiles/temperature"), "epsilon");
  EXPECT_STREQ(dataset_units("/profiles/temperature_error"), "epsilon");
  EXPECT_STREQ(dataset_units("/timeseries/min_temperature"), "epsilon");
  EXPECT_STREQ(dataset_units("/fields/w0/last_pressure"), "epsilon sigma^-d");
  EXPECT_STREQ(dataset_units("/profiles/density_1d"), "sigma^-d");
  EXPECT_STREQ(dataset_units("/coarse_grained/w2/velocity"), "sigma/tau");
  // z-scores are pure numbers whatever they score
  EXPECT_STREQ(dataset_units("/continuum/sonine/z/pressure"), "1");
  // a dataset's own entry before its name's: the box's total dissipation is not a density
  EXPECT_STREQ(dataset_units("/particles/dissipation"), "epsilon sigma^-d/tau");
  EXPECT_NE(std::string(dataset_units("/timeseries/dissipation")), "epsilon sigma^-d/tau");
  EXPECT_EQ(dataset_units("/nowhere/no_such_quantity"), nullptr);
}

TEST(Units, TheWriterPutsThemOnEveryDatasetAndRefusesAnUnknownOne)
{
  ASSERT_NE(std::getenv("GRANSCALE_STRICT_UNITS"), nullptr) << "the suite runs with GRANSCALE_STRICT_UNITS set";
  const auto dir = std::filesystem::temp_directory_path() / ("granscale_units_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "u.h5").string();
  {
    granscale::Hdf5File h5(path);
    h5.write("/timeseries/time", std::vector<double>{0.0, 1.0});
    EXPECT_THROW(h5.write("/timeseries/no_such_quantity", std::vector<double>{1.0}), std::logic_error);
    h5.close();
  }
  const granscale::Hdf5Reader in(path);
  EXPECT_EQ(in.text_attribute("/timeseries/time", "units"), "tau");
  std::filesystem::remove_all(dir);
}
