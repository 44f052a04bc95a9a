#include "can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

#include "can/socketcan_codec.hpp"
#include "common/config_error.hpp"
#include "common/errno_text.hpp"
#include "common/monotonic_clock.hpp"

namespace adrc::can {

static_assert(error_class::counters == 0x200u);  // CAN_ERR_CNT

const char* to_string(SocketErrorKind kind) noexcept {
  switch (kind) {
    case SocketErrorKind::no_socketcan_in_kernel:
      return "no_socketcan_in_kernel";
    case SocketErrorKind::no_such_interface:
      return "no_such_interface";
    case SocketErrorKind::interface_down:
      return "interface_down";
    case SocketErrorKind::not_a_can_interface:
      return "not_a_can_interface";
    case SocketErrorKind::fd_not_supported:
      return "fd_not_supported";
    case SocketErrorKind::permission:
      return "permission";
    case SocketErrorKind::virtual_interface:
      return "virtual_interface";
    case SocketErrorKind::other:
      return "other";
  }
  return "?";
}

const char* to_string(RecvStatus status) noexcept {
  switch (status) {
    case RecvStatus::frame:
      return "frame";
    case RecvStatus::error_frame:
      return "error_frame";
    case RecvStatus::timeout:
      return "timeout";
    case RecvStatus::error:
      return "error";
  }
  return "?";
}

const char* to_string(SendStatus status) noexcept {
  switch (status) {
    case SendStatus::ok:
      return "ok";
    case SendStatus::dropped_enobufs:
      return "dropped_enobufs";
    case SendStatus::dropped_would_block:
      return "dropped_would_block";
    case SendStatus::invalid_frame:
      return "invalid_frame";
    case SendStatus::error:
      return "error";
  }
  return "?";
}

SocketError::SocketError(SocketErrorKind kind, int errno_value, const std::string& message)
    : std::runtime_error(message), kind_(kind), errno_value_(errno_value) {}

SocketErrorKind classify_setup_errno(int errno_value, bool creating_socket) noexcept {
  switch (errno_value) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT:
      return creating_socket ? SocketErrorKind::no_socketcan_in_kernel : SocketErrorKind::other;
    case ENODEV:
    case ENXIO:
      return SocketErrorKind::no_such_interface;
    case ENETDOWN:
      return SocketErrorKind::interface_down;
    case EPERM:
    case EACCES:
      return SocketErrorKind::permission;
    default:
      return SocketErrorKind::other;
  }
}

std::string describe_setup_error(SocketErrorKind kind, std::string_view iface,
                                 std::string_view operation, int errno_value) {
  const std::string name(iface);
  std::string what = "CAN socket on '" + name + "': " + std::string(operation);
  if (errno_value != 0) what += " failed: " + errno_text(errno_value);
  switch (kind) {
    case SocketErrorKind::no_socketcan_in_kernel:
      return what +
             ". This kernel has no SocketCAN (CONFIG_CAN). Load it (sudo modprobe can-raw vcan), "
             "or "
             "run the program through scripts/vcan-sandbox, which provides a vcan bus inside "
             "User-Mode Linux: scripts/vcan-sandbox -- CMD";
    case SocketErrorKind::no_such_interface:
      return what + ". No interface '" + name +
             "' exists; for a virtual bus: sudo ip link add dev " + name +
             " type vcan && sudo ip link set dev " + name +
             " mtu 72 up, or run through scripts/vcan-sandbox --iface " + name + " -- CMD";
    case SocketErrorKind::interface_down:
      return what + ". Interface '" + name + "' is down; raise it: sudo ip link set dev " + name +
             " up (a real controller needs its bitrate first: sudo ip link set dev " + name +
             " type can bitrate 1000000)";
    case SocketErrorKind::not_a_can_interface:
      return what + ". '" + name + "' is not a CAN interface";
    case SocketErrorKind::fd_not_supported:
      return what + ". '" + name +
             "' is not CAN FD capable (mtu is 16, FD needs 72): sudo ip link set dev " + name +
             " down && sudo ip link set dev " + name +
             " mtu 72 up (vcan), or 'type can ... fd on' (a real controller)";
    case SocketErrorKind::permission:
      return what +
             ". Not permitted for this user (CAP_NET_RAW / CAP_NET_ADMIN, a seccomp or "
             "container policy?)";
    case SocketErrorKind::virtual_interface:
      return what + ". '" + name +
             "' is a virtual CAN interface: it has no controller, bit rate or bus state";
    case SocketErrorKind::other:
      return what;
  }
  return what;
}

