// The nominal motors, first-order speed lag, exact under ZOH (motor_model.hpp).
#include "control/motor_model.hpp"

#include <algorithm>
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

void MotorModel::reset() noexcept {
  speed_.fill(0.0);
  target_.fill(0.0);
  gain_.fill(1.0);
}

void MotorModel::start(const std::array<int, 4>& raw) noexcept {
  set_command(raw);
  speed_ = target_;
}

void MotorModel::set_command(const std::array<int, 4>& raw) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {
    target_[i] = gain_[i] * motor_speed_from_esc_raw(raw[i], motor_);
  }
}

EsoTorqueModes MotorModel::period_torque() const noexcept {
  Eigen::Matrix<double, 4, 3> f;  // columns: the held, e^{-s/tau} and e^{-2s/tau} thrust modes
  for (std::size_t i = 0; i < 4; ++i) {
    const double d = speed_[i] - target_[i];
    const int r = static_cast<int>(i);
    const double k_f = motor_.k_f_N_per_rad2s2;
    f(r, 0) = k_f * target_[i] * target_[i];
    f(r, 1) = 2.0 * k_f * target_[i] * d;
    f(r, 2) = k_f * d * d;
  }
  const Eigen::Matrix3d g = a_tau_ * f;
  return EsoTorqueModes{g.col(0), g.col(1), g.col(2)};
}

void MotorModel::advance() noexcept {
  for (std::size_t i = 0; i < 4; ++i) speed_[i] = target_[i] + (speed_[i] - target_[i]) * decay_;
}

bool MotorModel::correct_gain(std::size_t i, double speed_rad_s, double weight) noexcept {
  constexpr double kMinSpeedFraction = 0.05;
  const double floor = kMinSpeedFraction * motor_.w_max_rad_s;
  if (!(speed_[i] >= floor && speed_rad_s >= floor)) return false;
  const double ratio = speed_rad_s / speed_[i];
  gain_[i] = std::clamp(gain_[i] * std::pow(ratio, weight), kMinSpeedGain, kMaxSpeedGain);
  return true;
}

Vec3 MotorModel::torque_B_Nm() const noexcept {
  Eigen::Vector4d f;
  for (std::size_t i = 0; i < 4; ++i) {
    f(static_cast<int>(i)) = motor_thrust_from_speed(speed_[i], motor_);
  }
  return a_tau_ * f;
}

}  // namespace adrc::control
