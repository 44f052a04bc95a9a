// Helpers shared by the plant tests.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "control/bench_vehicle.hpp"
#include "control/paper_constants.hpp"
#include "control/quaternion.hpp"
#include "plant/plant.hpp"

namespace adrc::plant::test {

// Torque mode, ideal IMU, no disturbances, the given inertia (default: the paper's).
inline PlantConfig torque_config(const Mat3& J = control::paper::inertia_matrix_kg_m2()) {
  PlantConfig c;
  c.vehicle.J_B_kgm2 = J;
  c.vehicle.torque_limit_B_Nm = Vec3::Constant(1.0);  // no clamping unless a test wants it
  c.imu = ideal_imu();
  return c;
}

inline PlantConfig esc_config() {
  PlantConfig c;
  c.actuation.mode = ActuationMode::esc;
  c.imu = ideal_imu();
  return c;
}

// Rotational kinetic energy of the rigid body [J].
inline double kinetic_energy(const Plant& p) {
  const auto& s = p.state();
  return 0.5 * s.w_WB_B.dot(s.J_B_kgm2 * s.w_WB_B);
}

// Angular momentum of the rigid body in W [N m s].
inline Vec3 momentum_W(const Plant& p) {
  const auto& s = p.state();
  return control::rotation_matrix(s.q_WB) * (s.J_B_kgm2 * s.w_WB_B);
}

// Runs the plant for duration_s in steps of dt_s.
inline void run(Plant& p, double duration_s, double dt_s) {
  const long n = std::lround(duration_s / dt_s);
  for (long i = 0; i < n; ++i) p.step(dt_s);
}

// Expects the construction of a Plant from c to throw std::invalid_argument whose message
// contains `text` (a field name) and states the allowed range.
inline void expect_rejected(const PlantConfig& c, const std::string& text) {
  try {
    Plant p(c);
    ADD_FAILURE() << "no exception; expected one naming " << text;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(text));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("allowed"));
  }
}

// A number for RecordProperty: 4 significant digits, exponent when needed.
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Rotation angle between two attitudes [rad].
inline double angle_between(const Quat& a, const Quat& b) {
  return control::quat_to_rotation_vector(control::quat_multiply(control::quat_conjugate(a), b))
      .norm();
}

}  // namespace adrc::plant::test