namespace {

[[noreturn]] void throw_setup(std::string_view iface, std::string_view operation, int err,
                              bool creating_socket = false) {
  const SocketErrorKind kind = classify_setup_errno(err, creating_socket);
  throw SocketError(kind, err, describe_setup_error(kind, iface, operation, err));
}

[[noreturn]] void throw_kind(SocketErrorKind kind, std::string_view iface,
                             std::string_view operation) {
  throw SocketError(kind, 0, describe_setup_error(kind, iface, operation, 0));
}

void validate(std::string_view iface, const Options& o) {
  const std::string owner = "CAN socket";
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    throw ConfigError(
        {owner, "interface name", -1,
         "'" + std::string(iface) + "' (" + std::to_string(iface.size()) + " characters)",
         "1 to " + std::to_string(IFNAMSIZ - 1) + " characters", ""});
  }
  require_range(owner, "filters (count)", static_cast<std::int64_t>(o.filters.size()), 0,
                static_cast<std::int64_t>(kMaxFilters));
  for (std::size_t i = 0; i < o.filters.size(); ++i) {
    const Filter& f = o.filters[i];
    const std::uint32_t width = f.format == Filter::Format::standard ? kStdIdMask : kExtIdMask;
    if ((f.id & ~width) != 0 || (f.mask & ~width) != 0) {
      throw ConfigError({owner, "filter " + std::to_string(i), -1,
                         "id " + std::to_string(f.id) + " / mask " + std::to_string(f.mask),
                         "0 to " + std::to_string(width) + " (the identifier width)", ""});
    }
  }
  if ((o.error_mask & ~error_class::all) != 0) {
    throw ConfigError({owner, "error mask", -1, std::to_string(o.error_mask),
                       "bits of error_class::all (0 to 0x1FFFFFFF)", ""});
  }
  if (o.rcvbuf_bytes < 0 || o.sndbuf_bytes < 0) {
    throw ConfigError({owner, "buffer sizes", -1,
                       std::to_string(o.rcvbuf_bytes) + " / " + std::to_string(o.sndbuf_bytes),
                       "0 (kernel default) or more", "bytes"});
  }
}

template <typename T>
void set_option(int fd, int level, int name, const T& value, std::string_view iface,
                std::string_view what) {
  if (::setsockopt(fd, level, name, &value, sizeof(value)) != 0) throw_setup(iface, what, errno);
}

int get_int_option(int fd, int name) noexcept {
  int value = 0;
  socklen_t len = sizeof(value);
  return ::getsockopt(fd, SOL_SOCKET, name, &value, &len) == 0 ? value : 0;
}

// Closes fd if construction does not get as far as handing it to a Socket.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
  int release() noexcept { return std::exchange(fd, -1); }
};

// Checks that a named interface exists, is CAN, is up, and supports FD if asked for.
void check_interface(int fd, const std::string& iface, bool want_fd) {
  ifreq req{};
  std::memcpy(req.ifr_name, iface.data(), iface.size());
  if (::ioctl(fd, SIOCGIFHWADDR, &req) != 0) throw_setup(iface, "looking up the interface", errno);
  if (req.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    throw_kind(SocketErrorKind::not_a_can_interface, iface, "checking the link type");
  }
  if (::ioctl(fd, SIOCGIFFLAGS, &req) != 0) throw_setup(iface, "reading the flags", errno);
  if ((req.ifr_flags & IFF_UP) == 0) {
    throw_kind(SocketErrorKind::interface_down, iface, "checking that it is up");
  }
  if (want_fd) {
    if (::ioctl(fd, SIOCGIFMTU, &req) != 0) throw_setup(iface, "reading the MTU", errno);
    if (req.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      throw_kind(SocketErrorKind::fd_not_supported, iface, "checking the MTU for CAN FD");
    }
  }
}

}  // namespace

