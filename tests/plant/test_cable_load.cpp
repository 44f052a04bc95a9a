// The cable-suspended load: pendulum period, hand-derived coupling torque, conservation laws.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using test::torque_config;

constexpr double kG = 9.81;

CableLoadConfig load(double m, double l, const Vec3& hook, double theta0) {
  CableLoadConfig c;
  c.mass_kg = m;
  c.length_m = l;
  c.hook_B_m = hook;
  c.initial_direction_W = Vec3(std::sin(theta0), 0.0, -std::cos(theta0));
  return c;
}

// Period of n_x(t) from its upward zero crossings (linear interpolation) over `periods`.
double measured_period(Plant& p, double expected, int periods) {
  const double dt = 1e-3;
  std::vector<double> crossings;
  double prev = p.state().cable_load.direction_W.x();
  while (p.state().t_s < (periods + 1.5) * expected) {
    p.step(dt);
    const double now = p.state().cable_load.direction_W.x();
    if (prev < 0.0 && now >= 0.0) crossings.push_back(p.state().t_s - dt * now / (now - prev));
    prev = now;
  }
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(CableLoad, SmallAngleSwingHasThePendulumPeriod) {
  for (double l : {0.1, 0.3, 1.0}) {
    // Given a load on a very stiff body (huge J), swinging by 0.02 rad
    PlantConfig c = torque_config(Mat3::Identity());
    c.integrator_step_s = 1e-3;
    c.disturbances.push_back(load(0.01, l, Vec3(0.0, 0.0, -0.03), 0.02));
    Plant p(c);
    // Then the period is 2 pi sqrt(l / g), with the finite-amplitude correction 1 + theta^2 / 16
    const double expected = 2.0 * std::numbers::pi * std::sqrt(l / kG) * (1.0 + 0.02 * 0.02 / 16.0);
    const double ratio = measured_period(p, expected, 5) / expected;
    RecordProperty("period_error_l" + test::num(l), test::num(ratio - 1.0));
    EXPECT_NEAR(ratio, 1.0, 2e-5) << "l = " << l;
  }
}

TEST(CableLoad, HangingLoadOnAnOffsetHookGivesTheHandDerivedTorque) {
  // Body at rest, load hanging straight down from hook (d, 0, -h). With u = r_h x n_B = (0, d, 0):
  //   (J_y + m d^2) dw_y = m g d,  torque_y = m g d J_y / (J_y + m d^2),  T = m g J_y / (J_y + m
  //   d^2)
  const Mat3 J = control::paper::inertia_matrix_kg_m2();
  for (double m : {0.002, 0.01, 0.05}) {
    for (double d : {-0.02, 0.005, 0.03}) {
      PlantConfig c = torque_config(J);
      c.disturbances.push_back(load(m, 0.2, Vec3(d, 0.0, -0.015), 0.0));
      Plant p(c);
      const double Jy = J(1, 1);
      const Vec3 tau = p.torques().disturbance_B_Nm[0];
      EXPECT_NEAR(tau.y(), m * kG * d * Jy / (Jy + m * d * d), 1e-12) << m << " " << d;
      EXPECT_NEAR(tau.x(), 0.0, 1e-15);
      EXPECT_NEAR(tau.z(), 0.0, 1e-15);
      EXPECT_NEAR(p.state().cable_load.tension_N, m * kG * Jy / (Jy + m * d * d), 1e-12);
      EXPECT_NEAR(p.state().dw_WB_B.y(), m * kG * d / (Jy + m * d * d), 1e-9);
      EXPECT_NEAR(p.state().total_mass_kg, default_vehicle().mass_kg + m, 1e-15);
    }
  }
}

double coupled_energy(const Plant& p, double m) {
  const CableLoadState& s = p.state().cable_load;
  return test::kinetic_energy(p) + 0.5 * m * s.load_velocity_W_m_s.squaredNorm() +
         m * kG * s.load_position_W_m.z();
}

double coupled_vertical_momentum(const Plant& p, double m) {
  const CableLoadState& s = p.state().cable_load;
  return (test::momentum_W(p) + m * s.load_position_W_m.cross(s.load_velocity_W_m_s)).z();
}

TEST(CableLoad, BodyAndLoadTogetherConserveEnergyAndVerticalAngularMomentum) {
  const double m = 0.01;
  const std::array<Vec3, 3> hooks{Vec3(0.01, 0.005, -0.02), Vec3(-0.02, 0.0, 0.0),
                                  Vec3(0.0, 0.0, -0.03)};
  for (const Vec3& hook : hooks) {
    // Given a tumbling body and a swinging load, no other torque
    PlantConfig c = torque_config();
    CableLoadConfig l = load(m, 0.2, hook, 0.3);
    l.initial_rate_W_rad_s = Vec3(0.5, 1.0, 0.0);
    c.disturbances.push_back(l);
    c.initial.w_WB_B = Vec3(0.5, -0.3, 1.0);
    Plant p(c);
    const double e0 = coupled_energy(p, m);
    const double hz0 = coupled_vertical_momentum(p, m);
    double kinetic_max = 0.0;
    // When they interact for 5 s
    for (int i = 0; i < 5000; ++i) {
      p.step(1e-3);
      kinetic_max = std::max(kinetic_max, test::kinetic_energy(p));
    }
    // Then energy and the angular momentum about the vertical through the CoG are conserved
    const double scale = m * kG * 0.2;
    RecordProperty("energy_drift_rel_" + std::to_string(&hook - &hooks[0]),
                   test::num((coupled_energy(p, m) - e0) / scale));
    EXPECT_NEAR(coupled_energy(p, m), e0, 1e-9 * scale) << hook.transpose();
    EXPECT_NEAR(coupled_vertical_momentum(p, m), hz0, 1e-10) << hook.transpose();
    // and the body really exchanged energy with the load
    EXPECT_GT(kinetic_max,
              1.5 * 0.5 *
                  c.initial.w_WB_B.dot(control::paper::inertia_matrix_kg_m2() * c.initial.w_WB_B));
    EXPECT_NEAR(p.state().cable_load.direction_W.norm(), 1.0, 1e-14);
    EXPECT_NEAR(p.state().cable_load.direction_W.dot(p.state().cable_load.rate_W_rad_s), 0.0,
                1e-12);
  }
}

TEST(CableLoad, DampingDecaysTheSwingExponentially) {
  const double c_damp = 0.2, l = 0.25;
  PlantConfig c = torque_config(Mat3::Identity());
  c.integrator_step_s = 1e-3;
  CableLoadConfig cl = load(0.01, l, Vec3(0.0, 0.0, -0.02), 0.05);
  cl.damping_1_s = c_damp;
  c.disturbances.push_back(cl);
  Plant p(c);
  // theta'' + c theta' + (g / l) theta = 0: the amplitude decays as exp(-c t / 2).
  test::run(p, 10.0, 1e-3);
  double amplitude = 0.0;
  const double period = 2.0 * std::numbers::pi * std::sqrt(l / kG);
  while (p.state().t_s < 10.0 + period) {
    p.step(1e-3);
    amplitude = std::max(amplitude, std::asin(std::abs(p.state().cable_load.direction_W.x())));
  }
  EXPECT_NEAR(amplitude / (0.05 * std::exp(-0.5 * c_damp * 10.0)), 1.0, 0.03);
}

TEST(CableLoad, InvalidConfigurationsAreRejected) {
  const auto expect_throw = [](const std::vector<DisturbanceConfig>& d, const std::string& field,
                               double step_s = 2.5e-4) {
    PlantConfig c = torque_config();
    c.disturbances = d;
    c.integrator_step_s = step_s;
    test::expect_rejected(c, field);
  };
  const CableLoadConfig good = load(0.01, 0.2, Vec3(0, 0, -0.02), 0.0);
  CableLoadConfig bad = good;
  bad.length_m = 0.0;
  expect_throw({bad}, "disturbances[0].cable_load.length_m");
  bad = good;
  bad.mass_kg = -1.0;
  expect_throw({bad}, "disturbances[0].cable_load.mass_kg");
  bad = good;
  bad.initial_direction_W = Vec3::Zero();
  expect_throw({bad}, "disturbances[0].cable_load.initial_direction_W");
  bad = good;
  bad.hook_B_m = Vec3(3.0, 0.0, 0.0);
  expect_throw({bad}, "disturbances[0].cable_load.hook_B_m");
  bad = good;
  bad.damping_1_s = -0.1;
  expect_throw({bad}, "disturbances[0].cable_load.damping_1_s");
  expect_throw({good, good}, "at most one cable_load");
  bad = good;
  bad.length_m = 0.01;  // sqrt(l / g) = 32 ms: a 10 ms integrator step is too long
  expect_throw({bad}, "integrator_step_s", 1e-2);
}

}  // namespace
}  // namespace adrc::plant
