// Faults of the plant's sensor and actuators (plant/faults.hpp): each acts in its window only,
// as documented, and a fault out of its range is refused naming its field.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plant/faults.hpp"
#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using test::esc_config;
using test::expect_rejected;
using test::torque_config;

PlantFault fault(PlantFaultKind kind, double start_s, double end_s) {
  PlantFault f;
  f.kind = kind;
  f.start_s = start_s;
  f.end_s = end_s;
  return f;
}

// The IMU samples of `duration_s` of 1 ms steps (a 1 kHz ideal IMU: one sample per step).
std::vector<ImuSample> samples(Plant& p, double duration_s) {
  std::vector<ImuSample> out;
  const long n = std::lround(duration_s / 1e-3);
  for (long i = 0; i < n; ++i) {
    if (const auto s = p.poll_imu()) out.push_back(*s);
    p.step(1e-3);
  }
  return out;
}

PlantConfig rotating(std::vector<PlantFault> faults) {
  PlantConfig c = torque_config();
  c.initial.w_WB_B = Vec3(0.3, -0.2, 1.0);  // the attitude moves: stuck values are visible
  c.faults = std::move(faults);
  return c;
}

TEST(PlantFaults, ADropoutTakesTheSamplesOfItsWindowAndNoOther) {
  Plant p(rotating({fault(PlantFaultKind::imu_dropout, 0.010, 0.020)}));
  const std::vector<ImuSample> got = samples(p, 0.030);
  ASSERT_EQ(got.size(), 20u);
  for (const ImuSample& s : got) EXPECT_FALSE(s.t_s >= 0.010 - 1e-12 && s.t_s < 0.020 - 1e-12) << s.t_s;
  EXPECT_EQ(p.faults().counters().imu_dropout, 10u);
  EXPECT_EQ(p.faults().hits(0), 10u);
}

TEST(PlantFaults, NanOnOneAxisOrOnEverything) {
  PlantFault one = fault(PlantFaultKind::imu_nan, 0.005, 0.007);
  one.axis = 1;
  PlantFault all = fault(PlantFaultKind::imu_nan, 0.020, 0.021);
  Plant p(rotating({one, all}));
  const std::vector<ImuSample> got = samples(p, 0.030);
  ASSERT_EQ(got.size(), 30u);
  for (const ImuSample& s : got) {
    const int k = static_cast<int>(std::lround(s.t_s * 1e3));
    EXPECT_EQ(std::isnan(s.w_WB_B_rad_s.y()), k == 5 || k == 6 || k == 20) << k;
    EXPECT_EQ(std::isnan(s.w_WB_B_rad_s.x()), k == 20) << k;
    EXPECT_EQ(std::isnan(s.q_WB(0)), k == 20) << k;
  }
  EXPECT_EQ(p.faults().counters().imu_nan, 3u);
}

TEST(PlantFaults, AStuckImuRepeatsTheLastSampleBeforeTheFault) {
  Plant p(rotating({fault(PlantFaultKind::imu_stuck, 0.010, 0.020)}));
  const std::vector<ImuSample> got = samples(p, 0.030);
  ASSERT_EQ(got.size(), 30u);
  for (int k = 10; k < 20; ++k) {
    EXPECT_EQ(got[static_cast<std::size_t>(k)].q_WB, got[9].q_WB) << k;
    EXPECT_EQ(got[static_cast<std::size_t>(k)].gyro_seq, static_cast<std::uint64_t>(k));  // still counting
  }
  EXPECT_NE(got[20].q_WB, got[9].q_WB);  // moving again after the window
  EXPECT_EQ(p.faults().counters().imu_stuck, 10u);
}

TEST(PlantFaults, ABiasStepIsAddedInItsWindowAndSpikesComeOnTheirGrid) {
  PlantFault bias = fault(PlantFaultKind::imu_bias, 0.010, kNever);
  bias.axis = 0;
  bias.value = 0.5;
  PlantFault spike = fault(PlantFaultKind::imu_spike, 0.010, 0.030);
  spike.axis = 2;
  spike.value = 2.0;
  spike.period_s = 0.005;
  Plant with(rotating({bias, spike}));
  Plant without(rotating({}));
  const std::vector<ImuSample> a = samples(with, 0.040);
  const std::vector<ImuSample> b = samples(without, 0.040);
  ASSERT_EQ(a.size(), b.size());
  int spikes = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec3 d = a[k].w_WB_B_rad_s - b[k].w_WB_B_rad_s;
    EXPECT_NEAR(d.x(), k >= 10 ? 0.5 : 0.0, 1e-12) << k;
    EXPECT_EQ(d.y(), 0.0);
    if (d.z() != 0.0) {
      EXPECT_NEAR(d.z(), 2.0, 1e-12);
      EXPECT_TRUE(k == 10 || k == 15 || k == 20 || k == 25) << k;
      ++spikes;
    }
  }
  EXPECT_EQ(spikes, 4);
  EXPECT_EQ(with.faults().counters().imu_spike, 4u);
}

