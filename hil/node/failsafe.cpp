#include "hil/node/failsafe.hpp"

#include <algorithm>

#include "common/config_error.hpp"

namespace adrc::hil {

namespace {
constexpr std::int64_t kMillion = 1'000'000;
constexpr std::int64_t kMaxTimeoutNs = 60'000'000'000;
}  // namespace

const char* to_string(ArmState state) noexcept {
  switch (state) {
    case ArmState::starting:
      return "starting";
    case ArmState::armed:
      return "armed";
    case ArmState::failsafe:
      return "failsafe";
    case ArmState::rearming:
      return "rearming";
  }
  return "?";
}

const char* to_string(FailsafeReason reason) noexcept {
  switch (reason) {
    case FailsafeReason::none:
      return "none";
    case FailsafeReason::imu_timeout:
      return "imu_timeout";
    case FailsafeReason::imu_invalid:
      return "imu_invalid";
    case FailsafeReason::operator_stop:
      return "operator_stop";
  }
  return "?";
}

void FailsafeConfig::validate() const {
  constexpr const char* kOwner = "FailsafeConfig";
  require_range(kOwner, "imu_timeout_ns", imu_timeout_ns, 1, kMaxTimeoutNs);
  require_range(kOwner, "max_invalid_in_row", max_invalid_in_row, 1, kMillion);
  require_range(kOwner, "arm_valid_samples", arm_valid_samples, 1, kMillion);
  require_range(kOwner, "rearm_valid_samples", rearm_valid_samples, 0, kMillion);
  require_range(kOwner, "rearm_ramp_samples", rearm_ramp_samples, 0, kMillion);
}

Failsafe::Failsafe(const FailsafeConfig& config, std::int64_t start_ns)
    : config_(config), last_sample_ns_(start_ns) {
  config_.validate();
}

SampleDecision Failsafe::on_sample(bool valid, std::int64_t now_ns) noexcept {
  SampleDecision d;
  if (stopped_) return d;
  // A sample after a silence longer than the timeout: the silence counts first.
  on_idle(now_ns);
  last_sample_ns_ = now_ns;
  if (!valid) {
    ++counters_.invalid_samples;
    valid_in_row_ = 0;
    invalid_in_row_ =
        invalid_in_row_ < config_.max_invalid_in_row ? invalid_in_row_ + 1 : invalid_in_row_;
    if (state_ == ArmState::rearming) {
      enter(ArmState::failsafe, reason_, now_ns);  // not armed: not a new failsafe
    } else if (state_ == ArmState::armed && invalid_in_row_ >= config_.max_invalid_in_row) {
      enter_failsafe(FailsafeReason::imu_invalid, now_ns);
    }
    return d;  // an invalid sample is never used
  }
  ++counters_.valid_samples;
  invalid_in_row_ = 0;
  valid_in_row_ = valid_in_row_ < 0xFFFFFFFFu ? valid_in_row_ + 1 : valid_in_row_;
  switch (state_) {
    case ArmState::starting:
      if (valid_in_row_ >= config_.arm_valid_samples) {
        enter(ArmState::armed, FailsafeReason::none, now_ns);
        ramping_ = false;
        d.reset_controller = true;
      }
      break;
    case ArmState::failsafe:
      if (config_.rearm_valid_samples == 0) break;  // latched
      enter(ArmState::rearming, reason_, now_ns);
      [[fallthrough]];
    case ArmState::rearming:
      if (valid_in_row_ >= config_.rearm_valid_samples) {
        enter(ArmState::armed, reason_, now_ns);
        ++counters_.rearms;
        ramping_ = config_.rearm_ramp_samples > 0;
        d.reset_controller = true;
      }
      break;
    case ArmState::armed:
      break;
  }
  if (state_ == ArmState::armed) {
    d.run_controller = true;
    d.command_scale = command_scale();
    if (ramp_done_ < config_.rearm_ramp_samples) ++ramp_done_;
  }
  return d;
}

void Failsafe::on_stop(std::int64_t now_ns) noexcept {
  stopped_ = true;
  enter(ArmState::failsafe, FailsafeReason::operator_stop, now_ns);
}

bool Failsafe::on_idle(std::int64_t now_ns) noexcept {
  if (state_ != ArmState::armed && state_ != ArmState::rearming) return false;
  if (now_ns - last_sample_ns_ <= config_.imu_timeout_ns) return false;
  if (state_ == ArmState::rearming) {
    valid_in_row_ = 0;
    enter(ArmState::failsafe, reason_, now_ns);  // not armed: not a new failsafe
    return false;
  }
  enter_failsafe(FailsafeReason::imu_timeout, now_ns);
  return true;
}

NodeHealth Failsafe::health() const noexcept {
  switch (state_) {
    case ArmState::starting:
    case ArmState::armed:
      return NodeHealth::ok;
    case ArmState::failsafe:
    case ArmState::rearming:
      return NodeHealth::error;
  }
  return NodeHealth::error;
}

double Failsafe::command_scale() const noexcept {
  if (state_ != ArmState::armed) return 0.0;
  if (!ramping_ || ramp_done_ >= config_.rearm_ramp_samples) return 1.0;
  return static_cast<double>(ramp_done_) / static_cast<double>(config_.rearm_ramp_samples);
}

std::size_t Failsafe::event_count() const noexcept {
  return static_cast<std::size_t>(std::min<std::uint64_t>(counters_.events, kEventLog));
}

const FailsafeEvent& Failsafe::event(std::size_t i) const noexcept {
  const std::size_t n = event_count();
  const std::size_t first = static_cast<std::size_t>(counters_.events - n);
  return events_[(first + std::min(i, n - 1)) % kEventLog];
}

void Failsafe::enter(ArmState to, FailsafeReason reason, std::int64_t now_ns) noexcept {
  events_[counters_.events % kEventLog] = FailsafeEvent{now_ns, state_, to, reason};
  ++counters_.events;
  state_ = to;
  reason_ = reason;
  if (to == ArmState::armed) {
    ++counters_.arms;
    ramp_done_ = 0;
  }
}

void Failsafe::enter_failsafe(FailsafeReason reason, std::int64_t now_ns) noexcept {
  ++counters_.failsafes;
  ++(reason == FailsafeReason::imu_timeout ? counters_.timeouts : counters_.invalid_runs);
  valid_in_row_ = 0;
  enter(ArmState::failsafe, reason, now_ns);
}

}  // namespace adrc::hil
