// Plant construction: every invalid field is rejected with its name, value and range.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "common/config_error.hpp"
#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

struct BadField {
  std::string field;
  std::function<void(PlantConfig&)> spoil;
};

TEST(PlantConfig, DefaultsConstructInBothModes) {
  PlantConfig c;
  EXPECT_NO_THROW(Plant{c});
  c.actuation.mode = ActuationMode::esc;
  EXPECT_NO_THROW(Plant{c});
}

TEST(PlantConfig, InvalidFieldsAreRejectedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadField> cases = {
      {"vehicle.J_B_kgm2", [](PlantConfig& c) { c.vehicle.J_B_kgm2(0, 0) = -1e-5; }},
      {"vehicle.J_B_kgm2", [](PlantConfig& c) { c.vehicle.J_B_kgm2(0, 1) = 1e-6; }},
      {"vehicle.J_B_kgm2", [=](PlantConfig& c) { c.vehicle.J_B_kgm2(2, 2) = nan; }},
      {"vehicle.mass_kg", [](PlantConfig& c) { c.vehicle.mass_kg = 0.0; }},
      {"vehicle.gravity_m_s2", [](PlantConfig& c) { c.vehicle.gravity_m_s2 = -9.81; }},
      {"vehicle.torque_limit_B_Nm", [](PlantConfig& c) { c.vehicle.torque_limit_B_Nm.x() = -1.0; }},
      {"vehicle.geometry.arm_length_m",
       [](PlantConfig& c) { c.vehicle.geometry.arm_length_m = 0.0; }},
      {"vehicle.geometry.spin[2]", [](PlantConfig& c) { c.vehicle.geometry.spin[2] = 0; }},
      {"integrator_step_s", [](PlantConfig& c) { c.integrator_step_s = 0.0; }},
      {"integrator_step_s", [](PlantConfig& c) { c.integrator_step_s = 0.1; }},
      {"actuation.thrust_N", [](PlantConfig& c) { c.actuation.thrust_N = -1.0; }},
      {"initial.q_WB", [](PlantConfig& c) { c.initial.q_WB = Quat::Zero(); }},
      {"initial.w_WB_B", [=](PlantConfig& c) { c.initial.w_WB_B.y() = nan; }},
      {"disturbances.size()",
       [](PlantConfig& c) { c.disturbances.assign(kMaxDisturbances + 1, ConstantTorqueConfig{}); }},
      {"at most " + std::to_string(kMaxStates - kBodyStates) + " states",
       [](PlantConfig& c) { c.disturbances.assign(9, GustConfig{}); }},
      {"imu.gyro.rate_hz", [](PlantConfig& c) { c.imu.gyro.rate_hz = -1.0; }},
  };
  const std::vector<BadField> esc_cases = {
      {"vehicle.motor.k_f_N_per_rad2s2",
       [](PlantConfig& c) { c.vehicle.motor.k_f_N_per_rad2s2 = 0; }},
      {"vehicle.motor.w_max_rad_s", [=](PlantConfig& c) { c.vehicle.motor.w_max_rad_s = nan; }},
      {"vehicle.motor.tau_motor_s", [](PlantConfig& c) { c.vehicle.motor.tau_motor_s = 0.0; }},
      {"vehicle.rotor_inertia_kgm2", [](PlantConfig& c) { c.vehicle.rotor_inertia_kgm2 = -1.0; }},
      {"integrator_step_s", [](PlantConfig& c) { c.vehicle.motor.tau_motor_s = 1e-3; }},
      {"vehicle.mass_kg (plus payloads and loads)",
       [](PlantConfig& c) { c.vehicle.mass_kg = 0.1; }},
      {"initial.motor_speed_rad_s[1]",
       [](PlantConfig& c) {
         c.initial.motor_speed_rad_s = std::array<double, 4>{0, 1e5, 0, 0};
       }},
      {"initial.esc_command_raw[3]",
       [](PlantConfig& c) {
         c.initial.esc_command_raw = std::array<int, 4>{0, 0, 0, -5};
       }},
  };
  const auto check = [](const BadField& b, ActuationMode mode) {
    PlantConfig c;
    c.actuation.mode = mode;
    b.spoil(c);
    test::expect_rejected(c, b.field);
  };
  for (const BadField& b : cases) check(b, ActuationMode::torque);
  for (const BadField& b : esc_cases) check(b, ActuationMode::esc);
}

TEST(PlantConfig, MessagesGiveTheValueAndTheRange) {
  PlantConfig c;
  c.integrator_step_s = 0.5;
  try {
    Plant p(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "PlantConfig: integrator_step_s = 0.5 is out of range; allowed: [1e-06, 0.01]");
    EXPECT_EQ(e.issue().field, "integrator_step_s");
    EXPECT_EQ(e.issue().value, "0.5");
  }
}

TEST(PlantConfig, MotorConstantsAreNotCheckedInTorqueMode) {
  PlantConfig c;
  c.vehicle.motor = control::MotorParams{};  // all zero: irrelevant for torque mode
  EXPECT_NO_THROW(Plant{c});
}

}  // namespace
}  // namespace adrc::plant
