// hil-controller as a real process with hil-plant on a vcan bus, candump as the independent
// observer (labels vcan, process), in realtime at the sandbox's rate:
//   kill the plant  -> within the configured IMU timeout the controller is in failsafe, and the
//                      bus shows zero commands and ArmingStatus 0 from then on;
//   restart it      -> the controller re-arms (ArmingStatus 255) and the attitude converges again;
//   SIGTERM         -> a zero command, ArmingStatus 0 and NodeStatus OFFLINE on the bus, exit 0;
//   every run       -> no heap allocation in the RT loop after its warm-up.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>

#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

namespace bench = can::bench;
namespace dc = can::dronecan;
using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr int kTimeoutPeriods = 25;  // 100 ms at 250 Hz
constexpr double kPeriod_s = 1.0 / test::kRealtimeRateHz;
// What User-Mode Linux adds to a deadline: its wake-ups are late by up to tens of ms.
constexpr double kSchedulingSlack_s = 0.1;

// A command frame of the controller: torque (armed bit) or RawCommand (all zero = not driving).
std::optional<bool> command_drives(const RxEvent& e) {
  if (e.kind == RxEvent::Kind::bench) {
    if (const auto* t = std::get_if<bench::TorqueCommand>(&e.bench)) return t->armed;
  }
  if (e.kind == RxEvent::Kind::dronecan) {
    if (const auto* r = std::get_if<dc::RawCommand>(&e.dronecan)) {
      for (std::size_t i = 0; i < r->count; ++i)
        if (r->cmd[i] != 0) return true;
      return false;
    }
  }
  return std::nullopt;
}
std::optional<std::uint8_t> arming(const RxEvent& e) {
  for (std::uint8_t status : {0, 255})
    if (test::is_arming(e, status)) return status;
  return std::nullopt;
}

// These tests watch the bus only: --no-dds keeps the sandbox's one CPU for the loop and candump.
class HilController : public ::adrc::test::VcanTest {
 protected:
  std::vector<std::string> plant_argv(const std::filesystem::path& log, const std::string& act) {
    return test::with_sets(
        test::program_args(HIL_PLANT_EXE, test::scenario_file("paper"), iface_, log,
                           {"--actuation", act, "--duration", "0", "--no-dds"}),
        test::rate_overrides());
  }
  std::vector<std::string> controller_argv(const std::filesystem::path& log,
                                           const std::string& act) {
    return test::with_sets(
        test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper"), iface_, log,
                           {"--actuation", act, "--no-dds", "--imu-timeout-periods",
                            std::to_string(kTimeoutPeriods), "--rearm-samples", "50",
                            // esc: the plant, started next, brings the ESCs (slow in UML)
                            "--preflight-timeout", "30"}),
        test::rate_overrides());
  }
};

