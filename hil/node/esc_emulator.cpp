#include "hil/node/esc_emulator.hpp"

#include <algorithm>
#include <cmath>

#include "common/config_error.hpp"
#include "control/mixer.hpp"
#include "plant/motor.hpp"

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
    if (e.off) {
      ++e.ignored_off;
      continue;
    }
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
    if (e.off) {
      ++e.ignored_off;
      continue;
    }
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
    out[i] = e.armed && !e.timed_out && !e.off ? e.command_raw : 0;
  }
  return out;
}

void EscBank::set_powered(std::size_t i, bool powered) noexcept {
  if (i >= config_.count) return;
  EscState& e = escs_[i];
  if (powered == !e.off) return;
  e.off = !powered;
  e.command_raw = 0;
  e.timed_out = true;
  if (e.off) {
    e.armed = false;
  } else {
    e.armed = !config_.require_arming;  // a fresh boot
    ++e.reboots;
  }
}

bool EscBank::any_armed() const noexcept {
  return std::any_of(escs_.begin(), escs_.begin() + static_cast<std::ptrdiff_t>(config_.count),
                     [](const EscState& e) { return e.armed; });
}

can::dronecan::EscStatus esc_status_report(const EscReport& r,
                                           const control::MotorParams& motor) noexcept {
  constexpr double kTemperature_K = 300.0;
  constexpr double kMotorEfficiency = 0.5;  // shaft power / electrical power
  const double w = r.speed_rad_s;
  const double shaft_W = motor.k_m_Nm_per_rad2s2 * w * w * std::abs(w);
  can::dronecan::EscStatus st;
  st.error_count = r.error_count;
  st.voltage = static_cast<float>(r.battery_voltage_V);
  st.current = static_cast<float>(shaft_W / (kMotorEfficiency * r.battery_voltage_V));
  st.temperature = static_cast<float>(kTemperature_K);
  st.rpm = plant::rpm_from_rad_s(w);
  st.power_rating_pct = static_cast<std::uint8_t>(
      std::lround(100.0 * std::clamp(r.applied_raw, 0, control::kEscRawMax) /
                  static_cast<double>(control::kEscRawMax)));
  st.esc_index = r.esc_index;
  return st;
}

}  // namespace adrc::hil
