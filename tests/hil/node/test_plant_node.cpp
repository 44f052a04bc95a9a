// The plant node's logic without a bus (hil/node/plant_node.hpp) and the lockstep matcher
// (hil/node/lockstep.hpp): held commands, the torque armed bit and timeout, the ESCs through DroneCAN,
// IMU frames and their counters, housekeeping, the truth record, no allocation per step.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "alloc_counter.hpp"
#include "hil/node/lockstep.hpp"
#include "hil/node/lumped.hpp"
#include "hil/node/plant_node.hpp"
#include "hil_test_support.hpp"

namespace adrc::hil {
namespace {

namespace bench = can::bench;
namespace dc = can::dronecan;
constexpr std::int64_t kMs = 1'000'000;

can::Frame torque_frame(bench::Vec3 t, std::uint8_t counter, bool armed) {
  can::Frame f;
  EXPECT_EQ(bench::encode(bench::TorqueCommand{t, counter, armed, false}, f),
            bench::BenchStatus::ok);
  return f;
}

// The frames of a DroneCAN message from `node`.
template <class M>
std::vector<can::Frame> dronecan_frames(const M& m, std::uint8_t node, DronecanSender& s) {
  TxBatch b;
  s.append_from(m, 16, node, b);
  return {b.view().begin(), b.view().end()};
}

TEST(PlantNode, HoldsTheTorqueCommandAndZeroesItDisarmedOrTimedOut) {
  PlantNode p(test::plant_config());
  PlantRecord rec;
  const bench::Vec3 cmd{1e-3, -2e-3, 5e-4};
  const PlantRx rx = p.on_frame(torque_frame(cmd, 7, true), 0);
  EXPECT_EQ(rx.kind, PlantRx::Kind::torque_command);
  EXPECT_EQ(rx.counter, 7u);
  EXPECT_TRUE(rx.from_controller);
  // Applied, and held while no new command comes, up to 250 ms.
  for (int k = 0; k <= 250; ++k) {
    p.step(1e-3, rec);
    ASSERT_NEAR(rec.torque_actuator_B[0], 1e-3, 1e-12) << k;
  }
  p.step(1e-3, rec);  // t = 251 ms: timed out
  EXPECT_EQ(rec.torque_actuator_B[0], 0.0);
  EXPECT_FALSE(rec.command_armed);
  EXPECT_EQ(p.counters().torque_timeouts, 1u);
  // A disarmed command applies zero at once.
  p.on_frame(torque_frame(cmd, 8, true), p.plant_time_ns());
  p.step(1e-3, rec);
  EXPECT_NEAR(rec.torque_actuator_B[1], -2e-3, 1e-12);
  p.on_frame(torque_frame(cmd, 9, false), p.plant_time_ns());
  p.step(1e-3, rec);
  EXPECT_EQ(rec.torque_actuator_B[1], 0.0);
  EXPECT_EQ(rec.command_counter, 9u);
}

TEST(PlantNode, EscsNeedArmingThenFollowRawCommandsAndTimeOut) {
  PlantNode p(test::plant_config(true));
  DronecanSender controller(bench::kControllerNodeId);
  PlantRecord rec;
  dc::RawCommand cmd;
  cmd.count = 4;
  cmd.cmd = {3000, 3100, 3200, 3300};
  for (const auto& f : dronecan_frames(cmd, bench::kControllerNodeId, controller))
    EXPECT_EQ(p.on_frame(f, 0).kind, PlantRx::Kind::raw_command);
  p.step(1e-3, rec);
  EXPECT_EQ(rec.esc_applied, (Motor4i{0, 0, 0, 0}));  // not armed: ignored
  dc::ArmingStatus arm;
  arm.status = 255;
  for (const auto& f : dronecan_frames(arm, bench::kControllerNodeId, controller))
    EXPECT_EQ(p.on_frame(f, p.plant_time_ns()).kind, PlantRx::Kind::arming_status);
  for (const auto& f : dronecan_frames(cmd, bench::kControllerNodeId, controller))
    p.on_frame(f, p.plant_time_ns());
  const std::int64_t sent = p.plant_time_ns();
  p.step(1e-3, rec);
  EXPECT_EQ(rec.esc_applied, (Motor4i{3000, 3100, 3200, 3300}));
  EXPECT_TRUE(rec.command_armed);
  // The command stream stops: the last step with a non-zero output is at sent + 250 ms.
  std::int64_t last_nonzero = sent;
  for (int k = 0; k < 400; ++k) {
    const std::int64_t t = p.plant_time_ns();
    p.step(1e-3, rec);
    if (rec.esc_applied[0] != 0) last_nonzero = t;
  }
  EXPECT_EQ(last_nonzero - sent, 250 * kMs);
  EXPECT_EQ(p.escs().esc(0).timeouts, 1u);
}

TEST(PlantNode, ImuFramesCarryTheSampleInstantAsCounter) {
  for (bool fd : {false, true}) {
    for (double rate : {250.0, 1000.0}) {
      PlantNode p(test::plant_config(false, fd, rate));
      RxDispatcher rx;
      PlantRecord rec;
      bench::ImuPairer pairer;
      std::uint64_t samples = 0;
      for (int k = 0; k < 600; ++k) {
        TxBatch tx;
        ASSERT_TRUE(p.poll_imu(tx, 0)) << k;
        ASSERT_EQ(tx.size(), fd ? 1u : 2u);
        EXPECT_EQ(p.last_imu_index(), static_cast<std::uint64_t>(k));
        for (const can::Frame& f : tx.view()) {
          const RxEvent e = rx.dispatch(f, 0);
          ASSERT_EQ(e.kind, RxEvent::Kind::bench);
          if (const auto* m = std::get_if<bench::ImuFd>(&e.bench)) {
            EXPECT_EQ(m->sample_counter, static_cast<std::uint32_t>(k));
            ++samples;
          } else if (const auto* r = std::get_if<bench::ImuRate>(&e.bench)) {
            EXPECT_EQ(r->sample_counter, static_cast<std::uint8_t>(k));
            samples += pairer.add(*r).has_value();
          } else if (const auto* a = std::get_if<bench::ImuAttitude>(&e.bench)) {
            samples += pairer.add(*a).has_value();
          }
        }
        p.step(1.0 / rate, rec);
      }
      EXPECT_EQ(samples, 600u);
      // Two periods without a poll (a realtime overrun): the counter skips instant 600 and 601.
      p.step(2.0 / rate, rec);
      TxBatch tx;
      ASSERT_TRUE(p.poll_imu(tx, 0));
      EXPECT_EQ(p.last_imu_index(), 602u);
    }
  }
}

TEST(PlantNode, HousekeepingSendsEscStatusPerEscAndNodeStatusPerNode) {
  PlantNode p(test::plant_config(true));
  RxDispatcher rx;
  std::array<int, 4> status{};
  std::map<int, int> node_status;  // per source node
  for (std::int64_t t = 0; t < 1000 * kMs; t += kMs) {
    TxBatch tx;
    p.housekeeping(t, tx);
    for (const can::Frame& f : tx.view()) {
      const RxEvent e = rx.dispatch(f, static_cast<std::uint64_t>(t / 1000));
      if (e.kind != RxEvent::Kind::dronecan) continue;
      if (const auto* s = std::get_if<dc::EscStatus>(&e.dronecan)) {
        EXPECT_EQ(e.source_node, bench::kEscNodeIdBase + s->esc_index);
        ++status.at(s->esc_index);
      }
      if (std::holds_alternative<dc::NodeStatus>(e.dronecan)) ++node_status[e.source_node];
    }
  }
  for (int n : status) EXPECT_EQ(n, 50);  // 50 Hz each, staggered
  EXPECT_EQ(node_status.size(), 5u);      // the plant and its four ESC nodes, once each
  for (const auto& [node, n] : node_status) EXPECT_EQ(n, 1) << node;
  EXPECT_EQ(rx.counters().rejected, 0u);
}

TEST(PlantNode, OnlyTheControllersFramesCountAsItsPresence) {
  PlantNode p(test::plant_config(true));
  DronecanSender other(42);
  dc::NodeStatus n;
  for (const auto& f : dronecan_frames(n, 42, other)) p.on_frame(f, 0);
  EXPECT_FALSE(p.controller_seen());
  for (const auto& f : dronecan_frames(n, bench::kControllerNodeId, other)) p.on_frame(f, 0);
  EXPECT_TRUE(p.controller_seen());
}

TEST(PlantNode, TruthRecordIsTheStateAndEq7WithThePlantsReference) {
  PlantNodeConfig cfg = test::plant_config();
  PlantNode p(cfg);
  plant::Plant twin(cfg.plant);
  control::ReferenceGenerator ref(
      {cfg.step_period_s, cfg.controller.q_WD_initial, cfg.controller.reference});
  const control::Mat3 J = cfg.controller.inertia_kg_m2.asDiagonal();
  PlantRecord rec;
  for (int k = 0; k < 300; ++k) {
    const bench::Vec3 cmd{1e-4 * std::sin(k * 0.01), 2e-4, -1e-4};
    p.on_frame(torque_frame(cmd, static_cast<std::uint8_t>(k), true), p.plant_time_ns());
    p.step(1e-3, rec);
    // The twin gets the same torque, quantised as on the wire.
    control::Vec3 q;
    for (int i = 0; i < 3; ++i)
      q(i) = std::round(cmd[i] / bench::kTorqueLsb_Nm) * bench::kTorqueLsb_Nm;
    twin.set_torque_command(q);
    const control::Vec3 xi =
        twin.lumped_disturbance_Nm(ref.sample().q_WD, ref.sample().w_d_D, ref.sample().dw_d_D, J);
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(rec.xi_B[i], xi(i), 1e-15) << k;
      ASSERT_EQ(rec.w_WB_B[i], twin.state().w_WB_B(i)) << k;
    }
    twin.step(1e-3);
    ref.advance();
  }
}

TEST(PlantNode, NoAllocationPerStepFrameOrHousekeeping) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  for (bool esc : {false, true}) {
    PlantNode p(test::plant_config(esc));
    DronecanSender controller(bench::kControllerNodeId);
    dc::RawCommand cmd;
    cmd.count = 4;
    cmd.cmd = {3000, 3000, 3000, 3000};
    std::vector<can::Frame> frames = dronecan_frames(cmd, 10, controller);
    frames.push_back(torque_frame({1e-4, 0, 0}, 0, true));
    TxBatch tx;
    PlantRecord rec;
    adrc::test::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      tx.clear();
      p.poll_imu(tx, 0);
      for (const can::Frame& f : frames) p.on_frame(f, p.plant_time_ns());
      p.step(1e-3, rec);
      tx.clear();
      p.housekeeping(k * kMs, tx);
    }
    EXPECT_EQ(counter.count(), 0u);
  }
}

