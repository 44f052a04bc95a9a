// The plant node's logic without a bus (hil/node/plant_node.hpp) and the lockstep matcher
// (hil/node/lockstep.hpp): held commands, the torque armed bit and timeout, the ESCs through DroneCAN,
// IMU frames and their counters, housekeeping, the truth record, no allocation per step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "alloc_counter.hpp"
#include "can/dronecan/node_id_allocator.hpp"
#include "common/config_error.hpp"
#include "control/mixer.hpp"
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

TEST(PlantNode, AnImuNanFaultGoesOutAsSamplesFlaggedNotValid) {
  for (bool fd : {false, true}) {
    PlantNodeConfig c = test::plant_config(false, fd);
    plant::PlantFault nan;
    nan.kind = plant::PlantFaultKind::imu_nan;
    nan.start_s = 0.0095;
    nan.end_s = 0.0115;  // samples 10 and 11
    c.plant.faults = {nan};
    PlantNode p(c);
    RxDispatcher rx;
    PlantRecord rec;
    std::vector<int> not_valid;
    for (int k = 0; k < 20; ++k) {
      TxBatch tx;
      ASSERT_TRUE(p.poll_imu(tx, 0)) << k;  // sent, not dropped
      for (const can::Frame& f : tx.view()) {
        const RxEvent e = rx.dispatch(f, 0);
        ASSERT_EQ(e.kind, RxEvent::Kind::bench) << k;
        bool valid = true;
        if (const auto* m = std::get_if<bench::ImuFd>(&e.bench)) valid = m->valid;
        if (const auto* r = std::get_if<bench::ImuRate>(&e.bench)) valid = r->valid;
        if (!valid) not_valid.push_back(k);
      }
      p.step(1e-3, rec);
    }
    EXPECT_EQ(not_valid, (std::vector<int>{10, 11})) << "fd " << fd;
    EXPECT_EQ(p.counters().imu_not_valid_sent, 2u);
    EXPECT_EQ(p.counters().imu_encode_errors, 0u);
  }
}

// ESC actuation with static ESC node IDs (kEscNodeIdBase + i), as --static-esc-ids.
PlantNodeConfig static_esc_config() {
  PlantNodeConfig c = test::plant_config(true);
  c.esc_static_node_ids = true;
  return c;
}

