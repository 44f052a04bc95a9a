// The controller node's logic without a bus (hil/node/controller_node.hpp): what it sends for each
// sample, in which order, for both actuations and both frame formats; duplicates, held commands,
// the failsafe's frames, housekeeping rates, the stop frames, and no allocation per frame.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "hil/node/controller_node.hpp"
#include "hil_test_support.hpp"

namespace adrc::hil {
namespace {

namespace bench = can::bench;
namespace dc = can::dronecan;
using test::Decoded;

constexpr std::int64_t kMs = 1'000'000;

struct Harness {
  explicit Harness(ControllerNodeConfig cfg) : node(cfg, 0) {}
  // Delivers the frames of sample `counter` at t; returns what the node sent.
  Decoded sample(std::uint32_t counter, std::int64_t t, bool fd = false, bool valid = true,
                 bench::Quat q = {1, 0, 0, 0}) {
    tx.clear();
    last = FrameOutcome::none;
    for (const can::Frame& f : test::imu_frames(counter, fd, q, {0.01, -0.02, 0.03}, valid)) {
      const FrameOutcome o = node.on_frame(f, RxTime{0, t, t}, tx, rec);
      if (o != FrameOutcome::none) last = o;
    }
    return test::decode(tx, rx);
  }
  ControllerNode node;
  RxDispatcher rx;
  TxBatch tx;
  ControllerRecord rec;
  FrameOutcome last = FrameOutcome::none;
};

// Issue 12.1: a replayed stale pair (counter 1, one second after the run started) between two
// real samples must not move the controller's clock: the counter step (here about 255) is judged
// against the time that passed (no frame was missing) and counted as a discontinuity.
TEST(ControllerNode, AReplayedStaleSampleIsADiscontinuityNotATimeJump) {
  for (bool valid : {true, false}) {
    ControllerNodeConfig cfg = test::controller_config();
    cfg.counter_slack_ns = 3 * kMs;  // at 1 kHz: a step of 3 periods off the time is not a replay
    Harness h(cfg);
    std::uint64_t replays = 0;
    for (std::uint32_t k = 0; k < 3000; ++k) {
      h.sample(k & 0xFF, k * kMs);
      ASSERT_EQ(h.rec.sample_index, k) << "valid " << valid << " k " << k;
      ASSERT_EQ(h.rec.step_index, k);
      if (k % 500 == 250) {
        h.sample(1, k * kMs + kMs / 4, false, valid);  // the replay, a quarter period later
        ++replays;
        EXPECT_NE(h.rec.verdict, static_cast<std::uint8_t>(SampleVerdict::ok));
        EXPECT_EQ(h.rec.sample_index, k) << "a replay moved the clock";
      }
    }
    EXPECT_EQ(h.node.checker().counters().lost, 0u);
    // A valid replay is a counted discontinuity; an invalid one is counted as not valid.
    EXPECT_EQ(
        valid ? h.node.checker().counters().discontinuities : h.node.checker().counters().not_valid,
        replays);
    EXPECT_EQ(h.node.failsafe().counters().failsafes, 0u);
  }
}

// Issue 12.1: one invalid pair after every real sample moves nothing (no lost samples).
TEST(ControllerNode, AnInvalidSampleAfterEveryRealOneMovesNothing) {
  ControllerNodeConfig cfg = test::controller_config();
  cfg.failsafe.max_invalid_in_row = 3;
  Harness h(cfg);
  for (std::uint32_t k = 0; k < 1000; ++k) {
    h.sample(k & 0xFF, k * kMs);
    ASSERT_EQ(h.rec.sample_index, k);
    h.sample(1, k * kMs + kMs / 2, false, /*valid=*/false);
    ASSERT_EQ(h.rec.verdict, static_cast<std::uint8_t>(SampleVerdict::not_valid));
  }
  EXPECT_EQ(h.node.checker().counters().lost, 0u);
  EXPECT_EQ(h.rec.step_index, 999u);
}

// Issue 12.1: real losses are still lost samples: a step of 5 after 5 periods is 4 lost, and a
// plant that restarted (its counter from 0, time going on) is a discontinuity once, then the
// clock follows the time that passed.
TEST(ControllerNode, AStepThatMatchesTheTimeIsLostSamplesARestartResyncs) {
  ControllerNodeConfig cfg = test::controller_config();
  cfg.counter_slack_ns = 3 * kMs;
  Harness h(cfg);
  for (std::uint32_t k = 0; k < 100; ++k) h.sample(k, k * kMs);
  h.sample(104, 104 * kMs);
  EXPECT_EQ(h.rec.sample_index, 104u);
  EXPECT_EQ(h.node.checker().counters().lost, 4u);
  h.sample(200, 105 * kMs);  // the plant restarted with another counter
  EXPECT_EQ(h.rec.verdict, static_cast<std::uint8_t>(SampleVerdict::discontinuity));
  EXPECT_EQ(h.rec.sample_index, 104u);
  h.sample(201, 106 * kMs);  // and goes on from there: the clock follows the elapsed time
  EXPECT_EQ(h.rec.verdict, static_cast<std::uint8_t>(SampleVerdict::ok));
  EXPECT_EQ(h.rec.sample_index, 106u);
  EXPECT_EQ(h.node.checker().counters().discontinuities, 1u);
  EXPECT_EQ(h.node.checker().counters().lost, 4u);
}

TEST(ControllerNode, FirstSampleArmsThenAnswersWithTheLawsTorque) {
  for (bool fd : {false, true}) {
    Harness h(test::controller_config(false, fd));
    control::AttitudeController reference(test::paper_controller());
    for (std::uint32_t k = 0; k < 50; ++k) {
      const Decoded d = h.sample(k, k * kMs, fd);
      EXPECT_EQ(h.last, FrameOutcome::sample);
      // Given the first sample, the bus hears ArmingStatus 255 before the first command.
      if (k == 0) {
        ASSERT_EQ(d.kinds(), (std::vector<std::string>{"arming", "torque"}));
        EXPECT_EQ(d.all<dc::ArmingStatus>()[0].status, 255);
      } else {
        ASSERT_EQ(d.kinds(), (std::vector<std::string>{"torque"}));
      }
      // Then the torque is the law's (same input to a separate controller), within the LSB.
      const control::ControllerOutput out =
          reference.step(k, control::Quat(1, 0, 0, 0), control::Vec3(0.01, -0.02, 0.03));
      bench::Vec3 sent{};
      if (fd) {
        const auto c = d.all<bench::TorqueCommandFd>().at(0);
        EXPECT_EQ(c.imu_counter, k);
        EXPECT_TRUE(c.armed);
        sent = c.torque_B_Nm;
      } else {
        const auto c = d.all<bench::TorqueCommand>().at(0);
        EXPECT_EQ(c.imu_counter, k);
        EXPECT_TRUE(c.armed);
        sent = c.torque_B_Nm;
      }
      const double tol = fd ? 1e-9 : bench::kTorqueLsb_Nm / 2 + 1e-12;
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(sent[i], out.torque_applied_B_Nm(i), tol) << k;
      EXPECT_EQ(h.rec.step_index, k);
      EXPECT_TRUE(h.rec.armed);
      EXPECT_NEAR(h.rec.w_WB_B[1], -0.02, 1e-3);
    }
  }
}

TEST(ControllerNode, EscActuationSendsTheMixersRawCommand) {
  Harness h(test::controller_config(true));
  control::AttitudeController reference(test::paper_controller(control::ActuationKind::esc));
  for (std::uint32_t k = 0; k < 20; ++k) {
    const Decoded d = h.sample(k, k * kMs);
    const auto raw = d.all<dc::RawCommand>();
    ASSERT_EQ(raw.size(), 1u);
    const control::ControllerOutput out =
        reference.step(k, control::Quat(1, 0, 0, 0), control::Vec3(0.01, -0.02, 0.03));
    ASSERT_EQ(raw[0].count, 4);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(raw[0].cmd[i], out.esc_raw[i]) << k << " " << i;
    EXPECT_GT(raw[0].cmd[0], 1000);  // hover
  }
}

TEST(ControllerNode, MaxThrottleCapsEveryRawCommandValueAndCountsTheCappedCommands) {
  // Hover is about 1600 of 8191 (20 %): a 15 % cap (1229) cuts every motor's command.
  ControllerNodeConfig cfg = test::controller_config(true);
  cfg.max_throttle = 0.15;
  Harness h(cfg);
  Harness uncapped_h(test::controller_config(true));
  for (std::uint32_t k = 0; k < 20; ++k) {
    const auto capped = h.sample(k, k * kMs).all<dc::RawCommand>();
    const auto uncapped = uncapped_h.sample(k, k * kMs).all<dc::RawCommand>();
    ASSERT_EQ(capped.size(), 1u);
    ASSERT_EQ(uncapped.size(), 1u);
    for (std::size_t i = 0; i < 4; ++i) {
      ASSERT_GT(uncapped[0].cmd[i], 1229) << k << " " << i;
      EXPECT_EQ(capped[0].cmd[i], 1229) << k << " " << i;
    }
  }
  EXPECT_EQ(h.node.counters().throttle_capped, 20u);
  EXPECT_EQ(uncapped_h.node.counters().throttle_capped, 0u);
  cfg.max_throttle = 0.0;
  EXPECT_THROW(ControllerNode(cfg, 0), std::invalid_argument);
  cfg.max_throttle = 1.5;
  EXPECT_THROW(ControllerNode(cfg, 0), std::invalid_argument);
}

TEST(ControllerNode, ADuplicateIsAnsweredWithTheSameFramesAndNoStep) {
  for (bool esc : {false, true}) {
    Harness h(test::controller_config(esc));
    h.sample(0, 0);
    h.sample(1, kMs);
    const TxBatch first = h.tx;
    const std::uint64_t steps = h.node.counters().steps;
    h.sample(1, 2 * kMs);
    EXPECT_EQ(h.last, FrameOutcome::duplicate);
    ASSERT_EQ(h.tx.size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ(h.tx.view()[i].id, first.view()[i].id);
      EXPECT_EQ(h.tx.view()[i].data, first.view()[i].data);  // same transfer ID too
    }
    EXPECT_EQ(h.node.counters().steps, steps);
    EXPECT_EQ(h.node.counters().duplicates_answered, 1u);
    EXPECT_EQ(h.rec.event, static_cast<std::uint8_t>(ControllerEvent::duplicate));
  }
}

TEST(ControllerNode, InvalidSamplesHoldTheCommandThenTripTheFailsafe) {
  ControllerNodeConfig cfg = test::controller_config();
  cfg.failsafe.max_invalid_in_row = 3;
  Harness h(cfg);
  h.sample(0, 0);
  const auto held = h.sample(1, kMs).all<bench::TorqueCommand>().at(0);
  for (std::uint32_t k = 2; k < 4; ++k) {
    const Decoded d = h.sample(k, k * kMs, false, false);
    const auto c = d.all<bench::TorqueCommand>().at(0);
    EXPECT_TRUE(c.armed);
    EXPECT_EQ(c.imu_counter, k);  // answers this sample
    EXPECT_EQ(c.torque_B_Nm, held.torque_B_Nm);
  }
  // The third invalid sample in a row: ArmingStatus 0, then a zero command.
  const Decoded d = h.sample(4, 4 * kMs, false, false);
  ASSERT_EQ(d.kinds(), (std::vector<std::string>{"arming", "torque"}));
  EXPECT_EQ(d.all<dc::ArmingStatus>()[0].status, 0);
  const auto zero = d.all<bench::TorqueCommand>()[0];
  EXPECT_FALSE(zero.armed);
  EXPECT_EQ(zero.torque_B_Nm, (bench::Vec3{0, 0, 0}));
  EXPECT_EQ(h.node.failsafe().reason(), FailsafeReason::imu_invalid);
  EXPECT_EQ(h.rec.failsafe, static_cast<std::uint8_t>(FailsafeReason::imu_invalid));
  EXPECT_EQ(h.rec.health, static_cast<std::uint8_t>(NodeHealth::error));
}

TEST(ControllerNode, SilenceSendsZeroAndDisarmThenRearmsWithAResetController) {
  ControllerNodeConfig cfg = test::controller_config();
  cfg.failsafe.rearm_valid_samples = 5;
  cfg.failsafe.rearm_ramp_samples = 10;
  Harness h(cfg);
  for (std::uint32_t k = 0; k < 30; ++k) h.sample(k, k * kMs);
  EXPECT_EQ(h.rec.step_index, 29u);
  // Given 20 ms of timeout, an idle check at 49 ms does nothing, at 49 ms + 1 ns it trips.
  TxBatch tx;
  ControllerRecord rec;
  EXPECT_FALSE(h.node.on_idle(49 * kMs, tx, rec));
  EXPECT_TRUE(tx.empty());
  ASSERT_TRUE(h.node.on_idle(49 * kMs + 1, tx, rec));
  const Decoded d = test::decode(tx, h.rx);
  ASSERT_EQ(d.kinds(), (std::vector<std::string>{"torque", "arming"}));
  EXPECT_FALSE(d.all<bench::TorqueCommand>()[0].armed);
  EXPECT_EQ(d.all<dc::ArmingStatus>()[0].status, 0);
  EXPECT_EQ(rec.event, static_cast<std::uint8_t>(ControllerEvent::timeout));
  EXPECT_EQ(rec.failsafe, static_cast<std::uint8_t>(FailsafeReason::imu_timeout));
  // When samples come back (a restarted plant: counter from 0), the first 4 get zero commands,
  // the 5th re-arms: ArmingStatus 255, the controller restarts at step 0, the ramp at 0.
  for (std::uint32_t k = 0; k < 4; ++k) {
    const auto c = h.sample(k, (100 + k) * kMs).all<bench::TorqueCommand>().at(0);
    EXPECT_FALSE(c.armed);
  }
  const Decoded re = h.sample(4, 104 * kMs);
  ASSERT_EQ(re.kinds(), (std::vector<std::string>{"arming", "torque"}));
  EXPECT_EQ(re.all<dc::ArmingStatus>()[0].status, 255);
  EXPECT_EQ(h.rec.step_index, 0u);
  EXPECT_EQ(h.rec.t_s, 0.0);
  EXPECT_EQ(h.rec.command_scale, 0.0);
  EXPECT_EQ(re.all<bench::TorqueCommand>()[0].torque_B_Nm, (bench::Vec3{0, 0, 0}));
  h.sample(5, 105 * kMs);
  EXPECT_EQ(h.rec.step_index, 1u);
  EXPECT_DOUBLE_EQ(h.rec.command_scale, 0.1);
}

TEST(ControllerNode, HousekeepingRatesAndContents) {
  Harness h(test::controller_config());
  std::size_t arming = 0, node = 0, zero = 0;
  std::vector<dc::NodeStatus> statuses;
  // 2.05 s of silence, checked every millisecond.
  for (std::int64_t t = 0; t <= 2050 * kMs; t += kMs) {
    TxBatch tx;
    if (t >= h.node.next_housekeeping_ns()) h.node.housekeeping(t, tx);
    const Decoded d = test::decode(tx, h.rx);
    arming += d.all<dc::ArmingStatus>().size();
    zero += d.all<bench::TorqueCommand>().size();
    for (const auto& n : d.all<dc::NodeStatus>()) statuses.push_back(n);
  }
  node = statuses.size();
  EXPECT_EQ(arming, 21u);  // t = 0, 100 ms, ..., 2000 ms
  EXPECT_EQ(node, 3u);     // t = 0, 1 s, 2 s
  EXPECT_EQ(zero, 20u);    // silent and not armed: zeros with each ArmingStatus after the first
  EXPECT_EQ(statuses[0].mode, dc::NodeStatus::kModeInitialization);
  EXPECT_EQ(statuses[2].uptime_sec, 2u);
  EXPECT_EQ(statuses[0].health, dc::NodeStatus::kHealthOk);
}

TEST(ControllerNode, InLockstepNoUnaskedCommandGoesOut) {
  ControllerNodeConfig cfg = test::controller_config(true);
  cfg.mode = RunMode::lockstep;
  Harness h(cfg);
  std::size_t commands = 0;
  for (std::int64_t t = 0; t <= 2000 * kMs; t += kMs) {
    TxBatch tx;
    h.node.housekeeping(t, tx);
    commands += test::decode(tx, h.rx).all<dc::RawCommand>().size();
  }
  EXPECT_EQ(commands, 0u);
}

TEST(ControllerNode, ReferenceInputTakesEffectAtTheNextSampleAndSurvivesARearm) {
  ControllerNodeConfig cfg = test::controller_config();
  cfg.failsafe.rearm_valid_samples = 1;
  cfg.failsafe.rearm_ramp_samples = 0;
  Harness h(cfg);
  ReferenceMailbox input(to_command(cfg.controller.reference));
  h.node.set_reference_input(&input);
  for (std::uint32_t k = 0; k < 10; ++k) h.sample(k, k * kMs);
  EXPECT_EQ(h.node.counters().references_accepted, 0u);  // the initial value is not new
  EXPECT_NE(h.rec.w_d_D[2], 0.3);
  input.write(
      to_command(control::ReferenceProfile::constant_rate(control::Vec3(0.1, 0.2, 0.3)), 1));
  h.sample(10, 10 * kMs);
  EXPECT_EQ(h.rec.w_d_D, (Vec3d{0.1, 0.2, 0.3}));
  EXPECT_EQ(h.node.counters().references_accepted, 1u);
  // An invalid profile (a non-finite rate) is refused; the last one stays.
  control::ReferenceProfile bad = control::ReferenceProfile::constant_rate(control::Vec3(0, 0, 0));
  bad.constant_rate_D_rad_s(0) = std::nan("");
  input.write(to_command(bad, 2));
  h.sample(11, 11 * kMs);
  EXPECT_EQ(h.node.counters().references_rejected, 1u);
  EXPECT_EQ(h.rec.w_d_D, (Vec3d{0.1, 0.2, 0.3}));
  // A failsafe and re-arm reset the controller, but keep the reference it was given.
  TxBatch tx;
  ControllerRecord rec;
  ASSERT_TRUE(h.node.on_idle(100 * kMs, tx, rec));
  h.sample(12, 101 * kMs);
  EXPECT_EQ(h.rec.step_index, 0u);
  EXPECT_EQ(h.rec.w_d_D, (Vec3d{0.1, 0.2, 0.3}));
}

TEST(ControllerNode, StopSendsZeroDisarmAndOffline) {
  for (bool esc : {false, true}) {
    Harness h(test::controller_config(esc));
    for (std::uint32_t k = 0; k < 5; ++k) h.sample(k, k * kMs);
    TxBatch tx;
    ControllerRecord rec;
    h.node.stop(6 * kMs, tx, rec);
    const Decoded d = test::decode(tx, h.rx);
    ASSERT_EQ(d.kinds(), (std::vector<std::string>{esc ? "raw" : "torque", "arming", "node"}));
    if (esc) {
      for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.all<dc::RawCommand>()[0].cmd[i], 0);
    } else {
      EXPECT_FALSE(d.all<bench::TorqueCommand>()[0].armed);
    }
    EXPECT_EQ(d.all<dc::ArmingStatus>()[0].status, 0);
    EXPECT_EQ(d.all<dc::NodeStatus>()[0].mode, dc::NodeStatus::kModeOffline);
    EXPECT_EQ(rec.event, static_cast<std::uint8_t>(ControllerEvent::stop));
    EXPECT_FALSE(rec.armed);
    EXPECT_EQ(rec.failsafe, static_cast<std::uint8_t>(FailsafeReason::operator_stop));
    // Samples after the stop are answered with zeros.
    EXPECT_EQ(h.sample(5, 7 * kMs).kinds().size(), 1u);
    EXPECT_FALSE(h.rec.armed);
  }
}

TEST(ControllerNode, FramesOfTheOtherFormatAreCountedAndIgnored) {
  Harness h(test::controller_config(false, /*fd=*/true));
  h.sample(0, 0, /*fd=*/false);
  EXPECT_EQ(h.last, FrameOutcome::none);
  EXPECT_EQ(h.node.counters().unexpected_format, 2u);
  EXPECT_TRUE(h.tx.empty());
}

TEST(ControllerNode, NoAllocationPerFrameIdleOrHousekeeping) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  for (bool esc : {false, true}) {
    ControllerNode node(test::controller_config(esc), 0);
    // Frames made before counting: 2000 samples, every 7th invalid.
    std::vector<can::Frame> frames;
    for (std::uint32_t k = 0; k < 2000; ++k) {
      for (const can::Frame& f : test::imu_frames(k, false, {1, 0, 0, 0}, {0.1, 0, 0}, k % 7 != 0))
        frames.push_back(f);
    }
    TxBatch tx;
    ControllerRecord rec;
    adrc::test::AllocationCounter counter;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::int64_t t = static_cast<std::int64_t>(i / 2) * kMs;
      tx.clear();
      node.on_frame(frames[i], RxTime{0, t, t}, tx, rec);
      node.housekeeping(t, tx);
    }
    tx.clear();
    node.on_idle(3000 * kMs, tx, rec);
    node.stop(3001 * kMs, tx, rec);
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_EQ(node.counters().samples, 2000u);
  }
}

}  // namespace
}  // namespace adrc::hil
