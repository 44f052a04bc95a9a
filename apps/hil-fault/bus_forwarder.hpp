// The SocketCAN side of hil-fault: two CAN_RAW sockets (the controller's interface and the
// plant's), one loop that waits on both and on a signalfd, hands every received frame to the
// fault core (fault::Injector) and sends what it hands back when it is due.
//
// A frame's arrival time is its kernel receive stamp (SO_TIMESTAMPNS, CLOCK_REALTIME, moved onto
// CLOCK_MONOTONIC with their offset, read every 0.2 s), so a delay counts from when the frame
// reached the bus, whatever the scheduler did to this process.
//
// Lifecycle: open() (not RT-safe: sockets, buffers, throws can::SocketError /
// std::invalid_argument); run() is the loop: per wake-up one clock read, non-blocking receives
// and sends, no allocation, no lock, no logging except the optional progress line written with
// write(2) from a stack buffer. It returns when a signal arrives on the signalfd, the duration is
// over, or a socket fails (ENETDOWN: the interface went down), and says which.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "can/socketcan.hpp"
#include "fault/injector.hpp"

namespace adrc::hil_fault {

enum class FdMode : std::uint8_t { automatic, on, off };
// What the rules' windows count from: the program's start, the first frame in either direction,
// or the first frame from the controller's bus (the controller's first frame, which is what
// starts the plant's t = 0; the plant's frames before it are forwarded unchanged and counted).
enum class TimeZero : std::uint8_t { start, first_frame, first_controller_frame };

struct ForwarderConfig {
  std::string controller_iface;
  std::string plant_iface;
  FdMode fd = FdMode::automatic;
  TimeZero time_zero = TimeZero::start;
  double duration_s = 0.0;  // 0: until a signal
  double progress_s = 0.0;  // a status line on stderr every progress_s; 0: none
  int rcvbuf_bytes = 1 << 20;  // asked of the kernel per socket (it caps at net.core.rmem_max)
};

// What the sockets of one direction saw: its input (receive side) and output (send side).
struct SocketCounters {
  std::uint64_t kernel_drops = 0;   // frames the kernel dropped from the input socket's queue
  std::uint64_t before_time_zero = 0;  // first-controller-frame: forwarded unchanged before it
  std::uint64_t send_dropped = 0;   // output queue full (ENOBUFS / EAGAIN), never retried
  std::uint64_t send_invalid = 0;   // e.g. an FD frame for a classic interface
  std::uint64_t send_errors = 0;    // other send failures
  int last_send_errno = 0;
};

struct RunResult {
  enum class End : std::uint8_t { signal, duration, error };
  End ended_by = End::signal;
  int signal_number = 0;  // End::signal
  std::array<char, 192> error{};  // End::error: what failed (a buffer: the loop allocates nothing)
  double run_s = 0.0;     // from the time zero to the end (0 if it never started)
  bool started = false;   // the time zero was reached (first-frame: a frame arrived)
  std::uint64_t iterations = 0;
  std::array<SocketCounters, fault::kDirections> sockets{};  // by fault::Direction
};

class BusForwarder {
 public:
  // Opens both interfaces (FD when asked, or when both can and `automatic`). Throws
  // can::SocketError with what to do about it. Not RT-safe.
  static BusForwarder open(const ForwarderConfig& config);

  // Forwards until a signal on `signal_fd`, the duration or a socket failure. RT-safe loop
  // (see the file comment); call once.
  RunResult run(fault::Injector& injector, int signal_fd) noexcept;

  bool fd_enabled() const noexcept { return fd_; }
  const ForwarderConfig& config() const noexcept { return config_; }

 private:
  BusForwarder(ForwarderConfig config, can::Socket controller, can::Socket plant, bool fd);
  // Receives what is queued on `in` (at most a batch) into direction d. False on a socket error.
  // Arrival times are the kernel's receive stamps (CLOCK_REALTIME - realtime_offset_ns).
  bool receive_batch(fault::Injector& injector, fault::Direction d, std::int64_t now_ns,
                     std::int64_t realtime_offset_ns, RunResult& result) noexcept;
  // Sends every frame of direction d due at now_ns. False on a fatal send error.
  bool send_due(fault::Injector& injector, fault::Direction d, std::int64_t now_ns,
                RunResult& result) noexcept;
  void print_progress(const fault::Injector& injector, std::int64_t t_ns) const noexcept;
  can::Socket& input(fault::Direction d) noexcept;
  can::Socket& output(fault::Direction d) noexcept;

  ForwarderConfig config_;
  can::Socket controller_;
  can::Socket plant_;
  bool fd_ = false;
  std::int64_t t0_ns_ = 0;  // the time zero on CLOCK_MONOTONIC
  std::int64_t last_arrival_ns_ = 0;
  bool started_ = false;
};

// "to_plant 1200 seen 1190 forwarded 10 dropped ..." for both directions, into buf (always
// terminated); returns the length. RT-safe (snprintf into the caller's buffer).
std::size_t format_progress(const fault::Injector& injector, double t_s, char* buf,
                            std::size_t size) noexcept;

}  // namespace adrc::hil_fault
