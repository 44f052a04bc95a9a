// Quad-X mixer: consistency with allocation_matrix(), conventions, ranges, desaturation priority.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "control/bench_vehicle.hpp"
#include "control/mixer.hpp"
#include "control/paper_constants.hpp"
#include "control_test_support.hpp"

namespace adrc::control {
namespace {

MixerParams bench_params() {
  return MixerParams{bench::geometry(), bench::motor_params()};
}

Eigen::Vector4d as_vector(const std::array<double, 4>& a) {
  return {a[0], a[1], a[2], a[3]};
}

TEST(Mixer, ThenAllocationMatrixReproducesTheWrenchWhenNothingSaturates) {
  const Mixer mixer(bench_params());
  const Eigen::Matrix4d a = allocation_matrix(bench::geometry(), bench::motor_params());
  for (double tx : {-2e-3, 0.0, 1.5e-3}) {
    for (double ty : {-1.5e-3, 0.0, 2e-3}) {
      for (double tz : {-1e-3, 0.0, 8e-4}) {
        for (double thrust : {0.25, bench::kHoverThrust_N, 0.4}) {
          const MixerOutput out = mixer.mix(Vec3(tx, ty, tz), thrust);
          ASSERT_FALSE(out.saturation.any()) << tx << " " << ty << " " << tz << " " << thrust;
          const Eigen::Vector4d w = a * as_vector(out.motor_thrust_N);
          EXPECT_TRUE(w.head<3>().isApprox(Vec3(tx, ty, tz), 1e-12) ||
                      (w.head<3>() - Vec3(tx, ty, tz)).norm() < 1e-15);
          EXPECT_NEAR(w(3), thrust, 1e-14);
          // From the rounded commands: within the quantisation (a step of u is 1 / 8191).
          EXPECT_LT((out.torque_achieved_B_Nm - Vec3(tx, ty, tz)).cwiseAbs().maxCoeff(), 5e-6);
          EXPECT_NEAR(out.thrust_achieved_N, thrust, 1e-4);
        }
      }
    }
  }
}

TEST(Mixer, MotorsRespondAsTheVehicleHeaderSays) {
  // Index 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW; FLU body.
  const Mixer mixer(bench_params());
  const double hover = bench::kHoverThrust_N;
  const auto delta = [&](const Vec3& torque) -> Eigen::Vector4d {
    const MixerOutput o = mixer.mix(torque, hover);
    return as_vector(o.motor_thrust_N) - Eigen::Vector4d::Constant(hover / 4);
  };
  const Eigen::Vector4d roll = delta(Vec3(1e-3, 0, 0));  // +x: left side up
  EXPECT_GT(roll(1), 0);
  EXPECT_GT(roll(2), 0);
  EXPECT_LT(roll(0), 0);
  EXPECT_LT(roll(3), 0);
  const Eigen::Vector4d pitch = delta(Vec3(0, 1e-3, 0));  // +y (left): nose down, rear up
  EXPECT_GT(pitch(1), 0);
  EXPECT_GT(pitch(3), 0);
  EXPECT_LT(pitch(0), 0);
  EXPECT_LT(pitch(2), 0);
  const Eigen::Vector4d yaw = delta(Vec3(0, 0, 1e-3));  // +z (CCW): CW props push harder
  EXPECT_GT(yaw(2), 0);
  EXPECT_GT(yaw(3), 0);
  EXPECT_LT(yaw(0), 0);
  EXPECT_LT(yaw(1), 0);
}

TEST(Mixer, BenchVehicleProducesGammaBarAboutEachAxisAtHover) {
  const Mixer mixer(bench_params());
  const Vec3 gamma_bar = paper::gamma_bar_Nm();
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      Vec3 torque = Vec3::Zero();
      torque(axis) = sign * gamma_bar(axis);
      const MixerOutput out = mixer.mix(torque, bench::kHoverThrust_N);
      EXPECT_FALSE(out.saturation.any()) << "axis " << axis;
      EXPECT_NEAR(out.torque_achieved_B_Nm(axis), torque(axis), 5e-6);
    }
  }
}

