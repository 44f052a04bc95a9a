// The bus fault injector's core: what happens to each frame between the controller's interface
// and the plant's, without any I/O. The SocketCAN program (apps/hil-fault) feeds it the frames it
// receives and sends what it hands back when due; tests and fuzzers drive it directly.
//
//   fault::Injector inj(plan);                        // configure: sizes everything
//   inj.direction(Direction::to_plant).receive(frame, t_ns);
//   while (inj.direction(d).pop_due(now_ns, out)) send(out);
//   wait until min over d of inj.direction(d).next_due_ns()
//
// Times are nanoseconds since the injector's time zero (the rules' windows count from it), from a
// clock that does not go backwards. Deterministic: for a given plan (seed included) the output
// depends only on the frames and their times.
//
// Lifecycle and RT-safety: the constructors allocate (and validate the plan, throwing PlanError);
// receive(), pop_due(), next_due_ns() and the counters are RT-safe: no allocation, no lock, no
// I/O, bounded work (O(rules + held frames + log queue) per call). The queue has a fixed capacity
// (FaultPlan::queue_frames); a frame that finds it full is counted, never silently lost.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "can/frame.hpp"
#include "fault/plan.hpp"
#include "fault/rng.hpp"

namespace adrc::fault {

inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

// What one rule did in one direction. Frame counts.
struct RuleCounters {
  std::uint64_t seen = 0;        // frames its match accepted
  std::uint64_t active = 0;      // ... within its window
  std::uint64_t dropped = 0;     // drop
  std::uint64_t corrupted = 0;   // corrupt: changed
  std::uint64_t not_corruptible = 0;  // corrupt chose the frame, the target was not in it
  std::uint64_t delayed = 0;     // delay: given a delay > 0
  std::uint64_t duplicated = 0;  // duplicate: extra copies made
  std::uint64_t reordered = 0;   // reorder: held back
  std::uint64_t stuck = 0;       // stuck: frames replaced by (freeze) or absorbed into (repeat) a kept one
  std::uint64_t injected = 0;    // babble frames and stuck repeats made
  std::uint64_t skipped = 0;     // babble / repeat periods skipped because the caller was late
};

// One direction's totals. Conservation (checked by the tests and the fuzzer):
//   seen == forwarded + dropped + absorbed + queue_full + pending originals
//   sent == forwarded + duplicates_sent + injected_sent
struct DirectionCounters {
  std::uint64_t seen = 0;             // frames received
  std::uint64_t forwarded = 0;        // of those, sent on (possibly late, changed or reordered)
  std::uint64_t dropped = 0;          // lost to a drop fault
  std::uint64_t absorbed = 0;         // swallowed by a stuck transmitter (repeat mode)
  std::uint64_t delayed = 0;          // given a delay > 0 by some rule
  std::uint64_t corrupted = 0;        // changed by a corrupt fault
  std::uint64_t stuck = 0;            // content replaced by a stuck (freeze) fault
  std::uint64_t reordered = 0;        // held back by a reorder fault
  std::uint64_t duplicates_sent = 0;  // extra copies sent
  std::uint64_t injected_sent = 0;    // babble frames and stuck repeats sent
  std::uint64_t queue_full = 0;       // received frames lost because the queue was full
  std::uint64_t queue_full_extra = 0;  // copies / injected frames not made for the same reason
  std::uint64_t sent = 0;             // every frame handed out by pop_due
};

// Lists every counter once with its name (for the JSON summary and the tests).
template <class C, class V>
void visit_counters(C& c, V&& v) {
  v("seen", c.seen);
  v("forwarded", c.forwarded);
  v("dropped", c.dropped);
  v("absorbed", c.absorbed);
  v("delayed", c.delayed);
  v("corrupted", c.corrupted);
  v("stuck", c.stuck);
  v("reordered", c.reordered);
  v("duplicates_sent", c.duplicates_sent);
  v("injected_sent", c.injected_sent);
  v("queue_full", c.queue_full);
  v("queue_full_extra", c.queue_full_extra);
  v("sent", c.sent);
}

template <class C, class V>
void visit_rule_counters(C& c, V&& v) {
  v("seen", c.seen);
  v("active", c.active);
  v("dropped", c.dropped);
  v("corrupted", c.corrupted);
  v("not_corruptible", c.not_corruptible);
  v("delayed", c.delayed);
  v("duplicated", c.duplicated);
  v("reordered", c.reordered);
  v("stuck", c.stuck);
  v("injected", c.injected);
  v("skipped", c.skipped);
}

// Where a frame handed out by pop_due() came from.
enum class Origin : std::uint8_t { original, duplicate, injected };

// One direction: its rules, its queue, its counters.
class DirectionInjector {
 public:
  // Validates the plan (PlanError) and keeps the rules that include `direction`. Allocates.
  DirectionInjector(const FaultPlan& plan, Direction direction);

