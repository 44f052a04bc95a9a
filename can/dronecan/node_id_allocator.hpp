// The centralised (non-redundant) dynamic node-ID allocator of the DroneCAN specification
// (section 6, "Dynamic node ID allocation"), without I/O.
//
// Exchange (uavcan.protocol.dynamic_node_id.Allocation, see protocol_types.hpp): an allocatee
// sends its 16-byte unique ID in three anonymous single-frame requests of 6, 6 and 4 bytes
// (stage 1 has first_part_of_unique_id set). The allocator answers stage 1 and 2 with the
// bytes received so far (node_id 0), and stage 3 with the whole unique ID and the node ID. A
// stage is accepted only when it is the expected one; a follow-up later than 500 ms after the
// last accepted request resets the exchange (FOLLOWUP_TIMEOUT_MS), and a first-stage request
// always starts a new exchange (as in the specification's reference, a freshly started
// allocatee need not wait for someone else's stalled exchange). Non-anonymous Allocation
// messages come from another allocator: counted (two allocators on one bus is a configuration
// error the tools report), never acted on.
//
// Choice of the node ID: the one in the table for that unique ID; else the preferred ID if it
// is free, else the first free one searching upward to 125, then downward to 1; without a
// preference (0), the highest free one (125 down). A preference of 126 or 127 counts as 125:
// those two are reserved for maintenance tools and never handed out. Occupied: every node ID in
// the table, the allocator's own, and every node seen in NodeStatus (a static node) -- seen
// nodes without a table entry are identified with GetNodeInfo (next_node_to_identify) and
// recorded with their unique ID, or, when they do not answer (3 attempts by the caller's
// ServiceClient), as a mock entry with a zero unique ID, as the specification requires.
//
// Several allocatees at once: the specification's allocator serves one exchange at a time,
// and so does this one. The allocatees' own rules make them converge: every Allocation message
// restarts every allocatee's 600..1000 ms request timer, and an exchange's messages are at most
// 400 ms apart (the follow-up delay), so once one allocatee is being served the others stay
// quiet until it is done; two that start together either collide in the first stage (the later
// first-stage request restarts the exchange, the other allocatee hears an Allocation message
// during its follow-up delay and abandons) or share their first six bytes and are told apart
// by the second and third stages. Each allocatee then takes about one request period plus two
// follow-up delays: 0.6..1.8 s, one after another.
//
// Persistence: the allocator calls AllocationStore::save() with the whole table after every new
// entry and before it answers; when saving fails, an allocation is rolled back and not answered
// (the allocatee asks again), an identification is kept in memory (the ID stays occupied).
//
// Memory: about 2.5 KiB, fixed. RT-safety: every member function is noexcept and allocation free
// except the constructor (configuration, throws); those that may add a table entry call
// store.save(), whose RT-safety is the store's (a file store is not: run the allocator on a
// non-real-time thread).
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"

namespace adrc::can::dronecan {

inline constexpr std::uint8_t kMaxDynamicNodeId = 125;  // 126, 127: maintenance tools

struct AllocationEntry {
  enum class Origin : std::uint8_t {
    allocated = 0,   // handed out by an allocator
    identified = 1,  // a node found on the bus that told its unique ID (GetNodeInfo)
    mock = 2,        // a node found on the bus that did not answer: unique ID unknown (zeros)
  };
  UniqueId unique_id{};
  std::uint8_t node_id = 0;
  Origin origin = Origin::allocated;
};

const char* to_string(AllocationEntry::Origin origin) noexcept;

// Unique ID -> node ID, at most one entry per node ID and per (non-zero) unique ID. Grows
// only, as the specification says (it may be wiped as a whole). RT-safe, O(entries).
class AllocationTable {
 public:
  static constexpr std::size_t kCapacity = kMaxNodeId;

  enum class AddStatus : std::int8_t {
    ok = 0,
    invalid_node_id = -1,    // not 1..127
    node_id_taken = -2,      // the node ID has an entry
    unique_id_taken = -3,    // the (non-zero) unique ID has an entry
    full = -4,
  };

  // The node ID recorded for this unique ID (mock entries and zero unique IDs never match).
  std::optional<std::uint8_t> find(const UniqueId& unique_id) const noexcept;
  const AllocationEntry* entry_for_node(std::uint8_t node_id) const noexcept;
  bool has_node(std::uint8_t node_id) const noexcept { return entry_for_node(node_id) != nullptr; }
  AddStatus add(const AllocationEntry& entry) noexcept;
  // Removes the entry of node_id (an allocation that could not be saved).
  void remove(std::uint8_t node_id) noexcept;
  void clear() noexcept { size_ = 0; }

  std::span<const AllocationEntry> entries() const noexcept { return {entries_.data(), size_}; }
  std::size_t size() const noexcept { return size_; }

