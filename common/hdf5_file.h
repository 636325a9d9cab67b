// A thin RAII wrapper over the HDF5 C API for what granscale writes (and reads back):
// double datasets of any rank and integer datasets of rank 1 or 2 addressed by path (groups are
// created on the way), and scalar attributes.  Files are written to a
// temporary name and renamed on close(), so a crashed run never leaves a
// truncated file under the final name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace granscale
{
  class Hdf5File
  {
  public:
    /// Create (truncate) `path`.
    explicit Hdf5File(const std::string &path);
    ~Hdf5File();
    Hdf5File(const Hdf5File &) = delete;
    Hdf5File &operator=(const Hdf5File &) = delete;

    /// 1-D dataset of doubles.
    void write(const std::string &dataset, const std::vector<double> &values);
    /// 2-D dataset (rows x cols, row major) of doubles.
    void write(const std::string &dataset, const std::vector<double> &values, std::size_t rows, std::size_t cols);
    /// Dataset of doubles of any rank (`shape`, row major; its product the number of values).
    void write(const std::string &dataset, const std::vector<double> &values, const std::vector<std::size_t> &shape);
    /// 1-D dataset of 64-bit integers.
    void write(const std::string &dataset, const std::vector<std::int64_t> &values);
    /// 2-D dataset (rows x cols, row major) of 64-bit integers.
    void write(const std::string &dataset, const std::vector<std::int64_t> &values, std::size_t rows, std::size_t cols);

    /// Attributes on an existing object (group or dataset) or on "/".
    void attribute(const std::string &object, const std::string &name, double value);
    void attribute(const std::string &object, const std::string &name, std::int64_t value);
    void attribute(const std::string &object, const std::string &name, const std::string &value);

    /// The file's final name (it is written under a temporary one until close()).
    const std::string &path() const { return path_; }

    /// Flush, close and move the file to its final name.
    void close();

  private:
    void write_raw(const std::string &dataset, const void *data, std::int64_t type, int rank,
                   const unsigned long long *dims);
    std::string path_, tmp_path_;
    std::int64_t file_ = -1;
  };

  /// Reading back what Hdf5File wrote (the studies combine replicas from their files).
  class Hdf5Reader
  {
  public:
    /// Open `path` read-only; std::runtime_error if it cannot be opened.
    explicit Hdf5Reader(const std::string &path);
    ~Hdf5Reader();
    Hdf5Reader(const Hdf5Reader &) = delete;
    Hdf5Reader &operator=(const Hdf5Reader &) = delete;

    bool exists(const std::string &object) const;
    /// Shape of a dataset (one entry per rank).
    std::vector<std::size_t> shape(const std::string &dataset) const;
    /// All values of a dataset of any rank, row major, converted to double.
    std::vector<double> read(const std::string &dataset) const;
    /// A numeric scalar attribute.
    double attribute(const std::string &object, const std::string &name) const;
    /// A string attribute (fixed-length, as Hdf5File writes them).
    std::string text_attribute(const std::string &object, const std::string &name) const;

  private:
    std::string path_;
    std::int64_t file_ = -1;
  };
} // namespace granscale
