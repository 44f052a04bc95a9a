// The controller's failsafe: when it may command the vehicle, and what it tells the bus.
//
// States (docs/hil.md, "Failsafe policy"):
//   starting   never armed since start: commands zero, NodeStatus mode INITIALIZATION, health OK.
//              Arms after `arm_valid_samples` valid samples in a row (default 1, so that a
//              lockstep run answers sample 0 exactly as the offline simulation does). Silence
//              while starting is not a failsafe: there is nothing to stop yet.
//   armed      commands as computed (scaled by the re-arm ramp), ArmingStatus 255, health OK.
//   failsafe   entered from armed when the IMU is silent for longer than `imu_timeout_ns` (no
//              sample at all, valid or not) or after `max_invalid_in_row` invalid samples in a
//              row, or (with the ESC silence failsafe on) when an ESC has gone silent
//              (set_esc_fault): commands zero, ArmingStatus 0, health ERROR. The reason is kept.
//              While the ESC fault lasts the controller does not re-arm.
//   rearming   in failsafe, valid samples are coming: after `rearm_valid_samples` of them in a row
//              the controller re-arms: its ESO and reference are reset (the caller does it when
//              SampleDecision::reset_controller is set) and the command is ramped from zero to
//              full over `rearm_ramp_samples` samples. An invalid sample or a silence sends it
//              back to failsafe (the vehicle was not armed: not counted as a new failsafe).
//              `rearm_valid_samples` = 0 latches the failsafe until restart.
//
// Pure logic: times are passed in (CLOCK_MONOTONIC ns or any other monotonic clock), nothing is
// read from the system. Construction validates (throws std::invalid_argument); every other call
// is noexcept, O(1), allocation free and RT-safe.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace adrc::hil {

enum class ArmState : std::uint8_t { starting = 0, armed = 1, failsafe = 2, rearming = 3 };

// Values as dds/idl/adrc_hil.idl's FailsafeState (FAILSAFE_NONE, _IMU_TIMEOUT, _IMU_INVALID,
// _ESC_FAULT, _OPERATOR).
enum class FailsafeReason : std::uint8_t {
  none = 0,
  imu_timeout = 1,
  imu_invalid = 2,
  esc_silent = 5,     // an ESC's esc.Status stopped while armed (hil/node/esc_watch.hpp)
  operator_stop = 6,  // SIGINT / SIGTERM: disarmed for good
};

// NodeStatus health and mode this state maps to (uavcan.protocol.NodeStatus values).
enum class NodeHealth : std::uint8_t { ok = 0, warning = 1, error = 2, critical = 3 };

const char* to_string(ArmState state) noexcept;
const char* to_string(FailsafeReason reason) noexcept;

struct FailsafeConfig {
  std::int64_t imu_timeout_ns = 20'000'000;  // silence longer than this: failsafe, (0, 60 s]
  std::uint32_t max_invalid_in_row = 5;      // invalid samples in a row: failsafe, [1, 1e6]
  std::uint32_t arm_valid_samples = 1;       // valid samples in a row to arm at start, [1, 1e6]
  std::uint32_t rearm_valid_samples = 50;    // ... to re-arm after a failsafe, [0, 1e6]; 0 latches
  std::uint32_t rearm_ramp_samples = 100;    // ramp from 0 to full after re-arm, [0, 1e6]

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

// What to do with one sample.
struct SampleDecision {
  bool run_controller = false;    // armed: run the law and send its (scaled) command
  bool reset_controller = false;  // (re-)armed on this sample: reset ESO and reference first
  double command_scale = 0.0;     // multiply the command by this, in [0, 1]; 0 when not armed
};

// One state change, for the summary.
struct FailsafeEvent {
  std::int64_t time_ns = 0;
  ArmState from = ArmState::starting;
  ArmState to = ArmState::starting;
  FailsafeReason reason = FailsafeReason::none;
};

struct FailsafeCounters {
  std::uint64_t valid_samples = 0;
  std::uint64_t invalid_samples = 0;
  std::uint64_t failsafes = 0;     // armed -> failsafe, both reasons (rearming -> failsafe is not)
  std::uint64_t timeouts = 0;      // ... because of silence
  std::uint64_t invalid_runs = 0;  // ... because of invalid samples in a row
  std::uint64_t esc_faults = 0;    // ... because an ESC went silent
  std::uint64_t arms = 0;          // first arm and re-arms
  std::uint64_t rearms = 0;        // re-arms only
  std::uint64_t events = 0;        // state changes (the last kEventLog are kept)
};

// Every counter of FailsafeCounters once, with the name the summaries give it: v(name, count).
// RT-safe if v is.
template <class V>
void visit_counters(const FailsafeCounters& c, V&& v) {
  v("failsafes", c.failsafes);
  v("timeouts", c.timeouts);
  v("invalid_runs", c.invalid_runs);
  v("esc_faults", c.esc_faults);
  v("arms", c.arms);
  v("rearms", c.rearms);
  v("valid_samples", c.valid_samples);
  v("invalid_samples", c.invalid_samples);
  v("state_changes", c.events);
}

class Failsafe {
 public:
  static constexpr std::size_t kEventLog = 32;

