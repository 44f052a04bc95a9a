// The stateless disturbance models against hand-derived cases.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using test::run;
using test::torque_config;

TEST(Eq12, MatchesThePapersFormulaAtHandPickedTimes) {
  // t = 0: sin 0 = 0, exp(0) = 1, so xi = (0.001 * 2, 0.001 * 2, 0.001).
  EXPECT_TRUE(control::paper::disturbance_eq12_Nm(0.0).isApprox(Vec3(0.002, 0.002, 0.001), 1e-15));
  // t = pi: cos(0.5 pi) = 0 zeroes the x row.
  EXPECT_NEAR(control::paper::disturbance_eq12_Nm(std::numbers::pi).x(), 0.0, 1e-18);
  // t = pi / 0.6: the y row vanishes; t = pi / 1.4: the z row.
  EXPECT_NEAR(control::paper::disturbance_eq12_Nm(std::numbers::pi / 1.2).y(), 0.0, 1e-18);
  EXPECT_NEAR(control::paper::disturbance_eq12_Nm(std::numbers::pi / 1.4).z(), 0.0, 1e-18);
  // t = 5 pi / 3: sin(0.3 t) = 1, envelope 1 + 1/e.
  const double t = 5.0 * std::numbers::pi / 3.0;
  EXPECT_NEAR(control::paper::disturbance_eq12_Nm(t).x(),
              0.001 * (1.0 + std::exp(-1.0)) * std::cos(0.5 * t), 1e-18);
  // Bounded by the paper's stated amplitudes (0.002, 0.002, 0.001) on a grid.
  for (double s = 0.0; s < 100.0; s += 0.01) {
    const Vec3 xi = control::paper::disturbance_eq12_Nm(s);
    EXPECT_LE(std::abs(xi.x()), 0.002 + 1e-15);
    EXPECT_LE(std::abs(xi.z()), 0.001 + 1e-15);
  }
}

TEST(Eq12, PlantAppliesItFromItsStartTime) {
  PlantConfig c = torque_config();
  c.disturbances.push_back(Eq12TorqueConfig{0.5, 0.25});
  Plant p(c);
  EXPECT_EQ(p.torques().disturbance_B_Nm[0], Vec3::Zero());
  for (int k = 1; k <= 100; ++k) {
    p.step(0.01);
    const double t = p.state().t_s;
    const Vec3 expected =
        t >= 0.25 ? Vec3(0.5 * control::paper::disturbance_eq12_Nm(t - 0.25)) : Vec3::Zero();
    EXPECT_TRUE(p.torques().disturbance_B_Nm[0].isApprox(expected, 1e-12) ||
                (expected.isZero() && p.torques().disturbance_B_Nm[0].isZero()))
        << "t = " << t;
  }
  EXPECT_EQ(p.disturbance_name(0), "eq12");
}

TEST(ConstantTorque, BodyFrameIsFixedInBAndWorldFrameIsFixedInW) {
  const Vec3 tau(1e-4, -2e-4, 3e-4);
  for (double yaw : {0.0, 0.5, 2.0, -3.0}) {
    PlantConfig c = torque_config();
    c.initial.q_WB = control::quat_from_euler_rpy(0.3, -0.4, yaw);
    c.disturbances.push_back(ConstantTorqueConfig{tau, TorqueFrame::body});
    c.disturbances.push_back(ConstantTorqueConfig{tau, TorqueFrame::world});
    Plant p(c);
    const Mat3 R = control::rotation_matrix(p.state().q_WB);
    EXPECT_TRUE(p.torques().disturbance_B_Nm[0].isApprox(tau, 1e-15));
    EXPECT_TRUE((R * p.torques().disturbance_B_Nm[1]).isApprox(tau, 1e-12));
    EXPECT_TRUE(p.torques().external_B_Nm.isApprox(tau + R.transpose() * tau, 1e-12));
  }
}