  // A frame received at t_ns (non-decreasing across calls). RT-safe.
  void receive(const can::Frame& frame, std::int64_t t_ns) noexcept;

  // Hands out the next frame due at or before now_ns, in release order; false if none is due.
  // Call until it returns false. RT-safe.
  bool pop_due(std::int64_t now_ns, can::Frame& out, Origin* origin = nullptr) noexcept;

  // When pop_due() will next have something (a queued or held frame, a babble or repeat period);
  // kNever when nothing is scheduled. RT-safe.
  std::int64_t next_due_ns() const noexcept;

  // Frames queued or held now, and how many of them are received frames. RT-safe.
  std::size_t pending() const noexcept { return heap_.size() + held_count_; }
  std::uint64_t pending_originals() const noexcept { return pending_originals_; }

  Direction direction() const noexcept { return direction_; }
  const DirectionCounters& counters() const noexcept { return counters_; }
  // One per rule of the plan, in plan order (a rule of the other direction stays at zero).
  const std::vector<RuleCounters>& rule_counters() const noexcept { return rule_counters_; }

 private:
  struct Item {
    can::Frame frame;
    std::int64_t release_ns = 0;
    std::uint64_t seq = 0;  // ties in release time keep this order
    Origin origin = Origin::original;
    std::uint64_t arrival = 0;  // the received frame's number (copies share it)
  };
  struct Held {
    Item item;
    std::uint32_t remaining = 0;  // originals still to leave before this one
    std::int64_t deadline_ns = 0;
    bool used = false;
  };
  struct Capture {  // a stuck rule's kept frame of one ID
    can::Frame frame;
    std::int64_t next_ns = kNever;  // repeat mode: the next repeat
    bool used = false;
  };
  struct RuleState {
    RuleState(const Rule& r, std::size_t i, std::uint64_t seed, Direction d);
    Rule rule;
    std::size_t index = 0;  // in the plan
    std::int64_t start_ns = 0;
    std::int64_t end_ns = kNever;
    std::int64_t delay_ns = 0, jitter_ns = 0, gap_ns = 0, hold_ns = 0, period_ns = 0;
    Pcg32 rng_drop, rng_corrupt, rng_delay, rng_duplicate, rng_reorder, rng_babble;
    bool in_burst = false;
    std::int64_t last_release_ns = 0;
    std::array<Capture, kStuckIds> captures{};
    std::int64_t babble_next_ns = kNever;
    std::uint8_t babble_counter = 0;
  };
  static constexpr std::size_t kHeldMax = 64;

  bool active(const RuleState& r, std::int64_t t_ns) const noexcept {
    return t_ns >= r.start_ns && t_ns < r.end_ns;
  }
  enum class StuckOutcome : std::uint8_t { passed, frozen, absorbed };
  StuckOutcome apply_stuck(RuleState& r, can::Frame& frame, std::int64_t t_ns) noexcept;
  bool push(const Item& item) noexcept;  // false when the queue is full
  // An original that arrived as number `arrival` left at release_ns: held frames that came
  // before it count it.
  void release_held_after_original(std::uint64_t arrival, std::int64_t release_ns) noexcept;
  void release_expired_held(std::int64_t now_ns) noexcept;
  void generate_sources(std::int64_t now_ns) noexcept;
  void emit(RuleState& r, std::int64_t& next_ns, std::int64_t now_ns,
            const can::Frame& frame) noexcept;

  Direction direction_;
  std::vector<RuleState> rules_;
  std::vector<RuleCounters> rule_counters_;
  std::vector<Item> heap_;  // min-heap on (release_ns, seq), capacity fixed at construction
  std::size_t capacity_ = 0;
  std::array<Held, kHeldMax> held_{};
  std::size_t held_count_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t arrivals_ = 0;
  std::uint64_t pending_originals_ = 0;
  DirectionCounters counters_;
};

// Both directions of one plan.
class Injector {
 public:
  explicit Injector(const FaultPlan& plan);  // validates (PlanError), allocates

  DirectionInjector& direction(Direction d) noexcept { return dirs_[static_cast<std::size_t>(d)]; }
  const DirectionInjector& direction(Direction d) const noexcept {
    return dirs_[static_cast<std::size_t>(d)];
  }
  // The earlier next_due_ns() of the two directions. RT-safe.
  std::int64_t next_due_ns() const noexcept;
  const FaultPlan& plan() const noexcept { return plan_; }

 private:
  FaultPlan plan_;
  std::array<DirectionInjector, kDirections> dirs_;
};

}  // namespace adrc::fault
