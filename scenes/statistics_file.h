// A particle run's statistics file, DIR/statistics.txt, written as the run goes (as ASPECT's
// `statistics` and LAMMPS's thermo output are): a header that numbers and describes the columns,
// then one line per sample window, flushed at least once a wall second, so that a long run can be
// watched (`tail -f`) and plotted (gnuplot, numpy.loadtxt) while it runs.  A run continued from a
// checkpoint keeps the lines up to the checkpoint's time and appends after them, so the file of a
// continued run is the file of the uninterrupted one.  Formats: docs/outputs.md.
#pragma once

#include "common/files.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace granscale::scenes
{
  class StatisticsFile
  {
  public:
    using Columns = std::vector<std::pair<std::string, std::string>>; ///< name, description (with units)

    /// A fresh file in `dir`, or, for a run continued from the checkpoint `restart_from` (empty: a
    /// fresh run) at `restart_time`, one that starts with the lines up to that time of the
    /// statistics file beside the checkpoint (if there is one).
    StatisticsFile(const std::string &dir, const Columns &columns, const std::string &restart_from = "",
                   double restart_time = 0.0)
      : path_(dir + "/statistics.txt")
      , columns_(columns.size())
    {
      make_directories(dir);
      std::ostringstream header;
      for (std::size_t c = 0; c < columns.size(); ++c)
        header << "# " << c + 1 << ": " << columns[c].first << " (" << columns[c].second << ")\n";
      std::string kept = header.str();
      if (!restart_from.empty())
        {
          std::ifstream in(std::filesystem::path(restart_from).replace_filename("statistics.txt"));
          std::string line;
          while (std::getline(in, line))
            if (!line.empty() && line[0] != '#' && std::strtod(line.c_str(), nullptr) <= restart_time * (1 + 1e-12))
              kept += line + "\n";
        }
      write_file_atomically(path_, kept);
      file_ = std::fopen(path_.c_str(), "a");
      if (!file_)
        throw FileSystemError("cannot write " + path_);
    }
    StatisticsFile(const StatisticsFile &) = delete;
    StatisticsFile &operator=(const StatisticsFile &) = delete;
    ~StatisticsFile()
    {
      if (file_)
        std::fclose(file_);
    }

    /// One line: the values in the columns' order.
    void add(const std::vector<double> &values)
    {
      for (std::size_t c = 0; c < values.size() && c < columns_; ++c)
        std::fprintf(file_, c ? " %.10g" : "%.10g", values[c]);
      std::fputc('\n', file_);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_flush_ >= std::chrono::seconds(1))
        {
          std::fflush(file_);
          last_flush_ = now;
        }
    }
    /// Everything written so far on disk.
    void flush() { std::fflush(file_); }

  private:
    std::string path_;
    std::size_t columns_;
    std::FILE *file_ = nullptr;
    std::chrono::steady_clock::time_point last_flush_{};
  };
} // namespace granscale::scenes