TEST_F(HilController, KillThePlantFailsafeRestartItRecoversSigtermDisarms) {
  for (const std::string act : {"torque", "esc"}) {
    const test::ScratchDir dir("ctrl-" + act);
    test::BusLog bus(iface_, dir / "bus.log");
    const std::uint64_t start_us = test::realtime_now_us();
    ChildProcess controller(controller_argv(dir / "c", act), (dir / "controller.out").string());
    std::optional<ChildProcess> plant;
    plant.emplace(plant_argv(dir / "p1", act), (dir / "plant1.out").string());
    // Given the loop closed and armed for 2 s (process start-up is slow in User-Mode Linux),
    ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 500, 60s)) << act;
    // When the plant dies,
    const std::uint64_t kill_us = test::realtime_now_us();
    plant->signal(SIGKILL);
    ASSERT_TRUE(plant->wait_for(5s));
    std::this_thread::sleep_for(1500ms);
    // and comes back,
    const std::uint64_t restart_us = test::realtime_now_us();
    plant.emplace(plant_argv(dir / "p2", act), (dir / "plant2.out").string());
    ASSERT_TRUE(test::wait_armed_and_running(bus, restart_us, 1500, 60s)) << act;
    // and the controller is stopped with SIGTERM,
    const std::uint64_t term_us = test::realtime_now_us();
    controller.signal(SIGTERM);
    const std::optional<int> code = controller.wait_for(10s);
    ASSERT_TRUE(code);
    EXPECT_EQ(*code, 0) << test::read_text(dir / "controller.out");
    plant->signal(SIGTERM);
    EXPECT_EQ(plant->wait_for(10s).value_or(-1), 0) << test::read_text(dir / "plant2.out");
    // candump may lag: wait until it has written the controller's last frame.
    EXPECT_TRUE(bus.wait_for(
        [&](const std::vector<test::BusLog::Entry>& f) {
          return test::count_after(f, term_us, [](const RxEvent& e) {
                   if (e.kind != RxEvent::Kind::dronecan ||
                       e.source_node != bench::kControllerNodeId)
                     return false;
                   const auto* n = std::get_if<dc::NodeStatus>(&e.dronecan);
                   return n != nullptr && n->mode == dc::NodeStatus::kModeOffline;
                 }) > 0;
        },
        10s));
    bus.stop();
    const std::vector<test::BusLog::Entry> frames = bus.frames();

    // Then on the bus: the last IMU frame of the first plant, and what the controller sent after.
    std::uint64_t last_imu_us = 0, first_imu2_us = 0;
    for (const auto& f : frames) {
      if (!test::is_imu_frame(f.event)) continue;
      if (f.t_us < kill_us + 50'000) last_imu_us = f.t_us;
      if (f.t_us > restart_us && first_imu2_us == 0) first_imu2_us = f.t_us;
    }
    ASSERT_GT(last_imu_us, 0u);
    ASSERT_GT(first_imu2_us, 0u);
    std::uint64_t first_zero_us = 0, first_disarm_us = 0;
    std::size_t driving_in_gap = 0, armed_in_gap = 0, zero_in_gap = 0, disarm_in_gap = 0;
    bool rearmed = false, zero_after_term = false, disarm_after_term = false,
         offline_after_term = false;
    for (const auto& f : frames) {
      const std::optional<bool> drives = command_drives(f.event);
      const std::optional<std::uint8_t> arm = arming(f.event);
      if (f.t_us > last_imu_us && f.t_us < first_imu2_us) {
        if (drives && !*drives && first_zero_us == 0) first_zero_us = f.t_us;
        if (arm && *arm == 0 && first_disarm_us == 0) first_disarm_us = f.t_us;
        // After the failsafe, until the plant is back: nothing but zeros and ArmingStatus 0.
        const double since = (static_cast<double>(f.t_us) - last_imu_us) * 1e-6;
        if (since > kTimeoutPeriods * kPeriod_s + kSchedulingSlack_s) {
          if (drives) ++(*drives ? driving_in_gap : zero_in_gap);
          if (arm) ++(*arm == 0 ? disarm_in_gap : armed_in_gap);
        }
      }
      if (f.t_us > first_imu2_us && arm && *arm == 255) rearmed = true;
      if (f.t_us > term_us) {
        if (drives && !*drives) zero_after_term = true;
        if (arm && *arm == 0) disarm_after_term = true;
        if (f.event.kind == RxEvent::Kind::dronecan &&
            f.event.source_node == bench::kControllerNodeId)
          if (const auto* n = std::get_if<dc::NodeStatus>(&f.event.dronecan))
            offline_after_term = offline_after_term || n->mode == dc::NodeStatus::kModeOffline;
      }
    }
    const double to_zero_s = (static_cast<double>(first_zero_us) - last_imu_us) * 1e-6;
    const double to_disarm_s = (static_cast<double>(first_disarm_us) - last_imu_us) * 1e-6;
    ASSERT_GT(first_zero_us, 0u) << act;
    ASSERT_GT(first_disarm_us, 0u) << act;
    EXPECT_GT(to_zero_s, kTimeoutPeriods * kPeriod_s - 1e-3) << act;  // not before the timeout
    EXPECT_LE(to_zero_s, (kTimeoutPeriods + 1) * kPeriod_s + kSchedulingSlack_s) << act;
    EXPECT_LE(to_disarm_s, (kTimeoutPeriods + 1) * kPeriod_s + kSchedulingSlack_s) << act;
    EXPECT_EQ(driving_in_gap, 0u) << act;
    EXPECT_EQ(armed_in_gap, 0u) << act;
    EXPECT_GT(zero_in_gap, 0u) << act;  // zeros keep coming while the IMU is silent
    EXPECT_GT(disarm_in_gap, 0u) << act;
    EXPECT_TRUE(rearmed) << act;
    EXPECT_TRUE(zero_after_term) << act;
    EXPECT_TRUE(disarm_after_term) << act;
    EXPECT_TRUE(offline_after_term) << act;
    std::printf(
        "%s: last IMU -> zero command %.1f ms, -> ArmingStatus 0 %.1f ms (timeout %.0f ms)\n",
        act.c_str(), to_zero_s * 1e3, to_disarm_s * 1e3, kTimeoutPeriods * kPeriod_s * 1e3);

    // The controller's own account: one failsafe (timeout), one re-arm, converged after it,
    // ended by SIGTERM, and no allocation in the RT loop.
    const Json s = Json::parse(test::read_text(dir / "c" / "controller-summary.json"));
    EXPECT_EQ(s["failsafe"]["timeouts"].get<int>(), 1) << act;
    EXPECT_EQ(s["failsafe"]["rearms"].get<int>(), 1) << act;
    EXPECT_EQ(s["ended_by"].get<std::string>(), "SIGTERM");
    EXPECT_TRUE(s["allocations"]["counted"].get<bool>());
    EXPECT_EQ(s["allocations"]["count"].get<int>(), 0);
    const std::vector<ControllerRecord> log = test::read_controller_log(dir / "c");
    double max_qv_after_rearm = 0.0;
    std::size_t late = 0;
    for (const ControllerRecord& r : log) {
      // Records of the second plant's run, 4 s after the re-arm (step_index restarts at 0).
      if (r.event != 0 || !r.armed ||
          r.rx_kernel_realtime_ns / 1000 < static_cast<std::int64_t>(first_imu2_us))
        continue;
      if (r.t_s < 4.0) continue;
      ++late;
      for (int i = 1; i < 4; ++i)
        max_qv_after_rearm = std::max(max_qv_after_rearm, std::abs(r.q_DB[i]));
    }
    EXPECT_GT(late, 100u) << act;
    EXPECT_LE(max_qv_after_rearm, 0.1) << act;
  }
}

}  // namespace
}  // namespace adrc::hil
