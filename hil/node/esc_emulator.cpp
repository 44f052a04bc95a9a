#include "hil/node/esc_emulator.hpp"

#include <algorithm>

#include "common/config_error.hpp"
#include "control/mixer.hpp"

namespace adrc::hil {

void EscConfig::validate() const {
  require_range("EscConfig", "count", static_cast<std::int64_t>(count), 1, kMaxEscs);
  require_range("EscConfig", "command_timeout_ns", command_timeout_ns, 1'000'000, 10'000'000'000);
}

EscBank::EscBank(const EscConfig& config) : config_(config) {
  config_.validate();
  if (!config_.require_arming) {
    for (EscState& e : escs_) e.armed = true;
  }
}

void EscBank::on_arming_status(std::uint8_t status, std::int64_t) noexcept {
  if (!config_.require_arming) return;
  const bool arm = status == can::dronecan::ArmingStatus::kFullyArmed;
  for (std::size_t i = 0; i < config_.count; ++i) {
    EscState& e = escs_[i];
    if (arm == e.armed) continue;
    e.armed = arm;
    ++(arm ? e.arms : e.disarms);
    if (!arm) {
      e.command_raw = 0;
      e.timed_out = true;
    }
  }
}

void EscBank::on_raw_command(const can::dronecan::RawCommand& cmd, std::int64_t now_ns) noexcept {
  const std::size_t n = std::min<std::size_t>(config_.count, cmd.count);
  for (std::size_t i = 0; i < n; ++i) {
    EscState& e = escs_[i];
    if (!e.armed) {
      ++e.ignored_disarmed;
      continue;
    }
    e.command_raw = std::clamp(cmd.cmd[i], 0, control::kEscRawMax);
    e.last_command_ns = now_ns;
    e.timed_out = false;
    ++e.commands;
  }
}

std::array<int, kMaxEscs> EscBank::output(std::int64_t now_ns) noexcept {
  std::array<int, kMaxEscs> out{};
  for (std::size_t i = 0; i < config_.count; ++i) {
    EscState& e = escs_[i];
    if (!e.timed_out && now_ns - e.last_command_ns > config_.command_timeout_ns) {
      e.timed_out = true;
      ++e.timeouts;
    }
    out[i] = e.armed && !e.timed_out ? e.command_raw : 0;
  }
  return out;
}

bool EscBank::any_armed() const noexcept {
  return std::any_of(escs_.begin(), escs_.begin() + static_cast<std::ptrdiff_t>(config_.count),
                     [](const EscState& e) { return e.armed; });
}

}  // namespace adrc::hil
