// One ESC-driven motor as the plant models it (control/vehicle.hpp's map, docs/plant.md): the
// ESC holds the speed target w_target = u(raw) w_max of its last applied RawCommand value, and
// the motor follows with a first-order lag,
//   dw/dt = (w_target - w) / tau_motor.
// The plant integrates that rate with its body (RK4, plant.cpp); a motor on its own (hil-esc's
// emulated ESCs) takes the exact step of the same equation over a held target. The speed as
// uavcan.equipment.esc.Status carries it is a whole rpm (int18, +-131071 rpm):
// 1 rpm = 2 pi / 60 = 0.105 rad/s.
//
// Pure, allocation free, RT-safe.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "control/vehicle.hpp"

namespace adrc::plant {

inline constexpr double kRadPerSPerRpm = 2.0 * std::numbers::pi / 60.0;

// dw/dt of a motor at speed_rad_s held at target_rad_s [rad/s^2].
inline double motor_acceleration_rad_s2(double speed_rad_s, double target_rad_s,
                                        const control::MotorParams& m) noexcept {
  return (target_rad_s - speed_rad_s) / m.tau_motor_s;
}

// The speed dt_s later with the target held (the exact solution of the lag) [rad/s].
inline double motor_speed_after(double speed_rad_s, double target_rad_s, double dt_s,
                                const control::MotorParams& m) noexcept {
  if (!(dt_s > 0.0)) return speed_rad_s;
  return target_rad_s + (speed_rad_s - target_rad_s) * std::exp(-dt_s / m.tau_motor_s);
}

// The speed as esc.Status reports it: the nearest whole rpm (int18 range).
inline std::int32_t rpm_from_rad_s(double speed_rad_s) noexcept {
  constexpr double kMaxRpm = 131071.0;
  const double rpm = std::round(speed_rad_s / kRadPerSPerRpm);
  return static_cast<std::int32_t>(rpm > kMaxRpm ? kMaxRpm
                                                 : (rpm < -kMaxRpm - 1 ? -kMaxRpm - 1 : rpm));
}
inline double rad_s_from_rpm(std::int32_t rpm) noexcept {
  return static_cast<double>(rpm) * kRadPerSPerRpm;
}

}  // namespace adrc::plant
