#include "hil/node/imu_check.hpp"

#include <cmath>

namespace adrc::hil {

const char* to_string(SampleVerdict v) noexcept {
  switch (v) {
    case SampleVerdict::ok:
      return "ok";
    case SampleVerdict::not_valid:
      return "not_valid";
    case SampleVerdict::non_finite:
      return "non_finite";
    case SampleVerdict::not_unit:
      return "not_unit";
    case SampleVerdict::duplicate:
      return "duplicate";
    case SampleVerdict::discontinuity:
      return "discontinuity";
  }
  return "?";
}

ImuSampleChecker::ImuSampleChecker(unsigned counter_bits, std::uint32_t max_gap) noexcept
    : mask_(counter_bits >= 32 ? 0xFFFFFFFFu : (1u << counter_bits) - 1u),
      max_gap_(max_gap < 1 ? 1 : max_gap) {}

CheckedSample ImuSampleChecker::check(const can::bench::ImuSample& s) noexcept {
  ++counters_.samples;
  CheckedSample out;
  const std::uint32_t counter = s.sample_counter & mask_;
  if (have_last_) {
    const std::uint32_t step = (counter - last_counter_) & mask_;
    if (step == 0) {
      out.verdict = SampleVerdict::duplicate;
      out.index = index_;
      ++counters_.duplicates;
      return out;
    }
    if (step > max_gap_) {
      out.verdict = SampleVerdict::discontinuity;
      ++counters_.discontinuities;
      index_ += 1;
    } else {
      out.lost = step - 1;
      counters_.lost += out.lost;
      index_ += step;
    }
  }
  have_last_ = true;
  last_counter_ = counter;
  out.index = index_;
  if (out.verdict != SampleVerdict::ok) return out;

  bool finite = true;
  for (double v : s.w_WB_B_rad_s) finite = finite && std::isfinite(v);
  double norm2 = 0.0;
  for (double v : s.q_WB) {
    finite = finite && std::isfinite(v);
    norm2 += v * v;
  }
  if (!s.valid) {
    out.verdict = SampleVerdict::not_valid;
    ++counters_.not_valid;
  } else if (!finite) {
    out.verdict = SampleVerdict::non_finite;
    ++counters_.non_finite;
  } else if (std::abs(std::sqrt(norm2) - 1.0) > can::bench::kQuatNormTolerance) {
    out.verdict = SampleVerdict::not_unit;
    ++counters_.not_unit;
  } else {
    ++counters_.ok;
  }
  return out;
}

}  // namespace adrc::hil
