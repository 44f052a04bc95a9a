// The controller's nominal model of its four motors, so that the ESO of eq (8) is fed the torque
// the motors deliver rather than the torque the mixer commands (docs/control.md, "ESO input in
// esc mode"). Per motor i, with the nominal MotorParams of the mixer (control/vehicle.hpp):
//   tau dW_i/dt = W_target,i - W_i,   W_target,i = u(raw_i) w_max,   0 <= W_i <= w_max
//   f_i = k_f W_i^2,                  Gamma = A_tau f   (A_tau: torque rows of allocation_matrix)
// the same first-order speed lag as the plant's ESCs (docs/plant.md). Per motor and before the
// allocation, so that what the mixer's desaturation gave up, and a motor at 0 or w_max, are in it.
//
// EXACT UNDER ZOH of the command, like the ESO: over a period [0, T) with d_i = W_i(k) -
// W_target,i, W_i(s) = W_target,i + d_i e^{-s/tau}, so
//   f_i(s) = k_f W_target,i^2 + 2 k_f W_target,i d_i e^{-s/tau} + k_f d_i^2 e^{-2 s/tau}
// and Gamma(s) is three modes (EsoTorqueModes), each A_tau times its motor column; the ESO
// integrates each exactly. At the end of the period W_i(k+1) = W_target,i + d_i exp(-T/tau).
//
// A measured speed (esc.Status rpm) corrects the model's command-to-speed gain (correct_gain).
//
// Life cycle: construction validates (throws std::invalid_argument); every other call is
// noexcept, allocation free and RT-safe, O(1).
#pragma once

#include <Eigen/Core>
#include <array>

#include "control/eso.hpp"
#include "control/mixer.hpp"

namespace adrc::control {

inline constexpr double kMinSpeedGain = 0.5;  // range of the measured speed gain
inline constexpr double kMaxSpeedGain = 1.5;

class MotorModel {
 public:
  // params.motor.tau_motor_s > 0 (a model without lag has nothing to do); period_s in (0, 1].
  MotorModel(const MixerParams& params, double period_s);

  // Back to the state after construction: speeds 0, every speed gain 1. RT-safe.
  void reset() noexcept;
  // The speeds at the start: every motor at the steady state of its command raw (from there on
  // the model runs open loop). RT-safe.
  void start(const std::array<int, 4>& raw) noexcept;
  // The command held from now on (RawCommand values 0..8191, as the mixer sent them). RT-safe.
  void set_command(const std::array<int, 4>& raw) noexcept;
  // The torque of the period that starts now, as its three modes. RT-safe.
  EsoTorqueModes period_torque() const noexcept;
  // One period on: W <- W_target + (W - W_target) exp(-T/tau). RT-safe.
  void advance() noexcept;

  // A measured speed of motor i [rad/s] at the current time corrects the motor's speed gain g_i
  // (W_target,i = g_i u(raw_i) w_max: battery voltage, ESC calibration), not its speed, so that
  // the torque the ESO is fed stays continuous: g_i <- g_i (W_meas / W_i)^weight, weight in
  // (0, 1], g_i within [kMinSpeedGain, kMaxSpeedGain]; skipped below 5 % of w_max, where the
  // ratio says little. The new target applies from the next command on. i < 4 and a finite
  // speed are the caller's checks; returns false if skipped. RT-safe.
  bool correct_gain(std::size_t i, double speed_rad_s, double weight) noexcept;
  const std::array<double, 4>& speed_gain() const noexcept { return gain_; }

  const std::array<double, 4>& speed_rad_s() const noexcept { return speed_; }
  // Gamma = A_tau k_f W^2, the torque the nominal motors deliver now [N m]. RT-safe.
  Vec3 torque_B_Nm() const noexcept;
  double decay_per_period() const noexcept { return decay_; }  // exp(-T/tau)

 private:
  MotorParams motor_;
  Eigen::Matrix<double, 3, 4> a_tau_;  // torque rows of the allocation matrix
  double decay_;
  std::array<double, 4> speed_{};
  std::array<double, 4> target_{};
  std::array<double, 4> gain_{1.0, 1.0, 1.0, 1.0};
};

}  // namespace adrc::control
