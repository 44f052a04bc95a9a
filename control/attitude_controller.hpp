// The paper's ADRC attitude controller, one step per control period:
//   (step index, measured q_WB, w_WB_B)
//     -> reference q_WD, w_d_D, dw_d_D             (reference_generator.hpp)
//     -> errors q_DB (eq 3, canonical), w_r, w_e    (attitude_error.hpp, eq 5)
//     -> ESO estimate x(k): w_e_hat, xi_hat, eta2   (eso.hpp, eq 8)
//     -> bounded torque, eq (10)                    (bounded_law.hpp)
//     -> actuation: `torque` (sent as is) or `esc` (mixer.hpp: RawCommand values)
//   and, at the start of the next step, the ESO moves on with w_e(k) and the torque applied over
//   the period: in `torque` mode the law's; in `esc` mode the torque the nominal motors deliver
//   under the rounded commands (motor_model.hpp: per motor, first-order lag tau_motor_s of the
//   mixer's MotorParams; with tau_motor_s = 0 the allocated torque, as if the motors had no lag).
//   Measured motor speeds (esc.Status) correct each motor's command-to-speed gain, which the
//   motor model and the mixer then share (correct_motor_speed).
//
// Lifecycle: construction validates and allocates (throws std::invalid_argument); step(),
// the setters and reset() are noexcept and allocation free (RT-safe). One thread at a time.
#pragma once

#include <array>
#include <cstdint>

#include "control/bench_vehicle.hpp"
#include "control/bounded_law.hpp"
#include "control/eso.hpp"
#include "control/mixer.hpp"
#include "control/motor_model.hpp"
#include "control/paper_constants.hpp"
#include "control/reference_generator.hpp"

namespace adrc::control {

enum class ActuationKind : std::uint8_t {
  torque,  // torque_cmd goes out as is (a torque-controlled plant)
  esc,     // the mixer turns it into RawCommand values; the ESO is fed the motors' torque
};

enum class MotorSpeedStatus : std::uint8_t {
  accepted,
  clamped,         // outside [0, w_max] of the nominal motors: used clamped, counted
  bad_index,       // esc_index > 3: ignored
  not_finite,      // ignored
  no_motor_model,  // `torque` mode, or tau_motor_s = 0: nothing to correct, ignored
};

enum class StepStatus : std::uint8_t {
  ok,
  gap_clamped,           // more than max_catch_up_periods since the last step: the excess skipped
  measurement_rejected,  // q_WB or w_WB_B not finite, or | |q_WB| - 1 | > 0.1: commands held
  step_index_not_increasing,  // step_index <= the previous one: nothing done, last output returned
};

// The nominal model is inertia_kg_m2 (J of eqs 6-8) and, in `esc` mode, the mixer's vehicle:
// geometry, and motors with their speed range [0, w_max] and time constant tau_motor_s, which
// the ESO's input model uses (0: no lag modelled).
struct AttitudeControllerParams {
  double period_s = 1e-3;                       // control period (0, 1] [s]
  Vec3 inertia_kg_m2 = paper::inertia_kg_m2();  // nominal J (diagonal) [kg m^2]
  EsoGains eso_gains = EsoGains::paper();
  EsoDiscretisation eso_discretisation = EsoDiscretisation::zoh_exact;
  BoundedLawParams law = BoundedLawParams::recommended();
  ActuationKind actuation = ActuationKind::torque;
  MixerParams mixer{bench::geometry(), bench::motor_params()};
  double thrust_N = bench::kHoverThrust_N;  // collective thrust for `esc` [N]
  Quat q_WD_initial = quat_identity();
  ReferenceProfile reference = ReferenceProfile::paper_sinusoid();
  std::uint32_t max_catch_up_periods = 1000;  // periods propagated after a gap, >= 1
  // `esc` with tau_motor_s > 0: how far one measured speed moves a motor's speed gain, the
  // exponent w of g <- g (W_meas / W_model)^w, (0, 1] (motor_model.hpp).
  double motor_speed_report_weight = 0.2;

