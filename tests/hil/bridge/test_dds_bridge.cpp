// The pure parts of the DDS bridge (label unit): record -> Telemetry / PlantTruth field by field,
// AttitudeReference -> the RT thread's reference command for every mode, BenchStatus health,
// the options' ranges, and the telemetry tap's decimation and drop counting.
#include <gtest/gtest.h>

#include <cmath>

#include "dds/reference_builders.hpp"
#include "hil/bridge/dds_bridge.hpp"
#include "hil/loop/telemetry_tap.hpp"

namespace adrc::hil {
namespace {

// A record whose every field has a distinct value derived from k.
ControllerRecord make_record(std::uint64_t k) {
  ControllerRecord r;
  const double b = static_cast<double>(k);
  r.seq = k;
  r.step_index = 10 + k;
  r.t_s = 0.004 * b;
  r.rx_ns = 1'000'000'000 + static_cast<std::int64_t>(k) * 4'000'000;
  r.sent_ns = r.rx_ns + 50'000;
  for (int i = 0; i < 4; ++i) {
    r.q_WB[i] = 0.1 * i + b;
    r.q_WD[i] = 0.2 * i + b;
    r.q_DB[i] = 0.3 * i + b;
    r.motor_thrust_N[i] = 1.1 * i + b;
    r.motor_u[i] = 0.01 * i;
    r.esc_raw_sent[i] = 100 * i + static_cast<int>(k);
  }
  for (int i = 0; i < 3; ++i) {
    r.w_WB_B[i] = 1.0 + i + b;
    r.w_d_D[i] = 2.0 + i + b;
    r.w_e_B[i] = 3.0 + i + b;
    r.w_e_hat_B[i] = 4.0 + i + b;
    r.xi_hat_B[i] = 5.0 + i + b;
    r.eta2_B[i] = 6.0 + i + b;
    r.torque_cmd_B[i] = 7.0 + i + b;
    r.torque_applied_B[i] = 8.0 + i + b;
  }
  r.thrust_N = 9.0 + b;
  r.armed = k % 2 == 0;
  r.failsafe = static_cast<std::uint8_t>(FailsafeReason::imu_timeout);
  r.period_ns = 4'000'000;
  r.last_period_ns = 4'000'100;
  r.wake_latency_ns = 12'000;
  r.wake_latency_max_ns = 90'000;
  r.exec_ns = 30'000;
  r.exec_max_ns = 70'000;
  r.overruns = 3;
  return r;
}

TEST(DdsBridge, TelemetryCarriesEveryFieldOfTheRecord) {
  for (std::uint64_t k : {0u, 1u, 7u, 1000u}) {
    const ControllerRecord r = make_record(k);
    const dds::Telemetry t = to_telemetry(r, 3, 42 + k);
    EXPECT_EQ(t.vehicle_id, 3);
    EXPECT_EQ(t.sample_seq, 42 + k);
    EXPECT_EQ(t.step_index, r.step_index);
    EXPECT_EQ(t.stamp_ns, r.rx_ns);
    EXPECT_EQ(t.t_s, r.t_s);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(t.q_WB[i], r.q_WB[i]);
      EXPECT_EQ(t.q_WD[i], r.q_WD[i]);
      EXPECT_EQ(t.q_DB[i], r.q_DB[i]);
      EXPECT_EQ(t.motor_thrust_N[i], r.motor_thrust_N[i]);
      EXPECT_EQ(t.motor_u[i], r.motor_u[i]);
      EXPECT_EQ(t.esc_raw[i], r.esc_raw_sent[i]);
    }
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(t.w_WB_B_rad_s[i], r.w_WB_B[i]);
      EXPECT_EQ(t.w_d_D_rad_s[i], r.w_d_D[i]);
      EXPECT_EQ(t.w_e_B_rad_s[i], r.w_e_B[i]);
      EXPECT_EQ(t.w_e_hat_B_rad_s[i], r.w_e_hat_B[i]);
      EXPECT_EQ(t.xi_hat_B_Nm[i], r.xi_hat_B[i]);
      EXPECT_EQ(t.eta2_B_rad_s3[i], r.eta2_B[i]);
      EXPECT_EQ(t.torque_cmd_B_Nm[i], r.torque_cmd_B[i]);
      EXPECT_EQ(t.torque_applied_B_Nm[i], r.torque_applied_B[i]);
    }
    EXPECT_EQ(t.thrust_N, r.thrust_N);
    EXPECT_EQ(t.armed, r.armed);
    EXPECT_EQ(t.failsafe, adrc_msg_FAILSAFE_IMU_TIMEOUT);
    EXPECT_EQ(t.timing.period_ns, 4'000'000u);
    EXPECT_EQ(t.timing.last_period_ns, 4'000'100u);
    EXPECT_EQ(t.timing.wake_latency_ns, 12'000);
    EXPECT_EQ(t.timing.wake_latency_max_ns, 90'000);
    EXPECT_EQ(t.timing.exec_ns, 30'000u);
    EXPECT_EQ(t.timing.exec_max_ns, 70'000u);
    EXPECT_EQ(t.timing.overruns, 3u);
  }
}

TEST(DdsBridge, FailsafeReasonsKeepTheirWireValues) {
  const std::pair<FailsafeReason, adrc_msg_FailsafeState> table[] = {
      {FailsafeReason::none, adrc_msg_FAILSAFE_NONE},
      {FailsafeReason::imu_timeout, adrc_msg_FAILSAFE_IMU_TIMEOUT},
      {FailsafeReason::imu_invalid, adrc_msg_FAILSAFE_IMU_INVALID},
      {FailsafeReason::operator_stop, adrc_msg_FAILSAFE_OPERATOR}};
  for (const auto& [reason, wire] : table) {
    ControllerRecord r;
    r.failsafe = static_cast<std::uint8_t>(reason);
    EXPECT_EQ(to_telemetry(r, 1, 0).failsafe, wire) << to_string(reason);
  }
}

TEST(DdsBridge, TruthIsStampedWhenItsImuSampleGoesOut) {
  PlantRecord r;
  r.step = 17;
  r.t_s = 0.068;
  r.tick_ns = 5'000'000'000;
  r.wake_latency_ns = 30'000;
  for (int i = 0; i < 4; ++i) {
    r.q_WB[i] = 0.5 * i;
    r.motor_speed_rad_s[i] = 1000.0 + i;
  }
  for (int i = 0; i < 3; ++i) {
    r.w_WB_B[i] = 1.0 + i;
    r.xi_B[i] = 2.0 + i;
    r.torque_external_B[i] = 3.0 + i;
    r.torque_actuator_B[i] = 4.0 + i;
  }
  const std::int64_t period = 4'000'000;
  // realtime: the next step boundary (the planned wake-up of this tick plus one period).
  const dds::PlantTruth p = to_truth(r, 2, 5, period, RunMode::realtime);
  EXPECT_EQ(p.stamp_ns, r.tick_ns - r.wake_latency_ns + period);
  // lockstep: the next sample goes out right after the step.
  EXPECT_EQ(to_truth(r, 2, 5, period, RunMode::lockstep).stamp_ns, r.tick_ns);
  EXPECT_EQ(p.vehicle_id, 2);
  EXPECT_EQ(p.sample_seq, 5u);
  EXPECT_EQ(p.step_index, 17u);
  EXPECT_EQ(p.t_s, r.t_s);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p.q_WB[i], r.q_WB[i]);
    EXPECT_EQ(p.motor_speed_rad_s[i], r.motor_speed_rad_s[i]);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(p.w_WB_B_rad_s[i], r.w_WB_B[i]);
    EXPECT_EQ(p.xi_B_Nm[i], r.xi_B[i]);
    EXPECT_EQ(p.torque_ext_B_Nm[i], r.torque_external_B[i]);
    EXPECT_EQ(p.torque_applied_B_Nm[i], r.torque_actuator_B[i]);
  }
}

TEST(DdsBridge, ReferenceModesBecomeTheGeneratorsProfiles) {
  ReferenceCommand base;
  base.gain_1_s = 12.5;
  // HOLD
  dds::AttitudeReference hold = dds::make_hold_reference(1);
  hold.seq = 4;
  ReferenceCommand c = to_command(hold, base);
  EXPECT_EQ(c.kind, static_cast<std::uint8_t>(control::ReferenceKind::hold));
  EXPECT_EQ(c.seq, 4u);
  // ATTITUDE: target, slew limits, the base's final-approach gain; the profile is valid.
  const double h = 0.5 * 20.0 * M_PI / 180.0;
  dds::AttitudeReference att =
      dds::make_attitude_reference(1, {std::cos(h), std::sin(h), 0, 0}, 0.7, 3.5);
  c = to_command(att, base);
  EXPECT_EQ(c.kind, static_cast<std::uint8_t>(control::ReferenceKind::attitude_target));
  EXPECT_EQ(c.q_WT[0], std::cos(h));
  EXPECT_EQ(c.q_WT[1], std::sin(h));
  EXPECT_EQ(c.rate_limit_rad_s, 0.7);
  EXPECT_EQ(c.accel_limit_rad_s2, 3.5);
  EXPECT_EQ(c.gain_1_s, 12.5);
  EXPECT_FALSE(to_profile(c).first_violation(0.004));
  // RATE_PROFILE: every parameter per axis.
  dds::AttitudeReference prof = dds::make_rate_profile_reference(1, {0.1, 0.2, 0.3}, {0.5, 1, 2},
                                                                 {0, 0.1, 0.2}, {0.01, 0, -0.01});
  c = to_command(prof, base);
  EXPECT_EQ(c.kind, static_cast<std::uint8_t>(control::ReferenceKind::sinusoid));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.amplitude_rad_s[i], prof.amplitude_rad_s[i]);
    EXPECT_EQ(c.omega_rad_s[i], prof.omega_rad_s[i]);
    EXPECT_EQ(c.phase_rad[i], prof.phase_rad[i]);
    EXPECT_EQ(c.offset_rad_s[i], prof.offset_rad_s[i]);
  }
  EXPECT_FALSE(to_profile(c).first_violation(0.004));
  // The paper's trajectory.
  c = to_command(dds::make_paper_reference(1), base);
  const control::ReferenceProfile paper = control::ReferenceProfile::paper_sinusoid();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.amplitude_rad_s[i], paper.sinusoid.amplitude_rad_s(i));
    EXPECT_EQ(c.omega_rad_s[i], paper.sinusoid.omega_rad_s(i));
  }
}

