// Rigid-body rotation of eq (4): conservation laws, analytic cases, RK4 order, input handling.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using test::angle_between;
using test::kinetic_energy;
using test::momentum_W;
using test::run;
using test::torque_config;

// A strongly asymmetric body, with products of inertia (a rotated diagonal inertia).
Mat3 asymmetric_inertia() {
  const Mat3 R = control::rotation_matrix(control::quat_from_euler_rpy(0.3, -0.2, 0.7));
  return R * Vec3(1.0e-5, 2.0e-5, 3.2e-5).asDiagonal() * R.transpose();
}

std::vector<Vec3> initial_rates() {
  return {Vec3(5.0, 0.0, 0.0), Vec3(0.1, 4.0, 0.1), Vec3(0.0, 0.0, -6.0), Vec3(3.0, -2.0, 1.0),
          Vec3(-1.0, 5.0, -4.0)};
}

TEST(RigidBody, TorqueFreeRotationConservesEnergyAndMomentumInW) {
  for (const Mat3& J : {control::paper::inertia_matrix_kg_m2(), asymmetric_inertia()}) {
    for (const Vec3& w0 : initial_rates()) {
      // Given a torque-free tumbling body
      PlantConfig c = torque_config(J);
      c.initial.w_WB_B = w0;
      c.initial.q_WB = control::quat_from_euler_rpy(0.4, 0.1, -2.0);
      Plant p(c);
      const double e0 = kinetic_energy(p);
      const Vec3 h0 = momentum_W(p);
      // When it rotates for 4 s
      run(p, 4.0, 1e-3);
      // Then energy and the angular momentum in W are unchanged
      EXPECT_NEAR(kinetic_energy(p) / e0, 1.0, 1e-9) << "w0 = " << w0.transpose();
      EXPECT_LT((momentum_W(p) - h0).norm() / h0.norm(), 1e-9) << "w0 = " << w0.transpose();
      // and it has really moved
      EXPECT_GT(angle_between(p.state().q_WB, c.initial.q_WB), 1e-3);
    }
  }
}

TEST(RigidBody, ConstantTorqueAboutPrincipalAxisGivesAnalyticRateAndAngle) {
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      // Given a body at rest and a constant torque about one principal axis
      Plant p(torque_config(J));
      const Vec3 tau = sign * 5e-5 * Vec3::Unit(axis);  // angle stays below pi
      p.set_torque_command(tau);
      // When it runs for T
      const double T = 0.8;
      run(p, T, 1e-3);
      // Then w = tau / J T and the rotation angle is tau / J T^2 / 2 about that axis
      const double alpha = tau(axis) / J(axis, axis);
      EXPECT_NEAR(p.state().w_WB_B(axis), alpha * T, 1e-12 * std::abs(alpha));
      EXPECT_NEAR(p.state().w_WB_B.norm(), std::abs(alpha * T), 1e-12 * std::abs(alpha));
      const Vec3 theta = control::quat_to_rotation_vector(p.state().q_WB);
      EXPECT_NEAR(theta(axis), 0.5 * alpha * T * T, 1e-10 * std::abs(alpha));
      EXPECT_NEAR(p.state().dw_WB_B(axis), alpha, 1e-9 * std::abs(alpha));
    }
  }
}

