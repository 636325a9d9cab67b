// One name per value of an enum, written once, beside the enum: the table from
// which the name of a value, the value of a name (an unknown name is an error
// that lists the allowed ones) and the `a|b|c` pattern of a parameter file's
// Selection are all made, so that a new value is one line of its table.
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace granscale
{
  template <class Enum, std::size_t N>
  struct NameTable
  {
    const char *what; ///< what the names name, for messages ("closure", "wall kind")
    std::array<std::pair<Enum, const char *>, N> entries;

    /// The name of `value` (std::invalid_argument for a value without one: a table that lacks it).
    const char *name(Enum value) const
    {
      for (const auto &[v, n] : entries)
        if (v == value)
          return n;
      throw std::invalid_argument(std::string("a ") + what + " without a name");
    }

    bool contains(std::string_view name) const
    {
      for (const auto &entry : entries)
        if (name == entry.second)
          return true;
      return false;
    }

    /// The value named `name`; std::invalid_argument "unknown WHAT 'name' (allowed: a|b|c)" otherwise.
    Enum value(std::string_view name) const
    {
      for (const auto &[v, n] : entries)
        if (name == n)
          return v;
      throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (allowed: " +
                                  pattern() + ")");
    }

    /// Every name, in the table's order, separated by '|' (a ParameterHandler Selection).
    std::string pattern() const
    {
      std::string s;
      for (const auto &entry : entries)
        s += (s.empty() ? "" : "|") + std::string(entry.second);
      return s;
    }

    /// The names of `values` only, in the order given.
    std::string pattern(std::initializer_list<Enum> values) const
    {
      std::string s;
      for (const Enum v : values)
        s += (s.empty() ? "" : "|") + std::string(name(v));
      return s;
    }
  };
} // namespace granscale
