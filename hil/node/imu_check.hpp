// The controller's check of each IMU sample before it is used: the validity flag, finite values,
// a unit quaternion, and the sample counter (8 bits on classic frames, 32 on CAN FD), which it
// unwraps into a 64-bit sample index.
//
// Counter policy: the difference to the previous sample's counter, modulo 2^bits, is the step.
//   0                      duplicate: the same sample again (a lockstep re-send); not used twice
//   1                      the next sample
//   2 .. max_gap           samples were lost (step - 1 counted as lost), the index jumps
//   beyond max_gap         (CAN FD only: the 8-bit step is always <= 255) a discontinuity, e.g. a
//                          restarted plant: counted, the index moves on by one, not a sample to use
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
};

class ImuSampleChecker {
 public:
  // counter_bits: 8 (classic ImuRate/ImuAttitude) or 32 (ImuFd). max_gap: the largest counter
  // step taken as lost samples (CAN FD), >= 1.
  explicit ImuSampleChecker(unsigned counter_bits = 8, std::uint32_t max_gap = 1000) noexcept;

  CheckedSample check(const can::bench::ImuSample& s) noexcept;
  // Forgets the previous counter: the next sample is index 0 again.
  void reset() noexcept { have_last_ = false; }

  const ImuCheckCounters& counters() const noexcept { return counters_; }

 private:
  std::uint32_t mask_;
  std::uint32_t max_gap_;
  bool have_last_ = false;
  std::uint32_t last_counter_ = 0;
  std::uint64_t index_ = 0;
  ImuCheckCounters counters_;
};

}  // namespace adrc::hil
