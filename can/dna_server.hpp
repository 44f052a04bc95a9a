// The dynamic node-ID allocation server on a DronecanNode: the pure NodeIdAllocator fed with the
// node's Allocation and NodeStatus transfers, its answers broadcast from the node's ID, and the
// nodes it has to identify asked GetNodeInfo through the node's service client (the node's
// attempts, 3 by default, are the specification's "at least 3 attempts"). What happens is
// reported as DnaEvents (allocations, identifications, another allocator on the bus, a table
// that could not be saved).
//
// Used by `hil-can dna`; meant for any non-real-time thread that owns a DronecanNode (the
// allocator's store writes files). Not RT-safe.
#pragma once

#include <bitset>
#include <cstdint>
#include <functional>
#include <string>

#include "can/dronecan/node_id_allocator.hpp"
#include "can/dronecan_node.hpp"

namespace adrc::can {

// The priority of the allocator's answers: low, as in the specification's example exchange;
// allocation never competes with control traffic.
inline constexpr std::uint8_t kAllocationPriority = 30;

struct DnaEvent {
  enum class Kind : std::uint8_t {
    allocated,        // node_id given to unique_id (new_entry: first time seen)
    identified,       // a node found on the bus recorded with its unique ID (text: its name)
    mock_entry,       // a node found on the bus that did not answer GetNodeInfo (or had no ID)
    other_allocator,  // `source` answers allocation requests too (reported once per node)
    save_failed,      // the table could not be saved (text: why); the allocation was not made
  };
  Kind kind = Kind::allocated;
  std::uint64_t timestamp_us = 0;
  std::uint8_t node_id = 0;
  std::uint8_t preferred_node_id = 0;
  bool new_entry = false;
  dronecan::UniqueId unique_id{};
  std::uint8_t source = 0;
  std::string text;
};

const char* to_string(DnaEvent::Kind kind) noexcept;

class DnaServer {
 public:
  // The allocator uses the node's ID (the node must have one: throws std::invalid_argument).
  DnaServer(DronecanNode& node, const dronecan::AllocationTable& initial,
            dronecan::AllocationStore* store, bool identify_unknown_nodes,
            std::function<void(const DnaEvent&)> on_event);

  // Every transfer the node receives (its on_transfer handler calls this).
  void handle(const dronecan::RxTransfer& transfer);
  // Starts the GetNodeInfo calls the allocator wants; call once per loop.
  void poll();

  const dronecan::NodeIdAllocator& allocator() const noexcept { return allocator_; }

 private:
  void emit(DnaEvent ev);
  void report_save_failures(std::uint64_t timestamp_us);

  DronecanNode& node_;
  dronecan::NodeIdAllocator allocator_;
  std::function<void(const DnaEvent&)> on_event_;
  std::bitset<dronecan::kMaxNodeId + 1> other_allocators_;
  std::uint64_t save_failures_seen_ = 0;
};

}  // namespace adrc::can
