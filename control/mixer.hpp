// Control allocation for the quad X of control/vehicle.hpp: body torque + collective thrust ->
// per-motor thrust -> normalised command u -> DroneCAN RawCommand value (0..8191, forward only),
// and the inverse for the plant (RawCommand -> thrust -> wrench through allocation_matrix()).
//
// Motor map (vehicle.hpp, shared with the plant): f = k_f w^2, w = u w_max, so
// u = sqrt(f / f_max), f_max = k_f w_max^2; RawCommand = round(u * 8191).
//
// DESATURATION, priority roll/pitch > yaw > collective thrust (as PX4's sequential desaturation):
//   1. roll/pitch motor differentials are kept whole if their spread fits in [0, f_max]; only if
//      it does not (no thrust shift can help) they are scaled down together (direction kept);
//   2. yaw is added with the largest factor k in [0, 1] for which the spread still fits;
//   3. the collective thrust (f = T/4 per motor) is shifted, up or down, the least needed to fit.
// Thrust is thus given up before yaw, and yaw before roll/pitch. The achieved torque and thrust
// are computed back from the rounded RawCommand values, i.e. what the ESCs are actually sent.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "control/param_checks.hpp"
#include "control/quaternion.hpp"
#include "control/vehicle.hpp"

namespace adrc::control {

// Steady-state thrust of a motor at command u: k_f (u w_max)^2 [N]. RT-safe.
inline double motor_thrust_from_u(double u, const MotorParams& m) noexcept {
  return motor_thrust_from_speed(u * m.w_max_rad_s, m);
}

// Command giving thrust f: sqrt(f / f_max), clamped to [0, 1] (NaN -> 0). RT-safe.
inline double motor_u_from_thrust(double f_N, const MotorParams& m) noexcept {
  const double f_max = motor_thrust_max_N(m);
  if (!(f_N > 0.0)) return 0.0;
  return std::min(1.0, std::sqrt(f_N / f_max));
}

struct Wrench {
  Vec3 torque_B_Nm = Vec3::Zero();
  double thrust_N = 0.0;  // collective, along +z_B
};

// (torque, thrust) = A f for motor thrusts f [N]. RT-safe.
inline Wrench wrench_from_motor_thrusts(const Eigen::Matrix4d& allocation,
                                        const std::array<double, 4>& f_N) noexcept {
  const Eigen::Vector4d w = allocation * Eigen::Vector4d(f_N[0], f_N[1], f_N[2], f_N[3]);
  return Wrench{w.head<3>(), w(3)};
}

// Steady-state thrust of each motor for four RawCommand values [N]. RT-safe.
std::array<double, 4> motor_thrusts_from_esc_raw(const MotorParams& m,
                                                 const std::array<int, 4>& raw) noexcept;

// The inverse for the plant: steady-state wrench of four RawCommand values (no motor lag).
// RT-safe.
Wrench wrench_from_esc_raw(const QuadXGeometry& g, const MotorParams& m,
                           const std::array<int, 4>& raw) noexcept;

inline constexpr double kMinMotorTauS = 1e-4;  // nominal motor time constant range [s]
inline constexpr double kMaxMotorTauS = 10.0;

struct MixerParams {
  QuadXGeometry geometry;
  MotorParams motor;

  // First invalid field: arm length, k_f, k_m, w_max > 0, tau_motor 0 (no lag modelled: the
  // ESO is fed the commanded torque) or in [1e-4, 10] s, spins +1/-1 with the
  // diagonal motors (0 and 1, 2 and 3) turning the same way and the two diagonals opposite.
  // RT-safe.
  std::optional<Violation> first_violation() const noexcept;
  // Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

struct MixerSaturation {
  bool roll_pitch_scaled = false;  // roll/pitch alone did not fit: scaled down (step 1)
  bool yaw_reduced = false;        // yaw scaled by k < 1 (step 2)
  bool thrust_shifted = false;     // collective thrust moved up or down (step 3)
  bool input_rejected = false;     // a non-finite input was replaced by 0
  bool any() const noexcept {
    return roll_pitch_scaled || yaw_reduced || thrust_shifted || input_rejected;
  }
};

struct MixerOutput {
  std::array<double, 4> motor_thrust_N{};    // allocated thrust per motor, in [0, f_max] [N]
  std::array<double, 4> motor_u{};           // normalised command in [0, 1], before rounding
  std::array<int, 4> esc_raw{};              // RawCommand values, 0..8191
  Vec3 torque_achieved_B_Nm = Vec3::Zero();  // A f of the rounded commands [N m]
  double thrust_achieved_N = 0.0;            // idem, collective [N]
  MixerSaturation saturation;
};

class Mixer {
 public:
  // Validates (throws std::invalid_argument). Not RT-safe.
  explicit Mixer(const MixerParams& params);

  // Allocates torque_B_Nm and the collective thrust_N with the desaturation above. RT-safe.
  MixerOutput mix(const Vec3& torque_B_Nm, double thrust_N) const noexcept;
  // The same for motors whose speed is speed_gain_i times the nominal u w_max (measured, see
  // motor_model.hpp): u_i = sqrt(f_i / f_max) / speed_gain_i, clamped to [0, 1], and the achieved
  // wrench of the rounded commands at those speeds. The desaturation keeps the nominal f_max
  // (what a weaker motor cannot give is lost at its clamp, and not in the achieved torque).
  // With every gain 1 the output is that of mix() above, bit for bit. RT-safe.
  MixerOutput mix(const Vec3& torque_B_Nm, double thrust_N,
                  const std::array<double, 4>& speed_gain) const noexcept;

  double motor_thrust_max_N() const noexcept { return f_max_N_; }
  const Eigen::Matrix4d& allocation() const noexcept { return allocation_; }  // A
  const Eigen::Matrix4d& mixing() const noexcept { return mixing_; }          // A^-1
  const MixerParams& params() const noexcept { return params_; }

 private:
  MixerParams params_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d mixing_;
  double f_max_N_;
};

}  // namespace adrc::control
