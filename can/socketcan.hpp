// SocketCAN adapter: a move-only RAII CAN_RAW socket bound to one interface (or "any").
//
// In the style of can-utils candump.c: a non-blocking socket, kernel receive timestamps, and the
// kernel's receive-queue drop counter (SO_RXQ_OVFL); all set-up is done once in open(), so the
// real-time calls (receive, send) are single system calls plus a poll.
//
// Set-up errors throw SocketError, whose kind() says what is wrong (a kernel without SocketCAN,
// a missing or down interface, missing permission) and whose message says what to do about it.
// Invalid options throw std::invalid_argument naming the value and the allowed range.
//
// Frames are converted to and from the project's adrc::can::Frame here, at the boundary; the
// rest of the project never sees <linux/can.h>.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "can/frame.hpp"

namespace adrc::can {

// What went wrong while opening a socket.
enum class SocketErrorKind : std::uint8_t {
  no_socketcan_in_kernel,  // socket(PF_CAN) is not supported: use scripts/vcan-sandbox
  no_such_interface,       // no network interface of that name
  interface_down,          // the interface exists but is not up
  not_a_can_interface,     // the interface exists but is not CAN (e.g. "lo")
  fd_not_supported,        // CAN FD asked for, but the interface's MTU is the classic one
  permission,              // EPERM / EACCES
  virtual_interface,       // a controller operation (bit rate, restart) asked of vcan / vxcan
  other,                   // anything else: the message has the system call and errno text
};

// "no_socketcan_in_kernel", ... Pure, RT-safe.
const char* to_string(SocketErrorKind kind) noexcept;

class SocketError : public std::runtime_error {
 public:
  SocketError(SocketErrorKind kind, int errno_value, const std::string& message);
  SocketErrorKind kind() const noexcept { return kind_; }
  int errno_value() const noexcept { return errno_value_; }

 private:
  SocketErrorKind kind_;
  int errno_value_;
};

// Maps the errno of a failed set-up call to a kind. `creating_socket` is true for socket(),
// where EAFNOSUPPORT / EPROTONOSUPPORT mean that the kernel has no SocketCAN. Pure, RT-safe.
SocketErrorKind classify_setup_errno(int errno_value, bool creating_socket) noexcept;

// The message of a SocketError: what failed, why, and the command that fixes it. Not RT-safe.
std::string describe_setup_error(SocketErrorKind kind, std::string_view iface,
                                 std::string_view operation, int errno_value);

// Classes of CAN error frames, as in <linux/can/error.h> (CAN_ERR_*). Use them as
// Options::error_mask and read them in RecvResult::error_class.
namespace error_class {
inline constexpr std::uint32_t tx_timeout = 0x001;        // TX timeout (by netdevice driver)
inline constexpr std::uint32_t lost_arbitration = 0x002;  // data[0]: bit number
inline constexpr std::uint32_t controller = 0x004;        // data[1]: warning/passive/overflow
inline constexpr std::uint32_t protocol = 0x008;          // data[2], data[3]: type and location
inline constexpr std::uint32_t transceiver = 0x010;       // data[4]
inline constexpr std::uint32_t no_ack = 0x020;            // no acknowledge on transmission
inline constexpr std::uint32_t bus_off = 0x040;
inline constexpr std::uint32_t bus_error = 0x080;
inline constexpr std::uint32_t restarted = 0x100;  // controller restarted
inline constexpr std::uint32_t counters = 0x200;   // data[6], data[7]: TX / RX error counters
inline constexpr std::uint32_t all = 0x1FFFFFFF;
}  // namespace error_class

// An acceptance filter: a frame passes when (frame id & mask) == (id & mask), and its format
// matches `format` (any / 11-bit / 29-bit). `invert` passes the frames that do not match.
struct Filter {
  enum class Format : std::uint8_t { any, standard, extended };
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  Format format = Format::any;
  bool invert = false;