TEST(Mixer, OutputsStayInRangeForAnyInput) {
  const Mixer mixer(bench_params());
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> torque(-0.05, 0.05), thrust(-1.0, 2.0);
  const double specials[] = {test::kNaN, test::kInf, -test::kInf, 1e30, -1e30};
  for (int n = 0; n < 20000; ++n) {
    Vec3 t(torque(rng), torque(rng), torque(rng));
    double f = thrust(rng);
    if (n % 50 == 0) t(n % 3) = specials[(n / 50) % 5];
    if (n % 70 == 0) f = specials[(n / 70) % 5];
    const MixerOutput out = mixer.mix(t, f);
    for (std::size_t i = 0; i < 4; ++i) {
      ASSERT_GE(out.esc_raw[i], 0);
      ASSERT_LE(out.esc_raw[i], kEscRawMax);
      ASSERT_GE(out.motor_u[i], 0.0);
      ASSERT_LE(out.motor_u[i], 1.0);
      ASSERT_GE(out.motor_thrust_N[i], 0.0);
      ASSERT_LE(out.motor_thrust_N[i], mixer.motor_thrust_max_N());
      ASSERT_EQ(out.esc_raw[i], static_cast<int>(std::lround(out.motor_u[i] * 8191)));
    }
    ASSERT_TRUE(out.torque_achieved_B_Nm.allFinite());
    ASSERT_TRUE(std::isfinite(out.thrust_achieved_N));
  }
}

TEST(Mixer, YawIsGivenUpBeforeRollAndPitch) {
  // Given a roll/pitch demand that nearly fills the range and a large yaw demand, when mixed,
  // then roll/pitch come out whole and yaw is reduced (same sign, smaller).
  const Mixer mixer(bench_params());
  const Eigen::Matrix4d a = mixer.allocation();
  for (double yaw : {-8e-3, 6e-3}) {
    const Vec3 wanted(5e-3, -3e-3, yaw);
    const MixerOutput out = mixer.mix(wanted, bench::kHoverThrust_N);
    EXPECT_TRUE(out.saturation.yaw_reduced);
    EXPECT_FALSE(out.saturation.roll_pitch_scaled);
    const Eigen::Vector4d w = a * as_vector(out.motor_thrust_N);
    EXPECT_NEAR(w(0), wanted.x(), 1e-12);
    EXPECT_NEAR(w(1), wanted.y(), 1e-12);
    EXPECT_GT(w(2) * yaw, 0.0);
    EXPECT_LT(std::abs(w(2)), std::abs(yaw));
  }
}

TEST(Mixer, ThrustIsShiftedBeforeYawOrRollPitchIsReduced) {
  const Mixer mixer(bench_params());
  const Eigen::Matrix4d a = mixer.allocation();
  const double f_max = mixer.motor_thrust_max_N();
  for (double thrust : {0.0, 0.02, 4 * f_max - 0.02, 4 * f_max}) {
    const Vec3 wanted(5e-3, 3e-3, -2e-3);
    const MixerOutput out = mixer.mix(wanted, thrust);
    EXPECT_TRUE(out.saturation.thrust_shifted) << thrust;
    EXPECT_FALSE(out.saturation.yaw_reduced) << thrust;
    EXPECT_FALSE(out.saturation.roll_pitch_scaled) << thrust;
    const Eigen::Vector4d w = a * as_vector(out.motor_thrust_N);
    EXPECT_TRUE(w.head<3>().isApprox(wanted, 1e-12)) << thrust;
    // Shifted by the least amount: one motor sits at a limit.
    const double lo = *std::min_element(out.motor_thrust_N.begin(), out.motor_thrust_N.end());
    const double hi = *std::max_element(out.motor_thrust_N.begin(), out.motor_thrust_N.end());
    EXPECT_TRUE(std::abs(lo) < 1e-15 || std::abs(hi - f_max) < 1e-15) << thrust;
  }
}