  // Validates every part; throws std::invalid_argument naming the field, value and range.
  void validate() const;
};

// Everything the telemetry needs about one step. Fixed size.
struct ControllerOutput {
  std::uint64_t step_index = 0;
  double t_s = 0.0;  // reference time [s]
  StepStatus status = StepStatus::ok;
  // Reference.
  Quat q_WD = quat_identity();
  Vec3 w_d_D = Vec3::Zero();   // [rad/s]
  Vec3 dw_d_D = Vec3::Zero();  // [rad/s^2]
  // Errors, eq (3) and (5).
  Quat q_DB = quat_identity();  // canonical: q_DB(0) >= 0
  Vec3 w_r_B = Vec3::Zero();
  Vec3 w_e_B = Vec3::Zero();
  // ESO, eq (8): the estimate this step's law used.
  Vec3 w_e_hat_B = Vec3::Zero();
  Vec3 xi_hat_Nm = Vec3::Zero();  // J eta1
  Vec3 eta2_rad_s3 = Vec3::Zero();
  // Law, eq (10), and actuation.
  Vec3 torque_cmd_B_Nm = Vec3::Zero();      // law output, |.| <= M2 <= Gamma_bar
  Vec3 torque_applied_B_Nm = Vec3::Zero();  // what goes to the vehicle (steady state in `esc`)
  // What the ESO takes the actuators to deliver now, at t_s: torque_applied_B_Nm, or with the
  // motor model the torque of the estimated motor speeds.
  Vec3 torque_delivered_B_Nm = Vec3::Zero();
  // The law's feed-forward in place of xi_hat of eq (10): xi_hat, or with the motor model
  // xi_hat + tau d(xi_hat)/dt (the lead that the motor lag takes back; docs/control.md).
  Vec3 feedforward_B_Nm = Vec3::Zero();
  double thrust_cmd_N = 0.0;
  double thrust_applied_N = 0.0;
  std::array<double, 4> motor_thrust_N{};  // `esc` only (zeros in `torque` mode)
  std::array<double, 4> motor_u{};         // idem
  std::array<int, 4> esc_raw{};            // idem: RawCommand values 0..8191
  std::array<double, 4> motor_speed_est_rad_s{};  // motor model only: the speeds at t_s
  std::array<double, 4> motor_speed_gain{};       // idem: measured speed / nominal (1 unmeasured)
  MixerSaturation saturation;              // idem
};

struct ControllerCounters {
  std::uint64_t steps = 0;  // steps that ran the law
  std::uint64_t rejected_measurements = 0;
  std::uint64_t non_increasing_step_indices = 0;
  std::uint64_t clamped_gaps = 0;
  std::uint64_t mixer_saturated_steps = 0;  // `esc`: any desaturation flag set
  std::uint64_t motor_speed_corrections = 0;  // measured speeds taken (clamped ones included)
  std::uint64_t clamped_motor_speeds = 0;
  std::uint64_t rejected_motor_speeds = 0;  // bad index, not finite, or no motor model
};

class AttitudeController {
 public:
  // Validates (throws std::invalid_argument), discretises the ESO. Not RT-safe.
  explicit AttitudeController(const AttitudeControllerParams& params);

  // One control period. step_index counts periods (e.g. from the RT loop's clock); the first
  // accepted call is t = 0, and a jump of n > 1 propagates the ESO and the reference n periods
  // (at most max_catch_up_periods). RT-safe: noexcept, no allocation, O(n).
  ControllerOutput step(std::uint64_t step_index, const Quat& q_WB, const Vec3& w_WB_B) noexcept;

  // New reference profile from the current time on (rejected if invalid). RT-safe.
  ProfileStatus set_reference_profile(const ReferenceProfile& profile) noexcept;

  // A measured speed of motor esc_index [rad/s] (esc.Status rpm, converted by the caller), taken
  // as its speed at the time of the next step(). There it corrects the motor's command-to-speed
  // gain (battery voltage, ESC calibration; motor_model.hpp), which the motor model and the
  // mixer share from that step on; it does not overwrite the speed estimate, which would feed the
  // ESO a torque step the motors never made (docs/control.md). Clamped to [0, w_max]; rejected,
  // and counted, as the status says. RT-safe.
  MotorSpeedStatus correct_motor_speed(std::size_t esc_index, double speed_rad_s) noexcept;

  // Collective thrust for `esc`, in [0, 4 f_max]; false (and unchanged) otherwise. RT-safe.
  bool set_thrust_N(double thrust_N) noexcept;

  // Back to the state after construction (reference at t = 0, ESO uninitialised, counters 0).
  // RT-safe.
  void reset() noexcept;

  const ControllerOutput& last_output() const noexcept { return last_; }
  const ControllerCounters& counters() const noexcept { return counters_; }
  const AttitudeControllerParams& params() const noexcept { return params_; }

 private:
  // The ESO, the motor model and the reference moved on to step_index (> last_index_). RT-safe.
  StepStatus catch_up(std::uint64_t step_index) noexcept;
  // The output of a rejected measurement: the last commands held. RT-safe.
  ControllerOutput hold(std::uint64_t step_index) noexcept;
  // The torque command to what is applied: itself (torque), or through the mixer and the motor
  // model (esc). RT-safe.
  void actuate(ControllerOutput& out, bool starting) noexcept;
  void fill_reference(ControllerOutput& out) const noexcept;
  void apply_measured_speeds() noexcept;

  AttitudeControllerParams params_;
  ReferenceGenerator reference_;
  Eso eso_;
  BoundedLaw law_;
  Mixer mixer_;
  std::optional<MotorModel> motors_;  // `esc` with tau_motor_s > 0
  Vec3 lead_s_ = Vec3::Zero();        // tau J [kg m^2 s]: d(eta1)/dt -> the law's lead
  Vec3 l1_ = Vec3::Zero();            // L1 of eq (8) [1/s^2], for d(eta1)/dt
  std::array<double, 4> measured_speed_rad_s_{};
  std::array<bool, 4> measured_{};
  double thrust_N_;
  bool started_ = false;
  std::uint64_t last_index_ = 0;
  Vec3 last_w_e_B_ = Vec3::Zero();
  ControllerOutput last_;
  ControllerCounters counters_;
};

}  // namespace adrc::control
