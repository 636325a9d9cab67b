// What every scene's checkpoint shares: it begins with the hash of the set-up it belongs to (the
// settings that must match for a restart, common/binary_io.h text_hash), it ends with a checksum of
// everything before it (text_hash of the bytes), it is written to a temporary file and renamed into
// place (common/files.h), and a restart refuses a checkpoint of another set-up, or one whose bytes
// are not the ones written (cut short, altered, of a format before the checksum), with a message
// that names it.  The scenes put and get their own state in between.
#pragma once

#include "common/binary_io.h"
#include "common/files.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>

namespace granscale::scenes
{
  /// A checkpoint being written: `put` values and vectors after the set-up's hash, then `write`.
  class CheckpointWriter
  {
  public:
    explicit CheckpointWriter(std::uint64_t set_up) { put(set_up); }
    std::ostream &stream() { return out_; }
    /// Into DIR's checkpoint path, atomically, with the checksum appended.
    void write(const std::string &dir) const
    {
      std::string bytes = out_.str();
      const std::uint64_t sum = text_hash(bytes);
      bytes.append(reinterpret_cast<const char *>(&sum), sizeof sum);
      write_file_atomically(checkpoint_path(dir), bytes);
    }

  private:
    std::ostringstream out_{std::ios::binary};

  public:
    BinaryWriter put{out_};
  };

  /// A checkpoint being read: opened, its checksum and its set-up checked; then `get` what was put.
  /// std::runtime_error naming the path if it cannot be opened, is corrupt, or belongs to another
  /// set-up (`what_differs` says what the hash covers).
  class CheckpointReader
  {
  public:
    CheckpointReader(const std::string &path, std::uint64_t set_up, const std::string &what_differs)
      : in_(verified_bytes(path), std::ios::binary)
    {
      std::uint64_t h = 0;
      in_.read(reinterpret_cast<char *>(&h), sizeof h);
      if (!in_ || h != set_up)
        throw std::runtime_error("checkpoint " + path + " belongs to a different set-up (" + what_differs +
                                 " differ)");
    }
    std::istream &stream() { return in_; }

  private:
    /// The file's bytes without the checksum, once the checksum holds.
    static std::string verified_bytes(const std::string &path)
    {
      std::error_code ec;
      if (std::filesystem::is_directory(path, ec))
        throw std::runtime_error("checkpoint " + path + " is a directory, not a checkpoint file (DIR/checkpoint.bin)");
      std::ifstream file(path, std::ios::binary);
      if (!file)
        throw std::runtime_error("cannot open checkpoint " + path);
      std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
      std::uint64_t sum = 0;
      const bool long_enough = bytes.size() >= 2 * sizeof sum;
      if (long_enough)
        {
          std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
          bytes.resize(bytes.size() - sizeof sum);
        }
      if (!long_enough || text_hash(bytes) != sum)
        throw std::runtime_error("checkpoint " + path + " is corrupt: its checksum does not match its bytes (cut "
                                 "short, altered, or written by a version before checksums)");
      return bytes;
    }

    std::istringstream in_;

  public:
    BinaryReader get{in_};
  };

  /// Runs `load`, which reads the checkpoint at `path`: whatever is wrong with the file (a
  /// directory, cut short, altered, of another set-up, or holding a state no run reaches) is bad
  /// input of entry 'Run/Restart from' (std::invalid_argument: one line naming it, exit code 2).
  template <class Load>
  void load_restart(const std::string &path, Load &&load)
  {
    try
      {
        load();
      }
    catch (const std::invalid_argument &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        const std::string what = e.what();
        throw std::invalid_argument("entry 'Run/Restart from': " + what +
                                    (what.find(path) == std::string::npos ? " (" + path + ")" : std::string()));
      }
  }
} // namespace granscale::scenes