TEST(Mixer, RollPitchAreScaledOnlyWhenTheyCannotFitAndKeepTheirDirection) {
  const Mixer mixer(bench_params());
  const Eigen::Matrix4d a = mixer.allocation();
  for (double scale : {1.5, 4.0, 100.0}) {
    const Vec3 wanted = scale * Vec3(0.02, 0.01, 0.0);
    const MixerOutput out = mixer.mix(wanted, bench::kHoverThrust_N);
    EXPECT_TRUE(out.saturation.roll_pitch_scaled) << scale;
    const Eigen::Vector4d w = a * as_vector(out.motor_thrust_N);
    EXPECT_NEAR(w(0) / w(1), 2.0, 1e-12);  // direction of the roll/pitch torque kept
    EXPECT_GT(w(0), 0.0);
    // The whole motor range is used.
    const double lo = *std::min_element(out.motor_thrust_N.begin(), out.motor_thrust_N.end());
    const double hi = *std::max_element(out.motor_thrust_N.begin(), out.motor_thrust_N.end());
    EXPECT_NEAR(hi - lo, mixer.motor_thrust_max_N(), 1e-15);
  }
  // Just below the limit they are not scaled.
  const MixerOutput fits = mixer.mix(Vec3(0.01, 0.0, 0.0), bench::kHoverThrust_N);
  EXPECT_FALSE(fits.saturation.roll_pitch_scaled);
}

TEST(Mixer, EscCommandConversionsRoundAndClamp) {
  EXPECT_EQ(esc_raw_from_u(0.0), 0);
  EXPECT_EQ(esc_raw_from_u(1.0), 8191);
  EXPECT_EQ(esc_raw_from_u(0.5), 4096);  // round(4095.5) = 4096
  EXPECT_EQ(esc_raw_from_u(-0.3), 0);
  EXPECT_EQ(esc_raw_from_u(1.7), 8191);
  EXPECT_EQ(esc_raw_from_u(test::kNaN), 0);
  for (int raw = -8192; raw <= 8191; raw += 37) {
    const double u = esc_u_from_raw(raw);
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
    if (raw >= 0) {
      EXPECT_EQ(esc_raw_from_u(u), raw);
    } else {
      EXPECT_EQ(u, 0.0);  // forward-only ESC: reverse is stop
    }
  }
  const MotorParams m = bench::motor_params();
  for (double f : {0.0, 1e-4, 0.05, 0.16}) {
    EXPECT_NEAR(motor_thrust_from_u(motor_u_from_thrust(f, m), m), f, 1e-15);
  }
  EXPECT_EQ(motor_u_from_thrust(1.0, m), 1.0);
  EXPECT_EQ(motor_u_from_thrust(-1.0, m), 0.0);
}

