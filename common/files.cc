#include "common/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace granscale
{
  void write_file_atomically(const std::string &path, const std::string &content)
  {
    const std::string tmp = path + ".tmp";
    // a failed write (a full disk, a file-size limit) or rename leaves no temporary file behind
    errno = 0;
    const auto fail = [&](const std::string &what) {
      const std::string reason = errno != 0 ? std::strerror(errno) : "no reason given";
      std::remove(tmp.c_str());
      throw FileSystemError(what + " (" + reason + ")");
    };
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        fail("cannot write " + tmp);
      out << content;
      out.flush();
      if (!out)
        fail("error while writing " + tmp);
      out.close();
      if (!out)
        fail("error while closing " + tmp);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      fail("cannot rename " + tmp + " to " + path);
  }

  namespace
  {
    /// The directories this process holds, with the descriptors of their locks (open until it ends).
    std::vector<std::pair<std::filesystem::path, int>> &held_directories()
    {
      static std::vector<std::pair<std::filesystem::path, int>> held;
      return held;
    }
  } // namespace

  void claim_output_directory(const std::string &dir)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path path = fs::weakly_canonical(fs::path(dir), ec);
    if (ec)
      path = fs::absolute(fs::path(dir));
    for (const auto &[held, fd] : held_directories())
      if (std::mismatch(held.begin(), held.end(), path.begin(), path.end()).first == held.end())
        return; // the directory or one it lies in is this process's already
    const std::string lock = (path / ".granscale.lock").string();
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw FileSystemError("cannot create " + lock + " (" + std::strerror(errno) + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
      {
        ::close(fd);
        throw FileSystemError("the output directory " + dir + " is in use by another granscale run (it holds " + lock +
                              "); wait for it or give another --output");
      }
    held_directories().emplace_back(path, fd);
  }

  void make_directories(const std::string &path)
  {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec)
      throw FileSystemError("cannot create directory " + path + ": " + ec.message());
  }

  bool file_exists(const std::string &path) { return std::filesystem::exists(path); }
} // namespace granscale
