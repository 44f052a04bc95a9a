// One process's CAN bus: a SocketCAN socket opened with the filters of its role, so that the
// kernel queues only the frames this process needs, kernel receive timestamps converted to
// CLOCK_MONOTONIC, and sending of a whole TxBatch with every drop counted (never retried).
//
//   controller receives  bench IMU (ImuRate 0x080, ImuAttitude 0x081, ImuFd 0x088),
//                        uavcan.equipment.esc.Status, uavcan.protocol.NodeStatus
//   plant receives       bench commands (TorqueCommand 0x0C0, TorqueCommandFd 0x0C8),
//                        esc.RawCommand, safety.ArmingStatus, NodeStatus
//
// open() is not RT-safe (throws can::SocketError with what to do); receive() and send() are.
#pragma once

#include <cstdint>
#include <string>

#include "can/socketcan.hpp"
#include "hil/node/frame_io.hpp"

namespace adrc::hil {

enum class BusRole : std::uint8_t { controller, plant };

// The socket options of a role: its filters, CAN FD on or off, kernel timestamps. Pure.
can::Options bus_options(BusRole role, bool fd);

// The 29-bit filter passing one DroneCAN message type from any source node. Pure.
can::Filter dronecan_message_filter(std::uint16_t data_type_id) noexcept;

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

  // Waits up to timeout_ns (<= 0: do not wait) for one frame. RT-safe.
  can::RecvStatus receive(can::Frame& out, std::int64_t timeout_ns, RxTime& time) noexcept;

  // Sends every frame of the batch once, in order; returns how many went out. A full queue
  // drops the frame (counted). RT-safe.
  std::size_t send(const TxBatch& batch) noexcept;

  const BusTxCounters& tx_counters() const noexcept { return tx_; }
  const BusRxCounters& rx_counters() const noexcept { return rx_; }
  std::uint64_t kernel_drops() const noexcept { return socket_.kernel_drops(); }
  const can::Socket& socket() const noexcept { return socket_; }

 private:
  explicit CanBus(can::Socket socket) noexcept : socket_(std::move(socket)) {}
  can::Socket socket_;
  BusTxCounters tx_;
  BusRxCounters rx_;
};

// CLOCK_REALTIME minus CLOCK_MONOTONIC now [ns], to convert kernel time stamps. RT-safe.
std::int64_t realtime_minus_monotonic_ns() noexcept;

}  // namespace adrc::hil
