// The plant's ESCs, behaving like real DroneCAN ESCs (AM32 with its defaults):
//   - a RawCommand is ignored until ArmingStatus 255 (fully armed) has been seen;
//   - any other ArmingStatus value disarms at once: output zero, commands ignored again;
//   - with no RawCommand for `command_timeout_ns` (AM32: 250 ms) the output goes to zero; the ESC
//     stays armed and the next command applies again;
//   - forward only: negative values command zero; entries beyond the RawCommand's length are not
//     for this ESC (its last command stays and times out).
// ESC i takes entry i of RawCommand.cmd (control/vehicle.hpp numbering).
//
// Pure logic: times are passed in (the plant's clock [ns]). Construction validates (throws
// std::invalid_argument); every other call is noexcept, O(kMaxEscs), allocation free, RT-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "can/dronecan/messages.hpp"
#include "control/vehicle.hpp"

namespace adrc::hil {

inline constexpr std::size_t kMaxEscs = 4;

struct EscConfig {
  std::size_t count = kMaxEscs;                   // ESCs emulated, [1, kMaxEscs]
  std::int64_t command_timeout_ns = 250'000'000;  // [1 ms, 10 s]
  bool require_arming = true;                     // false: armed from the start (no ArmingStatus)

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

struct EscState {
  bool armed = false;
  bool timed_out = true;         // no command yet, or none for command_timeout_ns
  std::int32_t command_raw = 0;  // last accepted command, 0..8191
  std::int64_t last_command_ns = 0;
  std::uint64_t commands = 0;          // accepted
  std::uint64_t ignored_disarmed = 0;  // received while disarmed
  std::uint64_t timeouts = 0;          // times the command stream stopped
  std::uint64_t arms = 0;
  std::uint64_t disarms = 0;
  bool off = false;                // powered off (an esc_reboot fault): no output, deaf
  std::uint64_t reboots = 0;       // times it came back from off (disarmed, as after a boot)
  std::uint64_t ignored_off = 0;   // commands and ArmingStatus it missed while off
};

// The counters of EscState once (not its state), with the name the summaries give them:
// v(name, count).
template <class V>
void visit_counters(const EscState& e, V&& v) {
  v("commands", e.commands);
  v("ignored_disarmed", e.ignored_disarmed);
  v("timeouts", e.timeouts);
  v("arms", e.arms);
  v("disarms", e.disarms);
  v("reboots", e.reboots);
  v("ignored_off", e.ignored_off);
}

class EscBank {
 public:
  explicit EscBank(const EscConfig& config = {});

  // An ArmingStatus at now_ns: 255 arms every ESC, anything else disarms them. RT-safe.
  void on_arming_status(std::uint8_t status, std::int64_t now_ns) noexcept;
  // A RawCommand at now_ns. RT-safe.
  void on_raw_command(const can::dronecan::RawCommand& cmd, std::int64_t now_ns) noexcept;
  // What each ESC drives its motor with at now_ns (0..8191; 0 for ESCs beyond count), applying
  // the command timeout. RT-safe.
  std::array<int, kMaxEscs> output(std::int64_t now_ns) noexcept;

  // ESC i powered (the default) or off (plant/faults.hpp esc_reboot): while off it gives 0 and
  // hears nothing; powered again it is disarmed with no command, as after a boot, until the next
  // ArmingStatus 255. RT-safe.
  void set_powered(std::size_t i, bool powered) noexcept;

  bool any_armed() const noexcept;
  const EscState& esc(std::size_t i) const noexcept { return escs_[i < kMaxEscs ? i : 0]; }
  const EscConfig& config() const noexcept { return config_; }

 private:
  EscConfig config_;
  std::array<EscState, kMaxEscs> escs_{};
};

// What an emulated ESC reports (uavcan.equipment.esc.Status), one formula for hil-plant's ESCs
// and hil-esc's: rpm the motor speed in whole rpm (plant/motor.hpp), voltage the battery's,
// current the shaft power k_m |w|^3 over an efficiency of 0.5 at that voltage, temperature
// 300 K, power_rating_pct the applied command in % of 8191. Pure, RT-safe.
struct EscReport {
  double speed_rad_s = 0.0;
  int applied_raw = 0;  // 0..8191
  double battery_voltage_V = 4.0;
  std::uint32_t error_count = 0;
  std::uint8_t esc_index = 0;
};
can::dronecan::EscStatus esc_status_report(const EscReport& r,
                                           const control::MotorParams& motor) noexcept;

}  // namespace adrc::hil