TEST(StepTorque, SwitchesExactlyAtItsTimesWhateverTheCallerStep) {
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  for (double dt : {1e-3, 7e-3, 0.033, 0.1}) {
    // Given a step of torque about y from 0.1 s to 0.3 s
    PlantConfig c = torque_config(J);
    c.disturbances.push_back(StepTorqueConfig{Vec3(0.0, 2e-5, 0.0), TorqueFrame::body, 0.1, 0.3});
    Plant p(c);
    // When the caller steps with a period that does not divide the switching times
    while (p.state().t_s < 0.5 - 1e-12) p.step(std::min(dt, 0.5 - p.state().t_s));
    // Then the body got exactly 0.2 s of torque
    EXPECT_NEAR(p.state().w_WB_B.y(), 2e-5 * 0.2 / J(1, 1), 1e-12) << "dt = " << dt;
    EXPECT_TRUE(p.torques().disturbance_B_Nm[0].isZero());
  }
}

TEST(CogOffset, TorqueIsRcCrossThrustAlongZ) {
  const double m = default_vehicle().mass_kg, g = 9.81;
  for (const Vec3& r_c :
       {Vec3(-0.01, 0.0, 0.0), Vec3(0.0, 0.004, -0.02), Vec3(0.003, -0.002, 0.05)}) {
    PlantConfig c = torque_config();
    c.disturbances.push_back(CogOffsetConfig{r_c});
    Plant p(c);
    // r_c x (0, 0, T) = (r_y T, -r_x T, 0); T = hover = m g.
    const double T = m * g;
    EXPECT_NEAR(p.state().thrust_N, T, 1e-15);
    EXPECT_TRUE(
        p.torques().disturbance_B_Nm[0].isApprox(Vec3(r_c.y() * T, -r_c.x() * T, 0.0), 1e-12));
    // A CoG moved forward (r_c = (-d, 0, 0)) pitches the nose down: positive torque about y (FLU).
    if (r_c.x() < 0.0) {
      p.step(0.05);
      EXPECT_GT(p.state().w_WB_B.y(), 0.0);
    }
  }
}

TEST(CogOffset, UsesTheConfiguredThrust) {
  PlantConfig c = torque_config();
  c.actuation.thrust_N = 0.5;
  c.disturbances.push_back(CogOffsetConfig{Vec3(0.0, 0.01, 0.0)});
  Plant p(c);
  EXPECT_NEAR(p.torques().disturbance_B_Nm[0].x(), 0.005, 1e-15);
}

TEST(Payload, ChangesMassAndInertiaAtItsTimes) {
  const Mat3 J0 = control::paper::inertia_matrix_kg_m2();
  const double m0 = default_vehicle().mass_kg;
  const double mp = 0.008;
  const Vec3 p_B(0.01, -0.004, -0.02);
  const Mat3 Jp = Vec3(1e-7, 2e-7, 3e-7).asDiagonal();
  PlantConfig c = torque_config(J0);
  c.disturbances.push_back(PayloadConfig{mp, p_B, Jp, 0.2, 0.6});
  Plant p(c);
  // Two-body inertia about the common CoG: J0 + Jp + mu (|p|^2 I - p p^T), mu = m0 mp / (m0 + mp).
  const double mu = m0 * mp / (m0 + mp);
  const Mat3 J_with = J0 + Jp + mu * (p_B.squaredNorm() * Mat3::Identity() - p_B * p_B.transpose());
  for (int k = 0; k < 100; ++k) {
    const double t = p.state().t_s;
    const bool attached = t >= 0.2 - 1e-12 && t < 0.6 - 1e-12;
    EXPECT_TRUE(p.state().J_B_kgm2.isApprox(attached ? J_with : J0, 1e-12)) << "t = " << t;
    EXPECT_NEAR(p.state().rigid_mass_kg, attached ? m0 + mp : m0, 1e-15) << "t = " << t;
    EXPECT_TRUE(
        p.state().cog_B_m.isApprox(attached ? Vec3(mp / (m0 + mp) * p_B) : Vec3::Zero(), 1e-12) ||
        (!attached && p.state().cog_B_m.isZero()));
    p.step(0.01);
  }
}

