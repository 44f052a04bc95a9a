// One process's CAN bus: a SocketCAN socket opened with the filters of its role, so that the
// kernel queues only the frames this process needs, kernel receive timestamps converted to
// CLOCK_MONOTONIC, and sending of a whole TxBatch with every drop counted (never retried).
//
//   controller receives  bench IMU (ImuRate 0x080, ImuAttitude 0x081, ImuFd 0x088),
//                        uavcan.equipment.esc.Status, uavcan.protocol.NodeStatus, and the
//                        commands (only another controller's reach it: a second bench)
//   plant receives       bench commands (TorqueCommand 0x0C0, TorqueCommandFd 0x0C8),
//                        esc.RawCommand, safety.ArmingStatus, NodeStatus
//   plant with external  bench commands, ArmingStatus, NodeStatus and the real ESCs'
//   ESCs receives        esc.Status (not RawCommand: the ESCs take it, the plant does not)
//
// The lean path of a real-time loop (docs/benchmarks.md, "system calls per cycle"): receive()
// reads every frame already queued in one recvmmsg and hands them out one by one; once the queue
// was found empty it waits in one ppoll before reading again. It reads no clock: the kernel's
// receive stamp (CLOCK_REALTIME) becomes CLOCK_MONOTONIC through an offset measured at open()
// and again every kOffsetRefreshFrames frames. send() sends a whole batch in one sendmmsg.
// open() is not RT-safe (throws can::SocketError with what to do); receive() and send() are.
#pragma once

#include <cstdint>
#include <string>

#include "can/dronecan_node.hpp"
#include "can/socketcan.hpp"
#include "hil/node/frame_io.hpp"

namespace adrc::hil {

enum class BusRole : std::uint8_t { controller, plant, plant_external_escs };

// The socket options of a role: its filters, CAN FD on or off, kernel timestamps. Pure.
can::Options bus_options(BusRole role, bool fd);

// The 29-bit filter passing one DroneCAN message type from any source node (can/dronecan_node.hpp).
using can::dronecan_message_filter;

struct BusTxCounters {
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;  // ENOBUFS / EAGAIN: the queue was full; dropped, not retried
  std::uint64_t errors = 0;   // any other failure (e.g. ENETDOWN), or an invalid frame
};

struct BusRxCounters {
  std::uint64_t frames = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t errors = 0;  // receive() failed
};

class CanBus {
 public:
  // Opens `iface` for `role`. Throws can::SocketError (no SocketCAN, no such interface, down,
  // no CAN FD on the interface when fd is asked, ...) with the message to print. Not RT-safe.
  static CanBus open(const std::string& iface, BusRole role, bool fd);

  // Waits up to timeout_ns (<= 0: do not wait) for one frame. It may return timeout early (a
  // spurious wake-up): callers loop on their own deadline. Fills time.rx_ns and
  // time.kernel_realtime_ns of a frame; time.woke_ns is the caller's (it reads the clock, this
  // does not). RT-safe.
  can::RecvStatus receive(can::Frame& out, std::int64_t timeout_ns, RxTime& time) noexcept;

  // Sends every frame of the batch once, in order, in one sendmmsg per kMaxBatch frames; returns
  // how many went out. A full queue drops the frame (counted). RT-safe.
  std::size_t send(const TxBatch& batch) noexcept;

  // True when the frame receive() just returned was the first of a new read (the loop woke
  // for it); false for the frames that came with it. RT-safe.
  bool woke_for_last_frame() const noexcept { return rx_next_ == 1; }
  // Frames may be waiting: read but not handed out yet, or the last read filled its batch (the
  // kernel may hold more). False: a receive() now would make a system call and likely find
  // nothing. RT-safe.
  bool maybe_pending() const noexcept { return rx_next_ < rx_count_ || rx_maybe_queued_; }
  // Reads that returned frames so far. RT-safe.
  std::uint64_t batches() const noexcept { return batches_; }

  static constexpr std::uint64_t kOffsetRefreshFrames = 4096;

  const BusTxCounters& tx_counters() const noexcept { return tx_; }
  const BusRxCounters& rx_counters() const noexcept { return rx_; }
  std::uint64_t kernel_drops() const noexcept { return socket_.kernel_drops(); }
  const can::Socket& socket() const noexcept { return socket_; }

 private:
  explicit CanBus(can::Socket socket) noexcept;
  bool refill(std::int64_t timeout_ns) noexcept;  // false: nothing (timeout) or an error

  can::Socket socket_;
  BusTxCounters tx_;
  BusRxCounters rx_;
  // Frames read by the last recvmmsg, handed out from rx_next_.
  can::Frame rx_frames_[can::Socket::kMaxBatch];
  can::RecvResult rx_results_[can::Socket::kMaxBatch];
  std::size_t rx_count_ = 0;
  std::size_t rx_next_ = 0;
  bool rx_maybe_queued_ = true;  // false: the last read left the kernel queue empty
  can::RecvResult rx_error_;     // the last failed read
  std::int64_t realtime_minus_monotonic_ns_ = 0;
  std::uint64_t frames_since_offset_ = 0;
  std::uint64_t batches_ = 0;
};

// What a short listen on a bus heard of other nodes (issue 12.2): before a node starts, frames that
// say another bench runs there.
struct BusListen {
  std::uint64_t imu_frames = 0;        // bench IMU frames: a plant is running
  std::uint64_t commands = 0;          // TorqueCommand(Fd), RawCommand, ArmingStatus: a controller
  std::uint64_t own_id_transfers = 0;  // DroneCAN transfers from `own_id`
  std::uint8_t command_source = 0;     // a DroneCAN command's source node (0: bench frame)
};
// Receives on `bus` (a controller-role socket sees all of these) for listen_ns. Not RT-safe
// (before the loop starts).
BusListen listen_bus(CanBus& bus, std::int64_t listen_ns, std::uint8_t own_id);

// CLOCK_REALTIME minus CLOCK_MONOTONIC now [ns], to convert kernel time stamps. RT-safe.
std::int64_t realtime_minus_monotonic_ns() noexcept;

}  // namespace adrc::hil