  // Validates (throws std::invalid_argument). Not RT-safe. `start_ns`: the time silence is
  // measured from until the first sample.
  explicit Failsafe(const FailsafeConfig& config, std::int64_t start_ns = 0);

  // A sample (valid or not) arrived at now_ns. RT-safe.
  SampleDecision on_sample(bool valid, std::int64_t now_ns) noexcept;

  // The process is stopping (SIGINT / SIGTERM): disarmed for good, reason operator_stop, never
  // re-armed. RT-safe.
  void on_stop(std::int64_t now_ns) noexcept;

  // The ESC silence failsafe's input: `fault` while an ESC is silent. Armed (or re-arming) and a
  // fault: failsafe, reason esc_silent; while the fault lasts valid samples do not re-arm. RT-safe.
  void set_esc_fault(bool fault, std::int64_t now_ns) noexcept;
  bool esc_fault() const noexcept { return esc_fault_; }

  // No sample at now_ns (a wait ended without one): enters failsafe if the silence is longer
  // than the timeout. Returns true if it entered failsafe on this call. RT-safe.
  bool on_idle(std::int64_t now_ns) noexcept;

  ArmState state() const noexcept { return state_; }
  bool armed() const noexcept { return state_ == ArmState::armed; }
  // The reason of the current (or, once re-armed, the last) failsafe.
  FailsafeReason reason() const noexcept { return reason_; }
  NodeHealth health() const noexcept;
  // NodeStatus mode: 1 (INITIALIZATION) while starting, 0 (OPERATIONAL) after.
  std::uint8_t node_mode() const noexcept { return state_ == ArmState::starting ? 1 : 0; }
  // The ramp factor the next armed sample gets, in [0, 1].
  double command_scale() const noexcept;
  // Time of the last sample (or start) [ns].
  std::int64_t last_sample_ns() const noexcept { return last_sample_ns_; }

  const FailsafeCounters& counters() const noexcept { return counters_; }
  const FailsafeConfig& config() const noexcept { return config_; }
  // The last min(counters().events, kEventLog) events, oldest first: event(0) .. event(n - 1).
  std::size_t event_count() const noexcept;
  const FailsafeEvent& event(std::size_t i) const noexcept;

 private:
  void enter(ArmState to, FailsafeReason reason, std::int64_t now_ns) noexcept;
  void enter_failsafe(FailsafeReason reason, std::int64_t now_ns) noexcept;

  FailsafeConfig config_;
  ArmState state_ = ArmState::starting;
  FailsafeReason reason_ = FailsafeReason::none;
  std::int64_t last_sample_ns_ = 0;
  std::int64_t last_event_ns_ = std::numeric_limits<std::int64_t>::min();  // events are monotonic
  std::uint32_t valid_in_row_ = 0;
  std::uint32_t invalid_in_row_ = 0;
  std::uint32_t ramp_done_ = 0;  // armed samples since the last (re-)arm, saturating
  bool ramping_ = false;         // the last arm was a re-arm: ramp applies
  bool stopped_ = false;
  bool esc_fault_ = false;
  FailsafeCounters counters_;
  std::array<FailsafeEvent, kEventLog> events_{};
};

}  // namespace adrc::hil
