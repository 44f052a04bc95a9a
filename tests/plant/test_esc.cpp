// ESC actuation: default motor constants, motor lag, torques and thrust, rotor effects, clamps.
#include <gtest/gtest.h>

#include <cmath>

#include "common/config_error.hpp"
#include "control/mixer.hpp"
#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

using test::esc_config;

TEST(DefaultVehicle, IsTheBenchVehicleWithThePapersInertiaAndBounds) {
  const VehicleConfig v = default_vehicle();
  // One source of truth: the paper's J and Gamma_bar, control::bench's mass and motors.
  EXPECT_EQ(v.J_B_kgm2, control::paper::inertia_matrix_kg_m2());
  EXPECT_EQ(v.torque_limit_B_Nm, control::paper::gamma_bar_Nm());
  EXPECT_EQ(v.mass_kg, control::bench::kMass_kg);
  EXPECT_EQ(v.geometry.arm_length_m, control::bench::geometry().arm_length_m);
  EXPECT_EQ(v.motor.k_f_N_per_rad2s2, control::bench::motor_params().k_f_N_per_rad2s2);
  EXPECT_EQ(v.motor.k_m_Nm_per_rad2s2, control::bench::motor_params().k_m_Nm_per_rad2s2);
  EXPECT_EQ(v.motor.w_max_rad_s, control::bench::motor_params().w_max_rad_s);
  EXPECT_EQ(v.motor.tau_motor_s, control::bench::motor_params().tau_motor_s);
  EXPECT_EQ(v.rotor_inertia_kgm2, control::bench::kRotorInertia_kg_m2);
}

TEST(DefaultVehicle, QuadXLimitsAreTheFormulaAndExceedThePapersBounds) {
  const VehicleConfig v = default_vehicle();
  const Eigen::Matrix4d A = control::allocation_matrix(v.geometry, v.motor);
  const double f_max = control::motor_thrust_max_N(v.motor);
  // The largest torque per axis over every corner of the box 0 <= f_i <= f_max.
  Vec3 best = Vec3::Zero();
  for (int corner = 0; corner < 16; ++corner) {
    Eigen::Vector4d f;
    for (int i = 0; i < 4; ++i) f(i) = (corner >> i) & 1 ? f_max : 0.0;
    best = best.cwiseMax((A.topRows<3>() * f).cwiseAbs());
  }
  EXPECT_TRUE(best.isApprox(esc_torque_limits_B_Nm(v), 1e-12)) << best.transpose();
  // The numbers docs/plant.md states: f_max 0.16 N, bounds 1.041e-2 and 5.12e-3 N m.
  EXPECT_NEAR(f_max, 0.16, 1e-12);
  EXPECT_NEAR(best.x(), 1.0409e-2, 1e-6);
  EXPECT_NEAR(best.z(), 5.12e-3, 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_GT(best(i), control::paper::gamma_bar_Nm()(i)) << i;
  // It can hover with a margin (thrust to weight about 2.04).
  EXPECT_NEAR(4.0 * f_max / (v.mass_kg * v.gravity_m_s2), 2.0387, 1e-4);
}

TEST(DefaultVehicle, HoveringEscsProduceGammaBarOnEachAxisThroughTheControllersMixer) {
  // Given the controller's mixer with the same motors and the plant in esc mode at hover
  const VehicleConfig v = default_vehicle();
  const control::Mixer mixer(control::MixerParams{v.geometry, v.motor});
  const Vec3 bar = control::paper::gamma_bar_Nm();
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const Vec3 wanted = sign * bar(axis) * Vec3::Unit(axis);
      // When it mixes +-Gamma_bar_i at the hover thrust
      const control::MixerOutput out = mixer.mix(wanted, v.mass_kg * v.gravity_m_s2);
      // Then no priority had to give and the ESCs' steady torque is Gamma_bar_i (rounding only)
      EXPECT_FALSE(out.saturation.roll_pitch_scaled || out.saturation.yaw_reduced);
      EXPECT_FALSE(out.saturation.thrust_shifted);
      PlantConfig c = esc_config();
      c.initial.esc_command_raw = out.esc_raw;
      Plant p(c);
      EXPECT_LT((p.torques().commanded_B_Nm - wanted).norm(), 5e-6) << axis << " " << sign;
    }
  }
}