PlantRx torque_rx(std::uint32_t counter) {
  PlantRx r;
  r.kind = PlantRx::Kind::torque_command;
  r.counter = counter;
  return r;
}

PlantRx raw_rx(std::uint8_t tid, std::uint8_t source = 10) {
  PlantRx r;
  r.kind = PlantRx::Kind::raw_command;
  r.transfer_id = tid;
  r.source_node = source;
  return r;
}

TEST(LockstepMatcher, TorqueMatchesOnlyTheAwaitedCounterModuloItsWidth) {
  for (unsigned bits : {8u, 32u}) {
    LockstepMatcher m(false, bits);
    for (std::uint64_t k = 0; k < 1000; ++k) {
      m.expect(k);
      if (k > 0) {
        EXPECT_FALSE(m.on_rx(torque_rx(static_cast<std::uint32_t>(k - 1))));  // late
      }
      EXPECT_FALSE(m.on_rx(raw_rx(0)));  // not ours
      EXPECT_TRUE(m.on_rx(torque_rx(static_cast<std::uint32_t>(k))));
      EXPECT_FALSE(m.waiting());
      EXPECT_FALSE(m.on_rx(torque_rx(static_cast<std::uint32_t>(k))));  // a second answer
    }
    EXPECT_EQ(m.counters().matched, 1000u);
    EXPECT_EQ(m.counters().stale, 999u + 1000u);
  }
  LockstepMatcher m8(false, 8);
  m8.expect(256 + 3);
  EXPECT_TRUE(m8.on_rx(torque_rx(3)));
}

TEST(LockstepMatcher, EscTakesTheFirstRawCommandAndDropsARepeatedTransfer) {
  LockstepMatcher m(true, 8);
  EXPECT_FALSE(m.on_rx(raw_rx(0)));  // nothing awaited
  EXPECT_EQ(m.counters().unsolicited, 1u);
  for (std::uint64_t k = 0; k < 100; ++k) {
    m.expect(k);
    EXPECT_FALSE(m.on_rx(torque_rx(static_cast<std::uint32_t>(k))));  // not a RawCommand
    // The controller's repeated answer to k - 1 (same transfer ID): stale, still waiting.
    if (k > 0) {
      EXPECT_FALSE(m.on_rx(raw_rx(static_cast<std::uint8_t>((k - 1) % 32))));
    }
    EXPECT_TRUE(m.waiting());
    EXPECT_TRUE(m.on_rx(raw_rx(static_cast<std::uint8_t>(k % 32))));
  }
  EXPECT_EQ(m.counters().matched, 100u);
  EXPECT_EQ(m.counters().stale, 99u);
}

}  // namespace
}  // namespace adrc::hil
