// The ESC silence watch (hil/node/esc_watch.hpp), times passed in: an episode per silence while
// the controller is active (armed and its IMU live), none while disarmed or with the IMU stale,
// the ESC given the timeout after arming, the episode's end and length, indices outside the
// mixer ignored, bad configs; and the failsafe's ESC fault input (hil/node/failsafe.hpp).
#include <gtest/gtest.h>

#include <cstdint>

#include "common/config_error.hpp"
#include "hil/node/esc_watch.hpp"
#include "hil/node/failsafe.hpp"

namespace adrc::hil {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kTimeout = 500 * kMs;

// Every ESC of `w` reports at `t` and the loop is live and armed at `t`.
void all_report(EscSilenceWatcher& w, std::int64_t t) {
  for (std::size_t i = 0; i < w.esc_count(); ++i)
    w.on_status(static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(20 + i), t);
}

TEST(EscSilenceWatcher, AnEscThatStopsWhileArmedStartsOneEpisodeAndItsNextStatusEndsIt) {
  EscSilenceWatcher w(4, kTimeout);
  std::int64_t t = 0;
  // Given four ESCs at 50 Hz and the controller armed with its IMU live for 1 s,
  for (int k = 0; k < 50; ++k, t += 20 * kMs) {
    all_report(w, t);
    EXPECT_EQ(w.poll(true, t, t), 0u);
  }
  // when ESC 2 stops (the others keep on),
  const std::int64_t last2 = t - 20 * kMs;
  std::uint32_t started = 0;
  int episodes_started = 0;
  for (int k = 0; k < 100; ++k, t += 20 * kMs) {
    for (std::uint8_t i : {0, 1, 3}) w.on_status(i, static_cast<std::uint8_t>(20 + i), t);
    const std::uint32_t s = w.poll(true, t, t);
    if (s != 0) {
      started |= s;
      ++episodes_started;
      // then the episode starts only once the silence is longer than the timeout,
      EXPECT_GT(t - last2, kTimeout);
      EXPECT_LE(t - last2, kTimeout + 20 * kMs);
    }
  }
  // once, for ESC 2 only, and stays on while it is silent,
  EXPECT_EQ(started, 1u << 2);
  EXPECT_EQ(episodes_started, 1);
  EXPECT_EQ(w.silent_mask(), 1u << 2);
  EXPECT_EQ(w.silences(), 1u);
  EXPECT_TRUE(w.esc(2).silent);
  EXPECT_EQ(w.esc(2).node_id, 22);
  EXPECT_EQ(w.esc(2).silent_from_ns, last2);
  // and its next status ends it, saying how long it lasted.
  const auto lasted = w.on_status(2, 22, t);
  ASSERT_TRUE(lasted);
  EXPECT_EQ(*lasted, t - last2);
  EXPECT_EQ(w.silent_mask(), 0u);
  EXPECT_EQ(w.esc(2).longest_silence_ns, t - last2);
  EXPECT_FALSE(w.on_status(2, 22, t + kMs));  // a status with no episode ends nothing
  EXPECT_EQ(w.esc(2).silences, 1u);
}

TEST(EscSilenceWatcher, NoEpisodeWhileDisarmedOrWhileTheImuIsStale) {
  EscSilenceWatcher w(2, kTimeout);
  all_report(w, 0);
  // Disarmed: silence for 10 s is nothing.
  for (std::int64_t t = 0; t < 10'000 * kMs; t += 50 * kMs) EXPECT_EQ(w.poll(false, t, t), 0u);
  // Armed but the last IMU sample is older than the timeout (the plant ended, lockstep stalled).
  for (std::int64_t t = 10'000 * kMs; t < 20'000 * kMs; t += 50 * kMs)
    EXPECT_EQ(w.poll(true, 10'000 * kMs - kTimeout - kMs, t), 0u);
  EXPECT_EQ(w.silences(), 0u);
  // Armed and live again: the ESCs get the timeout from then on, not from their last status.
  const std::int64_t t0 = 20'000 * kMs;
  EXPECT_EQ(w.poll(true, t0, t0), 0u);
  EXPECT_EQ(w.poll(true, t0 + kTimeout, t0 + kTimeout), 0u);
  EXPECT_EQ(w.poll(true, t0 + kTimeout + kMs, t0 + kTimeout + kMs), 0b11u);
  EXPECT_EQ(w.esc(0).silent_from_ns, 0);  // the episode counts from the last status heard
}

TEST(EscSilenceWatcher, EscsAndImuStoppingTogetherAreNoEpisode) {
  EscSilenceWatcher w(4, kTimeout);
  std::int64_t t = 0;
  for (int k = 0; k < 50; ++k, t += 20 * kMs) {
    all_report(w, t);
    EXPECT_EQ(w.poll(true, t, t), 0u);
  }
  // The plant ends: its last ESC status at t - 20 ms, its last IMU sample 10 ms later; the
  // controller is still armed (its IMU timeout is longer, as in lockstep).
  const std::int64_t last_esc = t - 20 * kMs;
  const std::int64_t last_imu = last_esc + 10 * kMs;
  for (std::int64_t now = last_imu; now < last_imu + 3 * kTimeout; now += 5 * kMs)
    EXPECT_EQ(w.poll(true, last_imu, now), 0u) << now;
  EXPECT_EQ(w.silences(), 0u);
}

TEST(EscSilenceWatcher, AnEscNeverHeardIsSilentOneTimeoutAfterArming) {
  EscSilenceWatcher w(4, kTimeout);
  std::int64_t t = 1'000 * kMs;
  for (; t < 1'000 * kMs + kTimeout; t += 10 * kMs) {
    for (std::uint8_t i : {0, 1, 2}) w.on_status(i, 20, t);
    EXPECT_EQ(w.poll(true, t, t), 0u);
  }
  t += 10 * kMs;
  for (std::uint8_t i : {0, 1, 2}) w.on_status(i, 20, t);
  EXPECT_EQ(w.poll(true, t, t), 1u << 3);
  EXPECT_FALSE(w.esc(3).seen);
  EXPECT_EQ(w.esc(3).silent_from_ns, 1'000 * kMs);
}

TEST(EscSilenceWatcher, IndicesTheMixerDoesNotDriveAreIgnoredAndCounted) {
  EscSilenceWatcher w(2, kTimeout);
  EXPECT_FALSE(w.on_status(2, 9, 0));
  EXPECT_FALSE(w.on_status(31, 9, 0));
  EXPECT_EQ(w.ignored(), 2u);
  EXPECT_FALSE(w.esc(0).seen);
  EXPECT_FALSE(w.esc(1).seen);
}

TEST(EscSilenceWatcher, BadConfigurationsAreConfigErrors) {
  EXPECT_THROW(EscSilenceWatcher(0, kTimeout), ConfigError);
  EXPECT_THROW(EscSilenceWatcher(33, kTimeout), ConfigError);
  EXPECT_THROW(EscSilenceWatcher(4, 0), ConfigError);
  EXPECT_THROW(EscSilenceWatcher(4, 61'000 * kMs), ConfigError);
  EXPECT_NO_THROW(EscSilenceWatcher(32, kMs));
}

TEST(FailsafeEscFault, AnEscFaultWhileArmedIsAFailsafeThatHoldsUntilItClears) {
  FailsafeConfig c;
  c.imu_timeout_ns = 20 * kMs;
  c.rearm_valid_samples = 3;
  c.rearm_ramp_samples = 0;
  Failsafe f(c);
  std::int64_t t = kMs;
  EXPECT_TRUE(f.on_sample(true, t).run_controller);
  // A fault arrives: failsafe at once, reason esc_silent, counted as such.
  f.set_esc_fault(true, t += kMs);
  EXPECT_EQ(f.state(), ArmState::failsafe);
  EXPECT_EQ(f.reason(), FailsafeReason::esc_silent);
  EXPECT_EQ(f.counters().failsafes, 1u);
  EXPECT_EQ(f.counters().esc_faults, 1u);
  EXPECT_EQ(f.counters().timeouts, 0u);
  EXPECT_STREQ(to_string(f.reason()), "esc_silent");
  // While it lasts, valid samples do not re-arm.
  for (int i = 0; i < 20; ++i) {
    f.set_esc_fault(true, t += kMs);
    EXPECT_FALSE(f.on_sample(true, t).run_controller);
  }
  EXPECT_EQ(f.counters().failsafes, 1u);  // one episode, one failsafe
  // Once it clears, the usual re-arm.
  int armed_after = 0;
  for (int i = 1; i <= 5 && armed_after == 0; ++i) {
    f.set_esc_fault(false, t += kMs);
    if (f.on_sample(true, t).run_controller) armed_after = i;
  }
  EXPECT_EQ(armed_after, 3);
  EXPECT_EQ(f.counters().rearms, 1u);
  // A fault while re-arming sends it back to failsafe without a new failsafe count.
  f.set_esc_fault(true, t += kMs);
  f.set_esc_fault(false, t += kMs);
  f.on_sample(true, t += kMs);
  EXPECT_EQ(f.state(), ArmState::rearming);
  f.set_esc_fault(true, t += kMs);
  EXPECT_EQ(f.state(), ArmState::failsafe);
  EXPECT_EQ(f.counters().failsafes, 2u);
  // Not armed yet at start: a fault is nothing (the watch only runs while armed anyway).
  Failsafe g(c);
  g.set_esc_fault(true, kMs);
  EXPECT_EQ(g.state(), ArmState::starting);
}

}  // namespace
}  // namespace adrc::hil
