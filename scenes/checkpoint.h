// What every scene's checkpoint shares: it begins with the hash of the set-up it belongs to (the
// settings that must match for a restart, common/binary_io.h text_hash), it is written to a
// temporary file and renamed into place (common/files.h), and a restart refuses a checkpoint of
// another set-up with a message that names it.  The scenes put and get their own state in between.
#pragma once

#include "common/binary_io.h"
#include "common/files.h"

#include <cstdint>
#include <fstream>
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
    /// Into DIR's checkpoint path, atomically.
    void write(const std::string &dir) const { write_file_atomically(checkpoint_path(dir), out_.str()); }

  private:
    std::ostringstream out_{std::ios::binary};

  public:
    BinaryWriter put{out_};
  };

  /// A checkpoint being read: opened and its set-up checked; then `get` what was put.
  /// std::runtime_error naming the path if it cannot be opened or belongs to another set-up
  /// (`what_differs` says what the hash covers).
  class CheckpointReader
  {
  public:
    CheckpointReader(const std::string &path, std::uint64_t set_up, const std::string &what_differs)
      : in_(path, std::ios::binary)
    {
      if (!in_)
        throw std::runtime_error("cannot open checkpoint " + path);
      std::uint64_t h = 0;
      in_.read(reinterpret_cast<char *>(&h), sizeof h);
      if (!in_ || h != set_up)
        throw std::runtime_error("checkpoint " + path + " belongs to a different set-up (" + what_differs +
                                 " differ)");
    }
    std::istream &stream() { return in_; }

  private:
    std::ifstream in_;

  public:
    BinaryReader get{in_};
  };
} // namespace granscale::scenes
