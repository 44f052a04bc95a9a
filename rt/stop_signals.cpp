#include "rt/stop_signals.hpp"

#include <poll.h>
#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace adrc::rt {

StopSignals::StopSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  fd_ = ::signalfd(-1, &set_, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd_ < 0) {
    const int err = errno;
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
    throw std::system_error(err, std::system_category(), "signalfd");
  }
}

StopSignals::~StopSignals() {
  ::close(fd_);
  pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
}

std::optional<int> StopSignals::wait(std::chrono::milliseconds timeout) {
  const int ms = timeout.count() < 0 ? 0 : static_cast<int>(timeout.count());
  pollfd p{fd_, POLLIN, 0};
  for (;;) {
    const int n = ::poll(&p, 1, ms);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    signalfd_siginfo info{};
    const ssize_t got = ::read(fd_, &info, sizeof info);
    if (got != static_cast<ssize_t>(sizeof info)) {
      if (got < 0 && errno == EINTR) continue;
      return std::nullopt;  // EAGAIN: taken by someone else meanwhile
    }
    taken_ = static_cast<int>(info.ssi_signo);
    return taken_;
  }
}

bool StopSignals::requested() {
  if (taken_) return true;
  return wait(std::chrono::milliseconds(0)).has_value();
}

const char* StopSignals::name(int signo) noexcept {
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

}  // namespace adrc::rt