TEST(Esc, StartsAtHoverWithThrustEqualToWeight) {
  Plant p(esc_config());
  const VehicleConfig& v = p.config().vehicle;
  EXPECT_NEAR(p.state().thrust_N, v.mass_kg * v.gravity_m_s2, 1e-12);
  const double hover = hover_motor_speed_rad_s(v, v.mass_kg * v.gravity_m_s2);
  for (double w : p.state().motor_speed_rad_s) EXPECT_DOUBLE_EQ(w, hover);
  EXPECT_LT(p.torques().actuator_B_Nm.norm(), 1e-6);  // only the rounding of the raw command
}

TEST(Esc, MotorLagIsFirstOrderWithTau) {
  for (std::size_t motor = 0; motor < 4; ++motor) {
    // Given motors at rest and a full command on one of them
    PlantConfig c = esc_config();
    c.initial.motor_speed_rad_s = std::array<double, 4>{0.0, 0.0, 0.0, 0.0};
    c.initial.esc_command_raw = std::array<int, 4>{0, 0, 0, 0};
    c.vehicle.J_B_kgm2 = Mat3::Identity();  // keep the body quiet
    Plant p(c);
    std::array<int, 4> raw{0, 0, 0, 0};
    raw[motor] = control::kEscRawMax;
    p.set_esc_command(raw);
    const double w_max = c.vehicle.motor.w_max_rad_s, tau = c.vehicle.motor.tau_motor_s;
    // Then w(t) = w_max (1 - exp(-t / tau)) at every sample
    for (int k = 1; k <= 150; ++k) {
      p.step(1e-3);
      const double t = p.state().t_s;
      EXPECT_NEAR(p.state().motor_speed_rad_s[motor], w_max * (1.0 - std::exp(-t / tau)),
                  1e-8 * w_max)
          << "t = " << t;
      for (std::size_t other = 0; other < 4; ++other) {
        if (other != motor) {
          EXPECT_EQ(p.state().motor_speed_rad_s[other], 0.0);
        }
      }
    }
  }
}

TEST(Esc, EachMotorAloneGivesItsQuadXTorque) {
  const VehicleConfig v = default_vehicle();
  const double a = v.geometry.arm_length_m / std::sqrt(2.0);
  const double c = v.motor.k_m_Nm_per_rad2s2 / v.motor.k_f_N_per_rad2s2;
  // (x, y) of each motor and its spin, from control/vehicle.hpp's table.
  const double x[4] = {+a, -a, +a, -a}, y[4] = {-a, +a, +a, -a}, spin[4] = {+1, +1, -1, -1};
  for (int motor = 0; motor < 4; ++motor) {
    std::array<double, 4> speeds{0.0, 0.0, 0.0, 0.0};
    std::array<int, 4> raw{0, 0, 0, 0};
    raw[static_cast<std::size_t>(motor)] = 5000;
    speeds[static_cast<std::size_t>(motor)] = control::motor_speed_from_esc_raw(5000, v.motor);
    PlantConfig cfg = esc_config();
    cfg.initial.motor_speed_rad_s = speeds;
    cfg.initial.esc_command_raw = raw;
    Plant p(cfg);
    const double w = speeds[static_cast<std::size_t>(motor)];
    const double f = v.motor.k_f_N_per_rad2s2 * w * w;
    // thrust f at (x, y) gives (y f, -x f); the reaction torque is -spin c f about z
    const Vec3 expected(y[motor] * f, -x[motor] * f, -spin[motor] * c * f);
    EXPECT_TRUE(p.torques().actuator_B_Nm.isApprox(expected, 1e-12)) << "motor " << motor;
    EXPECT_TRUE(p.torques().commanded_B_Nm.isApprox(expected, 1e-12)) << "motor " << motor;
    EXPECT_NEAR(p.state().thrust_N, f, 1e-15);
  }
}

