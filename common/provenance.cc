#include "common/provenance.h"

#include "common/json.h"

#include <ctime>

namespace granscale
{
  namespace
  {
    std::string &stored_command_line()
    {
      static std::string line;
      return line;
    }
  } // namespace

  void set_command_line(int argc, const char *const *argv)
  {
    std::string line;
    for (int i = 0; i < argc; ++i)
      {
        const std::string arg = argv[i];
        const bool plain = !arg.empty() && arg.find_first_of(" \t\"'\\$") == std::string::npos;
        line += (i ? " " : "") + (plain ? arg : "'" + arg + "'");
      }
    stored_command_line() = line;
  }

  const std::string &command_line() { return stored_command_line(); }

  std::string utc_now()
  {
    const std::time_t t = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&t, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
  }

  JsonObject provenance_json()
  {
    const BuildInfo &b = build_info();
    JsonObject j;
    j.set("version", b.version);
    j.set("commit", b.commit);
    j.set("build_type", b.build_type);
    j.set("date", utc_now());
    j.set("command_line", command_line());
    return j;
  }

  std::string build_line()
  {
    const BuildInfo &b = build_info();
    return std::string("granscale ") + b.version + " (commit " + b.commit + ", " + b.build_type + " build)";
  }
} // namespace granscale