 private:
  std::array<AllocationEntry, kCapacity> entries_{};
  std::size_t size_ = 0;
};

const char* to_string(AllocationTable::AddStatus status) noexcept;

// Where a table is kept across restarts. save() must make the whole table durable or fail.
class AllocationStore {
 public:
  virtual ~AllocationStore() = default;
  virtual bool save(const AllocationTable& table) noexcept = 0;
  // Why the last save() failed.
  virtual std::string_view error() const noexcept = 0;
};

struct AllocatorConfig {
  std::uint8_t local_node_id = 0;  // the allocator's own node ID, 1..127
  std::uint64_t followup_timeout_us = std::uint64_t{Allocation::kFollowupTimeoutMs} * 1000;
  bool identify_unknown_nodes = true;  // GetNodeInfo of nodes seen without an entry
};

struct AllocatorCounters {
  std::uint64_t requests = 0;        // anonymous Allocation requests received
  std::uint64_t followups_sent = 0;  // stage 1 and 2 answered
  std::uint64_t allocations = 0;     // exchanges completed (a node ID answered)
  std::uint64_t new_entries = 0;     // of them, unique IDs seen for the first time
  std::uint64_t exchange_timeouts = 0;  // exchanges reset by the follow-up timeout
  std::uint64_t exchange_restarts = 0;  // exchanges replaced by a new first stage
  std::uint64_t identified = 0;         // nodes recorded from GetNodeInfo
  std::uint64_t mock_entries = 0;       // nodes recorded without a unique ID
  // Rejections:
  std::uint64_t malformed_requests = 0;   // a unique-ID length that fits no stage
  std::uint64_t unexpected_stage = 0;     // a follow-up without (or out of) an exchange
  std::uint64_t other_allocator = 0;      // a non-anonymous Allocation from another node
  std::uint64_t no_free_node_id = 0;      // every ID 1..125 occupied
  std::uint64_t save_failures = 0;        // AllocationStore::save() failed
  std::uint64_t own_id_seen = 0;          // a NodeStatus from the allocator's own node ID
};

struct AllocatorAction {
  enum class Kind : std::uint8_t {
    none,       // nothing to send
    followup,   // answer a first or second stage: broadcast `response`
    allocated,  // the exchange is complete: broadcast `response` (carries the node ID)
  };
  Kind kind = Kind::none;
  Allocation response;      // to broadcast from the allocator's node ID
  std::uint8_t preferred_node_id = 0;  // allocated: what the allocatee asked for
  bool new_entry = false;              // allocated: the unique ID was not in the table
};

class NodeIdAllocator {
 public:
  // `initial` is the table loaded from the store (may be empty); `store` may be null (nothing is
  // kept). Throws std::invalid_argument for a local node ID outside 1..127 or a follow-up
  // timeout of 0. Not RT-safe.
  NodeIdAllocator(const AllocatorConfig& config, const AllocationTable& initial,
                  AllocationStore* store);

  // An Allocation message received at now_us: `anonymous` as the transfer was. Returns what to
  // broadcast. See the header comment for the rules.
  AllocatorAction on_allocation(const Allocation& msg, bool anonymous, std::uint8_t source_node,
                                std::uint64_t now_us) noexcept;

  // A NodeStatus from node_id: that ID is in use.
  void on_node_status(std::uint8_t node_id) noexcept;

  // A node seen in NodeStatus without a table entry and not yet being identified (marked as
  // being identified now), lowest ID first, 1..125 only (126 and 127 are never handed out);
  // nullopt when there is none (or identification is off). Ask it GetNodeInfo, then report with on_node_info / on_node_info_failed.
  std::optional<std::uint8_t> next_node_to_identify() noexcept;
  // Its GetNodeInfo answer: recorded with its unique ID (a zero or already recorded unique ID
  // makes a mock entry: the ID is occupied all the same).
  void on_node_info(std::uint8_t node_id, const UniqueId& unique_id) noexcept;
  // It did not answer any attempt: a mock entry.
  void on_node_info_failed(std::uint8_t node_id) noexcept;
  // The caller could not ask now (no free call slot): hand it out again later.
  void identify_later(std::uint8_t node_id) noexcept;

  // Occupied: in the table, seen on the bus, the allocator's own ID, 0, 126 and 127.
  bool occupied(std::uint8_t node_id) const noexcept;
  // The node ID the allocator would give for this preference now (nullopt: none free).
  std::optional<std::uint8_t> choose_node_id(std::uint8_t preferred) const noexcept;

  // Bytes of the unique ID received in the exchange in progress (0: none).
  std::size_t exchange_bytes() const noexcept { return current_.len; }
  const AllocationTable& table() const noexcept { return table_; }
  const AllocatorCounters& counters() const noexcept { return counters_; }
  // The last save() failure, empty if none (valid until the next save).
  std::string_view last_save_error() const noexcept { return last_save_error_; }

 private:
  bool save() noexcept;
  void record_seen(std::uint8_t node_id, const UniqueId& unique_id,
                   AllocationEntry::Origin origin) noexcept;

  AllocatorConfig config_;
  AllocationTable table_;
  AllocationStore* store_;
  AllocatorCounters counters_;
  ByteString<kUniqueIdLength> current_;  // unique ID bytes of the exchange in progress
  std::uint64_t last_request_us_ = 0;
  std::bitset<kMaxNodeId + 1> seen_;         // NodeStatus seen, no table entry
  std::bitset<kMaxNodeId + 1> identifying_;  // handed out by next_node_to_identify
  std::string_view last_save_error_;
};

}  // namespace adrc::can::dronecan
