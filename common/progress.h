// Progress of long runs: one self-updating line on a terminal, plain
// periodic log lines otherwise (log files, CI).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace granscale
{
  class Progress
  {
  public:
    /// `interval` seconds between plain log lines; `quiet` silences everything.
    explicit Progress(std::string label, double interval = 10.0, bool quiet = false);
    /// fraction in [0, 1]; `status` is free text (simulated time, rates).
    void update(double fraction, const std::string &status);
    void finish(const std::string &status);
    double elapsed() const;

  private:
    std::string label_;
    double interval_;
    bool quiet_, terminal_;
    std::chrono::steady_clock::time_point start_, last_;
    bool printed_ = false;
  };
} // namespace granscale