TEST(Esc, AcceleratingRotorsPushBackOnTheBody) {
  // Given hovering motors and a step up on the two CCW motors (0, 1)
  Plant p(esc_config());
  const VehicleConfig& v = p.config().vehicle;
  const auto w0 = p.state().motor_speed_rad_s;
  p.set_esc_command({8000, 8000, 0, 0});
  // Then the yaw torque adds -sum spin_i J_r dW_i/dt to the drag reaction
  double drag = 0.0, reaction = 0.0;
  const double c = v.motor.k_m_Nm_per_rad2s2;
  for (std::size_t i = 0; i < 4; ++i) {
    const double spin = v.geometry.spin[i];
    const double target = control::motor_speed_from_esc_raw(i < 2 ? 8000 : 0, v.motor);
    drag += -spin * c * w0[i] * w0[i];
    reaction += -spin * v.rotor_inertia_kgm2 * (target - w0[i]) / v.motor.tau_motor_s;
  }
  EXPECT_NEAR(p.torques().actuator_B_Nm.z(), drag + reaction, 1e-12);
  EXPECT_LT(reaction, 0.0);  // CCW rotors spinning up twist the body CW
}

TEST(Esc, GyroscopicTorqueIsMinusWCrossRotorMomentum) {
  const VehicleConfig v = default_vehicle();
  PlantConfig cfg = esc_config();
  const std::array<double, 4> speeds{2000.0, 1900.0, 1500.0, 1400.0};
  cfg.initial.motor_speed_rad_s = speeds;
  std::array<int, 4> raw{};
  for (std::size_t i = 0; i < 4; ++i)
    raw[i] = control::esc_raw_from_motor_speed(speeds[i], v.motor);
  cfg.initial.esc_command_raw = raw;
  for (const Vec3& w : {Vec3(1.0, 0.0, 0.0), Vec3(0.0, -2.0, 0.0), Vec3(0.5, 0.5, 3.0)}) {
    cfg.initial.w_WB_B = w;
    Plant p(cfg);
    // h = J_r (W0 + W1 - W2 - W3) along +z (motors 0, 1 CCW); Gamma_g = -w x (0, 0, h)
    const double h = v.rotor_inertia_kgm2 * (speeds[0] + speeds[1] - speeds[2] - speeds[3]);
    const Vec3 expected = -w.cross(Vec3(0.0, 0.0, h));
    EXPECT_TRUE(p.torques().gyroscopic_B_Nm.isApprox(expected, 1e-12)) << w.transpose();
    EXPECT_NEAR(p.torques().gyroscopic_B_Nm.z(), 0.0, 1e-20);
  }
}

TEST(Esc, StatusReportsTheMotorSpeedsInWholeRpmAtTheirRate) {
  // Given ESCs reporting at 50 Hz while the motors spin up from hover to a higher command
  PlantConfig c = esc_config();
  c.actuation.esc_status_rate_hz = 50.0;
  Plant p(c);
  p.set_esc_command({7000, 6000, 8191, 5000});
  constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;  // rad/s per rpm
  int reports = 0;
  for (int k = 0; k < 1000; ++k) {  // 1 s at 1 kHz
    if (const auto s = p.poll_esc_status()) {
      // Then a report is due at every 20 ms, with the speeds of that instant in whole rpm
      EXPECT_NEAR(s->t_s, 0.02 * reports, 1e-9);
      for (std::size_t i = 0; i < 4; ++i) {
        const double rpm = s->speed_rad_s[i] / kRpm;
        EXPECT_NEAR(rpm, std::round(rpm), 1e-6) << i;
        EXPECT_LE(std::abs(s->speed_rad_s[i] - p.state().motor_speed_rad_s[i]), 0.5 * kRpm) << i;
      }
      ++reports;
    }
    EXPECT_FALSE(p.poll_esc_status().has_value());  // once per instant
    p.step(1e-3);
  }
  EXPECT_EQ(reports, 50);
  // and without a rate there are none.
  Plant silent(esc_config());
  silent.step(0.1);
  EXPECT_FALSE(silent.poll_esc_status().has_value());
}

