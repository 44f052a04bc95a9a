// Quad-X control allocation with roll/pitch > yaw > thrust desaturation (mixer.hpp).
#include "control/mixer.hpp"

#include <Eigen/LU>

namespace adrc::control {

std::array<double, 4> motor_thrusts_from_esc_raw(const MotorParams& m,
                                                 const std::array<int, 4>& raw) noexcept {
  std::array<double, 4> f{};
  for (std::size_t i = 0; i < 4; ++i) f[i] = motor_thrust_from_u(esc_u_from_raw(raw[i]), m);
  return f;
}

Wrench wrench_from_esc_raw(const QuadXGeometry& g, const MotorParams& m,
                           const std::array<int, 4>& raw) noexcept {
  return wrench_from_motor_thrusts(allocation_matrix(g, m), motor_thrusts_from_esc_raw(m, raw));
}

std::optional<Violation> MixerParams::first_violation() const noexcept {
  static constexpr const char* kSpin[4] = {"geometry.spin[0]", "geometry.spin[1]",
                                           "geometry.spin[2]", "geometry.spin[3]"};
  if (auto v = check_positive("geometry.arm_length_m", geometry.arm_length_m)) return v;
  if (auto v = check_positive("motor.k_f_N_per_rad2s2", motor.k_f_N_per_rad2s2)) return v;
  if (auto v = check_positive("motor.k_m_Nm_per_rad2s2", motor.k_m_Nm_per_rad2s2)) return v;
  if (auto v = check_positive("motor.w_max_rad_s", motor.w_max_rad_s)) return v;
  // 0: the motors are taken to follow their command at once (no lag modelled, eq 8 as is).
  const double tau = motor.tau_motor_s;
  if (!(tau == 0.0 || (tau >= kMinMotorTauS && tau <= kMaxMotorTauS))) {
    return Violation{"motor.tau_motor_s", -1, tau, "0 (no lag modelled) or [1e-4, 10] s"};
  }
  const auto& s = geometry.spin;
  if (s[0] != 1 && s[0] != -1) return Violation{kSpin[0], -1, double(s[0]), "+1 (CCW) or -1 (CW)"};
  if (s[1] != s[0]) {
    return Violation{kSpin[1], -1, double(s[1]),
                     "spin[0] (diagonal motors turn alike) =", double(s[0])};
  }
  if (s[2] != -s[0]) {
    return Violation{kSpin[2], -1, double(s[2]),
                     "-spin[0] (the diagonals turn opposite) =", double(-s[0])};
  }
  if (s[3] != s[2]) {
    return Violation{kSpin[3], -1, double(s[3]),
                     "spin[2] (diagonal motors turn alike) =", double(s[2])};
  }
  return std::nullopt;
}

void MixerParams::validate() const {
  throw_if("MixerParams", first_violation());
}

Mixer::Mixer(const MixerParams& params)
    : params_((params.validate(), params)),
      allocation_(allocation_matrix(params.geometry, params.motor)),
      mixing_(allocation_.inverse()),
      f_max_N_(motor_thrust_from_u(1.0, params.motor)) {}

MixerOutput Mixer::mix(const Vec3& torque_B_Nm, double thrust_N) const noexcept {
  return mix(torque_B_Nm, thrust_N, {1.0, 1.0, 1.0, 1.0});
}

MixerOutput Mixer::mix(const Vec3& torque_B_Nm, double thrust_N,
                       const std::array<double, 4>& speed_gain) const noexcept {
  MixerOutput out;
  Vec3 tau = torque_B_Nm;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(tau(i))) {
      tau(i) = 0.0;
      out.saturation.input_rejected = true;
    }
  }
  if (!std::isfinite(thrust_N)) {
    thrust_N = 0.0;
    out.saturation.input_rejected = true;
  }
  // Each motor's range [0, f_max_i], f_max_i = k_f (speed_gain_i w_max)^2 (all f_max nominally).
  std::array<double, 4> f_max{};
  for (std::size_t i = 0; i < 4; ++i) {
    f_max[i] = speed_gain[i] == 1.0 ? f_max_N_ : motor_thrust_from_u(speed_gain[i], params_.motor);
  }
  const auto top = [&](int i) { return f_max[static_cast<std::size_t>(i)]; };

  // Per-motor differentials (each sums to zero: they leave the collective thrust alone).
  Eigen::Vector4d f_rp = mixing_.col(0) * tau.x() + mixing_.col(1) * tau.y();
  const Eigen::Vector4d f_yaw = mixing_.col(2) * tau.z();

  // A common shift t fits motor i at the top and motor j at 0 iff d_i - d_j <= f_max_i: each
  // ordered pair bounds what the differentials d may be (with equal ranges: their spread).
  // 1. Roll/pitch: scaled only if their spread alone exceeds the motor range.
  double c = 1.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double d = f_rp(i) - f_rp(j);
      if (d > top(i)) c = std::min(c, top(i) / d);
    }
  }
  if (c < 1.0) {
    f_rp *= c;
    out.saturation.roll_pitch_scaled = true;
  }

  // 2. Yaw: the largest k in [0, 1] with (f_rp + k f_yaw)_i - (...)_j <= f_max_i for every pair.
  // Each pair is affine in k, so each bounds k directly.
  double k = 1.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double slope = f_yaw(i) - f_yaw(j);
      if (slope > 0.0) k = std::min(k, (top(i) - (f_rp(i) - f_rp(j))) / slope);
    }
  }
  k = std::max(k, 0.0);
  if (k < 1.0) out.saturation.yaw_reduced = true;
  const Eigen::Vector4d g = f_rp + k * f_yaw;

  // 3. Collective thrust: A^-1 e_thrust = (1/4)(1, 1, 1, 1) for a quad X; shift it into the range.
  const double t_wanted = 0.25 * thrust_N;
  double t_hi = top(0) - g(0);
  for (int i = 1; i < 4; ++i) t_hi = std::min(t_hi, top(i) - g(i));
  // (Not std::clamp: rounding may leave the bounds crossed by an ulp once the spread is f_max.)
  const double t = std::max(-g.minCoeff(), std::min(t_wanted, t_hi));
  if (std::abs(t - t_wanted) > 1e-12 * f_max_N_) out.saturation.thrust_shifted = true;

  for (std::size_t i = 0; i < 4; ++i) {
    const int r = static_cast<int>(i);
    const double f = std::clamp(g(r) + t, 0.0, f_max[i]);  // the clamp only absorbs rounding
    out.motor_thrust_N[i] = f;
    out.motor_u[i] = std::min(1.0, motor_u_from_thrust(f, params_.motor) / speed_gain[i]);
    out.esc_raw[i] = esc_raw_from_u(out.motor_u[i]);
  }
  std::array<double, 4> f_achieved{};
  for (std::size_t i = 0; i < 4; ++i) {
    f_achieved[i] = motor_thrust_from_u(speed_gain[i] * esc_u_from_raw(out.esc_raw[i]),
                                        params_.motor);
  }
  const Wrench achieved = wrench_from_motor_thrusts(allocation_, f_achieved);
  out.torque_achieved_B_Nm = achieved.torque_B_Nm;
  out.thrust_achieved_N = achieved.thrust_N;
  return out;
}

}  // namespace adrc::control
