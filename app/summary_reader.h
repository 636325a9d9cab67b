// A run's summary.json read back by the studies: numbers by key, an absent key an error (a
// misspelled or renamed key must not read as NaN), JSON null as NaN, and elements of arrays by
// `name[i]`.  Boost only, so that the tests read summaries as the studies do.
#pragma once

#include <boost/optional.hpp>
#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

namespace granscale::app::study_detail
{
  /// A run's summary.json, read back; numbers that are null or absent are NaN.  A key may name an
  /// element of an array, `name[i]` (from 0), and `name[i]_error` is then element i of
  /// `name_error` (the per-slab figures, e.g. `slab_d2[0]`).
  struct Summary
  {
    boost::property_tree::ptree tree;
    std::string path;
    explicit Summary(const std::string &file = "") : path(file)
    {
      if (!path.empty())
        boost::property_tree::read_json(path, tree);
    }
    /// The number at `key`, NaN if there is none (for keys a summary may leave out, such as the
    /// error of a quantity that has none).
    double optional_number(const std::string &key) const
    {
      return text(key) ? number(key) : std::numeric_limits<double>::quiet_NaN();
    }
    /// The number at `key`; NaN for a JSON null (how summaries write a value that is not finite).
    /// A key that is not there is an error: a misspelled or renamed key must not read as NaN.
    double number(const std::string &key) const
    {
      const auto v = text(key);
      if (!v)
        throw std::runtime_error((path.empty() ? std::string("summary") : path) + " has no key '" + key + "'");
      if (*v == "null")
        return std::numeric_limits<double>::quiet_NaN();
      try
        {
          return std::stod(*v);
        }
      catch (const std::exception &)
        {
          return std::numeric_limits<double>::quiet_NaN();
        }
    }

  private:
    /// The text at `key`, or at element i of an array for `name[i]` / `name[i]_error`.
    boost::optional<std::string> text(const std::string &key) const
    {
      const auto open = key.rfind('[');
      const auto close = key.find(']', open == std::string::npos ? 0 : open);
      const std::string after = close == std::string::npos ? "" : key.substr(close + 1);
      if (open == std::string::npos || close == std::string::npos || close == open + 1 ||
          (!after.empty() && after != "_error") ||
          key.find_first_not_of("0123456789", open + 1) != close)
        return tree.get_optional<std::string>(key);
      const std::size_t index = std::stoul(key.substr(open + 1, close - open - 1));
      const auto array = tree.get_child_optional(key.substr(0, open) + after);
      if (!array || index >= array->size())
        return boost::none;
      auto element = array->begin();
      std::advance(element, index);
      if (!element->first.empty()) // an object, not an array
        return boost::none;
      return element->second.get_value_optional<std::string>();
    }
  };

} // namespace granscale::app::study_detail
