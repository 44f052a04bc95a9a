#include "hil/process/shutdown.hpp"

#include <pthread.h>

#include <cerrno>
#include <ctime>

namespace adrc::hil {

ShutdownSignals::ShutdownSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set_, &previous_);
}

ShutdownSignals::~ShutdownSignals() {
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

std::optional<int> ShutdownSignals::wait(std::chrono::milliseconds timeout) {
  const auto ms = timeout.count() < 0 ? 0 : timeout.count();
  const timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * 1'000'000)};
  for (;;) {
    const int s = sigtimedwait(&set_, nullptr, &ts);
    if (s > 0) return s;
    if (errno == EINTR) continue;
    return std::nullopt;  // EAGAIN: timeout
  }
}

const char* ShutdownSignals::name(int signo) noexcept {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
  }
  return "signal";
}

}  // namespace adrc::hil
