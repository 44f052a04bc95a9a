// What leaves the real-time threads: one trivially copyable record per controller cycle and per
// plant step, pushed through an rt::SpscQueue to a non-RT thread that writes the CSV log, and
// through a second one to the DDS writer (Telemetry / PlantTruth: every field of those IDL types
// is here, see dds/idl/adrc_hil.idl).
//
// visit_fields(record, visitor) lists every field once, with its CSV column name and unit, for
// the header, the row writer and the reader (hil/log/csv.hpp): one list, no second copy to keep in
// step. Names follow sim/log_row's columns where they mean the same thing.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

namespace adrc::hil {

using Quat4 = std::array<double, 4>;
using Vec3d = std::array<double, 3>;
using Motor4d = std::array<double, 4>;
using Motor4i = std::array<std::int32_t, 4>;

// Why the controller wrote a record.
enum class ControllerEvent : std::uint8_t {
  sample = 0,     // an IMU sample arrived (verdict says whether it was used)
  duplicate = 1,  // the same sample again: the last answer was re-sent (lockstep)
  timeout = 2,    // silence: entered failsafe, zero command sent
  stop = 3,       // SIGINT/SIGTERM: zero command and ArmingStatus 0 sent
};

struct ControllerRecord {
  std::uint64_t seq = 0;             // +1 per record
  std::uint8_t event = 0;            // ControllerEvent
  std::uint8_t verdict = 0;          // hil::SampleVerdict of the sample
  std::uint32_t sample_counter = 0;  // as on the wire (8 bits classic, 32 bits FD)
  std::uint64_t sample_index = 0;    // unwrapped
  std::uint64_t step_index = 0;      // the controller's step (since it last armed)
  double t_s = 0.0;                  // controller time step_index * period [s]
  // Times, CLOCK_MONOTONIC [ns] unless said otherwise.
  std::int64_t rx_kernel_realtime_ns = 0;  // kernel receive stamp of the frame completing the
                                           // sample, CLOCK_REALTIME
  std::int64_t rx_ns = 0;                  // the same on CLOCK_MONOTONIC
  std::int64_t woke_ns = 0;                // the RT thread got the frame
  std::int64_t sent_ns = 0;                // the command's send() returned
  // Measurement as used (decoded from the wire).
  Quat4 q_WB{1, 0, 0, 0};
  Vec3d w_WB_B{};
  // Reference, errors (eq 3, 5), ESO (eq 8), law (eq 10), actuation.
  Quat4 q_WD{1, 0, 0, 0};
  Vec3d w_d_D{};
  Vec3d dw_d_D{};
  Quat4 q_DB{1, 0, 0, 0};
  Vec3d w_e_B{};
  Vec3d w_e_hat_B{};
  Vec3d xi_hat_B{};
  Vec3d eta2_B{};
  Vec3d torque_cmd_B{};      // law output Gamma
  Vec3d torque_applied_B{};  // allocated torque, fed to the ESO
  Vec3d torque_sent_B{};     // on the wire (torque actuation): scaled by the ramp, 0 disarmed
  double thrust_N = 0.0;
  Motor4d motor_thrust_N{};
  Motor4d motor_u{};
  Motor4i esc_raw_sent{};        // on the wire (esc actuation)
  std::uint8_t step_status = 0;  // control::StepStatus
  // Failsafe.
  bool armed = false;
  std::uint8_t arm_state = 0;  // hil::ArmState
  std::uint8_t failsafe = 0;   // hil::FailsafeReason (as the IDL's FailsafeState)
  std::uint8_t health = 0;     // NodeStatus health
  double command_scale = 0.0;
  // Timing (the IDL's LoopTiming).
  std::int64_t period_ns = 0;        // configured
  std::int64_t last_period_ns = 0;   // rx_ns minus the previous sample's
  std::int64_t wake_latency_ns = 0;  // woke_ns - rx_ns
  std::int64_t wake_latency_max_ns = 0;
  std::int64_t exec_ns = 0;  // sent_ns - woke_ns
  std::int64_t exec_max_ns = 0;
  std::uint64_t overruns = 0;      // samples answered later than one period after rx
  std::uint64_t lost_samples = 0;  // total so far
};

struct PlantRecord {
  std::uint64_t step = 0;             // plant step index
  double t_s = 0.0;                   // plant time [s]
  std::int64_t tick_ns = 0;           // CLOCK_MONOTONIC of this step's wake-up [ns]
  std::int64_t wake_latency_ns = 0;   // wake-up minus the planned boundary [ns] (realtime)
  std::uint64_t skipped_periods = 0;  // periods this step covered beyond one (realtime overrun)
  bool imu_sent = false;              // an IMU sample of this state went out
  std::uint64_t imu_index = 0;        // its sample index (its counter on the wire, unwrapped)
  std::int64_t imu_sent_ns = 0;       // CLOCK_MONOTONIC just before it was sent [ns]
  // Truth at t_s with the command applied over the step.
  Quat4 q_WB{1, 0, 0, 0};
  Vec3d w_WB_B{};
  Vec3d dw_WB_B{};
  Vec3d torque_commanded_B{};  // Gamma as commanded (esc: steady state of the command)
  Vec3d torque_actuator_B{};   // Gamma as the actuators apply it now
  Vec3d torque_external_B{};   // disturbances + gyroscopic
  Vec3d xi_B{};                // lumped disturbance, eq (7), with the plant's copy of the reference
  Motor4d motor_speed_rad_s{};
  Motor4i esc_applied{};              // what the emulated ESCs drive (after arming and timeout)
  Vec3d torque_rx_B{};                // the held torque command as decoded (torque actuation)
  bool command_armed = false;         // torque: the held command's armed bit; esc: any ESC armed
  std::uint32_t command_counter = 0;  // imu_counter of the held torque command
  std::uint64_t commands = 0;         // commands received so far
};

static_assert(std::is_trivially_copyable_v<ControllerRecord>);
static_assert(std::is_trivially_copyable_v<PlantRecord>);

// Visitors get v(name, unit, field) for every field, in CSV column order. Arrays are expanded by
// the visitor (quaternions .w .x .y .z, vectors .x .y .z, motors .0 .. .3).
template <class R, class V>
requires std::is_same_v<std::remove_const_t<R>, ControllerRecord>
void visit_fields(R& r, V&& v) {
  v("seq", "1", r.seq);
  v("event", "1", r.event);
  v("verdict", "1", r.verdict);
  v("sample_counter", "1", r.sample_counter);
  v("sample_index", "1", r.sample_index);
  v("step_index", "1", r.step_index);
  v("t", "s", r.t_s);
  v("rx_kernel_realtime", "ns", r.rx_kernel_realtime_ns);
  v("rx", "ns", r.rx_ns);
  v("woke", "ns", r.woke_ns);
  v("sent", "ns", r.sent_ns);
  v("q_WB_meas", "1", r.q_WB);
  v("w_WB_B_meas", "rad/s", r.w_WB_B);
  v("q_WD", "1", r.q_WD);
  v("w_d_D", "rad/s", r.w_d_D);
  v("dw_d_D", "rad/s^2", r.dw_d_D);
  v("q_DB", "1", r.q_DB);
  v("w_e_B", "rad/s", r.w_e_B);
  v("w_e_hat_B", "rad/s", r.w_e_hat_B);
  v("xi_hat_B", "N m", r.xi_hat_B);
  v("eta2_B", "rad/s^3", r.eta2_B);
  v("gamma_B", "N m", r.torque_cmd_B);
  v("gamma_applied_B", "N m", r.torque_applied_B);
  v("gamma_sent_B", "N m", r.torque_sent_B);
  v("thrust", "N", r.thrust_N);
  v("motor_thrust", "N", r.motor_thrust_N);
  v("motor_u", "1", r.motor_u);
  v("esc_raw", "1", r.esc_raw_sent);
  v("status", "1", r.step_status);
  v("armed", "1", r.armed);
  v("arm_state", "1", r.arm_state);
  v("failsafe", "1", r.failsafe);
  v("health", "1", r.health);
  v("command_scale", "1", r.command_scale);
  v("period", "ns", r.period_ns);
  v("last_period", "ns", r.last_period_ns);
  v("wake_latency", "ns", r.wake_latency_ns);
  v("wake_latency_max", "ns", r.wake_latency_max_ns);
  v("exec", "ns", r.exec_ns);
  v("exec_max", "ns", r.exec_max_ns);
  v("overruns", "1", r.overruns);
  v("lost_samples", "1", r.lost_samples);
}

template <class R, class V>
requires std::is_same_v<std::remove_const_t<R>, PlantRecord>
void visit_fields(R& r, V&& v) {
  v("step", "1", r.step);
  v("t", "s", r.t_s);
  v("tick", "ns", r.tick_ns);
  v("wake_latency", "ns", r.wake_latency_ns);
  v("skipped_periods", "1", r.skipped_periods);
  v("imu_sent", "1", r.imu_sent);
  v("imu_index", "1", r.imu_index);
  v("imu_sent_time", "ns", r.imu_sent_ns);
  v("q_WB", "1", r.q_WB);
  v("w_WB_B", "rad/s", r.w_WB_B);
  v("dw_WB_B", "rad/s^2", r.dw_WB_B);
  v("gamma_commanded_B", "N m", r.torque_commanded_B);
  v("gamma_act_B", "N m", r.torque_actuator_B);
  v("tau_ext_B", "N m", r.torque_external_B);
  v("xi_B", "N m", r.xi_B);
  v("motor_speed", "rad/s", r.motor_speed_rad_s);
  v("esc_applied", "1", r.esc_applied);
  v("gamma_rx_B", "N m", r.torque_rx_B);
  v("command_armed", "1", r.command_armed);
  v("command_counter", "1", r.command_counter);
  v("commands", "1", r.commands);
}

}  // namespace adrc::hil