  // Exactly one identifier of one format.
  static Filter exact(std::uint32_t id, bool extended) noexcept {
    return {id, extended ? kExtIdMask : kStdIdMask, extended ? Format::extended : Format::standard,
            false};
  }
};

inline constexpr std::size_t kMaxFilters = 512;  // CAN_RAW_FILTER_MAX

struct Options {
  bool fd = false;               // receive and send CAN FD frames (needs interface mtu 72)
  std::vector<Filter> filters;   // OR-ed; empty: every data frame (unless !receive_data)
  bool receive_data = true;      // false: no data frame is queued at all (send-only socket)
  std::uint32_t error_mask = 0;  // error_class bits to receive as error frames; 0: none
  int rcvbuf_bytes = 0;          // SO_RCVBUF request (kernel doubles it, caps it at
  int sndbuf_bytes = 0;          //   net.core.[rw]mem_max); 0: kernel default
  bool timestamps = true;        // kernel receive timestamps (SO_TIMESTAMPNS)
  bool loopback = true;          // other sockets of this host see the frames we send
  bool receive_own = false;      // this socket sees its own frames too (RecvResult::own)
};

enum class RecvStatus : std::uint8_t {
  frame,        // a data (or remote) frame is in the output Frame
  error_frame,  // an error frame: error_class says which, the Frame holds its data bytes
  timeout,      // nothing arrived within the timeout
  error,        // the socket failed (errno_value), e.g. ENETDOWN when the interface went down
};

struct RecvResult {
  RecvStatus status = RecvStatus::timeout;
  std::int64_t timestamp_ns = 0;  // kernel receive time, CLOCK_REALTIME [ns]; 0 if not enabled
  std::uint32_t error_class = 0;  // error_class bits (status error_frame)
  int errno_value = 0;            // status error
  bool own = false;               // sent by this very socket (needs Options::receive_own)
  bool local = false;             // sent by a socket of this host (loopback)
};

enum class SendStatus : std::uint8_t {
  ok,
  dropped_enobufs,      // the interface's transmit queue is full: frame dropped, not retried
  dropped_would_block,  // the socket's send buffer is full (EAGAIN): frame dropped
  invalid_frame,        // !frame_is_valid(), or an FD frame on a socket opened without fd
  error,                // anything else (errno in last_send_errno()), e.g. ENETDOWN
};

// "frame", "timeout", "dropped_enobufs", ... Pure, RT-safe.
const char* to_string(RecvStatus status) noexcept;
const char* to_string(SendStatus status) noexcept;

class Socket {
 public:
  // Opens a CAN_RAW socket on `iface` ("any": every CAN interface). Not RT-safe.
  // Throws std::invalid_argument for bad options, SocketError when the system says no.
  static Socket open(std::string_view iface, const Options& options = {});

  // Moving transfers the descriptor and the counters; the moved-from socket is closed (-1).
  // Destruction closes the descriptor. Not RT-safe (close, string).
  Socket(Socket&& other) noexcept;
  Socket& operator=(Socket&& other) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  ~Socket();

  // Receives one frame, waiting up to timeout_ns (<= 0: do not wait). RT-safe: no allocation,
  // no lock; one recvmsg, plus ppoll when nothing is queued yet.
  RecvResult receive(Frame& out, std::int64_t timeout_ns) noexcept;

  // Sends one frame without blocking. A full queue is counted as a drop and never retried.
  // RT-safe: no allocation, no lock; one system call.
  SendStatus send(const Frame& frame) noexcept;

  // The lean calls of a real-time loop (hil/loop/can_bus.hpp), with no clock read:
  // Every frame already queued, up to `count` (at most kMaxBatch), in one recvmmsg without
  // waiting: fills out[i] and results[i] for i < the returned count; 0: nothing queued; -1: the
  // socket failed (errno_value in results[0]). RT-safe.
  static constexpr std::size_t kMaxBatch = 16;
  int receive_queued(Frame* out, RecvResult* results, std::size_t count) noexcept;
  // Waits up to timeout_ns for a frame to be queued, in one ppoll (no clock read: a signal or a
  // spurious wake-up ends it early, as false). 1: readable, 0: not (yet), -1: failed (errno). RT-safe.
  int wait_readable(std::int64_t timeout_ns) noexcept;
  // Sends frames[0..count) in order in one sendmmsg (more only after a failed frame, which is
  // counted as send() counts it and not retried); status[i] says what became of frame i.
  // count at most kMaxBatch. Returns how many went out. RT-safe.
  std::size_t send_many(const Frame* frames, SendStatus* status, std::size_t count) noexcept;

  // Frames the kernel dropped because this socket's receive queue was full, as of the last
  // frame received (SO_RXQ_OVFL reports the count with the next frame that does get queued).
  // RT-safe.
  std::uint64_t kernel_drops() const noexcept { return kernel_drops_; }
  // Frames send() dropped (dropped_enobufs + dropped_would_block). RT-safe.
  std::uint64_t sent_dropped() const noexcept { return sent_dropped_; }
  // errno of the last send() that returned error or a drop; 0 before. RT-safe.
  int last_send_errno() const noexcept { return last_send_errno_; }

  // Accessors below: RT-safe unless said otherwise.
  bool fd_enabled() const noexcept { return fd_enabled_; }
  const std::string& interface_name() const noexcept { return iface_; }
  // The socket's actual buffer sizes as the kernel reported them at open (already doubled).
  int rcvbuf_bytes() const noexcept { return rcvbuf_bytes_; }
  int sndbuf_bytes() const noexcept { return sndbuf_bytes_; }
  // The file descriptor, for poll/epoll sets and for tests. Ownership stays here.
  int native_handle() const noexcept { return fd_; }

 private:
  Socket(int fd, std::string iface, bool fd_enabled) noexcept;
  RecvResult read_queued(Frame& out) noexcept;
  RecvResult parse_received(const void* msg, std::size_t bytes, const void* raw,
                            Frame& out) noexcept;
  SendStatus classify_send_errno(int err) noexcept;
  void close() noexcept;

  int fd_ = -1;
  std::string iface_;
  bool fd_enabled_ = false;
  int rcvbuf_bytes_ = 0;
  int sndbuf_bytes_ = 0;
  std::uint64_t kernel_drops_ = 0;
  std::uint32_t last_ovfl_ = 0;  // last raw SO_RXQ_OVFL value (32-bit, wraps)
  std::uint64_t sent_dropped_ = 0;
  int last_send_errno_ = 0;
};

}  // namespace adrc::can
