// The failsafe state machine (hil/node/failsafe.hpp): arming at start, the two failsafe triggers,
// the re-arm policy with its ramp, the latch, the operator stop, the event log, bad configs.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"
#include "hil/node/failsafe.hpp"

namespace adrc::hil {
namespace {

constexpr std::int64_t kPeriod = 1'000'000;  // 1 ms

FailsafeConfig config(std::uint32_t timeout_periods = 20, std::uint32_t max_invalid = 5,
                      std::uint32_t rearm = 50, std::uint32_t ramp = 100) {
  FailsafeConfig c;
  c.imu_timeout_ns = timeout_periods * kPeriod;
  c.max_invalid_in_row = max_invalid;
  c.rearm_valid_samples = rearm;
  c.rearm_ramp_samples = ramp;
  return c;
}

// Feeds n samples one period apart from t, returns the time after the last one.
std::int64_t feed(Failsafe& f, int n, bool valid, std::int64_t t, SampleDecision* last = nullptr) {
  for (int i = 0; i < n; ++i) {
    t += kPeriod;
    const SampleDecision d = f.on_sample(valid, t);
    if (last != nullptr) *last = d;
  }
  return t;
}

TEST(Failsafe, ArmsOnTheFirstValidSampleWithoutRampAndResetsTheController) {
  Failsafe f(config());
  EXPECT_EQ(f.state(), ArmState::starting);
  EXPECT_EQ(f.node_mode(), 1);  // INITIALIZATION
  EXPECT_EQ(f.health(), NodeHealth::ok);
  const SampleDecision d = f.on_sample(true, kPeriod);
  EXPECT_TRUE(d.run_controller);
  EXPECT_TRUE(d.reset_controller);
  EXPECT_EQ(d.command_scale, 1.0);
  EXPECT_TRUE(f.armed());
  EXPECT_EQ(f.node_mode(), 0);
  const SampleDecision d2 = f.on_sample(true, 2 * kPeriod);
  EXPECT_TRUE(d2.run_controller);
  EXPECT_FALSE(d2.reset_controller);
}

TEST(Failsafe, SilenceWhileStartingIsNotAFailsafe) {
  Failsafe f(config(), 0);
  EXPECT_FALSE(f.on_idle(1'000 * kPeriod));
  EXPECT_EQ(f.state(), ArmState::starting);
  EXPECT_EQ(f.counters().failsafes, 0u);
}

TEST(Failsafe, InvalidSamplesAtStartDelayArmingButNeverArm) {
  Failsafe f(config());
  SampleDecision d;
  std::int64_t t = feed(f, 10, false, 0, &d);
  EXPECT_FALSE(d.run_controller);
  EXPECT_EQ(f.state(), ArmState::starting);
  feed(f, 1, true, t, &d);
  EXPECT_TRUE(d.run_controller);
}

TEST(Failsafe, SilenceTripsExactlyAfterTheTimeoutOverAGridOfTimeouts) {
  for (std::uint32_t periods : {1u, 2u, 5u, 20u, 250u}) {
    Failsafe f(config(periods));
    const std::int64_t t = feed(f, 3, true, 0);
    // Given an armed controller, when the IMU stops,
    // then idle checks up to the timeout keep it armed, the first one beyond trips it.
    EXPECT_FALSE(f.on_idle(t + periods * kPeriod)) << periods;
    EXPECT_TRUE(f.armed()) << periods;
    EXPECT_TRUE(f.on_idle(t + periods * kPeriod + 1)) << periods;
    EXPECT_EQ(f.state(), ArmState::failsafe);
    EXPECT_EQ(f.reason(), FailsafeReason::imu_timeout);
    EXPECT_EQ(f.health(), NodeHealth::error);
    EXPECT_EQ(f.command_scale(), 0.0);
    EXPECT_EQ(f.counters().timeouts, 1u);
    // A second idle check is not a second failsafe.
    EXPECT_FALSE(f.on_idle(t + 10 * periods * kPeriod));
    EXPECT_EQ(f.counters().failsafes, 1u);
  }
}

TEST(Failsafe, ALateSampleCountsTheSilenceFirst) {
  Failsafe f(config(20));
  const std::int64_t t = feed(f, 3, true, 0);
  // No idle check in between: the sample itself reveals the silence.
  const SampleDecision d = f.on_sample(true, t + 21 * kPeriod);
  EXPECT_FALSE(d.run_controller);
  EXPECT_EQ(f.counters().timeouts, 1u);
  EXPECT_EQ(f.state(), ArmState::rearming);
}

TEST(Failsafe, InvalidRunTripsAtExactlyMaxInvalidInARow) {
  for (std::uint32_t max_invalid : {1u, 2u, 5u, 17u}) {
    Failsafe f(config(20, max_invalid));
    std::int64_t t = feed(f, 2, true, 0);
    SampleDecision d;
    t = feed(f, static_cast<int>(max_invalid) - 1, false, t, &d);
    EXPECT_TRUE(f.armed()) << max_invalid;
    // an interrupting valid sample restarts the count
    t = feed(f, 1, true, t);
    t = feed(f, static_cast<int>(max_invalid) - 1, false, t);
    EXPECT_TRUE(f.armed()) << max_invalid;
    feed(f, 1, false, t, &d);
    EXPECT_EQ(f.state(), ArmState::failsafe) << max_invalid;
    EXPECT_EQ(f.reason(), FailsafeReason::imu_invalid);
    EXPECT_FALSE(d.run_controller);
    EXPECT_EQ(f.counters().invalid_runs, 1u);
  }
}

TEST(Failsafe, InvalidSamplesBelowTheLimitAreNotUsedButKeepItArmed) {
  Failsafe f(config(20, 5));
  std::int64_t t = feed(f, 1, true, 0);
  SampleDecision d;
  feed(f, 1, false, t, &d);
  EXPECT_FALSE(d.run_controller);  // never used
  EXPECT_TRUE(f.armed());          // but no failsafe yet: the caller holds its last command
}

TEST(Failsafe, RearmsAfterNValidSamplesAndRampsFromZero) {
  for (std::uint32_t rearm : {1u, 3u, 50u}) {
    for (std::uint32_t ramp : {0u, 1u, 4u, 100u}) {
      Failsafe f(config(20, 5, rearm, ramp));
      std::int64_t t = feed(f, 5, true, 0);
      ASSERT_TRUE(f.on_idle(t + 100 * kPeriod));
      t += 100 * kPeriod;
      SampleDecision d;
      t = feed(f, static_cast<int>(rearm) - 1, true, t, &d);
      EXPECT_FALSE(f.armed()) << rearm << " " << ramp;
      if (rearm > 1) {
        EXPECT_EQ(f.state(), ArmState::rearming);
      }
      // The rearm_valid_samples-th valid sample re-arms, resets, and starts the ramp at 0.
      t = feed(f, 1, true, t, &d);
      EXPECT_TRUE(f.armed());
      EXPECT_TRUE(d.reset_controller);
      EXPECT_TRUE(d.run_controller);
      EXPECT_EQ(d.command_scale, ramp == 0 ? 1.0 : 0.0);
      EXPECT_EQ(f.reason(), FailsafeReason::imu_timeout);  // the last failsafe's reason
      EXPECT_EQ(f.health(), NodeHealth::ok);
      for (std::uint32_t i = 1; i <= ramp + 2; ++i) {
        t = feed(f, 1, true, t, &d);
        const double expected = i >= ramp ? 1.0 : static_cast<double>(i) / ramp;
        EXPECT_DOUBLE_EQ(d.command_scale, expected) << rearm << " " << ramp << " " << i;
        EXPECT_FALSE(d.reset_controller);
      }
      EXPECT_EQ(f.counters().rearms, 1u);
      EXPECT_EQ(f.counters().arms, 2u);
    }
  }
}

TEST(Failsafe, AnInvalidSampleOrSilenceWhileRearmingGoesBackToFailsafe) {
  Failsafe f(config(20, 5, 10, 0));
  std::int64_t t = feed(f, 5, true, 0);
  ASSERT_TRUE(f.on_idle(t + 50 * kPeriod));
  t += 50 * kPeriod;
  t = feed(f, 9, true, t);
  EXPECT_EQ(f.state(), ArmState::rearming);
  t = feed(f, 1, false, t);
  EXPECT_EQ(f.state(), ArmState::failsafe);
  t = feed(f, 9, true, t);
  EXPECT_EQ(f.state(), ArmState::rearming);
  EXPECT_FALSE(f.on_idle(t + 21 * kPeriod));  // not armed: no new failsafe counted
  EXPECT_EQ(f.state(), ArmState::failsafe);
  EXPECT_EQ(f.counters().failsafes, 1u);
  t += 21 * kPeriod;
  feed(f, 10, true, t);
  EXPECT_TRUE(f.armed());
}

TEST(Failsafe, ZeroRearmSamplesLatchesTheFailsafe) {
  Failsafe f(config(20, 5, 0, 0));
  std::int64_t t = feed(f, 5, true, 0);
  ASSERT_TRUE(f.on_idle(t + 21 * kPeriod));
  SampleDecision d;
  feed(f, 10'000, true, t + 21 * kPeriod, &d);
  EXPECT_FALSE(d.run_controller);
  EXPECT_EQ(f.state(), ArmState::failsafe);
}

TEST(Failsafe, OperatorStopDisarmsForGood) {
  Failsafe f(config());
  std::int64_t t = feed(f, 5, true, 0);
  f.on_stop(t);
  EXPECT_EQ(f.reason(), FailsafeReason::operator_stop);
  SampleDecision d;
  feed(f, 1000, true, t, &d);
  EXPECT_FALSE(d.run_controller);
  EXPECT_FALSE(f.armed());
}

TEST(Failsafe, EventLogKeepsTheLastEventsOldestFirst) {
  Failsafe f(config(1, 5, 1, 0));
  std::int64_t t = 0;
  // 1 arm, then 40 x (timeout, rearming, armed) = 121 events.
  t = feed(f, 1, true, t);
  for (int i = 0; i < 40; ++i) {
    t += 10 * kPeriod;
    ASSERT_TRUE(f.on_idle(t));
    t = feed(f, 1, true, t);
  }
  EXPECT_EQ(f.counters().events, 121u);
  ASSERT_EQ(f.event_count(), Failsafe::kEventLog);
  for (std::size_t i = 1; i < f.event_count(); ++i) {
    EXPECT_LE(f.event(i - 1).time_ns, f.event(i).time_ns);
  }
  const FailsafeEvent& last = f.event(f.event_count() - 1);
  EXPECT_EQ(last.from, ArmState::rearming);
  EXPECT_EQ(last.to, ArmState::armed);
}

TEST(Failsafe, RejectsEachBadFieldNamingIt) {
  struct Case {
    const char* field;
    void (*set)(FailsafeConfig&);
  };
  const Case cases[] = {
      {"imu_timeout_ns", [](FailsafeConfig& c) { c.imu_timeout_ns = 0; }},
      {"imu_timeout_ns", [](FailsafeConfig& c) { c.imu_timeout_ns = 61'000'000'000; }},
      {"max_invalid_in_row", [](FailsafeConfig& c) { c.max_invalid_in_row = 0; }},
      {"arm_valid_samples", [](FailsafeConfig& c) { c.arm_valid_samples = 0; }},
      {"rearm_valid_samples", [](FailsafeConfig& c) { c.rearm_valid_samples = 2'000'000; }},
      {"rearm_ramp_samples", [](FailsafeConfig& c) { c.rearm_ramp_samples = 2'000'000; }},
  };
  for (const Case& c : cases) {
    FailsafeConfig cfg;
    c.set(cfg);
    try {
      Failsafe f(cfg);
      ADD_FAILURE() << c.field << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.issue().owner, "FailsafeConfig");
      EXPECT_EQ(e.issue().field, c.field);
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is out of range; allowed: ["), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace adrc::hil