TEST(Payload, ItsCogShiftGivesTheThrustTorque) {
  const double m0 = default_vehicle().mass_kg, mp = 0.01, g = 9.81;
  const Vec3 p_B(0.02, 0.0, -0.01);
  PlantConfig c = torque_config();
  c.disturbances.push_back(PayloadConfig{mp, p_B, Mat3::Zero(), 0.0, kNever});
  Plant p(c);
  // r_c = -c = -(mp / M) p, T = M g  =>  torque = -(mp / M) p x (0, 0, M g) = -mp g p x e3.
  const Vec3 expected = -mp * g * p_B.cross(Vec3::UnitZ());
  EXPECT_TRUE(p.torques().disturbance_B_Nm[0].isApprox(expected, 1e-12));
  EXPECT_NEAR(p.state().thrust_N, (m0 + mp) * g, 1e-15);
  EXPECT_EQ(p.disturbance_name(0), "payload");
}

TEST(Payload, PickUpConservesAngularMomentumAndDropKeepsTheRate) {
  PlantConfig c = torque_config();
  c.initial.w_WB_B = Vec3(0.0, 0.0, 2.0);  // spinning about the principal z axis
  c.disturbances.push_back(PayloadConfig{0.01, Vec3(0.02, 0.0, 0.0), Mat3::Zero(), 0.1, 0.2});
  Plant p(c);
  p.step(0.1 - 1e-9);
  const Mat3 J_before = p.state().J_B_kgm2;
  const Vec3 h_before = J_before * p.state().w_WB_B;
  p.step(2e-9);  // across the pick-up
  EXPECT_FALSE(p.state().J_B_kgm2.isApprox(J_before, 1e-6));
  EXPECT_TRUE((p.state().J_B_kgm2 * p.state().w_WB_B).isApprox(h_before, 1e-7));
  EXPECT_LT(p.state().w_WB_B.z(), 2.0 - 1e-3);  // heavier: slower
  p.step(0.1 - 2e-9);
  const Vec3 w_before_drop = p.state().w_WB_B;
  p.step(2e-9);  // across the drop
  EXPECT_TRUE(p.state().w_WB_B.isApprox(w_before_drop, 1e-6));
}

TEST(DisturbanceConfig, InvalidModelsAreRejectedNamingTheField) {
  const auto expect_throw = [](DisturbanceConfig d, const std::string& field) {
    PlantConfig c = torque_config();
    c.disturbances.push_back(ConstantTorqueConfig{});
    c.disturbances.push_back(d);
    test::expect_rejected(c, "disturbances[1]." + field);
  };
  const double nan = std::nan("");
  expect_throw(Eq12TorqueConfig{nan, 0.0}, "eq12.scale");
  expect_throw(Eq12TorqueConfig{1.0, -1.0}, "eq12.start_s");
  expect_throw(StepTorqueConfig{Vec3(nan, 0, 0), TorqueFrame::body, 0.0, 1.0},
               "step_torque.torque_Nm");
  expect_throw(StepTorqueConfig{Vec3::Zero(), TorqueFrame::body, 1.0, 0.5}, "step_torque.end_s");
  expect_throw(ConstantTorqueConfig{Vec3(0, 0, INFINITY), TorqueFrame::world},
               "constant_torque.torque_Nm");
  expect_throw(CogOffsetConfig{Vec3(2.0, 0.0, 0.0)}, "cog_offset.r_c_B_m");
  expect_throw(PayloadConfig{0.0, Vec3::Zero(), Mat3::Zero(), 0.0, 1.0}, "payload.mass_kg");
  expect_throw(PayloadConfig{0.01, Vec3::Zero(), -Mat3::Identity(), 0.0, 1.0},
               "payload.inertia_B_kgm2");
  expect_throw(PayloadConfig{0.01, Vec3::Zero(), Mat3::Zero(), 1.0, 1.0}, "payload.release_s");
}

}  // namespace
}  // namespace adrc::plant
