// MotorModel: the nominal motors' first-order speed lag (exact under ZOH), their torque as three
// exponential modes per period, the speed gain from measured speeds, errors, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "alloc_counter.hpp"
#include "control/bench_vehicle.hpp"
#include "control/motor_model.hpp"
#include "control_test_support.hpp"

namespace adrc::control {
namespace {

MixerParams bench_mixer(double tau_s = 0.02) {
  MixerParams p{bench::geometry(), bench::motor_params()};
  p.motor.tau_motor_s = tau_s;
  return p;
}

Vec3 torque_of_speeds(const MixerParams& p, const std::array<double, 4>& w) {
  std::array<double, 4> f{};
  for (std::size_t i = 0; i < 4; ++i) f[i] = motor_thrust_from_speed(w[i], p.motor);
  return wrench_from_motor_thrusts(allocation_matrix(p.geometry, p.motor), f).torque_B_Nm;
}

TEST(MotorModel, SpeedsFollowTheCommandWithTheExactFirstOrderLag) {
  // Given motors at the steady state of one command, when another command is held for n periods,
  // then each speed is W_target + (W_0 - W_target) exp(-n T / tau), for any period.
  for (double period : {1e-3, 4e-3}) {
    const MixerParams p = bench_mixer();
    MotorModel m(p, period);
    const std::array<int, 4> first{5737, 5000, 6500, 0}, second{8191, 5737, 100, 4000};
    m.start(first);
    m.set_command(second);
    for (int n = 1; n <= 50; ++n) {
      m.advance();
      for (std::size_t i = 0; i < 4; ++i) {
        const double w0 = motor_speed_from_esc_raw(first[i], p.motor);
        const double wt = motor_speed_from_esc_raw(second[i], p.motor);
        const double expected = wt + (w0 - wt) * std::exp(-n * period / p.motor.tau_motor_s);
        ASSERT_NEAR(m.speed_rad_s()[i], expected, 1e-9 * p.motor.w_max_rad_s) << n << " " << i;
        // and they stay in the speed range of the motors
        ASSERT_GE(m.speed_rad_s()[i], 0.0);
        ASSERT_LE(m.speed_rad_s()[i], p.motor.w_max_rad_s);
      }
    }
    EXPECT_DOUBLE_EQ(m.decay_per_period(), std::exp(-period / 0.02));
  }
}

TEST(MotorModel, PeriodTorqueModesAreTheTorqueOfTheLaggedSpeedsAtEveryInstant) {
  // Gamma(s) = G0 + G1 e^{-s/tau} + G2 e^{-2s/tau} equals A_tau k_f W(s)^2 over the period.
  const MixerParams p = bench_mixer(0.03);
  const double period = 2e-3;
  MotorModel m(p, period);
  m.start({4000, 7000, 5737, 6000});
  const std::array<int, 4> cmd{7500, 3000, 5737, 8191};
  m.set_command(cmd);
  m.advance();  // somewhere along the way
  const std::array<double, 4> w_start = m.speed_rad_s();
  const EsoTorqueModes modes = m.period_torque();
  EXPECT_LT((torque_of_speeds(p, w_start) - m.torque_B_Nm()).norm(), 1e-15);
  for (double s : {0.0, 0.3e-3, 1e-3, 2e-3, 50e-3}) {
    std::array<double, 4> w{};
    for (std::size_t i = 0; i < 4; ++i) {
      const double wt = motor_speed_from_esc_raw(cmd[i], p.motor);
      w[i] = wt + (w_start[i] - wt) * std::exp(-s / p.motor.tau_motor_s);
    }
    const double e1 = std::exp(-s / p.motor.tau_motor_s);
    const Vec3 from_modes = modes.held_B_Nm + modes.decay1_B_Nm * e1 + modes.decay2_B_Nm * e1 * e1;
    EXPECT_LT((from_modes - torque_of_speeds(p, w)).norm(), 1e-15) << s;
  }
  // The held mode is the steady state of the command: the mixer's achieved torque.
  EXPECT_LT((modes.held_B_Nm - wrench_from_esc_raw(p.geometry, p.motor, cmd).torque_B_Nm).norm(),
            1e-15);
}

TEST(MotorModel, MeasuredSpeedsMoveTheSpeedGainNotTheSpeed) {
  // Given motors that really run at 80 % of the nominal speed for their command,
  const MixerParams p = bench_mixer();
  MotorModel m(p, 1e-3);
  const std::array<int, 4> hover{5737, 5737, 5737, 5737};
  m.start(hover);
  const double w_hat = m.speed_rad_s()[0];
  // when one report arrives, the speed estimate is unchanged (no torque step for the ESO) and
  // the gain moves by (0.8)^w
  ASSERT_TRUE(m.correct_gain(0, 0.8 * w_hat, 0.2));
  EXPECT_EQ(m.speed_rad_s()[0], w_hat);
  EXPECT_NEAR(m.speed_gain()[0], std::pow(0.8, 0.2), 1e-15);
  EXPECT_EQ(m.speed_gain()[1], 1.0);
  // and with reports at every period while the model settles, the gain converges to 0.8 and the
  // modelled speed to the measured one.
  for (int k = 0; k < 2000; ++k) {
    m.set_command(hover);
    m.advance();
    for (std::size_t i = 0; i < 4; ++i) {
      m.correct_gain(i, 0.8 * motor_speed_from_esc_raw(hover[i], p.motor), 0.2);
    }
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(m.speed_gain()[i], 0.8, 1e-6) << i;
    EXPECT_NEAR(m.speed_rad_s()[i], 0.8 * w_hat, 1e-3) << i;
  }
  // Gains stay within [0.5, 1.5]; a speed below 5 % of w_max says nothing and is skipped.
  for (int k = 0; k < 100; ++k) m.correct_gain(2, 10.0 * w_hat, 1.0);
  EXPECT_EQ(m.speed_gain()[2], kMaxSpeedGain);
  for (int k = 0; k < 100; ++k) m.correct_gain(3, 0.06 * p.motor.w_max_rad_s, 1.0);
  EXPECT_EQ(m.speed_gain()[3], kMinSpeedGain);
  const double before = m.speed_gain()[1];
  EXPECT_FALSE(m.correct_gain(1, 0.01 * p.motor.w_max_rad_s, 1.0));
  EXPECT_EQ(m.speed_gain()[1], before);
  m.reset();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(m.speed_gain()[i], 1.0);
}

TEST(MotorModel, CallsAfterConstructionDoNotAllocate) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  MotorModel m(bench_mixer(), 1e-3);
  double sink = 0.0;
  adrc::test::AllocationCounter counter;
  m.start({5737, 5737, 5737, 5737});
  for (int k = 0; k < 1000; ++k) {
    m.set_command({5000 + k, 6000, 5737 - k, 4000});
    const EsoTorqueModes t = m.period_torque();
    sink += t.decay1_B_Nm.x() + m.torque_B_Nm().z();
    m.advance();
    m.correct_gain(static_cast<std::size_t>(k % 4), 1700.0, 0.2);
  }
  m.reset();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(MotorModel, ConstructionRejectsAMissingLagAndBadMotorsNamingThem) {
  struct Bad {
    MixerParams params;
    double period_s;
    const char* message;
  };
  MixerParams no_lag = bench_mixer(0.0);
  MixerParams bad_k_f = bench_mixer();
  bad_k_f.motor.k_f_N_per_rad2s2 = -1.0;
  for (const Bad& c : {Bad{no_lag, 1e-3, "MotorModel: motor.tau_motor_s = 0 is out of range"},
                       Bad{bad_k_f, 1e-3, "MixerParams: motor.k_f_N_per_rad2s2 = -1"},
                       Bad{bench_mixer(), 0.0, "MotorModel: period_s = 0 is out of range"}}) {
    std::string error = "no exception";
    try {
      MotorModel m(c.params, c.period_s);
      static_cast<void>(m);
    } catch (const std::invalid_argument& e) {
      error = e.what();
    }
    EXPECT_TRUE(test::contains(error, c.message)) << error;
  }
}

}  // namespace
}  // namespace adrc::control