TEST(PlantFaults, ADeadOrWeakMotorLosesItsThrustFromTheStartOfItsWindow) {
  PlantConfig dead = esc_config();
  dead.faults = {fault(PlantFaultKind::motor_dead, 0.0105, kNever)};
  dead.faults[0].motor = 0;
  PlantConfig weak = esc_config();
  weak.faults = {fault(PlantFaultKind::motor_weak, 0.0105, kNever)};
  weak.faults[0].motor = 0;
  weak.faults[0].value = 0.5;
  Plant healthy(esc_config());
  Plant a(dead);
  Plant b(weak);
  test::run(healthy, 0.010, 1e-3);
  test::run(a, 0.010, 1e-3);
  test::run(b, 0.010, 1e-3);
  EXPECT_EQ(a.state().thrust_N, healthy.state().thrust_N);  // nothing before the window
  EXPECT_EQ(a.state().w_WB_B, healthy.state().w_WB_B);
  test::run(healthy, 0.002, 1e-3);
  test::run(a, 0.002, 1e-3);
  test::run(b, 0.002, 1e-3);
  const double T = healthy.state().thrust_N;  // four equal motors at hover
  EXPECT_NEAR(a.state().thrust_N, 0.75 * T, 1e-6 * T);
  EXPECT_NEAR(b.state().thrust_N, 0.875 * T, 1e-6 * T);
  // The missing thrust of one corner rolls and pitches the vehicle.
  EXPECT_GT(a.state().w_WB_B.head<2>().norm(), 10.0 * healthy.state().w_WB_B.head<2>().norm() + 1e-9);
}

TEST(PlantFaults, AnEscRebootSpinsItsMotorDownForTheWindowThenItFollowsTheCommandAgain) {
  PlantConfig c = esc_config();
  c.faults = {fault(PlantFaultKind::esc_reboot, 0.1, 0.3)};
  c.faults[0].motor = 2;
  Plant p(c);
  const double hover = p.state().motor_speed_rad_s[2];
  test::run(p, 0.3, 1e-3);
  EXPECT_LT(p.state().motor_speed_rad_s[2], 0.01 * hover);  // 10 time constants of 20 ms
  EXPECT_GT(p.state().motor_speed_rad_s[0], 0.9 * hover);
  test::run(p, 0.3, 1e-3);
  EXPECT_NEAR(p.state().motor_speed_rad_s[2], hover, 0.01 * hover);
}

TEST(PlantFaults, OutOfRangeOrMisplacedFaultsAreRefusedNamingTheirField) {
  PlantConfig motor_in_torque_mode = torque_config();
  motor_in_torque_mode.faults = {fault(PlantFaultKind::motor_dead, 1.0, 2.0)};
  expect_rejected(motor_in_torque_mode, "plant_faults[0].kind");

  PlantConfig axis = torque_config();
  axis.faults = {fault(PlantFaultKind::imu_bias, 1.0, 2.0)};
  axis.faults[0].axis = 3;
  expect_rejected(axis, "plant_faults[0].axis");

  PlantConfig share = esc_config();
  share.faults = {fault(PlantFaultKind::imu_dropout, 0.0, 1.0),
                  fault(PlantFaultKind::motor_weak, 1.0, 2.0)};
  share.faults[1].value = 1.0;
  expect_rejected(share, "plant_faults[1].thrust_share");

  PlantConfig backwards = torque_config();
  backwards.faults = {fault(PlantFaultKind::imu_stuck, 2.0, 2.0)};
  expect_rejected(backwards, "plant_faults[0].end_s");

  PlantConfig period = torque_config();
  period.faults = {fault(PlantFaultKind::imu_spike, 1.0, 2.0)};
  period.faults[0].period_s = 1e-6;
  expect_rejected(period, "plant_faults[0].period_s");

  PlantConfig motor = esc_config();
  motor.faults = {fault(PlantFaultKind::esc_reboot, 1.0, 2.0)};
  motor.faults[0].motor = 4;
  expect_rejected(motor, "plant_faults[0].motor");

  PlantConfig external = esc_config();
  external.actuation.escs = EscSource::external;
  external.faults = {fault(PlantFaultKind::esc_reboot, 1.0, 2.0)};
  expect_rejected(external, "plant_faults[0].kind");

  PlantConfig start = torque_config();
  start.faults = {fault(PlantFaultKind::imu_dropout, std::nan(""), 2.0)};
  expect_rejected(start, "plant_faults[0].start_s");
}

}  // namespace
}  // namespace adrc::plant
