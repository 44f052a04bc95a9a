#include "hil/node/imu_check.hpp"

#include <algorithm>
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

ImuSampleChecker::ImuSampleChecker(const ImuCheckConfig& config) noexcept
    : config_(config),
      mask_(config.counter_bits >= 32 ? 0xFFFFFFFFu : (1u << config.counter_bits) - 1u) {
  if (config_.max_gap < 1) config_.max_gap = 1;
}

std::uint64_t ImuSampleChecker::unwrapped_step(std::uint32_t step,
                                               std::int64_t elapsed_ns) const noexcept {
  if (config_.lockstep) return step == 1 ? 1 : 0;
  std::uint64_t k = step;
  if (config_.period_ns > 0) {
    const double expected =
        static_cast<double>(elapsed_ns) / static_cast<double>(config_.period_ns);
    const double slack = std::max(
        1.5, static_cast<double>(config_.slack_ns) / static_cast<double>(config_.period_ns));
    // The step the wire counter allows (modulo its wrap) nearest to the time that passed.
    const double modulus = static_cast<double>(mask_) + 1.0;
    double unwrapped = step + modulus * std::round((expected - step) / modulus);
    if (unwrapped < 1.0) unwrapped += modulus;
    if (std::abs(unwrapped - expected) > slack) return 0;
    k = static_cast<std::uint64_t>(unwrapped);
  }
  return k > config_.max_gap ? 0 : k;
}

std::uint64_t ImuSampleChecker::elapsed_steps(std::uint32_t step,
                                              std::int64_t elapsed_ns) const noexcept {
  if (config_.lockstep || config_.period_ns <= 0) return 1;
  const double expected = static_cast<double>(elapsed_ns) / static_cast<double>(config_.period_ns);
  // The counter's own step if it is near the time (jitter beyond the slack), else the time.
  const double modulus = static_cast<double>(mask_) + 1.0;
  double unwrapped = step + modulus * std::round((expected - step) / modulus);
  if (unwrapped < 1.0) unwrapped += modulus;
  const double slack = 4.0 * std::max(1.5, static_cast<double>(config_.slack_ns) /
                                               static_cast<double>(config_.period_ns));
  const double moved = std::abs(unwrapped - expected) <= slack ? unwrapped : std::round(expected);
  return static_cast<std::uint64_t>(std::max(1.0, moved));
}

CheckedSample ImuSampleChecker::content_check(const can::bench::ImuSample& s) noexcept {
  CheckedSample out;
  out.index = index_;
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
  }
  return out;
}

CheckedSample ImuSampleChecker::check(const can::bench::ImuSample& s, std::int64_t rx_ns) noexcept {
  ++counters_.samples;
  CheckedSample out = content_check(s);
  if (out.verdict != SampleVerdict::ok) return out;  // moves nothing
  const std::uint32_t counter = s.sample_counter & mask_;
  if (have_last_ && !counter_known_) {
    index_ += elapsed_steps(0, rx_ns - last_rx_ns_);  // a new stream after a silence
  } else if (have_last_) {
    const std::uint32_t step = (counter - last_counter_) & mask_;
    if (step == 0) {
      out.verdict = SampleVerdict::duplicate;
      ++counters_.duplicates;
      return out;
    }
    if (const std::uint64_t k = unwrapped_step(step, rx_ns - last_rx_ns_); k > 0) {
      out.lost = k - 1;
      counters_.lost += out.lost;
      index_ += k;
    } else if (have_candidate_ && ((counter - candidate_counter_) & mask_) == 1 &&
               unwrapped_step(1, rx_ns - candidate_rx_ns_) == 1) {
      // The stream went on from the discontinuity: follow it, by the time that passed.
      index_ += elapsed_steps(step, rx_ns - last_rx_ns_);
      ++counters_.resyncs;
    } else {
      out.verdict = SampleVerdict::discontinuity;
      ++counters_.discontinuities;
      have_candidate_ = true;
      candidate_counter_ = counter;
      candidate_rx_ns_ = rx_ns;
      return out;
    }
  }
  have_last_ = true;
  counter_known_ = true;
  have_candidate_ = false;
  last_counter_ = counter;
  last_rx_ns_ = rx_ns;
  out.index = index_;
  ++counters_.ok;
  return out;
}

}  // namespace adrc::hil
