#include "can/dronecan/node_id_allocator.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace adrc::can::dronecan {
namespace {

bool is_zero(const UniqueId& id) noexcept {
  return std::all_of(id.begin(), id.end(), [](std::uint8_t b) { return b == 0; });
}

bool matchable(const AllocationEntry& e) noexcept {
  return e.origin != AllocationEntry::Origin::mock && !is_zero(e.unique_id);
}

constexpr std::size_t kStage3Bytes = kUniqueIdLength - 2 * Allocation::kMaxUniqueIdInRequest;

// The stage a request claims to be (1, 2, 3), or 0 when its length fits none.
int request_stage(const Allocation& msg) noexcept {
  const std::size_t n = msg.unique_id.len;
  if (msg.first_part_of_unique_id) {
    // Six bytes on classic CAN; the whole unique ID at once on CAN FD.
    return n == Allocation::kMaxUniqueIdInRequest || n == kUniqueIdLength ? 1 : 0;
  }
  if (n == Allocation::kMaxUniqueIdInRequest) return 2;
  if (n == kStage3Bytes) return 3;
  return 0;
}

int expected_stage(std::size_t bytes_so_far) noexcept {
  if (bytes_so_far == 0) return 1;
  if (bytes_so_far >= 2 * Allocation::kMaxUniqueIdInRequest) return 3;
  if (bytes_so_far >= Allocation::kMaxUniqueIdInRequest) return 2;
  return 0;
}

}  // namespace

const char* to_string(AllocationEntry::Origin origin) noexcept {
  switch (origin) {
    case AllocationEntry::Origin::allocated:
      return "allocated";
    case AllocationEntry::Origin::identified:
      return "identified";
    case AllocationEntry::Origin::mock:
      return "mock";
  }
  return "unknown";
}

std::optional<std::uint8_t> AllocationTable::find(const UniqueId& unique_id) const noexcept {
  if (is_zero(unique_id)) return std::nullopt;
  for (const AllocationEntry& e : entries()) {
    if (matchable(e) && e.unique_id == unique_id) return e.node_id;
  }
  return std::nullopt;
}

const AllocationEntry* AllocationTable::entry_for_node(std::uint8_t node_id) const noexcept {
  for (const AllocationEntry& e : entries()) {
    if (e.node_id == node_id) return &e;
  }
  return nullptr;
}

AllocationTable::AddStatus AllocationTable::add(const AllocationEntry& entry) noexcept {
  if (entry.node_id == 0 || entry.node_id > kMaxNodeId) return AddStatus::invalid_node_id;
  if (has_node(entry.node_id)) return AddStatus::node_id_taken;
  if (matchable(entry) && find(entry.unique_id)) return AddStatus::unique_id_taken;
  if (size_ == entries_.size()) return AddStatus::full;
  entries_[size_++] = entry;
  return AddStatus::ok;
}

void AllocationTable::remove(std::uint8_t node_id) noexcept {
  const auto end = entries_.begin() + static_cast<std::ptrdiff_t>(size_);
  const auto it = std::remove_if(entries_.begin(), end,
                                 [&](const AllocationEntry& e) { return e.node_id == node_id; });
  size_ = static_cast<std::size_t>(it - entries_.begin());
}

const char* to_string(AllocationTable::AddStatus status) noexcept {
  switch (status) {
    case AllocationTable::AddStatus::ok:
      return "ok";
    case AllocationTable::AddStatus::invalid_node_id:
      return "node ID outside 1..127";
    case AllocationTable::AddStatus::node_id_taken:
      return "node ID already in the table";
    case AllocationTable::AddStatus::unique_id_taken:
      return "unique ID already in the table";
    case AllocationTable::AddStatus::full:
      return "table full";
  }
  return "unknown";
}

NodeIdAllocator::NodeIdAllocator(const AllocatorConfig& config, const AllocationTable& initial,
                                 AllocationStore* store)
    : config_(config), table_(initial), store_(store) {
  if (config.local_node_id == 0 || config.local_node_id > kMaxNodeId) {
    throw std::invalid_argument("NodeIdAllocator: local_node_id = " +
                                std::to_string(config.local_node_id) + " outside [1, 127]");
  }
  if (config.followup_timeout_us == 0) {
    throw std::invalid_argument("NodeIdAllocator: followup_timeout_us must be > 0");
  }
}

bool NodeIdAllocator::occupied(std::uint8_t node_id) const noexcept {
  return node_id == 0 || node_id > kMaxDynamicNodeId || node_id == config_.local_node_id ||
         table_.has_node(node_id) || seen_.test(node_id);
}

std::optional<std::uint8_t> NodeIdAllocator::choose_node_id(std::uint8_t preferred) const noexcept {
  // 0 (no preference) and the reserved 126/127 start at the top: the highest free ID.
  const int start = preferred == 0 || preferred > kMaxDynamicNodeId ? kMaxDynamicNodeId : preferred;
  for (int id = start; id <= kMaxDynamicNodeId; ++id) {
    if (!occupied(static_cast<std::uint8_t>(id))) return static_cast<std::uint8_t>(id);
  }
  for (int id = start - 1; id >= 1; --id) {
    if (!occupied(static_cast<std::uint8_t>(id))) return static_cast<std::uint8_t>(id);
  }
  return std::nullopt;
}

