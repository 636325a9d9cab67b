// File helpers: atomic writes (temporary file in the same directory, then
// rename, so a reader or a crash never sees half a file) and directories.
#pragma once

#include <string>

namespace granscale
{
  void write_file_atomically(const std::string &path, const std::string &content);
  /// mkdir -p; throws std::runtime_error on failure.
  void make_directories(const std::string &path);
  bool file_exists(const std::string &path);
} // namespace granscale
