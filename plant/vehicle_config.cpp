#include "plant/vehicle_config.hpp"

#include <cmath>

#include "control/bench_vehicle.hpp"
#include "control/paper_constants.hpp"

namespace adrc::plant {

VehicleConfig default_vehicle() noexcept {
  VehicleConfig v;
  v.J_B_kgm2 = control::paper::inertia_matrix_kg_m2();
  v.mass_kg = control::bench::kMass_kg;
  v.geometry = control::bench::geometry();
  v.motor = control::bench::motor_params();
  v.rotor_inertia_kgm2 = control::bench::kRotorInertia_kg_m2;
  v.torque_limit_B_Nm = control::paper::gamma_bar_Nm();
  v.gravity_m_s2 = control::bench::kGravity_m_s2;
  return v;
}

Vec3 esc_torque_limits_B_Nm(const VehicleConfig& v) noexcept {
  const double f_max = control::motor_thrust_max_N(v.motor);
  const double c = v.motor.k_m_Nm_per_rad2s2 / v.motor.k_f_N_per_rad2s2;
  const double rp = std::sqrt(2.0) * v.geometry.arm_length_m * f_max;
  return {rp, rp, 2.0 * c * f_max};
}

double hover_motor_speed_rad_s(const VehicleConfig& v, double weight_N) noexcept {
  return control::motor_speed_for_thrust(weight_N / 4.0, v.motor);
}

}  // namespace adrc::plant
