// The default bench vehicle, the one source of truth for the controller's nominal motors AND the
// plant's default "true" vehicle (plant::default_vehicle() builds from it and from
// paper_constants.hpp). NOT from the paper, which gives only J and Gamma_bar (eq 11): a
// Crazyflie-class quad X (control/vehicle.hpp) completed around them so that, hovering, its motors
// can produce Gamma_bar about each axis on its own. docs/control.md has the arithmetic:
//   f_max = k_f w_max^2 = 0.16 N per motor, hover 0.0785 N per motor (m = 32 g),
//   roll/pitch at hover: 4 (a / sqrt 2) min(f_hover, f_max - f_hover) = 1.02e-2 N m >= 9.6e-3,
//   yaw at hover: 4 c f_hover = 5.0e-3 N m >= 4.6e-3, with c = k_m / k_f = 0.016 m.
// Every function here is noexcept, allocation free and RT-safe.
#pragma once

#include "control/vehicle.hpp"

namespace adrc::control::bench {

inline constexpr double kGravity_m_s2 = 9.81;
inline constexpr double kMass_kg = 0.032;
inline constexpr double kHoverThrust_N = kMass_kg * kGravity_m_s2;
// One rotor (motor armature + 45 mm prop) about its axis [kg m^2]: an estimate, prop of about
// 0.3 g with a radius of gyration of about 8 mm plus the 7 mm coreless armature. Only the plant
// uses it (rotor gyroscopic torque and spin-up reaction); the controller does not model it.
inline constexpr double kRotorInertia_kg_m2 = 2.5e-8;

inline QuadXGeometry geometry() noexcept {
  return QuadXGeometry{};
}  // arm 0.046 m

inline MotorParams motor_params() noexcept {
  MotorParams m;
  m.k_f_N_per_rad2s2 = 2.56e-8;     // f_max = 2.56e-8 * 2500^2 = 0.16 N
  m.k_m_Nm_per_rad2s2 = 4.096e-10;  // c = k_m / k_f = 0.016 m
  m.w_max_rad_s = 2500.0;
  m.tau_motor_s = 0.02;
  return m;
}

}  // namespace adrc::control::bench