TEST(Mixer, CommandSpeedThrustMapIsOneRoundTripForEveryRawValue) {
  // The map the mixer and the plant's ESCs share (vehicle.hpp), for two sets of motor values.
  MotorParams other = bench::motor_params();
  other.w_max_rad_s = 2533.0;
  other.k_f_N_per_rad2s2 = 2.3e-8;
  for (const MotorParams& m : {bench::motor_params(), other}) {
    for (int raw = 0; raw <= kEscRawMax; ++raw) {
      const double w = motor_speed_from_esc_raw(raw, m);
      ASSERT_EQ(w, esc_u_from_raw(raw) * m.w_max_rad_s);
      ASSERT_EQ(esc_raw_from_motor_speed(w, m), raw);
      // Half an LSB off still rounds to the same value.
      ASSERT_EQ(esc_raw_from_motor_speed(w + 0.49 * m.w_max_rad_s / kEscRawMax, m), raw);
      const double f = motor_thrust_from_speed(w, m);
      ASSERT_NEAR(motor_speed_for_thrust(f, m), w, 1e-9 * m.w_max_rad_s);
      ASSERT_EQ(f, motor_thrust_from_u(esc_u_from_raw(raw), m));
    }
    EXPECT_EQ(motor_speed_from_esc_raw(-5, m), 0.0);
    EXPECT_EQ(motor_speed_from_esc_raw(9000, m), m.w_max_rad_s);
    EXPECT_EQ(esc_raw_from_motor_speed(-1.0, m), 0);
    EXPECT_EQ(esc_raw_from_motor_speed(2.0 * m.w_max_rad_s, m), kEscRawMax);
    EXPECT_EQ(motor_speed_for_thrust(-1.0, m), 0.0);
    EXPECT_EQ(motor_thrust_max_N(m), motor_thrust_from_u(1.0, m));
  }
}

TEST(Mixer, PlantInverseOfTheCommandsIsTheAchievedWrench) {
  const Mixer mixer(bench_params());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> torque(-0.012, 0.012), thrust(0.0, 0.64);
  for (int n = 0; n < 500; ++n) {
    const MixerOutput out = mixer.mix(Vec3(torque(rng), torque(rng), torque(rng)), thrust(rng));
    const Wrench w = wrench_from_esc_raw(bench::geometry(), bench::motor_params(), out.esc_raw);
    EXPECT_TRUE(w.torque_B_Nm.isApprox(out.torque_achieved_B_Nm, 1e-14) ||
                (w.torque_B_Nm - out.torque_achieved_B_Nm).norm() < 1e-18);
    EXPECT_NEAR(w.thrust_N, out.thrust_achieved_N, 1e-15);
  }
}

TEST(Mixer, MixDoesNotAllocate) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  const Mixer mixer(bench_params());
  double sink = 0.0;
  adrc::test::AllocationCounter counter;
  for (int n = 0; n < 1000; ++n) {
    sink += mixer.mix(Vec3(1e-5 * n, -2e-3, 1e-3), 0.3).thrust_achieved_N;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(sink, 0.0);
}

TEST(Mixer, UnitSpeedGainsGiveTheNominalMixBitForBit) {
  const Mixer mixer(bench_params());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> t(-0.012, 0.012), thrust(0.0, 0.7);
  for (int n = 0; n < 2000; ++n) {
    const Vec3 torque(t(rng), t(rng), 0.5 * t(rng));
    const double T = thrust(rng);
    const MixerOutput a = mixer.mix(torque, T);
    const MixerOutput b = mixer.mix(torque, T, {1.0, 1.0, 1.0, 1.0});
    ASSERT_EQ(a.motor_thrust_N, b.motor_thrust_N) << n;
    ASSERT_EQ(a.esc_raw, b.esc_raw) << n;
    ASSERT_EQ(a.torque_achieved_B_Nm, b.torque_achieved_B_Nm) << n;
    ASSERT_EQ(a.saturation.any(), b.saturation.any()) << n;
  }
}

