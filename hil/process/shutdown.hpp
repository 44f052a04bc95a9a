// SIGINT / SIGTERM / SIGHUP for the HIL processes, without an asynchronous handler: the
// constructor blocks them in the calling thread, and every thread created after it inherits the
// mask, so they are only ever taken by wait() (sigtimedwait) in the main thread, which then stops
// the RT thread the ordinary way. An RT loop is thus never interrupted by a handler. Create it in
// main() before any thread. Not RT-safe.
#pragma once

#include <signal.h>

#include <chrono>
#include <optional>

namespace adrc::hil {

class ShutdownSignals {
 public:
  ShutdownSignals();   // blocks SIGINT, SIGTERM, SIGHUP in this thread
  ~ShutdownSignals();  // restores the previous mask (a pending signal is then delivered)
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  // The next of those signals, waiting up to `timeout`; nullopt if none came.
  std::optional<int> wait(std::chrono::milliseconds timeout);

  // "SIGINT", "SIGTERM", "SIGHUP".
  static const char* name(int signo) noexcept;

 private:
  sigset_t set_{};
  sigset_t previous_{};
};

}  // namespace adrc::hil