TEST(RigidBody, QuaternionStaysUnitOverLongRuns) {
  PlantConfig c = torque_config(asymmetric_inertia());
  c.initial.w_WB_B = Vec3(7.0, -3.0, 11.0);
  c.integrator_step_s = 1e-3;
  Plant p(c);
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {  // 100 s
    p.step(1e-3);
    worst = std::max(worst, std::abs(p.state().q_WB.norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-14);
}

// Attitude and rate after T of torque-free tumbling with integrator step h.
std::pair<Quat, Vec3> tumble(double h, double T) {
  PlantConfig c = torque_config(asymmetric_inertia());
  c.integrator_step_s = h;
  c.initial.w_WB_B = Vec3(4.0, 1.0, -3.0);
  Plant p(c);
  p.step(T);  // one call: the plant sub-steps at h
  return {p.state().q_WB, p.state().w_WB_B};
}

TEST(RigidBody, Rk4ErrorShrinksWithTheFourthPowerOfTheStep) {
  const double T = 1.0;
  const auto [q_ref, w_ref] = tumble(1e-5, T);
  std::vector<double> errors;
  for (double h : {8e-3, 4e-3, 2e-3, 1e-3}) {
    const auto [q, w] = tumble(h, T);
    errors.push_back(angle_between(q, q_ref) + (w - w_ref).norm() / w_ref.norm());
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    RecordProperty("order_" + std::to_string(i), test::num(order));
    EXPECT_GT(order, 3.6) << "between steps " << i - 1 << " and " << i;
    EXPECT_LT(order, 4.4) << "between steps " << i - 1 << " and " << i;
  }
}

TEST(RigidBody, OneLongStepEqualsManyShortOnes) {
  // Given two identical tumbling plants
  PlantConfig c = torque_config(asymmetric_inertia());
  c.initial.w_WB_B = Vec3(2.0, -1.0, 3.0);
  c.integrator_step_s = 1e-3;
  Plant a(c), b(c);
  // When one steps 0.5 s at once and the other in 500 calls of 1 ms
  a.step(0.5);
  run(b, 0.5, 1e-3);
  // Then both sub-stepped identically
  EXPECT_NEAR(a.state().t_s, 0.5, 1e-15);
  EXPECT_LT(angle_between(a.state().q_WB, b.state().q_WB), 1e-12);
  EXPECT_LT((a.state().w_WB_B - b.state().w_WB_B).norm(), 1e-12);
}

TEST(RigidBody, TorqueCommandIsHeldUntilTheNextOne) {
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  Plant p(torque_config(J));
  const Vec3 tau1(1e-4, 0.0, 0.0), tau2(-3e-4, 0.0, 0.0);
  p.set_torque_command(tau1);
  run(p, 0.05, 1e-3);
  p.set_torque_command(tau2);
  run(p, 0.02, 1e-3);
  EXPECT_NEAR(p.state().w_WB_B.x(), (tau1.x() * 0.05 + tau2.x() * 0.02) / J(0, 0), 1e-10);
}

TEST(RigidBody, InvalidStepsAreCountedAndLeaveTheStateAlone) {
  PlantConfig c = torque_config();
  c.initial.w_WB_B = Vec3(1.0, 2.0, 3.0);
  Plant p(c);
  p.step(0.01);
  const PlantState before = p.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double dt : {0.0, -1e-3, nan, inf, -inf}) p.step(dt);
  EXPECT_EQ(p.counters().rejected_steps, 5u);
  EXPECT_EQ(p.state().t_s, before.t_s);
  EXPECT_EQ(p.state().q_WB, before.q_WB);
  EXPECT_EQ(p.state().w_WB_B, before.w_WB_B);
  // A too long step is clamped to kMaxStepS.
  p.step(5.0);
  EXPECT_EQ(p.counters().clamped_steps, 1u);
  EXPECT_NEAR(p.state().t_s, before.t_s + Plant::kMaxStepS, 1e-12);
}

TEST(RigidBody, TorqueCommandsAreGuarded) {
  PlantConfig c = torque_config();
  c.vehicle.torque_limit_B_Nm = control::paper::gamma_bar_Nm();
  Plant p(c);
  const Vec3 limit = control::paper::gamma_bar_Nm();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Within the limit: applied as is.
  p.set_torque_command(0.5 * limit);
  EXPECT_EQ(p.torques().actuator_B_Nm, 0.5 * limit);
  // Non-finite: ignored, the previous command stays.
  p.set_torque_command(Vec3(nan, 0.0, 0.0));
  EXPECT_EQ(p.torques().actuator_B_Nm, 0.5 * limit);
  EXPECT_EQ(p.counters().rejected_torque_commands, 1u);
  // Beyond the limit, each axis and sign: clamped.
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      p.set_torque_command(sign * 3.0 * limit(axis) * Vec3::Unit(axis));
      EXPECT_DOUBLE_EQ(p.torques().actuator_B_Nm(axis), sign * limit(axis));
    }
  }
  EXPECT_EQ(p.counters().clamped_torque_commands, 6u);
  // ESC commands are not for a torque-mode plant.
  p.set_esc_command({100, 100, 100, 100});
  EXPECT_EQ(p.counters().wrong_mode_commands, 1u);
}

}  // namespace
}  // namespace adrc::plant
