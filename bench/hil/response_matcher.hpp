// Pairs each IMU sample the stimulus put on the bus with the responder's answer, and measures the
// time between the two as seen by one measuring socket (kernel receive timestamps, both frames
// through the same receive path: the difference is the responder's in-to-out time plus the bus
// loopback).
//
// Two ways to find the answer of a sample:
//   by_counter  bench.TorqueCommand(Fd) carries the sample counter (imu_counter, 8 bits on the
//               classic frame): the answer pairs with the pending sample of that counter.
//   by_order    uavcan.equipment.esc.RawCommand carries no counter: each answer pairs with the
//               oldest sample still pending (the responder answers in order).
// A sample whose answer has not come within answer_timeout_ns is lost; an answer with no pending
// sample (too late, a duplicate, an unknown counter) is unmatched. With by_counter a sample still
// pending when its counter comes round again (256 samples later) is lost as well.
//
// Memory: two fixed tables of 256 entries, no heap; every call is O(1) amortised (by_order) or
// O(1) (by_counter), noexcept and RT-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace adrc::bench {

enum class MatchMode : std::uint8_t { by_counter, by_order };

// "counter", "order". RT-safe.
const char* to_string(MatchMode mode) noexcept;

struct MatchCounters {
  std::uint64_t samples = 0;    // IMU samples seen on the measuring socket
  std::uint64_t answered = 0;   // samples paired with an answer in time
  std::uint64_t lost = 0;       // samples without an answer within the timeout
  std::uint64_t unmatched = 0;  // answers without a pending sample
};

class ResponseMatcher {
 public:
  static constexpr std::size_t kSlots = 256;

  // answer_timeout_ns > 0; throws std::invalid_argument otherwise. Not RT-safe.
  ResponseMatcher(MatchMode mode, std::int64_t answer_timeout_ns);

  // A sample went past the measuring socket at t_ns (its counter mod 256). In by_order mode
  // samples older than the timeout are declared lost here, and a full table loses the oldest.
  // RT-safe.
  void on_sample(std::uint8_t counter, std::int64_t t_ns) noexcept;

  // An answer at t_ns; `counter` is used in by_counter mode and ignored in by_order mode.
  // Returns the response time [ns] when it pairs with a pending sample. RT-safe.
  std::optional<std::int64_t> on_answer(std::uint8_t counter, std::int64_t t_ns) noexcept;

  // The end of the measurement at t_ns: samples still pending and older than the timeout are
  // lost; younger ones are forgotten (their answer may still be on its way) and counted in
  // forgotten(). RT-safe.
  void finish(std::int64_t t_ns) noexcept;

  const MatchCounters& counters() const noexcept { return counters_; }
  std::uint64_t pending() const noexcept { return pending_; }
  std::uint64_t forgotten() const noexcept { return forgotten_; }
  MatchMode mode() const noexcept { return mode_; }

 private:
  void expire(std::int64_t t_ns) noexcept;  // by_order: drop samples older than the timeout

  MatchMode mode_;
  std::int64_t timeout_ns_;
  // by_counter: one slot per counter value. by_order: a ring buffer [head_, head_ + pending_).
  std::array<std::int64_t, kSlots> t_ns_{};
  std::array<bool, kSlots> waiting_{};
  std::size_t head_ = 0;
  std::uint64_t pending_ = 0;
  std::uint64_t forgotten_ = 0;
  MatchCounters counters_;
};

}  // namespace adrc::bench