Socket Socket::open(std::string_view iface_view, const Options& o) {
  validate(iface_view, o);
  const std::string iface(iface_view);

  FdGuard guard{::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW)};
  if (guard.fd < 0) throw_setup(iface, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno, true);
  const int fd = guard.fd;

  int ifindex = 0;  // "any": every CAN interface
  if (iface != "any") {
    check_interface(fd, iface, o.fd);
    ifindex = static_cast<int>(::if_nametoindex(iface.c_str()));
    if (ifindex == 0) throw_setup(iface, "if_nametoindex", errno);
  }

  const int on = 1;
  const int off = 0;
  if (o.fd) {
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
      const int err = errno;
      if (err == ENOPROTOOPT)
        throw_kind(SocketErrorKind::fd_not_supported, iface, "CAN_RAW_FD_FRAMES");
      throw_setup(iface, "setsockopt(CAN_RAW_FD_FRAMES)", err);
    }
  }
  if (!o.receive_data || !o.filters.empty()) {
    can_filter filters[kMaxFilters];
    for (std::size_t i = 0; i < o.filters.size(); ++i) filters[i] = kernel::encode(o.filters[i]);
    const auto bytes =
        static_cast<socklen_t>(sizeof(can_filter) * (o.receive_data ? o.filters.size() : 0));
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, bytes ? filters : nullptr, bytes) != 0) {
      throw_setup(iface, "setsockopt(CAN_RAW_FILTER)", errno);
    }
  }
  const can_err_mask_t err_mask = o.error_mask;
  set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, err_mask, iface,
             "setsockopt(CAN_RAW_ERR_FILTER)");
  set_option(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, o.loopback ? on : off, iface,
             "setsockopt(CAN_RAW_LOOPBACK)");
  set_option(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, o.receive_own ? on : off, iface,
             "setsockopt(CAN_RAW_RECV_OWN_MSGS)");
  if (o.rcvbuf_bytes > 0) {
    set_option(fd, SOL_SOCKET, SO_RCVBUF, o.rcvbuf_bytes, iface, "setsockopt(SO_RCVBUF)");
  }
  if (o.sndbuf_bytes > 0) {
    set_option(fd, SOL_SOCKET, SO_SNDBUF, o.sndbuf_bytes, iface, "setsockopt(SO_SNDBUF)");
  }
  if (o.timestamps)
    set_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, on, iface, "setsockopt(SO_TIMESTAMPNS)");
  set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, on, iface, "setsockopt(SO_RXQ_OVFL)");

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    throw_setup(iface, "bind", errno);
  }

  Socket s(guard.release(), iface, o.fd);
  s.rcvbuf_bytes_ = get_int_option(s.fd_, SO_RCVBUF);
  s.sndbuf_bytes_ = get_int_option(s.fd_, SO_SNDBUF);
  return s;
}

Socket::Socket(int fd, std::string iface, bool fd_enabled) noexcept
    : fd_(fd), iface_(std::move(iface)), fd_enabled_(fd_enabled) {}

Socket::Socket(Socket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      iface_(std::move(other.iface_)),
      fd_enabled_(other.fd_enabled_),
      rcvbuf_bytes_(other.rcvbuf_bytes_),
      sndbuf_bytes_(other.sndbuf_bytes_),
      kernel_drops_(other.kernel_drops_),
      last_ovfl_(other.last_ovfl_),
      sent_dropped_(other.sent_dropped_),
      last_send_errno_(other.last_send_errno_) {}

Socket& Socket::operator=(Socket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    iface_ = std::move(other.iface_);
    fd_enabled_ = other.fd_enabled_;
    rcvbuf_bytes_ = other.rcvbuf_bytes_;
    sndbuf_bytes_ = other.sndbuf_bytes_;
    kernel_drops_ = other.kernel_drops_;
    last_ovfl_ = other.last_ovfl_;
    sent_dropped_ = other.sent_dropped_;
    last_send_errno_ = other.last_send_errno_;
  }
  return *this;
}

Socket::~Socket() {
  close();
}

void Socket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

namespace {
constexpr std::size_t kControlBytes =
    CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));
}  // namespace

RecvResult Socket::parse_received(const void* msg_ptr, std::size_t bytes, const void* raw_ptr,
                                  Frame& out) noexcept {
  RecvResult r;
  const auto* msg = static_cast<const msghdr*>(msg_ptr);
  const auto& raw = *static_cast<const canfd_frame*>(raw_ptr);
  for (cmsghdr* c = CMSG_FIRSTHDR(msg); c != nullptr; c = CMSG_NXTHDR(const_cast<msghdr*>(msg), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      r.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t total;
      std::memcpy(&total, CMSG_DATA(c), sizeof(total));
      kernel_drops_ += static_cast<std::uint32_t>(total - last_ovfl_);  // the kernel's count wraps
      last_ovfl_ = total;
    }
  }
  r.own = (msg->msg_flags & MSG_CONFIRM) != 0;
  r.local = (msg->msg_flags & MSG_DONTROUTE) != 0;
  switch (kernel::decode(raw, bytes, out)) {
    case kernel::Decoded::data:
      r.status = RecvStatus::frame;
      break;
    case kernel::Decoded::error:
      r.status = RecvStatus::error_frame;
      r.error_class = out.id;
      break;
    case kernel::Decoded::bad_size:
      r.status = RecvStatus::error;
      r.errno_value = EPROTO;
      break;
  }
  return r;
}

RecvResult Socket::read_queued(Frame& out) noexcept {
  RecvResult r;
  canfd_frame raw;
  iovec iov{&raw, sizeof(raw)};
  alignas(cmsghdr) unsigned char control[kControlBytes];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);

  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return r;  // timeout: nothing queued
    r.status = RecvStatus::error;
    r.errno_value = errno;
    return r;
  }
  return parse_received(&msg, static_cast<std::size_t>(n), &raw, out);
}

