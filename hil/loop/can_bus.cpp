#include "hil/loop/can_bus.hpp"

#include <ctime>
#include <utility>

#include "rt/clock.hpp"

namespace adrc::hil {

namespace bench = can::bench;
namespace dc = can::dronecan;

can::Filter dronecan_message_filter(std::uint16_t data_type_id) noexcept {
  // Message IDs: priority[28:24] data_type_id[23:8] service_not_message[7]=0 source[6:0].
  return can::Filter{static_cast<std::uint32_t>(data_type_id) << 8, 0x00FFFF80u,
                     can::Filter::Format::extended, false};
}

can::Options bus_options(BusRole role, bool fd) {
  can::Options o;
  o.fd = fd;
  o.timestamps = true;
  o.loopback = true;  // other processes on this host (the other node, candump) see our frames
  o.receive_own = false;
  const auto bench_id = [](std::uint32_t id) { return can::Filter::exact(id, false); };
  if (role == BusRole::controller) {
    o.filters = {bench_id(bench::kImuRateId), bench_id(bench::kImuAttitudeId),
                 bench_id(bench::kImuFdId), dronecan_message_filter(dc::EscStatus::kDataTypeId),
                 dronecan_message_filter(dc::NodeStatus::kDataTypeId)};
  } else {
    o.filters = {bench_id(bench::kTorqueCommandId), bench_id(bench::kTorqueCommandFdId),
                 dronecan_message_filter(dc::RawCommand::kDataTypeId),
                 dronecan_message_filter(dc::ArmingStatus::kDataTypeId),
                 dronecan_message_filter(dc::NodeStatus::kDataTypeId)};
  }
  // Room for a few hundred frames: a descheduled loop must not lose its commands.
  o.rcvbuf_bytes = 256 * 1024;
  return o;
}

CanBus CanBus::open(const std::string& iface, BusRole role, bool fd) {
  return CanBus(can::Socket::open(iface, bus_options(role, fd)));
}

std::int64_t realtime_minus_monotonic_ns() noexcept {
  timespec real{};
  clock_gettime(CLOCK_REALTIME, &real);
  return rt::to_ns(real) - rt::monotonic_now_ns();
}

can::RecvStatus CanBus::receive(can::Frame& out, std::int64_t timeout_ns, RxTime& time) noexcept {
  const can::RecvResult r = socket_.receive(out, timeout_ns);
  time.woke_ns = rt::monotonic_now_ns();
  switch (r.status) {
    case can::RecvStatus::frame:
      ++rx_.frames;
      time.kernel_realtime_ns = r.timestamp_ns;
      time.rx_ns =
          r.timestamp_ns != 0 ? r.timestamp_ns - realtime_minus_monotonic_ns() : time.woke_ns;
      // A stamp a little in the future (clock read order) is taken as now.
      if (time.rx_ns > time.woke_ns) time.rx_ns = time.woke_ns;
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
  std::size_t n = 0;
  for (const can::Frame& f : batch.view()) {
    switch (socket_.send(f)) {
      case can::SendStatus::ok:
        ++tx_.sent;
        ++n;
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
  return n;
}

}  // namespace adrc::hil