TEST(DdsBridge, HealthOverTheStatesAndCounters) {
  LoopStatus s;
  EXPECT_EQ(bench_health(s, 0, 0), adrc_msg_HEALTH_STARTING);
  s.running = true;
  EXPECT_EQ(bench_health(s, 0, 0), adrc_msg_HEALTH_OK);
  EXPECT_EQ(bench_health(s, 1, 0), adrc_msg_HEALTH_DEGRADED);
  EXPECT_EQ(bench_health(s, 0, 1), adrc_msg_HEALTH_DEGRADED);
  s.can_rx_dropped = 1;
  EXPECT_EQ(bench_health(s, 0, 0), adrc_msg_HEALTH_DEGRADED);
  s.can_rx_dropped = 0;
  for (std::uint8_t h = 0; h < 4; ++h) {
    s.health = h;
    const adrc_msg_Health expected = h == 0   ? adrc_msg_HEALTH_OK
                                     : h == 1 ? adrc_msg_HEALTH_DEGRADED
                                              : adrc_msg_HEALTH_FAILED;
    EXPECT_EQ(bench_health(s, 0, 0), expected) << int(h);
  }
}

TEST(DdsBridge, OptionsOutOfRangeAreRefusedWithTheirValue) {
  DdsOptions o;
  EXPECT_NO_THROW(o.validate());
  auto refuses = [](DdsOptions bad, const std::string& text) {
    try {
      bad.validate();
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  DdsOptions d = o;
  d.telemetry_decimation = 0;
  refuses(d, "--telemetry-decimation = 0");
  d = o;
  d.status_rate_hz = 2.0;
  refuses(d, "BenchStatus rate");
  d = o;
  d.queue_capacity = 1000;
  refuses(d, "--telemetry-queue = 1000");
  d = o;
  d.reference_limits.max_tilt_rad = 0.0;
  refuses(d, "max_tilt_rad");
  d = o;
  d.reference_limits.unit_tolerance = 0.9;
  refuses(d, "unit_tolerance");
  d = o;
  d.domain = 231;
  refuses(d, "domain id = 231");
  d = o;
  d.topic_prefix = "bad prefix";
  refuses(d, "bad prefix");
}

TEST(TelemetryTap, DecimatesAndCountsDropsWithoutBlocking) {
  for (std::uint32_t n : {1u, 2u, 5u}) {
    rt::SpscQueue<ControllerRecord> q(16);
    LoopStatusMailbox status;
    Doorbell bell;
    TelemetryTap<ControllerRecord> tap(&q, n, &bell, &status);
    // Given 100 records offered and nobody popping,
    for (std::uint64_t k = 0; k < 100; ++k) tap.offer(make_record(k));
    // then every n-th went in until the queue was full, the rest counted as dropped,
    const std::uint64_t offered = (100 + n - 1) / n;
    EXPECT_EQ(q.pushed(), 16u) << n;
    EXPECT_EQ(q.dropped(), offered - 16) << n;
    ControllerRecord r;
    for (std::uint64_t i = 0; i < 16; ++i) {
      ASSERT_TRUE(q.try_pop(r));
      EXPECT_EQ(r.seq, i * n) << n;  // the first of each group of n
    }
    // and the status mailbox has the latest counters.
    LoopStatus s;
    s.steps = 7;
    tap.status(s);
    LoopStatus out;
    EXPECT_TRUE(status.read(out));
    EXPECT_EQ(out.steps, 7u);
  }
  // Off: nothing happens.
  TelemetryTap<ControllerRecord> off;
  EXPECT_FALSE(off.enabled());
  off.offer(make_record(0));
  off.status(LoopStatus{});
}

}  // namespace
}  // namespace adrc::hil
