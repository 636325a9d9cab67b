// Small pieces the two families of studies share (app/study.cc: profiles
// against the 1D continuum; app/study_sweep.cc: scene sweeps against theory
// and the 0D continuum).  Only app/ includes this.
#pragma once

#include "app/input.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace granscale::app::study_detail
{
  inline std::string three_digits(int k)
  {
    std::ostringstream o;
    o << std::setw(3) << std::setfill('0') << k;
    return o.str();
  }

  inline std::string format(double x)
  {
    std::ostringstream o;
    o << x;
    return o.str();
  }

  /// A run's summary.json, read back; numbers that are null or absent are NaN.
  struct Summary
  {
    boost::property_tree::ptree tree;
    std::string path;
    explicit Summary(const std::string &file = "") : path(file)
    {
      if (!path.empty())
        boost::property_tree::read_json(path, tree);
    }
    /// The number at `key`, NaN if there is none (for keys a summary may leave out, such as the
    /// error of a quantity that has none).
    double optional_number(const std::string &key) const
    {
      return tree.get_optional<std::string>(key) ? number(key) : std::numeric_limits<double>::quiet_NaN();
    }
    /// The number at `key`; NaN for a JSON null (how summaries write a value that is not finite).
    /// A key that is not there is an error: a misspelled or renamed key must not read as NaN.
    double number(const std::string &key) const
    {
      const auto v = tree.get_optional<std::string>(key);
      if (!v)
        throw std::runtime_error((path.empty() ? std::string("summary") : path) + " has no key '" + key + "'");
      if (*v == "null")
        return std::numeric_limits<double>::quiet_NaN();
      try
        {
          return std::stod(*v);
        }
      catch (const std::exception &)
        {
          return std::numeric_limits<double>::quiet_NaN();
        }
    }
  };

  template <class F>
  double seconds(F &&f)
  {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// Run `work` on every rank, then agree: if it threw on any rank, every rank throws (so that
  /// no rank waits forever for one that failed).
  /// Bad input keeps its kind (InputError, exit code 2) on the rank that found it.
  template <class F>
  void on_all_ranks(F &&work, const std::string &what)
  {
    std::string failure;
    bool input = false;
    try
      {
        work();
      }
    catch (const InputError &e)
      {
        failure = e.what();
        input = true;
      }
    catch (const std::exception &e)
      {
        failure = e.what();
      }
    if (dealii::Utilities::MPI::max(int(!failure.empty()), MPI_COMM_WORLD) != 0)
      {
        if (input)
          throw InputError(failure);
        throw std::runtime_error(failure.empty() ? what + " failed on another rank" : failure);
      }
  }
} // namespace granscale::app::study_detail
