#include "hil/loop/can_bus.hpp"

#include <algorithm>
#include <cerrno>
#include <ctime>
#include <utility>
#include <variant>

#include "rt/clock.hpp"

namespace adrc::hil {

namespace bench = can::bench;
namespace dc = can::dronecan;

can::Options bus_options(BusRole role, bool fd) {
  can::Options o;
  o.fd = fd;
  o.timestamps = true;
  o.loopback = true;  // other processes on this host (the other node, candump) see our frames
  o.receive_own = false;
  const auto bench_id = [](std::uint32_t id) { return can::Filter::exact(id, false); };
  if (role == BusRole::controller) {
    // The commands too: ours never come back to this socket, so any is another controller's.
    o.filters = {bench_id(bench::kImuRateId),
                 bench_id(bench::kImuAttitudeId),
                 bench_id(bench::kImuFdId),
                 dronecan_message_filter(dc::EscStatus::kDataTypeId),
                 dronecan_message_filter(dc::NodeStatus::kDataTypeId),
                 bench_id(bench::kTorqueCommandId),
                 bench_id(bench::kTorqueCommandFdId),
                 dronecan_message_filter(dc::RawCommand::kDataTypeId),
                 dronecan_message_filter(dc::ArmingStatus::kDataTypeId)};
  } else if (role == BusRole::plant_external_escs) {
    o.filters = {bench_id(bench::kTorqueCommandId), bench_id(bench::kTorqueCommandFdId),
                 dronecan_message_filter(dc::EscStatus::kDataTypeId),
                 dronecan_message_filter(dc::ArmingStatus::kDataTypeId),
                 dronecan_message_filter(dc::NodeStatus::kDataTypeId)};
  } else {
    // The emulated ESCs' allocation: the other allocatees' requests and the server's answers.
    o.filters = {bench_id(bench::kTorqueCommandId), bench_id(bench::kTorqueCommandFdId),
                 dronecan_message_filter(dc::RawCommand::kDataTypeId),
                 dronecan_message_filter(dc::ArmingStatus::kDataTypeId),
                 dronecan_message_filter(dc::NodeStatus::kDataTypeId),
                 can::dronecan_anonymous_filter(dc::Allocation::kDataTypeId),
                 dronecan_message_filter(dc::Allocation::kDataTypeId)};
  }
  // Room for a few hundred frames: a descheduled loop must not lose its commands.
  o.rcvbuf_bytes = 256 * 1024;
  return o;
}

CanBus CanBus::open(const std::string& iface, BusRole role, bool fd) {
  return CanBus(can::Socket::open(iface, bus_options(role, fd)));
}

CanBus::CanBus(can::Socket socket) noexcept
    : socket_(std::move(socket)), realtime_minus_monotonic_ns_(realtime_minus_monotonic_ns()) {}

BusListen listen_bus(CanBus& bus, std::int64_t listen_ns, std::uint8_t own_id) {
  BusListen out;
  RxDispatcher rx;
  can::Frame f;
  RxTime t;
  const std::int64_t end = rt::monotonic_now_ns() + listen_ns;
  for (std::int64_t now = rt::monotonic_now_ns(); now < end; now = rt::monotonic_now_ns()) {
    if (bus.receive(f, end - now, t) != can::RecvStatus::frame) continue;
    const RxEvent ev = rx.dispatch(f, static_cast<std::uint64_t>(t.rx_ns / 1000));
    if (ev.kind == RxEvent::Kind::bench) {
      if (std::holds_alternative<bench::ImuRate>(ev.bench) ||
          std::holds_alternative<bench::ImuAttitude>(ev.bench) ||
          std::holds_alternative<bench::ImuFd>(ev.bench)) {
        ++out.imu_frames;
      } else {
        ++out.commands;
      }
    } else if (ev.kind == RxEvent::Kind::dronecan) {
      if (ev.source_node == own_id) ++out.own_id_transfers;
      if (std::holds_alternative<dc::RawCommand>(ev.dronecan) ||
          std::holds_alternative<dc::ArmingStatus>(ev.dronecan)) {
        ++out.commands;
        out.command_source = ev.source_node;
      }
    }
  }
  return out;
}

std::int64_t realtime_minus_monotonic_ns() noexcept {
  timespec real{};
  clock_gettime(CLOCK_REALTIME, &real);
  return rt::to_ns(real) - rt::monotonic_now_ns();
}

bool CanBus::refill(std::int64_t timeout_ns) noexcept {
  rx_count_ = 0;
  rx_next_ = 0;
  bool waited = false;
  if (!rx_maybe_queued_ && timeout_ns > 0) {  // not waiting: one read all the same
    waited = true;
    const int ready = socket_.wait_readable(timeout_ns);
    if (ready < 0) {
      rx_error_ = can::RecvResult{};
      rx_error_.status = can::RecvStatus::error;
      rx_error_.errno_value = errno;
      return false;
    }
    if (ready == 0) return false;
  }
  const int n = socket_.receive_queued(rx_frames_, rx_results_, can::Socket::kMaxBatch);
  if (n < 0) {
    rx_error_ = rx_results_[0];
    rx_maybe_queued_ = false;
    return false;
  }
  rx_count_ = static_cast<std::size_t>(n);
  if (n > 0) ++batches_;
  rx_maybe_queued_ = rx_count_ == can::Socket::kMaxBatch;
  if (n == 0 && timeout_ns > 0 && !waited) return refill(timeout_ns);  // now wait, once
  return n > 0;
}

can::RecvStatus CanBus::receive(can::Frame& out, std::int64_t timeout_ns, RxTime& time) noexcept {
  if (rx_next_ == rx_count_ && !refill(timeout_ns)) {
    if (rx_error_.status == can::RecvStatus::error) {
      rx_error_.status = can::RecvStatus::timeout;  // reported once
      ++rx_.errors;
      return can::RecvStatus::error;
    }
    return can::RecvStatus::timeout;
  }
  const can::RecvResult& r = rx_results_[rx_next_];
  out = rx_frames_[rx_next_];
  ++rx_next_;
  switch (r.status) {
    case can::RecvStatus::frame:
      ++rx_.frames;
      if (++frames_since_offset_ >= kOffsetRefreshFrames) {  // 2 clock reads per 4096 frames
        frames_since_offset_ = 0;
        realtime_minus_monotonic_ns_ = realtime_minus_monotonic_ns();
      }
      time.kernel_realtime_ns = r.timestamp_ns;
      // No stamp (timestamps off): the caller's last clock reading.
      time.rx_ns = r.timestamp_ns != 0 ? r.timestamp_ns - realtime_minus_monotonic_ns_ : time.woke_ns;
      break;
    case can::RecvStatus::error_frame:
      ++rx_.error_frames;
      break;
    case can::RecvStatus::error:
      ++rx_.errors;
      break;
    case can::RecvStatus::timeout:
      break;
  }
  return r.status;
}

std::size_t CanBus::send(const TxBatch& batch) noexcept {
  const std::span<const can::Frame> frames = batch.view();
  std::size_t n = 0;
  can::SendStatus status[can::Socket::kMaxBatch];
  for (std::size_t at = 0; at < frames.size(); at += can::Socket::kMaxBatch) {
    const std::size_t count = std::min(frames.size() - at, can::Socket::kMaxBatch);
    n += socket_.send_many(frames.data() + at, status, count);
    for (std::size_t i = 0; i < count; ++i) {
      switch (status[i]) {
        case can::SendStatus::ok:
          ++tx_.sent;
          break;
        case can::SendStatus::dropped_enobufs:
        case can::SendStatus::dropped_would_block:
          ++tx_.dropped;
          break;
        case can::SendStatus::invalid_frame:
        case can::SendStatus::error:
          ++tx_.errors;
          break;
      }
    }
  }
  return n;
}

}  // namespace adrc::hil
