// The lumped disturbance of eq (7), xi = J_nom dw_e/dt - Gamma, against the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using control::quat_derivative;
using test::torque_config;

TEST(Lumped, EqualsTheEq12InputWhenAtRestWithoutReference) {
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  const Mat3 J_nom_wrong = 1.3 * J;
  // Given the paper's disturbance and a controller cancelling it (the body stays at rest)
  PlantConfig c = torque_config(J);
  c.disturbances.push_back(Eq12TorqueConfig{});
  Plant p(c);
  const Quat q_WD = control::quat_from_euler_rpy(0.1, 0.2, 0.3);  // irrelevant with w_d = 0
  // At t = 0 exactly: at rest, Gamma = 0, xi = eq (12).
  EXPECT_TRUE(p.lumped_disturbance_Nm(q_WD, Vec3::Zero(), Vec3::Zero(), J)
                  .isApprox(control::paper::disturbance_eq12_Nm(0.0), 1e-14));
  for (int k = 0; k < 2000; ++k) {
    const double t = p.state().t_s;
    p.set_torque_command(
        -control::paper::disturbance_eq12_Nm(t + 0.5e-3));  // midpoint: the body stays at rest
    // Then xi = eq (12)(t), whatever Gamma is
    const Vec3 xi = p.lumped_disturbance_Nm(q_WD, Vec3::Zero(), Vec3::Zero(), J);
    EXPECT_LT((xi - control::paper::disturbance_eq12_Nm(t)).norm(), 1e-12) << "t = " << t;
    // and with a wrong nominal inertia xi = J_nom J^-1 (Gamma + d) - Gamma
    const Vec3 gamma = p.torques().commanded_B_Nm;
    const Vec3 xi_wrong = p.lumped_disturbance_Nm(q_WD, Vec3::Zero(), Vec3::Zero(), J_nom_wrong);
    EXPECT_LT((xi_wrong - (1.3 * (gamma + control::paper::disturbance_eq12_Nm(t)) - gamma)).norm(),
              1e-12);
    p.step(1e-3);
  }
  EXPECT_LT(p.state().w_WB_B.norm(), 1e-5);  // it did stay at rest
}

// The paper's Section 5 reference rate, in D, and its derivative.
Vec3 w_d(double t) {
  return {0.1 * std::sin(0.5 * t), 0.1 * std::sin(t), 0.1 * std::sin(2.0 * t)};
}
Vec3 dw_d(double t) {
  return {0.05 * std::cos(0.5 * t), 0.1 * std::cos(t), 0.2 * std::cos(2.0 * t)};
}

Quat rk4_reference(const Quat& q, double t, double h) {
  const Quat k1 = quat_derivative(q, w_d(t));
  const Quat k2 = quat_derivative(q + 0.5 * h * k1, w_d(t + 0.5 * h));
  const Quat k3 = quat_derivative(q + 0.5 * h * k2, w_d(t + 0.5 * h));
  const Quat k4 = quat_derivative(q + h * k3, w_d(t + h));
  return (q + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).normalized();
}

// w_e = w - R(q_DB)^T w_d
Vec3 rate_error(const Plant& p, const Quat& q_WD, double t) {
  const Quat q_DB = control::quat_multiply(control::quat_conjugate(q_WD), p.state().q_WB);
  return p.state().w_WB_B - control::rotation_matrix(q_DB).transpose() * w_d(t);
}

TEST(Lumped, EqualsJNominalTimesTheFiniteDifferenceOfTheRateErrorMinusGamma) {
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  const Mat3 J_nom = 0.8 * J + Mat3::Identity() * 1e-7;
  for (const Vec3& w0 : {Vec3(0.5, -0.3, 0.8), Vec3(-2.0, 1.0, 0.2)}) {
    // Given a tumbling body with several disturbances and a tracking reference
    PlantConfig c = torque_config(J);
    c.initial.w_WB_B = w0;
    c.initial.q_WB = control::quat_from_euler_rpy(0.3, -0.2, 1.0);
    c.disturbances.push_back(Eq12TorqueConfig{0.02, 0.0});
    c.disturbances.push_back(CogOffsetConfig{Vec3(2e-5, -1e-5, 0.0)});
    CableLoadConfig load;
    load.mass_kg = 0.002;
    load.length_m = 0.15;
    load.hook_B_m = Vec3(0.002, 0.0, -0.02);
    load.initial_direction_W = Vec3(0.2, 0.1, -1.0);
    c.disturbances.push_back(load);
    c.integrator_step_s = 1e-4;
    Plant p(c);
    const Vec3 gamma(1e-6, -5e-7, 2e-7);
    p.set_torque_command(gamma);
    Quat q_WD = control::quat_from_euler_rpy(0.1, 0.0, 0.5);

    const double h = 1e-4;
    const int lag = 1;  // finite-difference half width: 0.1 ms
    std::vector<Vec3> w_e, xi, coupling;
    for (int k = 0; k <= 10000; ++k) {  // 1 s
      const double t = p.state().t_s;
      w_e.push_back(rate_error(p, q_WD, t));
      xi.push_back(p.lumped_disturbance_Nm(q_WD, w_d(t), dw_d(t), J_nom));
      const Quat q_DB = control::quat_multiply(control::quat_conjugate(q_WD), p.state().q_WB);
      const Vec3 w_r = control::rotation_matrix(q_DB).transpose() * w_d(t);
      coupling.push_back(J_nom * w_e.back().cross(w_r));
      p.step(h);
      q_WD = rk4_reference(q_WD, t, h);
    }
    double worst = 0.0, coupling_max = 0.0;
    for (std::size_t k = 1000; k + lag < w_e.size(); k += 250) {
      const Vec3 truth = J_nom * (w_e[k + lag] - w_e[k - lag]) / (2.0 * lag * h) - gamma;
      worst = std::max(worst, (truth - xi[k]).norm() / truth.norm());
      coupling_max = std::max(coupling_max, coupling[k].norm() / truth.norm());
    }
    // Then xi matches J_nom dw_e/dt - Gamma to the finite-difference error (it shrinks as the
    // square of the half width: 3.6e-7 here, 1.4e-6 at twice the width)
    RecordProperty("worst_relative_error", test::num(worst));
    RecordProperty("coupling_term_relative", test::num(coupling_max));
    EXPECT_LT(worst, 1e-6) << "w0 = " << w0.transpose();
    // and the check can tell the sign of the w_e x w_r term, which is far larger than that.
    EXPECT_GT(coupling_max, 1e-3) << "w0 = " << w0.transpose();
  }
}

}  // namespace
}  // namespace adrc::plant