TEST(Mixer, WeakerMotorsGetLargerCommandsAndTheirSmallerRangeInTheDesaturation) {
  // Given motors whose measured speed is 0.75 to 1.1 of the nominal for their command,
  const Mixer mixer(bench_params());
  const MotorParams& m = bench::motor_params();
  const std::array<double, 4> gain{0.75, 1.0, 0.9, 1.1};
  // when a torque that fits is mixed, then the commands are divided by the gains and the torque
  // those motors deliver is the one asked for (within the RawCommand quantisation),
  const Vec3 wanted(2e-3, -1.5e-3, 1e-3);
  const MixerOutput out = mixer.mix(wanted, bench::kHoverThrust_N, gain);
  ASSERT_FALSE(out.saturation.any());
  const MixerOutput nominal = mixer.mix(wanted, bench::kHoverThrust_N);
  std::array<double, 4> delivered{};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.motor_u[i], nominal.motor_u[i] / gain[i], 1e-12) << i;
    delivered[i] = motor_thrust_from_u(gain[i] * esc_u_from_raw(out.esc_raw[i]), m);
  }
  const Wrench w = wrench_from_motor_thrusts(allocation_matrix(bench::geometry(), m), delivered);
  EXPECT_LT((w.torque_B_Nm - wanted).cwiseAbs().maxCoeff(), 5e-6);
  EXPECT_LT((out.torque_achieved_B_Nm - w.torque_B_Nm).norm(), 1e-15);
  // and for any input, each motor stays within its own range [0, k_f (g w_max)^2], u <= 1.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> t(-0.03, 0.03), thrust(0.0, 0.8);
  for (int n = 0; n < 5000; ++n) {
    const MixerOutput o = mixer.mix(Vec3(t(rng), t(rng), t(rng)), thrust(rng), gain);
    for (std::size_t i = 0; i < 4; ++i) {
      ASSERT_LE(o.motor_thrust_N[i], motor_thrust_from_u(gain[i], m) * (1 + 1e-12)) << n;
      ASSERT_GE(o.motor_thrust_N[i], 0.0) << n;
      ASSERT_LE(o.motor_u[i], 1.0) << n;
    }
  }
}

TEST(Mixer, ConstructionRejectsEachBadParameterNamingIt) {
  struct Bad {
    MixerParams params;
    const char* message;
  };
  std::vector<Bad> cases;
  MixerParams p = bench_params();
  p.geometry.arm_length_m = 0.0;
  cases.push_back({p, "MixerParams: geometry.arm_length_m = 0 is out of range; allowed: > 0"});
  p = bench_params();
  p.motor.k_f_N_per_rad2s2 = -1.0;
  cases.push_back({p, "MixerParams: motor.k_f_N_per_rad2s2 = -1 is out of range; allowed: > 0"});
  p = bench_params();
  p.motor.w_max_rad_s = test::kNaN;
  cases.push_back({p, "MixerParams: motor.w_max_rad_s = nan is out of range; allowed: > 0"});
  p = bench_params();
  p.motor.tau_motor_s = -0.1;
  cases.push_back({p,
                   "MixerParams: motor.tau_motor_s = -0.1 is out of range; allowed: 0 (no lag "
                   "modelled) or [1e-4, 10] s"});
  p = bench_params();
  p.motor.tau_motor_s = 5e-5;  // too short to model: below the plant's own lower bound
  cases.push_back({p, "MixerParams: motor.tau_motor_s = 5e-05 is out of range"});
  p = bench_params();
  p.motor.tau_motor_s = 11.0;
  cases.push_back({p, "MixerParams: motor.tau_motor_s = 11 is out of range"});
  p = bench_params();
  p.geometry.spin = {1, -1, -1, 1};
  cases.push_back({p, "MixerParams: geometry.spin[1] = -1 is out of range; allowed: spin[0]"});
  p = bench_params();
  p.geometry.spin = {2, 2, -2, -2};
  cases.push_back(
      {p, "MixerParams: geometry.spin[0] = 2 is out of range; allowed: +1 (CCW) or -1 (CW)"});
  p = bench_params();
  p.geometry.spin = {1, 1, 1, 1};
  cases.push_back({p, "MixerParams: geometry.spin[2] = 1 is out of range; allowed: -spin[0]"});
  for (const Bad& c : cases) {
    const std::string error = test::construction_error<Mixer>(c.params);
    EXPECT_TRUE(test::contains(error, c.message)) << error;
  }
  p = bench_params();
  p.geometry.spin = {-1, -1, 1, 1};  // mirrored spins are a valid quad X too
  EXPECT_NO_THROW(Mixer{p});
}

}  // namespace
}  // namespace adrc::control