int Socket::receive_queued(Frame* out, RecvResult* results, std::size_t count) noexcept {
  if (count > kMaxBatch) count = kMaxBatch;
  if (count == 0) return 0;
  canfd_frame raw[kMaxBatch];
  iovec iov[kMaxBatch];
  alignas(cmsghdr) unsigned char control[kMaxBatch][kControlBytes];
  mmsghdr msgs[kMaxBatch];
  for (std::size_t i = 0; i < count; ++i) {
    iov[i] = iovec{&raw[i], sizeof(raw[i])};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = kControlBytes;
  }
  const int n = ::recvmmsg(fd_, msgs, static_cast<unsigned>(count), MSG_DONTWAIT, nullptr);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
    results[0] = RecvResult{};
    results[0].status = RecvStatus::error;
    results[0].errno_value = errno;
    return -1;
  }
  for (int i = 0; i < n; ++i) {
    results[i] = parse_received(&msgs[i].msg_hdr, msgs[i].msg_len, &raw[i], out[i]);
  }
  return n;
}

int Socket::wait_readable(std::int64_t timeout_ns) noexcept {
  if (timeout_ns < 0) timeout_ns = 0;
  const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
                    static_cast<long>(timeout_ns % 1'000'000'000)};
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::ppoll(&p, 1, &ts, nullptr);
  if (ready < 0) return errno == EINTR ? 0 : -1;
  return ready > 0 ? 1 : 0;
}

RecvResult Socket::receive(Frame& out, std::int64_t timeout_ns) noexcept {
  RecvResult r = read_queued(out);
  if (r.status != RecvStatus::timeout || timeout_ns <= 0) return r;

  const std::int64_t deadline = monotonic_now_ns() + timeout_ns;
  for (;;) {  // bounded by the deadline: EINTR and spurious wake-ups only shorten the wait
    const std::int64_t left = deadline - monotonic_now_ns();
    if (left <= 0) return r;
    const timespec ts{static_cast<time_t>(left / 1'000'000'000),
                      static_cast<long>(left % 1'000'000'000)};
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::ppoll(&p, 1, &ts, nullptr);
    if (ready < 0 && errno != EINTR) {
      r.status = RecvStatus::error;
      r.errno_value = errno;
      return r;
    }
    if (ready == 0) return r;
    if (ready > 0) {
      r = read_queued(out);
      if (r.status != RecvStatus::timeout) return r;
    }
  }
}

SendStatus Socket::classify_send_errno(int err) noexcept {
  last_send_errno_ = err;
  if (err == ENOBUFS) {
    ++sent_dropped_;
    return SendStatus::dropped_enobufs;
  }
  if (err == EAGAIN || err == EWOULDBLOCK) {
    ++sent_dropped_;
    return SendStatus::dropped_would_block;
  }
  return SendStatus::error;
}

SendStatus Socket::send(const Frame& frame) noexcept {
  if (!frame_is_valid(frame) || (frame.fd && !fd_enabled_)) return SendStatus::invalid_frame;
  canfd_frame raw;
  const std::size_t bytes = kernel::encode(frame, raw);
  const ssize_t n = ::send(fd_, &raw, bytes, MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(bytes)) return SendStatus::ok;
  return classify_send_errno(n < 0 ? errno : EIO);  // CAN_RAW writes whole frames or nothing
}

std::size_t Socket::send_many(const Frame* frames, SendStatus* status, std::size_t count) noexcept {
  if (count > kMaxBatch) count = kMaxBatch;
  canfd_frame raw[kMaxBatch];
  iovec iov[kMaxBatch];
  mmsghdr msgs[kMaxBatch];
  std::size_t index[kMaxBatch];  // msgs[k] carries frames[index[k]]
  std::size_t queued = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!frame_is_valid(frames[i]) || (frames[i].fd && !fd_enabled_)) {
      status[i] = SendStatus::invalid_frame;
      continue;
    }
    iov[queued] = iovec{&raw[queued], kernel::encode(frames[i], raw[queued])};
    msgs[queued] = mmsghdr{};
    msgs[queued].msg_hdr.msg_iov = &iov[queued];
    msgs[queued].msg_hdr.msg_iovlen = 1;
    index[queued] = i;
    ++queued;
  }
  std::size_t sent = 0;
  std::size_t k = 0;
  while (k < queued) {  // bounded: every pass settles at least one frame
    const int n = ::sendmmsg(fd_, &msgs[k], static_cast<unsigned>(queued - k), MSG_DONTWAIT);
    if (n > 0) {
      for (int j = 0; j < n; ++j) status[index[k + static_cast<std::size_t>(j)]] = SendStatus::ok;
      k += static_cast<std::size_t>(n);
      sent += static_cast<std::size_t>(n);
      continue;
    }
    status[index[k]] = classify_send_errno(n < 0 ? errno : EIO);  // dropped, never retried
    ++k;
  }
  return sent;
}

}  // namespace adrc::can
