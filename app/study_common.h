// Small pieces every study kind shares (the profile studies, the sweeps, the
// regime map, the cooling gas's instability and the 2D bed), and the names
// their files use (ParameterHandler, Patterns, nan).  Only app/ includes this.
#pragma once

#include "app/input.h"
#include "app/parameter_sections.h"
#include "app/summary_reader.h"
#include "common/interrupt.h"
#include "common/files.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace granscale::app::study_detail
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  /// A figure a study could not measure.
  inline const double nan = std::numeric_limits<double>::quiet_NaN();

  inline std::string three_digits(int k)
  {
    std::ostringstream o;
    o << std::setw(3) << std::setfill('0') << k;
    return o.str();
  }

  /// The mean over the finite values of a set of replicas' figures and its standard error (NaN for
  /// none; the error NaN below 3 values).
  struct Estimate
  {
    double mean = std::numeric_limits<double>::quiet_NaN(), error = std::numeric_limits<double>::quiet_NaN();
    int count = 0; ///< the finite values
  };
  inline Estimate finite_mean_and_error(const std::vector<double> &x)
  {
    Estimate e;
    double sum = 0;
    for (double v : x)
      if (std::isfinite(v))
        {
          sum += v;
          ++e.count;
        }
    if (e.count == 0)
      return e;
    e.mean = sum / e.count;
    if (e.count < 3)
      return e;
    double var = 0, spread = 0;
    for (double v : x)
      if (std::isfinite(v))
        {
          var += (v - e.mean) * (v - e.mean) / (e.count - 1);
          spread = std::max(spread, std::abs(v - e.mean));
        }
    // values equal to rounding (every run parted at the same output) have no scatter, not 1e-16
    e.error = spread <= 1e-12 * std::abs(e.mean) ? 0.0 : std::sqrt(var / e.count);
    return e;
  }

  /// printf's formatting into a string of whatever length it takes (a verdict line quoting a long
  /// message is not cut).
  inline std::string printf_string(const char *format, ...) __attribute__((format(printf, 1, 2)));
  inline std::string printf_string(const char *format, ...)
  {
    va_list args, copy;
    va_start(args, format);
    va_copy(copy, args);
    const int size = std::vsnprintf(nullptr, 0, format, copy);
    va_end(copy);
    std::string text(size > 0 ? std::size_t(size) : 0, '\0');
    if (size > 0)
      std::vsnprintf(&text[0], text.size() + 1, format, args);
    va_end(args);
    return text;
  }

  /// A study file's bad entry: one line naming the file and the entry (exit code 2).
  [[noreturn]] inline void fail_entry(const std::string &file, const std::string &entry, const std::string &what)
  {
    throw InputError(file + ": entry '" + entry + "' " + what);
  }

  /// The non-empty, trimmed items of a `separator`-separated list.
  inline std::vector<std::string> split(const std::string &s, char separator)
  {
    std::vector<std::string> out;
    for (const std::string &item : dealii::Utilities::split_string_list(s, separator))
      if (!item.empty())
        out.push_back(item);
    return out;
  }

  /// "Section/Sub/Entry" = value as .prm text.
  inline std::string prm_setting(const std::string &path, const std::string &value)
  {
    const auto parts = split(path, '/');
    std::string text;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      text += "subsection " + parts[i] + "\n";
    text += "set " + parts.back() + " = " + value + "\n";
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      text += "end\n";
    return text;
  }

  /// `name` relative to the directory of `file` unless absolute; empty if it does not exist.
  inline std::string relative_to(const std::string &file, const std::string &name)
  {
    std::string path = name;
    if (!path.empty() && path[0] != '/')
      {
        const auto slash = file.find_last_of('/');
        path = (slash == std::string::npos ? std::string() : file.substr(0, slash + 1)) + path;
      }
    return file_exists(path) ? path : std::string();
  }

  /// The whole text of a file.
  inline std::string file_text(const std::string &path)
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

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
    bool input = false, stopped = false, files = false;
    try
      {
        work();
      }
    catch (const InputError &e)
      {
        failure = e.what();
        input = true;
      }
    catch (const FileSystemError &e)
      {
        failure = e.what();
        files = true;
      }
    catch (const Interrupted &e)
      {
        failure = e.what();
        stopped = true;
      }
    catch (const std::exception &e)
      {
        failure = e.what();
      }
    if (dealii::Utilities::MPI::max(int(!failure.empty()), MPI_COMM_WORLD) != 0)
      {
        if (input)
          throw InputError(failure);
        if (files)
          throw FileSystemError(failure);
        if (stopped || (failure.empty() && interrupted()))
          throw Interrupted(failure.empty() ? what + " stopped on a signal" : failure);
        throw std::runtime_error(failure.empty() ? what + " failed on another rank" : failure);
      }
  }

  /// After a run of a study's: a SIGTERM or SIGINT ends the study there (the run itself has written
  /// its outputs, marked interrupted), before the next run or the analysis.
  inline void stop_if_interrupted(const std::string &done, const std::string &dir)
  {
    if (!stop_reason().empty())
      throw std::runtime_error(done + " stopped itself (its outputs are in " + dir + "): " + stop_reason());
    if (interrupted())
      throw Interrupted("signal " + std::to_string(interrupt_signal()) + " after " + done + "; its outputs and the " +
                        "runs before it are in " + dir + " (a study starts afresh when run again)");
  }

  /// This rank's share of `tasks` handed out round robin (task t to rank t mod ranks), and the time
  /// its remaining ones will take at the mean of those done so far.
  class RankProgress
  {
  public:
    RankProgress(int tasks, unsigned int rank, unsigned int ranks)
      : mine_(tasks > int(rank) ? (tasks - int(rank) + int(ranks) - 1) / int(ranks) : 0)
    {
    }
    /// Records one task done in `wall` seconds; ", about N s left", or empty after the last.
    std::string done(double wall)
    {
      elapsed_ += wall;
      ++done_;
      if (done_ >= mine_)
        return "";
      std::ostringstream o;
      o << std::fixed << std::setprecision(0) << ", about " << elapsed_ / done_ * (mine_ - done_) << " s left";
      return o.str();
    }

  private:
    int mine_, done_ = 0;
    double elapsed_ = 0;
  };

  /// A study checked without running (`granscale check`): each scene file `text(i)`, i < count, is
  /// written into a scratch directory and read and checked as a run would (InputError naming the
  /// file and the entry); nothing is written to the study's output directory.
  /// A directory of this process under the system's temporary one, removed with what it holds when
  /// the object goes (`granscale check` writes the files it checks there).
  struct ScratchDirectory
  {
    explicit ScratchDirectory(const std::string &name)
      : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid())))
    {
      std::filesystem::create_directories(path);
    }
    ~ScratchDirectory()
    {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
    ScratchDirectory(const ScratchDirectory &) = delete;
    ScratchDirectory &operator=(const ScratchDirectory &) = delete;
    std::filesystem::path path;
  };

  template <class Text>
  void check_scene_texts(int count, Text &&text)
  {
    const ScratchDirectory scratch("granscale_check");
    for (int i = 0; i < count; ++i)
      {
        const std::string input = (scratch.path / ("input_" + std::to_string(i) + ".prm")).string();
        std::ofstream(input) << text(i);
        try
          {
            check_parameter_file(input);
          }
        catch (const InputError &e)
          {
            throw InputError(std::string(e.what()) + " (the scene file of point " + std::to_string(i + 1) +
                             " as the study writes it)");
          }
      }
  }

  /// Every (point, replica) run of a study spread round robin over the MPI ranks: the scene file
  /// `input_text(p, k)` is written to `replica_dir(p, k)`/input.prm and run there, a line is printed
  /// per run (or only per point's last replica with `terse`), and a signal stops the study after the
  /// run it came in.  Every rank calls it; a failure on one rank is a failure on all.
  template <class Dir, class Text>
  void run_replicas(const std::string &study, int points, int replicas, Dir &&replica_dir, Text &&input_text,
                    bool terse = false)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
    const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    const int tasks = points * replicas;
    // every point's scene file is read and checked before any replica runs, so that a bad value at
    // the last point is refused at once, not after the others have run (rank 0 writes them)
    on_all_ranks(
      [&] {
        if (rank != 0)
          return;
        for (int p = 0; p < points; ++p)
          {
            const std::string dir = replica_dir(p, 0);
            make_directories(dir);
            const std::string input = dir + "/input.prm";
            std::ofstream(input) << input_text(p, 0);
            check_parameter_file(input);
          }
      },
      "checking the " + study + " points' scene files");
    RankProgress progress(tasks, rank, ranks);
    on_all_ranks(
      [&] {
        for (int t = int(rank); t < tasks; t += int(ranks))
          {
            const int p = t / replicas, k = t % replicas;
            const std::string dir = replica_dir(p, k);
            make_directories(dir);
            const std::string input = dir + "/input.prm";
            std::ofstream(input) << input_text(p, k);
            const double wall = seconds([&] { run_parameter_file(input, dir); });
            const std::string left = progress.done(wall);
            // progress on stderr (stdout holds the results), with this rank's time left
            if (!terse || k + 1 == replicas)
              std::cerr << "study " << study << ": point " << p + 1 << "/" << points << ", replica " << k + 1 << "/"
                        << replicas << " (rank " << rank << ") done in " << std::fixed << std::setprecision(1)
                        << wall << " s" << left << "\n"
                        << std::defaultfloat << std::flush;
            stop_if_interrupted("point " + std::to_string(p + 1) + ", replica " + std::to_string(k + 1), dir);
          }
      },
      "a " + study + " run");
  }
} // namespace granscale::app::study_detail
