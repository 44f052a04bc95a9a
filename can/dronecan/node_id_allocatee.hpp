// The allocatee side of dynamic node-ID allocation (the rules A..E of the DSDL definition of
// uavcan.protocol.dynamic_node_id.Allocation), without I/O: what a node without an ID (an
// emulated ESC, as AM32 or libcanard's example ESC node) does to get one.
//
//   A  at start: the request timer runs with a random period of 600..1000 ms.
//   B  when it expires: it restarts, and a first-stage request goes out anonymously (preferred
//      node ID, first_part_of_unique_id, the first 6 bytes of the unique ID).
//   C  any Allocation message heard restarts the request timer.
//   D  an allocator's message (not anonymous) whose unique ID is a proper prefix of ours: after
//      a random follow-up delay of 0..400 ms, the next (up to) 6 bytes go out -- unless another
//      Allocation message is heard during the delay, which abandons the follow-up.
//   E  an allocator's message with our whole unique ID and a node ID: that is our node ID; the
//      allocatee stops.
//
// Requests are anonymous single frames: discriminator from the payload's CRC (transport.hpp),
// transfer ID counting up per request. Random periods come from a seeded generator (splitmix64),
// so a test replays the same timing for the same seed.
//
// Memory: ~80 bytes. Every member function is noexcept, allocation free and real-time safe
// except the constructor (configuration: throws std::invalid_argument). O(1) per call.
#pragma once

#include <cstdint>
#include <optional>

#include "can/dronecan/protocol_types.hpp"
#include "can/frame.hpp"

namespace adrc::can::dronecan {

struct AllocateeConfig {
  UniqueId unique_id{};
  std::uint8_t preferred_node_id = 0;  // 0: no preference; 1..127
  std::uint8_t priority = 30;          // as the specification's example exchange
  std::uint64_t seed = 1;              // of the random request periods and follow-up delays
};

struct AllocateeCounters {
  std::uint64_t first_stage_requests = 0;
  std::uint64_t followups = 0;           // second and third stages sent
  std::uint64_t followups_abandoned = 0;  // another Allocation heard during the delay
  std::uint64_t prefix_matches = 0;       // allocator messages that confirmed part of our ID
  std::uint64_t mismatches = 0;           // allocator messages for another unique ID
  std::uint64_t anonymous_heard = 0;      // other allocatees' requests
};

class NodeIdAllocatee {
 public:
  explicit NodeIdAllocatee(const AllocateeConfig& config);

  // Rule A: arms the request timer. Calling it again starts over (a restarted node).
  void start(std::uint64_t now_us) noexcept;

  // An Allocation transfer heard at now_us (anonymous: another allocatee's request). Rules C..E.
  void on_allocation(const Allocation& msg, bool anonymous, std::uint64_t now_us) noexcept;

  // The request frame due at now_us, if any (rule B or D). Call at least as often as
  // next_event_us() says.
  std::optional<Frame> poll(std::uint64_t now_us) noexcept;

  // When poll() has something to send next; nullopt once allocated or before start().
  std::optional<std::uint64_t> next_event_us() const noexcept;

  bool allocated() const noexcept { return node_id_ != 0; }
  std::uint8_t node_id() const noexcept { return node_id_; }
  const AllocateeCounters& counters() const noexcept { return counters_; }
  const AllocateeConfig& config() const noexcept { return config_; }

 private:
  std::uint64_t random_us(std::uint64_t min_us, std::uint64_t max_us) noexcept;
  Frame request_frame(std::size_t offset) noexcept;

  AllocateeConfig config_;
  std::uint64_t rng_state_;
  bool started_ = false;
  std::uint8_t node_id_ = 0;
  std::uint8_t transfer_id_ = 0;
  std::uint64_t request_at_us_ = 0;
  bool followup_pending_ = false;
  std::uint64_t followup_at_us_ = 0;
  std::size_t followup_offset_ = 0;
  AllocateeCounters counters_;
};

}  // namespace adrc::can::dronecan
