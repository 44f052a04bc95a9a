// The RT loops over a real bus, in one process (hil/loop/controller_loop.hpp,
// hil/loop/plant_loop.hpp): two sockets on the vcan bus, the controller's and the plant's loops in
// two threads. In lockstep the records equal the in-memory loopback's exactly (the bus adds nothing
// but transport); in realtime the loop closes and converges. Label vcan: fails, never skips,
// without a bus (run through scripts/vcan-sandbox).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hil/loop/controller_loop.hpp"
#include "hil/loop/plant_loop.hpp"
#include "hil/node/loopback.hpp"
#include "hil_test_support.hpp"
#include "rt/clock.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

struct Runs {
  std::vector<ControllerRecord> controller;
  std::vector<PlantRecord> plant;
  PlantLoopResult plant_result;
  ControllerLoopResult controller_result;
};

template <class R>
std::vector<R> drain(rt::SpscQueue<R>& q) {
  std::vector<R> out;
  R r;
  while (q.try_pop(r)) out.push_back(r);
  return out;
}

Runs run_on_bus(const std::string& iface, const ControllerNodeConfig& c, const PlantNodeConfig& p,
                const PlantLoopConfig& plant_loop) {
  CanBus controller_bus = CanBus::open(iface, BusRole::controller, c.fd);
  CanBus plant_bus = CanBus::open(iface, BusRole::plant, p.fd);
  rt::SpscQueue<ControllerRecord> cq(1 << 14);
  rt::SpscQueue<PlantRecord> pq(1 << 14);
  ControllerNode controller(c, rt::monotonic_now_ns());
  PlantNode plant(p);
  ControllerLoopConfig cl;
  cl.period_ns = std::llround(c.controller.period_s * 1e9);
  ControllerLoop controller_loop(controller, controller_bus, cq, cl);
  PlantLoop loop(plant, plant_bus, pq, plant_loop);
  {
    rt::RtThread plant_thread(
        [] {
          rt::RtThreadConfig t;
          t.name = "test-plant";
          t.priority = 0;
          return t;
        }(),
        [&](const rt::StopFlag& stop) { loop.run(stop); });
    rt::RtThread controller_thread(
        [] {
          rt::RtThreadConfig t;
          t.name = "test-ctrl";
          t.priority = 0;
          return t;
        }(),
        [&](const rt::StopFlag& stop) { controller_loop.run(stop); });
    plant_thread.join();
    controller_thread.request_stop();
    controller_thread.join();
  }
  return Runs{drain(cq), drain(pq), loop.result(), controller_loop.result()};
}

class LoopsOnVcan : public ::adrc::test::VcanTest {};

TEST_F(LoopsOnVcan, LockstepOverTheBusEqualsTheInMemoryLoopback) {
  for (bool esc : {false, true}) {
    for (bool fd : {false, true}) {
      const ControllerNodeConfig c = [&] {
        ControllerNodeConfig x = test::controller_config(esc, fd);
        x.mode = RunMode::lockstep;
        x.failsafe.imu_timeout_ns = 10'000'000'000;
        return x;
      }();
      const PlantNodeConfig p = test::plant_config(esc, fd);
      PlantLoopConfig l;
      l.mode = RunMode::lockstep;
      l.steps = 1500;
      l.start_timeout_ns = 10'000'000'000;
      const Runs bus = run_on_bus(iface_, c, p, l);
      const LoopbackRun mem = run_loopback(c, p, l.steps);
      ASSERT_EQ(bus.plant_result.status, PlantLoopStatus::finished) << esc << fd;
      ASSERT_EQ(bus.plant.size(), mem.plant.size());
      for (std::size_t k = 0; k < mem.plant.size(); ++k) {
        const PlantRecord& a = bus.plant[k];
        const PlantRecord& b = mem.plant[k];
        ASSERT_EQ(a.q_WB, b.q_WB) << esc << fd << " step " << k;
        ASSERT_EQ(a.w_WB_B, b.w_WB_B) << k;
        ASSERT_EQ(a.torque_actuator_B, b.torque_actuator_B) << k;
        ASSERT_EQ(a.esc_applied, b.esc_applied) << k;
      }
      // The controller answered every sample once: one sample record per step, in order.
      std::size_t samples = 0;
      for (const ControllerRecord& r : bus.controller) {
        if (r.event != static_cast<std::uint8_t>(ControllerEvent::sample)) continue;
        ASSERT_EQ(r.step_index, samples) << esc << fd;
        ++samples;
      }
      EXPECT_EQ(samples, l.steps);
      EXPECT_EQ(bus.plant_result.lockstep.matched, l.steps);
      EXPECT_EQ(bus.controller_result.receive_errors, 0u);
    }
  }
}

TEST_F(LoopsOnVcan, RealtimeLoopClosesAndConverges) {
  for (bool esc : {false, true}) {
    const double rate = 250.0;
    const ControllerNodeConfig c = [&] {
      ControllerNodeConfig x = test::controller_config(esc, false, rate);
      x.failsafe.imu_timeout_ns = 200'000'000;
      return x;
    }();
    const PlantNodeConfig p = test::plant_config(esc, false, rate);
    PlantLoopConfig l;
    l.mode = RunMode::realtime;
    l.period_ns = std::llround(1e9 / rate);
    l.duration_ns = 4'000'000'000;
    const Runs bus = run_on_bus(iface_, c, p, l);
    ASSERT_EQ(bus.plant_result.status, PlantLoopStatus::finished);
    double max_angle_late = 0.0;
    for (const ControllerRecord& r : bus.controller) {
      if (r.t_s < 2.0 || r.event != 0) continue;
      for (int i = 1; i < 4; ++i) max_angle_late = std::max(max_angle_late, std::abs(r.q_DB[i]));
    }
    EXPECT_LT(max_angle_late, 0.1) << (esc ? "esc" : "torque");
    EXPECT_GT(bus.controller_result.samples, 500u);  // of 1000: UML overruns skip samples
    std::printf(
        "%s: %llu samples, %llu plant overruns, max |q_v| after 2 s %.4f, wake p50 %lld us\n",
        esc ? "esc" : "torque", static_cast<unsigned long long>(bus.controller_result.samples),
        static_cast<unsigned long long>(bus.plant_result.wake.overruns), max_angle_late,
        static_cast<long long>(bus.controller_result.wake.latency.summary().p50_ns / 1000));
  }
}

}  // namespace
}  // namespace adrc::hil
