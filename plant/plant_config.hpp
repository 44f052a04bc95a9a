// PlantConfig: everything the plant needs, filled once (by the offline simulator from a scenario
// file, or by the HIL plant process) and validated by the Plant constructor.
#pragma once

#include <array>
#include <optional>
#include <variant>
#include <vector>

#include "plant/cable_load.hpp"
#include "plant/disturbances.hpp"
#include "plant/faults.hpp"
#include "plant/gust.hpp"
#include "plant/imu.hpp"
#include "plant/vehicle_config.hpp"

namespace adrc::plant {

enum class ActuationMode {
  torque,  // the paper's Gamma is applied directly (clamped to vehicle.torque_limit_B_Nm)
  esc,     // four ESCs take RawCommand values; motor lag, k_f w^2, k_m w^2, rotor inertia
};

// Esc mode: where the motor speeds come from.
enum class EscSource {
  emulated,  // the plant's motor model: a first-order lag to the held command's steady speed
  external,  // real ESCs: the speed each reports (esc.Status rpm), Plant::set_measured_motor_speed;
             // held between reports, thrust and drag from vehicle.motor (hil-plant only)
};

struct ActuationConfig {
  ActuationMode mode = ActuationMode::torque;
  EscSource escs = EscSource::emulated;  // esc mode only
  // Collective thrust T in torque mode [N]; nullopt: hover, total mass * g (follows payloads).
  // In esc mode T is the sum of the motor thrusts.
  std::optional<double> thrust_N;
  // Esc mode: how often the ESCs report their speed (uavcan.equipment.esc.Status rpm), all four
  // at the instants k / rate; 0: they do not report [Hz], 0 or [1, 1e4].
  double esc_status_rate_hz = 0.0;
};

struct InitialState {
  Quat q_WB = control::quat_identity();  // normalised by the plant
  Vec3 w_WB_B = Vec3::Zero();            // [rad/s]
  // esc mode: motor speeds and held RawCommand at t = 0; nullopt: hover for the mass at t = 0.
  std::optional<std::array<double, 4>> motor_speed_rad_s;
  std::optional<std::array<int, 4>> esc_command_raw;
};

using DisturbanceConfig = std::variant<Eq12TorqueConfig, StepTorqueConfig, ConstantTorqueConfig,
                                       CogOffsetConfig, PayloadConfig, CableLoadConfig, GustConfig>;

struct PlantConfig {
  VehicleConfig vehicle = default_vehicle();
  ActuationConfig actuation;
  std::vector<DisturbanceConfig> disturbances;  // summed; at most kMaxDisturbances
  ImuConfig imu;
  InitialState initial;
  double integrator_step_s = 2.5e-4;  // largest RK4 sub-step [s], (0, 0.01]
  std::vector<PlantFault> faults;     // sensor and actuator faults (plant/faults.hpp)
};

}  // namespace adrc::plant
