#include "hil/node/frame_io.hpp"

#include <stdexcept>
#include <string>

#include "can/dronecan/protocol_types.hpp"
#include "common/config_error.hpp"

namespace adrc::hil {

namespace dc = can::dronecan;

DronecanSender::DronecanSender(std::uint8_t node_id) : node_id_(node_id) {
  require_range("DronecanSender", "node_id", node_id, 1, dc::kMaxNodeId);
}

namespace {

// The bench's messages and the node-ID allocation (the plant's ESCs are allocatees).
std::optional<dc::AcceptedType> accept_bench_and_allocation(std::uint16_t data_type_id,
                                                            dc::TransferKind kind) noexcept {
  if (kind == dc::TransferKind::message && data_type_id == dc::Allocation::kDataTypeId) {
    return dc::AcceptedType{dc::Allocation::kSignature, dc::Allocation::kMaxPayload};
  }
  return dc::accept_bench_messages(data_type_id, kind);
}

}  // namespace

RxDispatcher::RxDispatcher()
    : reassembler_(dc::ReassemblerConfig{accept_bench_and_allocation}) {}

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
  ev.source_node = t.source_node;
  ev.transfer_id = t.transfer_id;
  if (t.kind == dc::TransferKind::message && t.data_type_id == dc::Allocation::kDataTypeId) {
    if (dc::decode(t.payload, ev.allocation) != dc::DecodeStatus::ok) {
      ++counters_.decode_errors;
      return ev;
    }
    ev.kind = RxEvent::Kind::allocation;
    ev.anonymous = t.anonymous;
    ++counters_.dronecan;
    return ev;
  }
  if (dc::decode_transfer(t, ev.dronecan) != dc::DecodeStatus::ok) {
    ++counters_.decode_errors;
    return ev;
  }
  ev.kind = RxEvent::Kind::dronecan;
  ++counters_.dronecan;
  return ev;
}

}  // namespace adrc::hil
