// File helpers: atomic writes (temporary file in the same directory, then
// rename, so a reader or a crash never sees half a file) and directories.
#pragma once

#include <stdexcept>
#include <string>

namespace granscale
{
  /// A file or directory that cannot be written (a path through a file, no space, no permission):
  /// the command line reports it as one line with exit code 2, like bad input.
  class FileSystemError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// Throws FileSystemError when the file cannot be written.
  void write_file_atomically(const std::string &path, const std::string &content);
  /// mkdir -p; throws FileSystemError on failure.
  void make_directories(const std::string &path);
  bool file_exists(const std::string &path);
  /// Claims `dir` (which must exist) as this process's output directory until the process ends, by
  /// an flock on DIR/.granscale.lock, which the system releases however the process ends (kill -9
  /// included): two runs writing into one directory would leave a mix of both, so a second process
  /// that claims it gets FileSystemError naming it.  A directory inside one this process holds
  /// needs no claim of its own (a study's runs).  The lock file stays; it holds nothing.
  void claim_output_directory(const std::string &dir);
  /// Where a particle run in `dir` keeps its checkpoint.
  inline std::string checkpoint_path(const std::string &dir) { return dir + "/checkpoint.bin"; }
} // namespace granscale
