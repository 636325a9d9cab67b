// A minimal writer for the flat summary.json files: an ordered list of keys
// with numbers, strings, booleans or arrays of numbers or of strings.  Non-finite numbers
// are written as null (JSON has no NaN).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace granscale
{
  /// The shortest text that reads back as exactly x (0.05, not 0.050000000000000003), as summary.json
  /// and the scene files granscale writes hold numbers.
  std::string shortest_text(double x);

  class JsonObject
  {
  public:
    using Value =
      std::variant<double, std::int64_t, std::string, bool, std::vector<double>, std::vector<std::string>, JsonObject>;

    void set(const std::string &key, double value) { put(key, value); }
    void set(const std::string &key, int value) { put(key, std::int64_t(value)); }
    void set(const std::string &key, std::int64_t value) { put(key, value); }
    void set(const std::string &key, std::uint64_t value) { put(key, static_cast<std::int64_t>(value)); }
    void set(const std::string &key, const std::string &value) { put(key, value); }
    void set(const std::string &key, const char *value) { put(key, std::string(value)); }
    void set(const std::string &key, bool value) { put(key, value); }
    void set(const std::string &key, const std::vector<double> &value) { put(key, value); }
    void set(const std::string &key, const std::vector<std::string> &value) { put(key, value); }
    void set(const std::string &key, const JsonObject &value) { put(key, value); }

    std::string str(int indent = 0) const;
    /// Numeric value of `key` (integers and booleans converted); NaN if absent or not a number.
    double number(const std::string &key) const;
    /// String value of `key`; empty if absent.
    std::string text(const std::string &key) const;
    /// Numeric array of `key`; empty if absent or not an array of numbers.
    std::vector<double> numbers(const std::string &key) const;
    /// Write atomically (temporary file, then rename), with the run's provenance (common/provenance.h)
    /// as the last entry, `provenance`.
    void write(const std::string &path) const;

  private:
    void put(const std::string &key, Value value);
    std::vector<std::pair<std::string, Value>> entries_;
  };
} // namespace granscale