TEST(PlantNode, HousekeepingSendsEscStatusPerEscAndNodeStatusPerNode) {
  PlantNode p(static_esc_config());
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

TEST(PlantNode, AnEscRebootFaultSilencesThatEscAndItComesBackDisarmed) {
  PlantNodeConfig c = static_esc_config();
  plant::PlantFault reboot;
  reboot.kind = plant::PlantFaultKind::esc_reboot;
  reboot.motor = 1;
  reboot.start_s = 0.2;
  reboot.end_s = 0.5;
  c.plant.faults = {reboot};
  PlantNode p(c);
  DronecanSender controller(bench::kControllerNodeId);
  dc::ArmingStatus arm;
  arm.status = 255;
  for (const auto& f : dronecan_frames(arm, bench::kControllerNodeId, controller)) p.on_frame(f, 0);
  RxDispatcher rx;
  PlantRecord rec;
  std::array<int, 4> in_window{};
  std::array<int, 4> outside{};
  for (int k = 0; k < 800; ++k) {
    const std::int64_t t = p.plant_time_ns();
    TxBatch tx;
    p.housekeeping(t, tx);
    for (const can::Frame& f : tx.view()) {
      const RxEvent e = rx.dispatch(f, static_cast<std::uint64_t>(t / 1000));
      if (const auto* s = std::get_if<dc::EscStatus>(&e.dronecan)) {
        ++(t >= 200 * kMs && t < 500 * kMs ? in_window : outside).at(s->esc_index);
      }
    }
    p.step(1e-3, rec);
    if (k == 300) {
      EXPECT_TRUE(p.escs().esc(1).off);
    }
  }
  EXPECT_EQ(in_window[1], 0);   // silent while off
  EXPECT_GE(in_window[0], 14);  // the others report on (50 Hz)
  EXPECT_GE(outside[1], 24);
  // Back disarmed, as after a power cycle, until the controller's next ArmingStatus.
  EXPECT_FALSE(p.escs().esc(1).armed);
  EXPECT_TRUE(p.escs().esc(0).armed);
  EXPECT_EQ(p.escs().esc(1).reboots, 1u);
}

// The default: the emulated ESCs start anonymous and are allocated, against the allocation
// server's logic (can/dronecan/node_id_allocator.hpp) answering from the controller's node ID.
TEST(PlantNode, EmulatedEscsStartAnonymousAndAreAllocatedTheIdsTheyAskFor) {
  PlantNode p(test::plant_config(true));
  ASSERT_FALSE(p.config().esc_static_node_ids);
  EXPECT_TRUE(p.allocating());
  dc::NodeIdAllocator server(dc::AllocatorConfig{bench::kControllerNodeId}, {}, nullptr);
  DronecanSender controller(bench::kControllerNodeId);
  RxDispatcher bus;  // what another node hears of the plant's frames
  std::map<int, int> esc_status;   // per source node
  std::map<int, int> node_status;  // per source node
  std::uint64_t requests = 0;
  std::int64_t ready_ns = -1;
  for (std::int64_t t = 0; t < 20'000 * kMs; t += kMs) {
    TxBatch tx;
    p.housekeeping(t, tx);
    for (const can::Frame& f : tx.view()) {
      const RxEvent e = bus.dispatch(f, static_cast<std::uint64_t>(t / 1000));
      if (e.kind == RxEvent::Kind::allocation) {
        ASSERT_TRUE(e.anonymous);
        ++requests;
        const dc::AllocatorAction a = server.on_allocation(e.allocation, true, 0, t / 1000);
        if (a.kind == dc::AllocatorAction::Kind::none) continue;
        TxBatch answer;
        ASSERT_EQ(controller.append(a.response, 30, answer), dc::TxStatus::ok);
        for (const can::Frame& r : answer.view()) {
          EXPECT_EQ(p.on_frame(r, 0).kind, PlantRx::Kind::other);
        }
        continue;
      }
      ASSERT_NE(e.kind, RxEvent::Kind::rejected);
      if (e.kind != RxEvent::Kind::dronecan) continue;  // a multi-frame esc.Status's first frame
      if (const auto* st = std::get_if<dc::EscStatus>(&e.dronecan)) {
        // Only once that ESC has its ID, and from it.
        EXPECT_EQ(e.source_node, p.esc_node(st->esc_index).node_id) << t;
        EXPECT_NE(e.source_node, 0);
        ++esc_status[e.source_node];
      } else if (std::holds_alternative<dc::NodeStatus>(e.dronecan)) {
        ++node_status[e.source_node];
      }
    }
    if (ready_ns < 0 && p.esc_nodes_ready()) ready_ns = t;
  }
  ASSERT_GE(ready_ns, 0) << "requests " << requests;
  EXPECT_FALSE(p.allocating());
  EXPECT_EQ(server.counters().allocations, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(p.esc_node(i).node_id, bench::kEscNodeIdBase + i) << i;  // the preferred IDs
    EXPECT_TRUE(p.esc_node(i).allocated);
    EXPECT_GT(esc_status[bench::kEscNodeIdBase + static_cast<int>(i)], 0) << i;
    EXPECT_GT(node_status[bench::kEscNodeIdBase + static_cast<int>(i)], 0) << i;
  }
  EXPECT_EQ(esc_status.size(), 4u);
  EXPECT_EQ(node_status.size(), 5u);  // the plant's own and the four ESCs'
  // Three stages each at least: 12 requests, plus the abandoned and restarted ones.
  EXPECT_GE(requests, 12u);
  EXPECT_EQ(p.counters().allocation_requests, requests);
  // The server's answers are not the controller's run traffic: the plant still waits for it.
  EXPECT_FALSE(p.controller_seen());
  // The specification's timing: 0.6..1.8 s per allocatee, one after another.
  EXPECT_GT(ready_ns, 600 * kMs);
  EXPECT_LT(ready_ns, 10'000 * kMs);
  std::printf("four anonymous plant ESCs allocated after %.3f s (%llu requests)\n",
              static_cast<double>(ready_ns) * 1e-9, static_cast<unsigned long long>(requests));
}

TEST(PlantNode, StaticEscIdsNeedNoAllocation) {
  PlantNode p(static_esc_config());
  EXPECT_FALSE(p.allocating());
  TxBatch tx;
  p.housekeeping(0, tx);
  RxDispatcher bus;
  for (const can::Frame& f : tx.view()) {
    EXPECT_NE(bus.dispatch(f, 0).kind, RxEvent::Kind::allocation);
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(p.esc_node(i).node_id, bench::kEscNodeIdBase + i);
    EXPECT_FALSE(p.esc_node(i).allocated);
  }
  EXPECT_EQ(p.counters().allocation_requests, 0u);
}

TEST(PlantNode, EscStatusKeepsItsRateOnItsOwnClockWhateverTheStepAndNodeStatusTheOther) {
  // Steps of 1, 4 (250 Hz) and 10 ms (100 Hz) of the esc.Status clock (plant time in lockstep)
  // over 1 s, while the NodeStatus clock (the wall clock) runs at a third of the speed.
  for (std::int64_t step_ms : {1, 4, 10}) {
    PlantNode p(static_esc_config());
    RxDispatcher rx;
    // Waiting on the wall clock first, far from plant time 0: then the schedule restarts.
    TxBatch before;
    p.housekeeping(5'000 * kMs, before);
    p.restart_esc_status_schedule();
    std::array<int, 4> status{};
    int node_status = 0;
    for (std::int64_t t = 0; t < 1000 * kMs; t += step_ms * kMs) {
      TxBatch tx;
      p.housekeeping(t, 5'000 * kMs + t / 3, tx);
      for (const can::Frame& f : tx.view()) {
        const RxEvent e = rx.dispatch(f, static_cast<std::uint64_t>(t / 1000));
        if (e.kind != RxEvent::Kind::dronecan) continue;
        if (const auto* s = std::get_if<dc::EscStatus>(&e.dronecan)) ++status.at(s->esc_index);
        if (std::holds_alternative<dc::NodeStatus>(e.dronecan)) ++node_status;
      }
    }
    for (int n : status) EXPECT_NEAR(n, 50, 1) << step_ms;  // 50 Hz of its own clock
    EXPECT_EQ(node_status, 0) << step_ms;  // 333 ms of the wall clock: not due yet after 5 s
  }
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
  for (int mode = 0; mode < 3; ++mode) {
    PlantNodeConfig cfg = test::plant_config(mode > 0);
    if (mode == 2) cfg.plant.actuation.escs = plant::EscSource::external;
    PlantNode p(cfg);
    DronecanSender controller(bench::kControllerNodeId);
    dc::RawCommand cmd;
    cmd.count = 4;
    cmd.cmd = {3000, 3000, 3000, 3000};
    std::vector<can::Frame> frames = dronecan_frames(cmd, 10, controller);
    for (std::uint8_t i = 0; i < 4; ++i) {
      dc::EscStatus st;
      st.rpm = 9000;
      st.esc_index = i;
      const std::vector<can::Frame> s = dronecan_frames(st, static_cast<std::uint8_t>(30 + i),
                                                        controller);
      frames.insert(frames.end(), s.begin(), s.end());
    }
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

// External ESCs (plant.actuation.escs = external): the ESCs are real nodes on the bus.
PlantNodeConfig external_config() {
  PlantNodeConfig c = test::plant_config(true);
  c.plant.actuation.escs = plant::EscSource::external;
  c.esc_status_late_ns = 100 * kMs;
  c.esc_silence_timeout_ns = 500 * kMs;
  return c;
}

// esc.Status of ESC `index` with `rpm`, from node 30 + index.
std::vector<can::Frame> status_frames(std::uint8_t index, std::int32_t rpm, DronecanSender& s) {
  dc::EscStatus st;
  st.rpm = rpm;
  st.esc_index = index;
  st.voltage = 16.0f;
  return dronecan_frames(st, static_cast<std::uint8_t>(30 + index), s);
}

constexpr double kRadPerSPerRpm = 2.0 * 3.14159265358979323846 / 60.0;

TEST(PlantNode, ExternalEscsTurnTheMotorsAtTheReportedRpmAndEmulateNothing) {
  PlantNode p(external_config());
  DronecanSender escs(30);
  DronecanSender controller(bench::kControllerNodeId);
  PlantRecord rec;
  const std::array<std::int32_t, 4> rpm = {9000, 9100, 9200, 9300};
  for (std::uint8_t i = 0; i < 4; ++i) {
    for (const auto& f : status_frames(i, rpm[i], escs)) p.on_frame(f, p.plant_time_ns());
  }
  // RawCommand and ArmingStatus reach real ESCs, not these motors.
  dc::ArmingStatus arm;
  arm.status = 255;
  dc::RawCommand cmd;
  cmd.count = 4;
  cmd.cmd = {8191, 0, 8191, 0};
  for (const auto& f : dronecan_frames(arm, bench::kControllerNodeId, controller))
    p.on_frame(f, p.plant_time_ns());
  for (const auto& f : dronecan_frames(cmd, bench::kControllerNodeId, controller))
    p.on_frame(f, p.plant_time_ns());
  const control::MotorParams& m = p.config().plant.vehicle.motor;
  const Eigen::Matrix4d A = control::allocation_matrix(p.config().plant.vehicle.geometry, m);
  for (int k = 0; k < 50; ++k) {
    p.step(1e-3, rec);
    Eigen::Vector4d f;
    for (int i = 0; i < 4; ++i) {
      const double w = rpm[static_cast<std::size_t>(i)] * kRadPerSPerRpm;
      ASSERT_DOUBLE_EQ(rec.motor_speed_rad_s[static_cast<std::size_t>(i)], w) << k;  // held
      f(i) = control::motor_thrust_from_speed(w, m);
    }
    const Eigen::Vector3d torque = A.topRows<3>() * f;
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(rec.torque_commanded_B[static_cast<std::size_t>(a)], torque(a), 1e-15);
      // No speed change after the first report: no rotor reaction.
      ASSERT_NEAR(rec.torque_actuator_B[static_cast<std::size_t>(a)], torque(a), 1e-15) << k;
    }
  }
  EXPECT_EQ(rec.esc_applied, (Motor4i{0, 0, 0, 0}));
  EXPECT_EQ(p.counters().esc_status_received, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(p.external_esc(i).statuses, 1u);
    EXPECT_EQ(p.external_esc(i).node_id, 30 + i);
    EXPECT_EQ(p.external_esc(i).last_rpm, rpm[i]);
  }
  // A new report moves the speed at once.
  for (const auto& f : status_frames(1, 12000, escs)) p.on_frame(f, p.plant_time_ns());
  p.step(1e-3, rec);
  EXPECT_DOUBLE_EQ(rec.motor_speed_rad_s[1], 12000 * kRadPerSPerRpm);
  // Housekeeping: only the plant's own NodeStatus, no esc.Status, no ESC NodeStatus.
  RxDispatcher rx;
  int frames = 0;
  for (std::int64_t t = 0; t < 1000 * kMs; t += kMs) {
    TxBatch tx;
    p.housekeeping(t, tx);
    for (const can::Frame& f : tx.view()) {
      const RxEvent e = rx.dispatch(f, static_cast<std::uint64_t>(t / 1000));
      ASSERT_EQ(e.kind, RxEvent::Kind::dronecan);
      EXPECT_TRUE(std::holds_alternative<dc::NodeStatus>(e.dronecan));
      EXPECT_EQ(e.source_node, bench::kPlantNodeId);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(p.counters().esc_status_sent, 0u);
}

TEST(PlantNode, ExternalEscReportsOutOfRangeAreClampedOrIgnoredAndCounted) {
  PlantNode p(external_config());
  DronecanSender escs(30);
  PlantRecord rec;
  const double w_max = p.config().plant.vehicle.motor.w_max_rad_s;
  for (const auto& f : status_frames(0, -500, escs)) p.on_frame(f, 0);  // reverse: forward only
  for (const auto& f : status_frames(1, 131071, escs)) p.on_frame(f, 0);  // beyond w_max
  for (const auto& f : status_frames(7, 9000, escs)) p.on_frame(f, 0);    // no such ESC
  p.step(1e-3, rec);
  EXPECT_EQ(rec.motor_speed_rad_s[0], 0.0);
  EXPECT_EQ(rec.motor_speed_rad_s[1], w_max);
  EXPECT_EQ(p.plant().counters().clamped_motor_speeds, 2u);
  EXPECT_EQ(p.counters().esc_status_ignored, 1u);
  EXPECT_EQ(p.counters().esc_status_received, 3u);
}

TEST(PlantNode, ExternalEscLateReportsAreCountedAndASilentOneIsNamed) {
  PlantNode p(external_config());
  DronecanSender escs(30);
  PlantRecord rec;
  // ESCs 0, 1, 3 report every 20 ms; ESC 2 every 20 ms, then one 150 ms gap (late), then stops
  // at t = 400 ms.
  std::optional<EscSilence> silent;
  std::int64_t t_gap_end = 0;
  for (int k = 0; k < 2000 && !silent; ++k) {
    const std::int64_t t = p.plant_time_ns();
    if (t % (20 * kMs) == 0) {
      for (std::uint8_t i = 0; i < 4; ++i) {
        const bool in_gap = i == 2 && t > 100 * kMs && t < 250 * kMs;
        if (i == 2 && (in_gap || t > 400 * kMs)) continue;
        if (i == 2 && t >= 250 * kMs && t_gap_end == 0) t_gap_end = t;
        for (const auto& f : status_frames(i, 9000, escs)) p.on_frame(f, t);
      }
    }
    p.step(1e-3, rec);
    silent = p.esc_silence();
  }
  ASSERT_TRUE(silent.has_value());
  EXPECT_EQ(silent->esc_index, 2u);
  EXPECT_FALSE(silent->never_reported);
  EXPECT_EQ(silent->last_node_id, 32);
  EXPECT_EQ(silent->silent_ns, 501 * kMs);  // first step past the 500 ms timeout
  EXPECT_EQ(silent->at_ns, 400 * kMs + 501 * kMs);
  EXPECT_EQ(p.external_esc(2).late, 1u);              // the 160 ms gap
  EXPECT_EQ(p.external_esc(2).max_gap_ns, 160 * kMs);
  EXPECT_EQ(p.external_esc(0).late, 0u);
  EXPECT_EQ(p.external_esc(0).max_gap_ns, 20 * kMs);
  EXPECT_GT(p.external_esc(2).stale_steps, 400u);  // 60 in the gap, 400 after it stopped
  EXPECT_EQ(p.external_esc(0).stale_steps, 0u);
}

TEST(PlantNode, AnExternalEscThatNeverReportsIsNamedAfterTheTimeout) {
  PlantNode p(external_config());
  DronecanSender escs(30);
  PlantRecord rec;
  std::optional<EscSilence> silent;
  int steps = 0;
  while (!silent && steps < 2000) {
    for (std::uint8_t i : {0, 1, 3}) {
      for (const auto& f : status_frames(i, 9000, escs)) p.on_frame(f, p.plant_time_ns());
    }
    p.step(1e-3, rec);
    ++steps;
    silent = p.esc_silence();
  }
  ASSERT_TRUE(silent.has_value());
  EXPECT_EQ(silent->esc_index, 2u);
  EXPECT_TRUE(silent->never_reported);
  EXPECT_EQ(steps, 501);
  // Emulated ESCs are never silent.
  PlantNode emulated(test::plant_config(true));
  for (int k = 0; k < 1000; ++k) emulated.step(1e-3, rec);
  EXPECT_FALSE(emulated.esc_silence().has_value());
}

TEST(PlantNode, ExternalEscsNeedEscActuation) {
  PlantNodeConfig c = external_config();
  c.plant.actuation.mode = plant::ActuationMode::torque;
  EXPECT_THROW(PlantNode{c}, ConfigError);
  c = external_config();
  c.esc_silence_timeout_ns = 0;
  EXPECT_THROW(PlantNode{c}, ConfigError);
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
