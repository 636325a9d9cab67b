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
#include <vector>

namespace granscale::app::study_detail
{
  /// A run's summary.json, read back; numbers that are null or absent are NaN.  A key may name an
  /// element of an array, `name[i]` (from 0), and `name[i]_error` is then element i of
  /// `name_error` (the per-slab figures, e.g. `slab_d2[0]`).
  struct Summary
  {
    boost::property_tree::ptree tree;
    std::string path;
    std::string name; ///< a part's key in its parent (children), else empty
    explicit Summary(const std::string &file = "") : path(file)
    {
      if (!path.empty())
        boost::property_tree::read_json(path, tree);
    }
    /// A part of a summary already read (`where` names it in errors, e.g. "FILE: per_width.0").
    Summary(const boost::property_tree::ptree &part, const std::string &where) : tree(part), path(where) {}
    /// Each element of the object or array at `key`, as a Summary named after it; a key that is not
    /// there is an error.
    std::vector<Summary> children(const std::string &key) const
    {
      const auto child = tree.get_child_optional(key);
      if (!child)
        throw std::runtime_error(where() + " has no key '" + key + "'");
      std::vector<Summary> out;
      std::size_t i = 0;
      for (const auto &[name, part] : *child)
        {
          out.emplace_back(part, where() + ": " + key + "." + (name.empty() ? std::to_string(i) : name));
          out.back().name = name.empty() ? std::to_string(i) : name;
          ++i;
        }
      return out;
    }
    bool has(const std::string &key) const { return tree.get_child_optional(key) || text(key); }
    /// The string at `key`; a key that is not there is an error.
    std::string word(const std::string &key) const
    {
      const auto v = text(key);
      if (!v)
        throw std::runtime_error(where() + " has no key '" + key + "'");
      return *v;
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
        throw std::runtime_error(where() + " has no key '" + key + "'");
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
    std::string where() const { return path.empty() ? std::string("summary") : path; }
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
