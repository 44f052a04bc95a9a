// The controller's check of each IMU sample before it is used: the validity flag, finite values,
// a unit quaternion, and the sample counter (8 bits on classic frames, 32 on CAN FD), which it
// unwraps into a 64-bit sample index.
//
// Content first: a sample flagged not valid, non-finite or not a unit quaternion is rejected and
// moves nothing (neither the index nor the counter it is judged from): a stale or spoofed frame
// must not steer the clock.
//
// Counter policy, for a sample with good content: the difference to the last accepted counter,
// modulo 2^bits, is the step; it is judged against the time that passed between the two kernel
// receive stamps (realtime: elapsed / IMU period, within a slack for the senders' jitter;
// lockstep, where samples come as fast as the plant steps, the step must be 1).
//   0                      duplicate: the same sample again (a lockstep re-send); not used twice
//   1 .. (plausible)       the next sample; step - 1 samples were lost, the index moves by step
//   implausible            a discontinuity (a replayed or spoofed frame, a restarted plant):
//                          counted, not used, and the index does not move. If the next sample
//                          follows it (step 1 from it), the stream really restarted: the checker
//                          re-synchronises to it and the index moves by the time that passed.
// Only samples that pass every check count as valid for the failsafe.
//
// Pure; every call noexcept, O(1), allocation free and RT-safe.
#pragma once

#include <cstdint>

#include "can/bench_frames.hpp"

namespace adrc::hil {

enum class SampleVerdict : std::uint8_t {
  ok = 0,
  not_valid = 1,     // the sender flagged it invalid
  non_finite = 2,    // NaN or inf in a rate or the quaternion
  not_unit = 3,      // | |q| - 1 | above kQuatNormTolerance
  duplicate = 4,     // the same counter as the previous sample
  discontinuity = 5  // a counter jump beyond max_gap
};
const char* to_string(SampleVerdict v) noexcept;

struct CheckedSample {
  SampleVerdict verdict = SampleVerdict::ok;
  std::uint64_t index = 0;  // unwrapped sample index (the first sample seen is index 0)
  std::uint64_t lost = 0;   // samples missing just before this one
  bool usable() const noexcept { return verdict == SampleVerdict::ok; }
};

struct ImuCheckCounters {
  std::uint64_t samples = 0;
  std::uint64_t ok = 0;
  std::uint64_t not_valid = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t not_unit = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t discontinuities = 0;
  std::uint64_t lost = 0;
  std::uint64_t resyncs = 0;  // discontinuities after which the stream was followed
};

// Every counter of ImuCheckCounters once, with the name the summaries give it: v(name, count).
// RT-safe if v is.
template <class V>
void visit_counters(const ImuCheckCounters& c, V&& v) {
  v("samples", c.samples);
  v("ok", c.ok);
  v("not_valid", c.not_valid);
  v("non_finite", c.non_finite);
  v("not_unit", c.not_unit);
  v("duplicates", c.duplicates);
  v("discontinuities", c.discontinuities);
  v("lost", c.lost);
  v("resyncs", c.resyncs);
}

struct ImuCheckConfig {
  unsigned counter_bits = 8;           // 8 (classic ImuRate/ImuAttitude) or 32 (ImuFd)
  std::uint32_t max_gap = 1000;        // the largest counter step ever taken as lost samples, >= 1
  std::int64_t period_ns = 0;          // the IMU period; 0: steps are not judged against time
  std::int64_t slack_ns = 20'000'000;  // |step - elapsed / period| allowed, as time [ns]
  bool lockstep = false;               // the step must be exactly 1 (time is not the plant's)
};

class ImuSampleChecker {
 public:
  explicit ImuSampleChecker(const ImuCheckConfig& config = {}) noexcept;

  // One sample whose last frame the kernel stamped at rx_ns (CLOCK_MONOTONIC). RT-safe.
  CheckedSample check(const can::bench::ImuSample& s, std::int64_t rx_ns) noexcept;
  // Forgets the previous counter: the next sample is index 0 again.
  void reset() noexcept {
    have_last_ = false;
    have_candidate_ = false;
  }
  // The stream stopped (the IMU silence tripped the failsafe): the next good sample starts a new
  // one, whatever its counter; the index moves by the time that passed. RT-safe.
  void restart_stream() noexcept {
    counter_known_ = false;
    have_candidate_ = false;
  }

  const ImuCheckCounters& counters() const noexcept { return counters_; }

 private:
  // The counter step as a number of periods, judged against the time that passed; 0 if it is
  // not plausible.
  std::uint64_t unwrapped_step(std::uint32_t step, std::int64_t elapsed_ns) const noexcept;
  // Periods moved on a re-synchronisation: the counter step unwrapped nearest to the elapsed
  // time if it is near it, else the elapsed time; at least 1.
  std::uint64_t elapsed_steps(std::uint32_t step, std::int64_t elapsed_ns) const noexcept;
  CheckedSample content_check(const can::bench::ImuSample& s) noexcept;

  ImuCheckConfig config_;
  std::uint32_t mask_;
  bool have_last_ = false;
  bool counter_known_ = true;
  std::uint32_t last_counter_ = 0;
  std::int64_t last_rx_ns_ = 0;
  bool have_candidate_ = false;  // the last discontinuity, to re-synchronise to
  std::uint32_t candidate_counter_ = 0;
  std::int64_t candidate_rx_ns_ = 0;
  std::uint64_t index_ = 0;
  ImuCheckCounters counters_;
};

}  // namespace adrc::hil
