#include "common/json.h"

#include "common/files.h"
#include "common/provenance.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace granscale
{
  std::string shortest_text(double x)
  {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    return std::string(buffer, end);
  }

  namespace
  {
    /// A JSON number: null where it is not finite (JSON has no NaN).
    std::string format_number(double x) { return std::isfinite(x) ? shortest_text(x) : "null"; }
    std::string quoted(const std::string &s)
    {
      std::string out = "\"";
      for (char c : s)
        {
          switch (c)
            {
              case '"':
                out += "\\\"";
                break;
              case '\\':
                out += "\\\\";
                break;
              case '\n':
                out += "\\n";
                break;
              case '\t':
                out += "\\t";
                break;
              default:
                if (static_cast<unsigned char>(c) < 0x20)
                  {
                    char b[8];
                    std::snprintf(b, sizeof b, "\\u%04x", c);
                    out += b;
                  }
                else
                  out += c;
            }
        }
      return out + "\"";
    }
  } // namespace

  void JsonObject::put(const std::string &key, Value value)
  {
    for (auto &entry : entries_)
      if (entry.first == key)
        {
          entry.second = std::move(value);
          return;
        }
    entries_.emplace_back(key, std::move(value));
  }

  std::string JsonObject::str(int indent) const
  {
    const std::string pad(indent + 2, ' ');
    std::ostringstream out;
    out << "{\n";
    for (std::size_t e = 0; e < entries_.size(); ++e)
      {
        out << pad << quoted(entries_[e].first) << ": ";
        const Value &v = entries_[e].second;
        if (auto d = std::get_if<double>(&v))
          out << format_number(*d);
        else if (auto i = std::get_if<std::int64_t>(&v))
          out << *i;
        else if (auto s = std::get_if<std::string>(&v))
          out << quoted(*s);
        else if (auto b = std::get_if<bool>(&v))
          out << (*b ? "true" : "false");
        else if (auto a = std::get_if<std::vector<double>>(&v))
          {
            out << "[";
            for (std::size_t k = 0; k < a->size(); ++k)
              out << (k ? ", " : "") << format_number((*a)[k]);
            out << "]";
          }
        else if (auto a = std::get_if<std::vector<std::string>>(&v))
          {
            out << "[";
            for (std::size_t k = 0; k < a->size(); ++k)
              out << (k ? ", " : "") << quoted((*a)[k]);
            out << "]";
          }
        else if (auto o = std::get_if<JsonObject>(&v))
          out << o->str(indent + 2);
        out << (e + 1 < entries_.size() ? ",\n" : "\n");
      }
    out << std::string(indent, ' ') << "}";
    return out.str();
  }

  double JsonObject::number(const std::string &key) const
  {
    for (const auto &entry : entries_)
      if (entry.first == key)
        {
          if (auto d = std::get_if<double>(&entry.second))
            return *d;
          if (auto i = std::get_if<std::int64_t>(&entry.second))
            return static_cast<double>(*i);
          if (auto b = std::get_if<bool>(&entry.second))
            return *b ? 1.0 : 0.0;
        }
    return std::nan("");
  }

  std::string JsonObject::text(const std::string &key) const
  {
    for (const auto &entry : entries_)
      if (entry.first == key)
        if (auto s = std::get_if<std::string>(&entry.second))
          return *s;
    return {};
  }

  std::vector<double> JsonObject::numbers(const std::string &key) const
  {
    for (const auto &entry : entries_)
      if (entry.first == key)
        if (auto v = std::get_if<std::vector<double>>(&entry.second))
          return *v;
    return {};
  }

  void JsonObject::write(const std::string &path) const
  {
    // every file written carries where it comes from, as its last entry
    JsonObject with = *this;
    with.set("provenance", provenance_json());
    write_file_atomically(path, with.str() + "\n");
  }
} // namespace granscale
