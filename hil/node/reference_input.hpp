// The controller's reference input: a trivially copyable copy of control::ReferenceProfile that
// a non-RT thread writes into an rt::Mailbox and the RT thread reads every sample (latest wins,
// never blocks). The mailbox starts with the scenario's reference; the DDS status thread writes
// every accepted AttitudeReference into it (hil/bridge/dds_bridge.hpp).
// Conversions are pure and RT-safe.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "control/reference_generator.hpp"
#include "rt/mailbox.hpp"

namespace adrc::hil {

struct ReferenceCommand {
  std::uint32_t seq = 0;  // the writer's sequence number (0: the scenario's reference)
  std::uint8_t kind = 0;  // control::ReferenceKind
  std::array<double, 3> constant_rate_D_rad_s{};
  std::array<double, 3> amplitude_rad_s{};
  std::array<double, 3> omega_rad_s{};
  std::array<double, 3> phase_rad{};
  std::array<double, 3> offset_rad_s{};
  std::array<double, 4> q_WT{1, 0, 0, 0};
  double rate_limit_rad_s = 1.0;
  double accel_limit_rad_s2 = 5.0;
  double gain_1_s = 20.0;
};
static_assert(std::is_trivially_copyable_v<ReferenceCommand>);

using ReferenceMailbox = rt::Mailbox<ReferenceCommand>;

ReferenceCommand to_command(const control::ReferenceProfile& p, std::uint32_t seq = 0) noexcept;
control::ReferenceProfile to_profile(const ReferenceCommand& c) noexcept;

}  // namespace adrc::hil
