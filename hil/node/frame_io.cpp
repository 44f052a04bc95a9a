#include "hil/node/frame_io.hpp"

#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::hil {

namespace dc = can::dronecan;

DronecanSender::DronecanSender(std::uint8_t node_id) : node_id_(node_id) {
  require_range("DronecanSender", "node_id", node_id, 1, dc::kMaxNodeId);
}

RxDispatcher::RxDispatcher() : reassembler_(dc::ReassemblerConfig{dc::accept_bench_messages}) {}

RxEvent RxDispatcher::dispatch(const can::Frame& frame, std::uint64_t timestamp_us) noexcept {
  ++counters_.frames;
  RxEvent ev;
  if (!frame.extended) {
    if (bench_.decode(frame, ev.bench) == can::bench::BenchStatus::ok) {
      ev.kind = RxEvent::Kind::bench;
      ++counters_.bench;
    } else {
      ++counters_.rejected;
    }
    return ev;
  }
  dc::RxTransfer t;
  const dc::RxStatus s = reassembler_.accept(frame, timestamp_us, t);
  if (s == dc::RxStatus::in_progress || s == dc::RxStatus::discarded) {
    ev.kind = RxEvent::Kind::in_progress;
    return ev;
  }
  if (s != dc::RxStatus::complete) {
    ++counters_.rejected;
    return ev;
  }
  if (dc::decode_transfer(t, ev.dronecan) != dc::DecodeStatus::ok) {
    ++counters_.decode_errors;
    return ev;
  }
  ev.kind = RxEvent::Kind::dronecan;
  ev.source_node = t.source_node;
  ev.transfer_id = t.transfer_id;
  ++counters_.dronecan;
  return ev;
}

}  // namespace adrc::hil