bool NodeIdAllocator::save() noexcept {
  if (store_ == nullptr) return true;
  if (store_->save(table_)) return true;
  ++counters_.save_failures;
  last_save_error_ = store_->error();
  return false;
}

AllocatorAction NodeIdAllocator::on_allocation(const Allocation& msg, bool anonymous,
                                               std::uint8_t source_node,
                                               std::uint64_t now_us) noexcept {
  AllocatorAction action;
  if (!anonymous) {
    if (source_node != config_.local_node_id) ++counters_.other_allocator;
    return action;
  }
  ++counters_.requests;
  if (current_.len > 0 && now_us > last_request_us_ + config_.followup_timeout_us) {
    ++counters_.exchange_timeouts;
    current_ = {};
  }
  const int stage = request_stage(msg);
  if (stage == 0) {
    ++counters_.malformed_requests;  // ignored without resetting the exchange
    return action;
  }
  if (stage == 1) {
    if (current_.len > 0) ++counters_.exchange_restarts;
    current_ = {};
  } else if (stage != expected_stage(current_.len)) {
    ++counters_.unexpected_stage;
    return action;
  }
  const std::span<const std::uint8_t> bytes = msg.unique_id.view();
  std::copy(bytes.begin(), bytes.end(), current_.data.begin() + current_.len);
  current_.len = static_cast<std::uint8_t>(current_.len + bytes.size());
  last_request_us_ = now_us;

  if (current_.len < kUniqueIdLength) {
    action.kind = AllocatorAction::Kind::followup;
    action.response.unique_id = current_;
    ++counters_.followups_sent;
    return action;
  }

  UniqueId unique_id{};
  std::copy(current_.data.begin(), current_.data.end(), unique_id.begin());
  current_ = {};
  std::optional<std::uint8_t> node_id = table_.find(unique_id);
  const bool new_entry = !node_id.has_value();
  if (new_entry) {
    node_id = choose_node_id(msg.node_id);
    if (!node_id) {
      ++counters_.no_free_node_id;
      return action;
    }
    if (table_.add({unique_id, *node_id, AllocationEntry::Origin::allocated}) !=
        AllocationTable::AddStatus::ok) {
      ++counters_.no_free_node_id;  // full: cannot happen with a free ID, kept for safety
      return action;
    }
    if (!save()) {
      table_.remove(*node_id);
      return action;
    }
    ++counters_.new_entries;
  }
  seen_.reset(*node_id);
  ++counters_.allocations;
  action.kind = AllocatorAction::Kind::allocated;
  action.response.node_id = *node_id;
  action.response.unique_id.assign(unique_id);
  action.preferred_node_id = msg.node_id;
  action.new_entry = new_entry;
  return action;
}

void NodeIdAllocator::on_node_status(std::uint8_t node_id) noexcept {
  if (node_id == 0 || node_id > kMaxNodeId) return;
  if (node_id == config_.local_node_id) {
    ++counters_.own_id_seen;
    return;
  }
  if (!table_.has_node(node_id)) seen_.set(node_id);
}

std::optional<std::uint8_t> NodeIdAllocator::next_node_to_identify() noexcept {
  if (!config_.identify_unknown_nodes) return std::nullopt;
  // 126 and 127 are never handed out: nothing to record for them.
  for (std::size_t id = 1; id <= kMaxDynamicNodeId; ++id) {
    if (seen_.test(id) && !identifying_.test(id) && !table_.has_node(static_cast<std::uint8_t>(id))) {
      identifying_.set(id);
      return static_cast<std::uint8_t>(id);
    }
  }
  return std::nullopt;
}

void NodeIdAllocator::record_seen(std::uint8_t node_id, const UniqueId& unique_id,
                                  AllocationEntry::Origin origin) noexcept {
  if (node_id == 0 || node_id > kMaxNodeId) return;
  identifying_.reset(node_id);
  if (table_.has_node(node_id)) return;
  AllocationEntry e{unique_id, node_id, origin};
  if (origin == AllocationEntry::Origin::identified && (is_zero(unique_id) || table_.find(unique_id))) {
    // Nothing to match it by later (or its unique ID belongs to another entry): occupied all
    // the same.
    e.origin = AllocationEntry::Origin::mock;
  }
  if (table_.add(e) != AllocationTable::AddStatus::ok) return;
  if (e.origin == AllocationEntry::Origin::mock) {
    ++counters_.mock_entries;
  } else {
    ++counters_.identified;
  }
  seen_.reset(node_id);
  (void)save();  // a failure leaves the entry in memory: the ID stays occupied
}

void NodeIdAllocator::on_node_info(std::uint8_t node_id, const UniqueId& unique_id) noexcept {
  record_seen(node_id, unique_id, AllocationEntry::Origin::identified);
}

void NodeIdAllocator::identify_later(std::uint8_t node_id) noexcept {
  if (node_id <= kMaxNodeId) identifying_.reset(node_id);
}

void NodeIdAllocator::on_node_info_failed(std::uint8_t node_id) noexcept {
  record_seen(node_id, UniqueId{}, AllocationEntry::Origin::mock);
}

}  // namespace adrc::can::dronecan
