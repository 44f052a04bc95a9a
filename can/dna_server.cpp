#include "can/dna_server.hpp"

#include <stdexcept>
#include <utility>

namespace adrc::can {
namespace {

namespace dc = dronecan;

dc::AllocatorConfig allocator_config(const DronecanNode& node, bool identify) {
  if (node.node_id() == 0) {
    throw std::invalid_argument("the allocation server needs a node ID (the node is anonymous)");
  }
  dc::AllocatorConfig c;
  c.local_node_id = node.node_id();
  c.identify_unknown_nodes = identify;
  return c;
}

}  // namespace

const char* to_string(DnaEvent::Kind kind) noexcept {
  switch (kind) {
    case DnaEvent::Kind::allocated:
      return "allocated";
    case DnaEvent::Kind::identified:
      return "identified";
    case DnaEvent::Kind::mock_entry:
      return "mock_entry";
    case DnaEvent::Kind::other_allocator:
      return "other_allocator";
    case DnaEvent::Kind::save_failed:
      return "save_failed";
  }
  return "unknown";
}

DnaServer::DnaServer(DronecanNode& node, const dc::AllocationTable& initial,
                     dc::AllocationStore* store, bool identify_unknown_nodes,
                     std::function<void(const DnaEvent&)> on_event)
    : node_(node),
      allocator_(allocator_config(node, identify_unknown_nodes), initial, store),
      on_event_(std::move(on_event)) {}

void DnaServer::emit(DnaEvent ev) {
  if (ev.timestamp_us == 0) ev.timestamp_us = DronecanNode::now_us();
  if (on_event_) on_event_(ev);
}

void DnaServer::report_save_failures(std::uint64_t timestamp_us) {
  if (allocator_.counters().save_failures == save_failures_seen_) return;
  save_failures_seen_ = allocator_.counters().save_failures;
  DnaEvent ev;
  ev.kind = DnaEvent::Kind::save_failed;
  ev.timestamp_us = timestamp_us;
  ev.text = std::string(allocator_.last_save_error());
  emit(ev);
}

void DnaServer::handle(const dc::RxTransfer& t) {
  if (t.kind != dc::TransferKind::message) return;
  if (t.data_type_id == dc::NodeStatus::kDataTypeId && !t.anonymous) {
    allocator_.on_node_status(t.source_node);
    return;
  }
  if (t.data_type_id != dc::Allocation::kDataTypeId) return;
  dc::Allocation msg;
  if (dc::decode(t.payload, msg) != dc::DecodeStatus::ok) return;
  const dc::AllocatorAction act = allocator_.on_allocation(msg, t.anonymous, t.source_node,
                                                           t.timestamp_us);
  if (!t.anonymous && t.source_node != node_.node_id() && !other_allocators_.test(t.source_node)) {
    other_allocators_.set(t.source_node);
    DnaEvent ev;
    ev.kind = DnaEvent::Kind::other_allocator;
    ev.timestamp_us = t.timestamp_us;
    ev.source = t.source_node;
    emit(ev);
  }
  report_save_failures(t.timestamp_us);
  if (act.kind == dc::AllocatorAction::Kind::none) return;
  node_.broadcast(act.response, kAllocationPriority);
  if (act.kind == dc::AllocatorAction::Kind::allocated) {
    DnaEvent ev;
    ev.kind = DnaEvent::Kind::allocated;
    ev.timestamp_us = t.timestamp_us;
    ev.node_id = act.response.node_id;
    ev.preferred_node_id = act.preferred_node_id;
    ev.new_entry = act.new_entry;
    std::copy(act.response.unique_id.data.begin(), act.response.unique_id.data.end(),
              ev.unique_id.begin());
    emit(ev);
  }
}

void DnaServer::poll() {
  while (const auto id = allocator_.next_node_to_identify()) {
    const std::uint8_t node_id = *id;
    const int h = node_.call(
        dc::GetNodeInfo::kDataTypeId, dc::GetNodeInfo::kSignature, node_id, {},
        [this, node_id](const dc::ServiceEvent& ev) {
          DnaEvent out;
          out.node_id = node_id;
          dc::GetNodeInfo::Response info;
          if (ev.kind == dc::ServiceEvent::Kind::response &&
              dc::decode(ev.payload, info) == dc::DecodeStatus::ok) {
            allocator_.on_node_info(node_id, info.hardware_version.unique_id);
            const dc::AllocationEntry* e = allocator_.table().entry_for_node(node_id);
            out.kind = e != nullptr && e->origin == dc::AllocationEntry::Origin::identified
                           ? DnaEvent::Kind::identified
                           : DnaEvent::Kind::mock_entry;
            out.unique_id = info.hardware_version.unique_id;
            out.text = std::string(info.name.str());
          } else {
            allocator_.on_node_info_failed(node_id);
            out.kind = DnaEvent::Kind::mock_entry;
            out.text = ev.kind == dc::ServiceEvent::Kind::response ? "malformed GetNodeInfo answer"
                                                                   : "no GetNodeInfo answer";
          }
          emit(out);
          report_save_failures(DronecanNode::now_us());
        });
    if (h < 0) {
      allocator_.identify_later(node_id);  // no free call slot now: the next poll asks
      break;
    }
  }
}

}  // namespace adrc::can
