// Vehicle description shared by the controller (its nominal model) and the plant (the "true"
// vehicle, which a scenario may make differ from the nominal one).
//
// Quadrotor in X configuration, body frame FLU (x forward, y left, z up; see quaternion.hpp).
// Motor / ESC index (the index in uavcan.equipment.esc.RawCommand.cmd), as PX4's quad X:
//   index 0: front-right, spins CCW seen from above
//   index 1: rear-left,   spins CCW
//   index 2: front-left,  spins CW
//   index 3: rear-right,  spins CW
// A propeller spinning CCW seen from above (+z) exerts a reaction torque -k_m w^2 about +z on the
// body; a CW one +k_m w^2.
//
// Motor model: thrust f = k_f w^2 [N], reaction torque k_m w^2 [N m] (so k_m / k_f = c [m]),
// speed target linear in the normalised command u in [0, 1]: w_target = u * w_max [rad/s],
// first-order lag with time constant tau_motor [s]. RawCommand value = round(u * 8191).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

namespace adrc::control {

struct QuadXGeometry {
  double arm_length_m = 0.046;  // centre to motor axis [m]
  // Spin direction of each motor: +1 CCW seen from above, -1 CW (see the table above).
  std::array<int, 4> spin = {+1, +1, -1, -1};
  // Position of each motor in B [m] (x forward, y left), derived from arm_length_m.
  Eigen::Vector2d motor_xy_m(int i) const noexcept {
    static constexpr double kSx[4] = {+1.0, -1.0, +1.0, -1.0};
    static constexpr double kSy[4] = {-1.0, +1.0, +1.0, -1.0};
    const double a = arm_length_m / std::sqrt(2.0);
    return {kSx[i] * a, kSy[i] * a};
  }
};

struct MotorParams {
  double k_f_N_per_rad2s2 = 0.0;   // thrust coefficient [N / (rad/s)^2]
  double k_m_Nm_per_rad2s2 = 0.0;  // reaction torque coefficient [N m / (rad/s)^2]
  double w_max_rad_s = 0.0;        // speed at command 8191 [rad/s]
  double tau_motor_s = 0.0;        // first-order lag time constant [s]
};

// THE command <-> speed <-> thrust map, used by the controller's mixer (with its nominal
// MotorParams) and by the plant's ESCs (with the "true" ones): same code, separate values.
inline constexpr int kEscRawMax = 8191;  // RawCommand full forward; 0 = stop

// round(u * 8191), clamped to 0..8191 (NaN -> 0). RT-safe.
inline int esc_raw_from_u(double u) noexcept {
  if (!(u > 0.0)) return 0;
  if (u >= 1.0) return kEscRawMax;
  return static_cast<int>(std::lround(u * kEscRawMax));
}

// u of a RawCommand value; negative values (reverse) are 0 for a forward-only ESC. RT-safe.
inline double esc_u_from_raw(int raw) noexcept {
  return static_cast<double>(std::clamp(raw, 0, kEscRawMax)) / kEscRawMax;
}

// Steady-state speed of a RawCommand value: u(raw) w_max [rad/s]. RT-safe.
inline double motor_speed_from_esc_raw(int raw, const MotorParams& m) noexcept {
  return esc_u_from_raw(raw) * m.w_max_rad_s;
}

// RawCommand value whose steady-state speed is closest to speed_rad_s (clamped). RT-safe.
inline int esc_raw_from_motor_speed(double speed_rad_s, const MotorParams& m) noexcept {
  return esc_raw_from_u(speed_rad_s / m.w_max_rad_s);
}

// Thrust of a motor turning at speed_rad_s: k_f w^2 [N]. RT-safe.
inline double motor_thrust_from_speed(double speed_rad_s, const MotorParams& m) noexcept {
  return m.k_f_N_per_rad2s2 * speed_rad_s * speed_rad_s;
}

// Largest thrust of one motor, k_f w_max^2 [N]. RT-safe.
inline double motor_thrust_max_N(const MotorParams& m) noexcept {
  return motor_thrust_from_speed(m.w_max_rad_s, m);
}

// Speed at which a motor gives thrust f_N (>= 0): sqrt(f / k_f) [rad/s]. RT-safe.
inline double motor_speed_for_thrust(double f_N, const MotorParams& m) noexcept {
  return std::sqrt(std::max(f_N, 0.0) / m.k_f_N_per_rad2s2);
}

// Allocation matrix A: (torque_B_Nm (3), collective thrust_N) = A * (motor thrusts f_i [N]).
// Torque of thrust f at (x, y): (y f, -x f, 0); reaction torque: -spin * (k_m / k_f) f.
inline Eigen::Matrix4d allocation_matrix(const QuadXGeometry& g, const MotorParams& m) noexcept {
  Eigen::Matrix4d a;
  const double c = m.k_m_Nm_per_rad2s2 / m.k_f_N_per_rad2s2;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d p = g.motor_xy_m(i);
    a(0, i) = p.y();
    a(1, i) = -p.x();
    a(2, i) = -g.spin[static_cast<std::size_t>(i)] * c;
    a(3, i) = 1.0;
  }
  return a;
}

}  // namespace adrc::control
