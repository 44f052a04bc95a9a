// Fuzzes DroneCAN reception: any frame sequence into the reassembler (the bench's types, the
// node types with services and anonymous frames addressed to node 42, and every type with a
// zero signature), completed transfers into the message, protocol and service decoders.
// Invariants: every frame has exactly one outcome; the session table never overflows; a
// delivered payload fits its type; services arrive only for node 42 and never from node 0;
// anonymous transfers are single-frame; a decoded message re-encodes to a payload that decodes
// to it.
#include <cstdint>
#include <cstring>
#include <span>
#include <variant>

#include "can/dronecan/messages.hpp"
#include "can/dronecan/param.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"
#include "fuzz_input.hpp"

namespace dc = adrc::can::dronecan;

namespace {

std::optional<dc::AcceptedType> accept_all(std::uint16_t, dc::TransferKind) noexcept {
  return dc::AcceptedType{0, dc::kMaxTransferPayload};
}

bool same(float a, float b) {
  return (a != a && b != b) || a == b;
}

bool same(const dc::Message& a, const dc::Message& b) {
  if (a.index() != b.index()) return false;
  if (const auto* x = std::get_if<dc::RawCommand>(&a)) {
    const auto& y = std::get<dc::RawCommand>(b);
    if (x->count != y.count) return false;
    for (std::size_t i = 0; i < x->count; ++i) {
      if (x->cmd[i] != y.cmd[i]) return false;
    }
    return true;
  }
  if (const auto* x = std::get_if<dc::EscStatus>(&a)) {
    const auto& y = std::get<dc::EscStatus>(b);
    return x->error_count == y.error_count && same(x->voltage, y.voltage) &&
           same(x->current, y.current) && same(x->temperature, y.temperature) && x->rpm == y.rpm &&
           x->power_rating_pct == y.power_rating_pct && x->esc_index == y.esc_index;
  }
  if (const auto* x = std::get_if<dc::NodeStatus>(&a)) {
    const auto& y = std::get<dc::NodeStatus>(b);
    return x->uptime_sec == y.uptime_sec && x->health == y.health && x->mode == y.mode &&
           x->sub_mode == y.sub_mode &&
           x->vendor_specific_status_code == y.vendor_specific_status_code;
  }
  return std::get<dc::ArmingStatus>(a).status == std::get<dc::ArmingStatus>(b).status;
}

void check_message(const dc::RxTransfer& t) {
  dc::Message m;
  if (dc::decode_transfer(t, m) != dc::DecodeStatus::ok) return;
  dc::Payload p;
  const auto len = std::visit([&](const auto& msg) { return dc::encode(msg, p); }, m);
  ADRC_FUZZ_CHECK(len.has_value());
  dc::RxTransfer again = t;
  again.payload = {p.data(), *len};
  dc::Message m2;
  ADRC_FUZZ_CHECK(dc::decode_transfer(again, m2) == dc::DecodeStatus::ok);
  ADRC_FUZZ_CHECK(same(m, m2));
}

template <class T>
void fixed_point(std::span<const std::uint8_t> payload) {
  T a;
  if (dc::decode(payload, a) != dc::DecodeStatus::ok) return;
  dc::Payload p;
  const auto len = dc::encode(a, p);
  ADRC_FUZZ_CHECK(len.has_value());
  T b;
  ADRC_FUZZ_CHECK(dc::decode({p.data(), *len}, b) == dc::DecodeStatus::ok);
  dc::Payload q;
  const auto len2 = dc::encode(b, q);
  ADRC_FUZZ_CHECK(len2 == len && std::memcmp(p.data(), q.data(), *len) == 0);
}

// A transfer of the node types into the decoder of its type and kind.
void check_node_transfer(const dc::RxTransfer& t) {
  ADRC_FUZZ_CHECK(t.payload.size() <= dc::kMaxTransferPayload);
  if (t.kind != dc::TransferKind::message) {
    ADRC_FUZZ_CHECK(t.destination_node == 42 && t.source_node != 0 && !t.anonymous);
  }
  if (t.anonymous) ADRC_FUZZ_CHECK(t.payload.size() <= dc::kSingleFramePayload);
  const bool req = t.kind == dc::TransferKind::service_request;
  if (t.kind == dc::TransferKind::message) {
    if (t.data_type_id == dc::Allocation::kDataTypeId) fixed_point<dc::Allocation>(t.payload);
    if (t.data_type_id == dc::LogMessage::kDataTypeId) fixed_point<dc::LogMessage>(t.payload);
    return;
  }
  switch (t.data_type_id) {
    case dc::GetNodeInfo::kDataTypeId:
      req ? fixed_point<dc::GetNodeInfo::Request>(t.payload)
          : fixed_point<dc::GetNodeInfo::Response>(t.payload);
      break;
    case dc::RestartNode::kDataTypeId:
      req ? fixed_point<dc::RestartNode::Request>(t.payload)
          : fixed_point<dc::RestartNode::Response>(t.payload);
      break;
    case dc::GetSet::kDataTypeId:
      req ? fixed_point<dc::GetSet::Request>(t.payload) : fixed_point<dc::GetSet::Response>(t.payload);
      break;
    case dc::ExecuteOpcode::kDataTypeId:
      req ? fixed_point<dc::ExecuteOpcode::Request>(t.payload)
          : fixed_point<dc::ExecuteOpcode::Response>(t.payload);
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::Reassembler bench_types(dc::ReassemblerConfig{dc::accept_bench_messages, 2'000'000, 0});
  dc::Reassembler all_types(dc::ReassemblerConfig{accept_all, 50'000, 42});
  dc::Reassembler node_types(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 42});
  adrc::fuzz::RecordReader reader(data, size);
  adrc::can::Frame f;
  std::uint64_t step = 0, t = 0, outcomes = 0;
  while (reader.next(f, step)) {
    t += step;
    for (dc::Reassembler* r : {&bench_types, &all_types, &node_types}) {
      dc::RxTransfer tr;
      const dc::RxStatus s = r->accept(f, t, tr);
      ADRC_FUZZ_CHECK(r->sessions_in_use() <= dc::Reassembler::kSessions);
      if (s == dc::RxStatus::complete) {
        ADRC_FUZZ_CHECK(tr.payload.size() <= dc::kMaxTransferPayload);
        if (r == &bench_types) check_message(tr);
        if (r == &node_types) check_node_transfer(tr);
      }
    }
    ++outcomes;
    if ((t & 0xFF) == 0) all_types.expire(t);
  }
  for (const dc::Reassembler* r : {&bench_types, &all_types, &node_types}) {
    const dc::RxCounters& c = r->counters();
    ADRC_FUZZ_CHECK(c.frames == outcomes);
    ADRC_FUZZ_CHECK(c.transfers == c.single_frame_transfers + c.multi_frame_transfers);
    ADRC_FUZZ_CHECK(c.transfers + c.discarded + c.rejected_frames() <= c.frames);
  }
  return 0;
}
