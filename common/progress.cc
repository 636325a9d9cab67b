#include "common/progress.h"

#include <unistd.h>

#include <cmath>

namespace granscale
{
  Progress::Progress(std::string label, double interval, bool quiet)
    : label_(std::move(label))
    , interval_(interval)
    , quiet_(quiet)
    , terminal_(isatty(fileno(stderr)))
    , start_(std::chrono::steady_clock::now())
    , last_(start_)
  {}

  double Progress::elapsed() const
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  void Progress::update(double fraction, const std::string &status)
  {
    if (quiet_)
      return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (terminal_ ? 0.2 : interval_))
      return;
    last_ = now;
    const double spent = elapsed();
    const double left = fraction > 1e-9 ? spent * (1.0 - fraction) / fraction : NAN;
    char eta[32];
    if (std::isfinite(left))
      std::snprintf(eta, sizeof eta, "%.0f s left", left);
    else
      std::snprintf(eta, sizeof eta, "time left unknown");
    if (terminal_)
      std::fprintf(stderr, "\r\033[K%s %5.1f%% | %s | %s", label_.c_str(), 100.0 * fraction, status.c_str(), eta);
    else
      std::fprintf(stderr, "%s %5.1f%% | %s | %s\n", label_.c_str(), 100.0 * fraction, status.c_str(), eta);
    std::fflush(stderr);
    printed_ = true;
  }

  void Progress::finish(const std::string &status)
  {
    if (quiet_)
      return;
    if (terminal_ && printed_)
      std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s done in %.1f s | %s\n", label_.c_str(), elapsed(), status.c_str());
  }
} // namespace granscale
