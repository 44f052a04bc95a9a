#include "apps/hil-fault/bus_forwarder.hpp"

#include <poll.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <utility>

#include "rt/clock.hpp"

namespace adrc::hil_fault {

namespace {

constexpr int kBatch = 64;                         // frames per socket and wake-up
constexpr std::int64_t kMaxWaitNs = 500'000'000;  // the loop wakes at least this often
// The realtime clock's offset is read again this often, not at every wake-up: one system call
// less per frame (in the sandbox a system call costs tens of microseconds); a slewing clock
// moves far less than a microsecond in that time.
constexpr std::int64_t kOffsetRefreshNs = 200'000'000;

std::int64_t realtime_offset_now() noexcept {
  timespec real{};
  ::clock_gettime(CLOCK_REALTIME, &real);
  return rt::to_ns(real) - rt::monotonic_now_ns();
}

can::Socket open_socket(const std::string& iface, bool fd, int rcvbuf_bytes) {
  can::Options o;
  o.fd = fd;
  o.rcvbuf_bytes = rcvbuf_bytes;
  o.timestamps = true;     // a frame's arrival is its kernel receive time
  o.loopback = true;       // the other programs on this host must see what is sent
  o.receive_own = false;   // never read back what we sent: no forwarding loop
  return can::Socket::open(iface, o);
}

std::int64_t seconds_to_ns(double s) {
  return s > 0.0 ? static_cast<std::int64_t>(std::llround(s * 1e9)) : 0;
}

}  // namespace

BusForwarder::BusForwarder(ForwarderConfig config, can::Socket controller, can::Socket plant,
                           bool fd)
    : config_(std::move(config)),
      controller_(std::move(controller)),
      plant_(std::move(plant)),
      fd_(fd) {}

BusForwarder BusForwarder::open(const ForwarderConfig& config) {
  bool fd = config.fd != FdMode::off;
  auto open_both = [&](bool want_fd) {
    can::Socket c = open_socket(config.controller_iface, want_fd, config.rcvbuf_bytes);
    can::Socket p = open_socket(config.plant_iface, want_fd, config.rcvbuf_bytes);
    return BusForwarder(config, std::move(c), std::move(p), want_fd);
  };
  if (config.fd == FdMode::automatic) {
    try {
      return open_both(true);
    } catch (const can::SocketError& e) {
      if (e.kind() != can::SocketErrorKind::fd_not_supported) throw;
      fd = false;  // one of them is classic: forward classic frames only
    }
  }
  return open_both(fd);
}

can::Socket& BusForwarder::input(fault::Direction d) noexcept {
  return d == fault::Direction::to_plant ? controller_ : plant_;
}

can::Socket& BusForwarder::output(fault::Direction d) noexcept {
  return d == fault::Direction::to_plant ? plant_ : controller_;
}

bool BusForwarder::receive_batch(fault::Injector& injector, fault::Direction d,
                                 std::int64_t now_ns, std::int64_t realtime_offset_ns,
                                 RunResult& result) noexcept {
  can::Socket& in = input(d);
  can::Frame f;
  for (int i = 0; i < kBatch; ++i) {
    const can::RecvResult r = in.receive(f, 0);
    if (r.status == can::RecvStatus::timeout) break;
    if (r.status == can::RecvStatus::error) {
      std::snprintf(result.error.data(), result.error.size(), "receive on %s failed: %s",
                    in.interface_name().c_str(), std::strerror(r.errno_value));
      return false;
    }
    if (r.status != can::RecvStatus::frame) continue;  // error frames are not asked for
    // The kernel's receive time on CLOCK_MONOTONIC: exact even when this process was preempted
    // between its clock read and the read of the frame. Never before an earlier arrival.
    std::int64_t arrival_ns = r.timestamp_ns > 0 ? r.timestamp_ns - realtime_offset_ns : now_ns;
    arrival_ns = std::max(arrival_ns, last_arrival_ns_);
    if (!started_) {
      if (config_.time_zero == TimeZero::first_controller_frame &&
          d == fault::Direction::to_controller) {
        // Before the time zero: the plant's frames go to the controller as they are.
        SocketCounters& c = result.sockets[static_cast<std::size_t>(d)];
        ++c.before_time_zero;
        if (output(d).send(f) != can::SendStatus::ok) ++c.send_dropped;
        continue;
      }
      started_ = true;
      t0_ns_ = arrival_ns;
    }
    arrival_ns = std::max(arrival_ns, t0_ns_);
    last_arrival_ns_ = arrival_ns;
    injector.direction(d).receive(f, arrival_ns - t0_ns_);
  }
  result.sockets[static_cast<std::size_t>(d)].kernel_drops = in.kernel_drops();
  return true;
}

bool BusForwarder::send_due(fault::Injector& injector, fault::Direction d, std::int64_t now_ns,
                            RunResult& result) noexcept {
  if (!started_) return true;
  can::Socket& out = output(d);
  SocketCounters& c = result.sockets[static_cast<std::size_t>(d)];
  can::Frame f;
  while (injector.direction(d).pop_due(now_ns - t0_ns_, f)) {
    switch (out.send(f)) {
      case can::SendStatus::ok:
        break;
      case can::SendStatus::dropped_enobufs:
      case can::SendStatus::dropped_would_block:
        ++c.send_dropped;
        c.last_send_errno = out.last_send_errno();
        break;
      case can::SendStatus::invalid_frame:
        ++c.send_invalid;
        break;
      case can::SendStatus::error: {
        ++c.send_errors;
        c.last_send_errno = out.last_send_errno();
        if (c.last_send_errno == ENETDOWN || c.last_send_errno == ENODEV ||
            c.last_send_errno == ENXIO) {
          std::snprintf(result.error.data(), result.error.size(), "send on %s failed: %s",
                        out.interface_name().c_str(), std::strerror(c.last_send_errno));
          return false;
        }
        break;
      }
    }
  }
  return true;
}

std::size_t format_progress(const fault::Injector& injector, double t_s, char* buf,
                            std::size_t size) noexcept {
  std::size_t n = 0;
  auto put = [&](int written) {
    if (written > 0) n = std::min(size - 1, n + static_cast<std::size_t>(written));
  };
  put(std::snprintf(buf, size, "hil-fault: t %.1f s", t_s));
  for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
    const fault::DirectionCounters& c = injector.direction(d).counters();
    put(std::snprintf(buf + n, size - n,
                      " | %s: seen %" PRIu64 " forwarded %" PRIu64 " dropped %" PRIu64
                      " delayed %" PRIu64 " corrupted %" PRIu64 " duplicated %" PRIu64
                      " injected %" PRIu64,
                      fault::to_string(d), c.seen, c.forwarded, c.dropped, c.delayed, c.corrupted,
                      c.duplicates_sent, c.injected_sent));
  }
  return n;
}

