#include "common/interrupt.h"

#include <csignal>

namespace
{
  volatile std::sig_atomic_t caught = 0;
  std::string own_reason;
} // namespace

extern "C" void granscale_on_interrupt(int signal) { caught = signal; }

namespace granscale
{
  void install_interrupt_handlers()
  {
    struct sigaction action = {};
    action.sa_handler = granscale_on_interrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND; // the second signal kills
    sigaction(SIGTERM, &action, nullptr);
    sigaction(SIGINT, &action, nullptr);
  }

  int interrupt_signal() { return caught; }

  void request_stop(const std::string &reason)
  {
    if (own_reason.empty())
      own_reason = reason;
  }

  const std::string &stop_reason() { return own_reason; }
} // namespace granscale
