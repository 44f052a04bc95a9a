#include "hil/loop/telemetry_tap.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace adrc::hil {

Doorbell::Doorbell() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
}

Doorbell::~Doorbell() {
  if (fd_ >= 0) ::close(fd_);
}

void Doorbell::signal() noexcept {
  // EAGAIN only when the counter is at its maximum: the consumer is woken anyway.
  (void)::eventfd_write(fd_, 1);
}

void Doorbell::wait(std::chrono::milliseconds timeout) noexcept {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) > 0) {
    eventfd_t value = 0;
    (void)::eventfd_read(fd_, &value);
  }
  sleeping_.store(false, std::memory_order_seq_cst);
}

}  // namespace adrc::hil