void BusForwarder::print_progress(const fault::Injector& injector, std::int64_t t_ns) const noexcept {
  char line[512];
  std::size_t n = format_progress(injector, static_cast<double>(t_ns) * 1e-9, line, sizeof line - 1);
  line[n++] = '\n';
  [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, line, n);
}

RunResult BusForwarder::run(fault::Injector& injector, int signal_fd) noexcept {
  RunResult result;
  const std::int64_t begin_ns = rt::monotonic_now_ns();
  if (config_.time_zero == TimeZero::start) {
    started_ = true;
    t0_ns_ = begin_ns;
  }
  const std::int64_t duration_ns = seconds_to_ns(config_.duration_s);
  const std::int64_t end_ns = duration_ns > 0 ? begin_ns + duration_ns : fault::kNever;
  const std::int64_t progress_ns = seconds_to_ns(config_.progress_s);
  std::int64_t next_progress_ns = progress_ns > 0 ? begin_ns + progress_ns : fault::kNever;

  pollfd fds[3] = {{controller_.native_handle(), POLLIN, 0},
                   {plant_.native_handle(), POLLIN, 0},
                   {signal_fd, POLLIN, 0}};
  std::int64_t now_ns = begin_ns;
  std::int64_t realtime_offset_ns = realtime_offset_now();
  std::int64_t next_offset_ns = begin_ns + kOffsetRefreshNs;
  for (;;) {
    ++result.iterations;
    std::int64_t wake_ns = std::min({end_ns, next_progress_ns, now_ns + kMaxWaitNs});
    if (started_) {
      const std::int64_t due = injector.next_due_ns();
      if (due != fault::kNever) wake_ns = std::min(wake_ns, t0_ns_ + due);
    }
    const timespec timeout = rt::to_timespec(std::max<std::int64_t>(0, wake_ns - now_ns));
    const int ready = ::ppoll(fds, 3, &timeout, nullptr);
    if (ready < 0 && errno != EINTR) {
      result.ended_by = RunResult::End::error;
      std::snprintf(result.error.data(), result.error.size(), "ppoll failed: %s",
                    std::strerror(errno));
      break;
    }
    now_ns = rt::monotonic_now_ns();
    if (now_ns >= next_offset_ns) {  // CLOCK_REALTIME - CLOCK_MONOTONIC, for the kernel stamps
      realtime_offset_ns = realtime_offset_now();
      next_offset_ns = now_ns + kOffsetRefreshNs;
    }
    if (ready > 0 && (fds[2].revents & POLLIN) != 0) {
      signalfd_siginfo info{};
      if (::read(signal_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        result.signal_number = static_cast<int>(info.ssi_signo);
      }
      result.ended_by = RunResult::End::signal;
      break;
    }
    bool ok = true;
    for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
      const short revents = fds[d == fault::Direction::to_plant ? 0 : 1].revents;
      if (ready > 0 && revents != 0) {
        ok = ok && receive_batch(injector, d, now_ns, realtime_offset_ns, result);
      }
    }
    // A frame read after the clock may carry a later time: that time has passed too.
    now_ns = std::max(now_ns, last_arrival_ns_);
    for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
      ok = ok && send_due(injector, d, now_ns, result);
    }
    if (!ok) {
      result.ended_by = RunResult::End::error;
      break;
    }
    if (now_ns >= next_progress_ns) {
      print_progress(injector, started_ ? now_ns - t0_ns_ : 0);
      next_progress_ns += progress_ns;
    }
    if (now_ns >= end_ns) {
      result.ended_by = RunResult::End::duration;
      break;
    }
  }
  result.started = started_;
  result.run_s = started_ ? static_cast<double>(now_ns - t0_ns_) * 1e-9 : 0.0;
  return result;
}

}  // namespace adrc::hil_fault
