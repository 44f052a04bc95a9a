// The nominal motors, first-order speed lag, exact under ZOH (motor_model.hpp).
#include "control/motor_model.hpp"

#include <cmath>

namespace adrc::control {

namespace {

const MixerParams& validated(const MixerParams& p, double period_s) {
  p.validate();
  throw_if("MotorModel", check_positive("motor.tau_motor_s", p.motor.tau_motor_s));
  throw_if("MotorModel", check_positive("period_s", period_s));
  return p;
}

}  // namespace

MotorModel::MotorModel(const MixerParams& params, double period_s)
    : motor_(validated(params, period_s).motor),
      a_tau_(allocation_matrix(params.geometry, params.motor).topRows<3>()),
      decay_(std::exp(-period_s / params.motor.tau_motor_s)) {}

void MotorModel::start(const std::array<int, 4>& raw) noexcept {
  set_command(raw);
  speed_ = target_;
}

void MotorModel::set_command(const std::array<int, 4>& raw) noexcept {
  for (std::size_t i = 0; i < 4; ++i) target_[i] = motor_speed_from_esc_raw(raw[i], motor_);
}

EsoTorqueModes MotorModel::period_torque(const Vec3& held_B_Nm) const noexcept {
  Eigen::Vector4d f1, f2;
  for (std::size_t i = 0; i < 4; ++i) {
    const double d = speed_[i] - target_[i];
    const int r = static_cast<int>(i);
    f1(r) = 2.0 * motor_.k_f_N_per_rad2s2 * target_[i] * d;
    f2(r) = motor_.k_f_N_per_rad2s2 * d * d;
  }
  return EsoTorqueModes{held_B_Nm, a_tau_ * f1, a_tau_ * f2};
}

void MotorModel::advance() noexcept {
  for (std::size_t i = 0; i < 4; ++i) speed_[i] = target_[i] + (speed_[i] - target_[i]) * decay_;
}

bool MotorModel::set_speed(std::size_t i, double speed_rad_s) noexcept {
  const double clamped = std::clamp(speed_rad_s, 0.0, motor_.w_max_rad_s);
  speed_[i] = clamped;
  return clamped != speed_rad_s;
}

Vec3 MotorModel::torque_B_Nm() const noexcept {
  Eigen::Vector4d f;
  for (std::size_t i = 0; i < 4; ++i) {
    f(static_cast<int>(i)) = motor_thrust_from_speed(speed_[i], motor_);
  }
  return a_tau_ * f;
}

}  // namespace adrc::control
