// The "true" vehicle the plant simulates, and the default: the paper's inertia and torque bounds
// (Section 5, eq 11, control/paper_constants.hpp) with the bench vehicle's motors
// (control/bench_vehicle.hpp), so that the controller's nominal model and the plant's default
// truth come from one place. Numbers: docs/plant.md, "Default vehicle".
#pragma once

#include <Eigen/Core>
#include <array>

#include "control/vehicle.hpp"

namespace adrc::plant {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct VehicleConfig {
  Mat3 J_B_kgm2 = Mat3::Identity();       // inertia about the centre of gravity, in B [kg m^2]
  double mass_kg = 0.0;                   // vehicle without payloads [kg]
  control::QuadXGeometry geometry;        // arm length, spin directions (control/vehicle.hpp)
  control::MotorParams motor;             // k_f, k_m, w_max, tau (control/vehicle.hpp)
  double rotor_inertia_kgm2 = 0.0;        // J_r of one rotor (motor + prop) about its axis
  Vec3 torque_limit_B_Nm = Vec3::Zero();  // torque mode: |Gamma_i| is clamped to this [N m]
  double gravity_m_s2 = 9.81;             // [m/s^2]
};

// The paper's J and Gamma_bar (torque-mode clamp), the bench vehicle's mass, geometry, motors and
// rotor inertia (control::bench). Pure, RT-safe.
VehicleConfig default_vehicle() noexcept;

// Per-axis torque bounds of the quad-X with every motor between 0 and f_max = k_f w_max^2:
// roll/pitch sqrt(2) L f_max, yaw 2 (k_m/k_f) f_max. Pure, RT-safe.
Vec3 esc_torque_limits_B_Nm(const VehicleConfig& v) noexcept;

// Rotor speed at which the four motors together carry weight_N [rad/s]. Pure, RT-safe.
double hover_motor_speed_rad_s(const VehicleConfig& v, double weight_N) noexcept;

}  // namespace adrc::plant