TEST(ExternalEscs, MeasuredSpeedsAreHeldAndTheirChangeReactsForOneReportInterval) {
  // Given a plant whose motor speeds come from real ESCs' reports
  PlantConfig cfg = esc_config();
  cfg.actuation.escs = EscSource::external;
  Plant p(cfg);
  const VehicleConfig& v = p.config().vehicle;
  const double w0 = p.state().motor_speed_rad_s[0];  // hover until the first report
  for (std::size_t i = 0; i < 4; ++i) p.set_measured_motor_speed(i, w0);
  p.step(0.02);
  // When motor 0 reports 100 rad/s more 20 ms later
  p.set_measured_motor_speed(0, w0 + 100.0);
  // Then its speed jumps and is held (no motor model), and for the next 20 ms the body feels
  // the rotor's reaction -spin J_r dW/dt with dW/dt = 100 / 0.02
  EXPECT_EQ(p.state().motor_speed_rad_s[0], w0 + 100.0);
  const double drag_z = [&] {
    double z = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      const double w = i == 0 ? w0 + 100.0 : w0;
      z += -v.geometry.spin[i] * v.motor.k_m_Nm_per_rad2s2 * w * w;
    }
    return z;
  }();
  const double reaction_z = -v.geometry.spin[0] * v.rotor_inertia_kgm2 * 100.0 / 0.02;
  EXPECT_NEAR(p.torques().actuator_B_Nm.z(), drag_z + reaction_z, 1e-12);
  p.step(0.019);
  EXPECT_EQ(p.state().motor_speed_rad_s[0], w0 + 100.0);
  EXPECT_NEAR(p.torques().actuator_B_Nm.z(), drag_z + reaction_z, 1e-12);
  p.step(0.002);
  EXPECT_NEAR(p.torques().actuator_B_Nm.z(), drag_z, 1e-12);
  // RawCommand does not move these motors (counted), bad speeds are clamped or ignored
  p.set_esc_command({8191, 8191, 8191, 8191});
  EXPECT_EQ(p.state().motor_speed_rad_s[0], w0 + 100.0);
  EXPECT_EQ(p.counters().wrong_mode_commands, 1u);
  p.set_measured_motor_speed(1, std::nan(""));
  p.set_measured_motor_speed(2, 10 * v.motor.w_max_rad_s);
  EXPECT_EQ(p.counters().rejected_motor_speeds, 1u);
  EXPECT_EQ(p.counters().clamped_motor_speeds, 1u);
  EXPECT_EQ(p.state().motor_speed_rad_s[2], v.motor.w_max_rad_s);
}

TEST(ExternalEscs, AreRefusedInTorqueModeAndWithoutThemMeasuredSpeedsAreWrongMode) {
  PlantConfig cfg;
  cfg.actuation.escs = EscSource::external;
  EXPECT_THROW(Plant{cfg}, ConfigError);
  Plant emulated(esc_config());
  emulated.set_measured_motor_speed(0, 100.0);
  EXPECT_EQ(emulated.counters().wrong_mode_commands, 1u);
}

TEST(Esc, RawCommandsAreClampedToWhatForwardOnlyEscsAccept) {
  Plant p(esc_config());
  const double w_max = p.config().vehicle.motor.w_max_rad_s;
  p.set_esc_command({-100, 9000, -8192, 8191});
  EXPECT_EQ(p.state().motor_target_rad_s[0], 0.0);
  EXPECT_EQ(p.state().motor_target_rad_s[1], w_max);
  EXPECT_EQ(p.state().motor_target_rad_s[2], 0.0);
  EXPECT_EQ(p.state().motor_target_rad_s[3], w_max);
  EXPECT_EQ(p.counters().clamped_esc_values, 3u);
  // Speeds stay within [0, w_max] whatever the commands.
  for (int k = 0; k < 300; ++k) {
    p.set_esc_command({k % 2 ? 8191 : 0, 0, 8191, k % 3 ? 0 : 8191});
    p.step(1e-3);
    for (double w : p.state().motor_speed_rad_s) {
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, w_max);
    }
  }
  p.set_torque_command(Vec3::Zero());
  EXPECT_EQ(p.counters().wrong_mode_commands, 1u);
}

}  // namespace
}  // namespace adrc::plant
