// The name tables (common/name_table.h) and every table of the libraries: each value has one
// name, each name gives its value back, an unknown name is refused with the allowed ones.
#include "common/name_table.h"

#include "continuum/closures.h"
#include "continuum/steady_1d.h"
#include "continuum/wall_laws.h"
#include "coupling/kernel.h"
#include "scenes/homogeneous_scene.h"
#include "scenes/walled_scene.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace granscale;

namespace
{
  enum class Colour
  {
    red,
    green,
    blue
  };
  const NameTable<Colour, 3> colours{"colour", {{{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}}}};

  /// Every value 0 .. N-1 of the enum has a distinct name that leads back to it.
  template <class Enum, std::size_t N>
  void expect_complete(const NameTable<Enum, N> &table)
  {
    std::set<std::string> names;
    for (std::size_t i = 0; i < N; ++i)
      {
        const Enum e = static_cast<Enum>(i);
        const std::string name = table.name(e);
        EXPECT_FALSE(name.empty()) << table.what;
        EXPECT_TRUE(names.insert(name).second) << table.what << ": '" << name << "' twice";
        EXPECT_EQ(table.value(name), e) << table.what << ": " << name;
      }
    EXPECT_EQ(table.pattern().size() + 1, [&] {
      std::size_t n = 0;
      for (const auto &s : names)
        n += s.size() + 1;
      return n;
    }()) << table.what;
  }
} // namespace

TEST(NameTable, NamesValuesAndPatterns)
{
  EXPECT_STREQ(colours.name(Colour::green), "green");
  EXPECT_EQ(colours.value("blue"), Colour::blue);
  EXPECT_TRUE(colours.contains("red"));
  EXPECT_FALSE(colours.contains("Red"));
  EXPECT_EQ(colours.pattern(), "red|green|blue");
  EXPECT_EQ(colours.pattern({Colour::blue, Colour::red}), "blue|red");
  try
    {
      colours.value("purple");
      FAIL() << "an unknown name must be refused";
    }
  catch (const std::invalid_argument &e)
    {
      EXPECT_EQ(std::string(e.what()), "unknown colour 'purple' (allowed: red|green|blue)");
    }
  EXPECT_THROW(colours.name(static_cast<Colour>(7)), std::invalid_argument);
}

TEST(NameTable, EveryTableOfTheLibrariesIsComplete)
{
  expect_complete(coupling::kernel_names);
  expect_complete(continuum::closure_names);
  expect_complete(continuum::radial_distribution_names);
  expect_complete(continuum::sonine_a2_names);
  expect_complete(continuum::wall_kind_names);
  expect_complete(continuum::wall_law_level_names);
  expect_complete(continuum::continuation_names);
  expect_complete(scenes::homogeneous_scene_names);
  expect_complete(scenes::placement_names);
  expect_complete(scenes::walled_scene_names);
}
