// SIGINT / SIGTERM / SIGHUP for every program of the project, without an asynchronous handler:
// the constructor blocks them in the calling thread (every thread created after it inherits the
// mask) and opens a signalfd on them, so that they are only ever taken here, by wait() or by a
// poll() on fd() in the main thread, which then stops its threads the ordinary way. An RT loop is
// thus never interrupted by a handler. Create it in main() before any thread. Not RT-safe.
#pragma once

#include <signal.h>

#include <chrono>
#include <optional>

namespace adrc::rt {

class StopSignals {
 public:
  StopSignals();   // blocks SIGINT, SIGTERM, SIGHUP in this thread; throws std::system_error
  ~StopSignals();  // restores the previous mask (a signal still pending is then delivered)
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The next of those signals, waiting up to `timeout` (0: do not wait); nullopt if none came.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // A stop was asked for: a signal is pending or was taken by wait(). For loops that poll.
  bool requested();
  // The signalfd, readable while a signal is pending: for a poll() next to other descriptors.
  int fd() const noexcept { return fd_; }

  // "SIGINT", "SIGTERM", "SIGHUP".
  static const char* name(int signo) noexcept;

 private:
  sigset_t set_{};
  sigset_t previous_{};
  int fd_ = -1;
  std::optional<int> taken_;
};

}  // namespace adrc::rt
