#include "common/hdf5_file.h"

#include "common/units.h"

#include "common/provenance.h"

#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace granscale
{
  namespace
  {
    void check(herr_t status, const std::string &what)
    {
      if (status < 0)
        throw std::runtime_error("HDF5 error: " + what);
    }
  } // namespace

  Hdf5File::Hdf5File(const std::string &path)
    : path_(path)
    , tmp_path_(path + ".tmp")
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors become exceptions below
    file_ = H5Fcreate(tmp_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0)
      throw std::runtime_error("cannot create HDF5 file " + tmp_path_);
    // every file written carries where it comes from
    const BuildInfo &b = build_info();
    attribute("/", "granscale_version", std::string(b.version));
    attribute("/", "granscale_commit", std::string(b.commit));
    attribute("/", "granscale_build_type", std::string(b.build_type));
    attribute("/", "granscale_date", utc_now());
    attribute("/", "granscale_command_line", command_line());
  }

  Hdf5File::~Hdf5File()
  {
    if (file_ >= 0)
      {
        H5Fclose(file_);
        std::remove(tmp_path_.c_str());
      }
  }

  void Hdf5File::write_raw(const std::string &dataset, const void *data, std::int64_t type, int rank,
                           const unsigned long long *dims)
  {
    std::vector<hsize_t> d(dims, dims + rank);
    hsize_t count = 1;
    for (hsize_t x : d)
      count *= x;
    const hid_t space = H5Screate_simple(rank, d.data(), nullptr);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t set = H5Dcreate2(file_, dataset.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    if (set < 0)
      {
        H5Sclose(space);
        throw std::runtime_error("cannot create dataset " + dataset + " in " + path_);
      }
    if (count > 0)
      check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + dataset);
    H5Dclose(set);
    H5Sclose(space);
    if (const char *units = dataset_units(dataset))
      attribute(dataset, "units", std::string(units));
    else if (std::getenv("GRANSCALE_STRICT_UNITS"))
      // the test suite's check that every dataset it makes granscale write has its units
      // (tests/CMakeLists.txt sets the variable for every test)
      throw std::logic_error("dataset " + dataset + " has no units in common/units.cc");
  }

  void Hdf5File::write(const std::string &dataset, const std::vector<double> &values)
  {
    const unsigned long long dims[1] = {values.size()};
    write_raw(dataset, values.data(), H5T_NATIVE_DOUBLE, 1, dims);
  }

  void Hdf5File::write(const std::string &dataset, const std::vector<double> &values, std::size_t rows,
                       std::size_t cols)
  {
    if (rows * cols != values.size())
      throw std::invalid_argument("dataset " + dataset + ": size does not match its shape");
    const unsigned long long dims[2] = {rows, cols};
    write_raw(dataset, values.data(), H5T_NATIVE_DOUBLE, 2, dims);
  }

  void Hdf5File::write(const std::string &dataset, const std::vector<double> &values, const std::vector<std::size_t> &shape)
  {
    std::vector<unsigned long long> dims(shape.begin(), shape.end());
    std::size_t count = 1;
    for (std::size_t d : shape)
      count *= d;
    if (shape.empty() || count != values.size())
      throw std::invalid_argument("dataset " + dataset + ": size does not match its shape");
    write_raw(dataset, values.data(), H5T_NATIVE_DOUBLE, int(dims.size()), dims.data());
  }

  void Hdf5File::write(const std::string &dataset, const std::vector<std::int64_t> &values)
  {
    const unsigned long long dims[1] = {values.size()};
    write_raw(dataset, values.data(), H5T_NATIVE_INT64, 1, dims);
  }

  void Hdf5File::write(const std::string &dataset, const std::vector<std::int64_t> &values, std::size_t rows,
                       std::size_t cols)
  {
    if (rows * cols != values.size())
      throw std::invalid_argument("dataset " + dataset + ": size does not match its shape");
    const unsigned long long dims[2] = {rows, cols};
    write_raw(dataset, values.data(), H5T_NATIVE_INT64, 2, dims);
  }

  namespace
  {
    template <class Writer>
    void with_attribute(hid_t file, const std::string &object, const std::string &name, hid_t type, hid_t space,
                        Writer writer)
    {
      const hid_t obj = H5Oopen(file, object.c_str(), H5P_DEFAULT);
      if (obj < 0)
        throw std::runtime_error("HDF5: no object " + object + " for attribute " + name);
      const hid_t attr = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
      if (attr < 0)
        {
          H5Oclose(obj);
          throw std::runtime_error("HDF5: cannot create attribute " + name + " on " + object);
        }
      writer(attr);
      H5Aclose(attr);
      H5Oclose(obj);
    }
  } // namespace

  void Hdf5File::attribute(const std::string &object, const std::string &name, double value)
  {
    const hid_t space = H5Screate(H5S_SCALAR);
    with_attribute(file_, object, name, H5T_NATIVE_DOUBLE, space,
                   [&](hid_t a) { check(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), name); });
    H5Sclose(space);
  }

  void Hdf5File::attribute(const std::string &object, const std::string &name, std::int64_t value)
  {
    const hid_t space = H5Screate(H5S_SCALAR);
    with_attribute(file_, object, name, H5T_NATIVE_INT64, space,
                   [&](hid_t a) { check(H5Awrite(a, H5T_NATIVE_INT64, &value), name); });
    H5Sclose(space);
  }

  void Hdf5File::attribute(const std::string &object, const std::string &name, const std::string &value)
  {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
    with_attribute(file_, object, name, type, space,
                   [&](hid_t a) { check(H5Awrite(a, type, value.c_str()), name); });
    H5Tclose(type);
    H5Sclose(space);
  }

  void Hdf5File::close()
  {
    if (file_ < 0)
      return;
    check(H5Fclose(file_), "closing " + tmp_path_);
    file_ = -1;
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp_path_ + " to " + path_);
  }

  Hdf5Reader::Hdf5Reader(const std::string &path)
    : path_(path)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0)
      throw std::runtime_error("cannot open HDF5 file " + path);
  }

  Hdf5Reader::~Hdf5Reader()
  {
    if (file_ >= 0)
      H5Fclose(file_);
  }

  bool Hdf5Reader::exists(const std::string &object) const
  {
    // check every link on the way, as H5Lexists requires
    std::size_t pos = 0;
    while (true)
      {
        pos = object.find('/', pos + 1);
        const std::string part = object.substr(0, pos);
        if (!part.empty() && part != "/" && H5Lexists(file_, part.c_str(), H5P_DEFAULT) <= 0)
          return false;
        if (pos == std::string::npos)
          return true;
      }
  }

  std::vector<std::size_t> Hdf5Reader::shape(const std::string &dataset) const
  {
    const hid_t set = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
    if (set < 0)
      throw std::runtime_error("HDF5: no dataset " + dataset + " in " + path_);
    const hid_t space = H5Dget_space(set);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(rank > 0 ? rank : 0);
    if (rank > 0)
      H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(set);
    return std::vector<std::size_t>(dims.begin(), dims.end());
  }

  std::vector<double> Hdf5Reader::read(const std::string &dataset) const
  {
    std::size_t size = 1;
    for (std::size_t d : shape(dataset))
      size *= d;
    std::vector<double> values(size);
    const hid_t set = H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT);
    if (size > 0)
      check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            "reading " + dataset + " from " + path_);
    H5Dclose(set);
    return values;
  }

  double Hdf5Reader::attribute(const std::string &object, const std::string &name) const
  {
    const hid_t attr = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0)
      throw std::runtime_error("HDF5: no attribute " + name + " on " + object + " in " + path_);
    double value = 0;
    const herr_t status = H5Aread(attr, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(attr);
    check(status, "reading attribute " + name + " of " + object);
    return value;
  }

  std::string Hdf5Reader::text_attribute(const std::string &object, const std::string &name) const
  {
    const hid_t attr = H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0)
      throw std::runtime_error("HDF5: no attribute " + name + " on " + object + " in " + path_);
    const hid_t type = H5Aget_type(attr);
    const bool text = H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) == 0;
    std::string value(text ? H5Tget_size(type) : 0, '\0');
    const herr_t status = text ? H5Aread(attr, type, value.data()) : -1;
    H5Tclose(type);
    H5Aclose(attr);
    check(status, "reading the text attribute " + name + " of " + object);
    value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
    return value;
  }
} // namespace granscale
