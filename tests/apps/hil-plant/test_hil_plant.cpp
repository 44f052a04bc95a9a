// hil-plant as a real process (labels vcan, process), with hil-controller, candump observing:
//   kill the controller -> the plant's ESCs (esc) or torque actuator (torque) go to zero 250 ms
//                          after the last command they took (+ at most one period), not sooner;
//   restart it          -> the new controller arms on the running plant and the attitude
//                          converges; the plant never stopped; no allocation in its RT loop;
//   no controller       -> exit 3 after --start-timeout, saying so;
//   lockstep, controller killed -> exit 3 after the retries, naming the unanswered sample.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>

#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr double kPeriod_s = 1.0 / test::kRealtimeRateHz;

class HilPlant : public ::adrc::test::VcanTest {
 protected:
  // These tests watch the bus only: without DDS the sandbox's one CPU is not shared with it.
  static std::vector<std::string> no_dds(std::vector<std::string> more) {
    more.push_back("--no-dds");
    return more;
  }
  std::vector<std::string> plant_argv(const std::filesystem::path& log,
                                      const std::vector<std::string>& more) {
    return test::with_sets(
        test::program_args(HIL_PLANT_EXE, test::scenario_file("paper"), iface_, log, no_dds(more)),
        test::rate_overrides());
  }
  std::vector<std::string> controller_argv(const std::filesystem::path& log,
                                           const std::vector<std::string>& more) {
    return test::with_sets(test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper"),
                                              iface_, log, no_dds(more)),
                           test::rate_overrides());
  }
};

bool zero(const PlantRecord& r, bool esc) {
  if (esc) return r.esc_applied == Motor4i{0, 0, 0, 0};
  return r.torque_actuator_B == Vec3d{0, 0, 0};
}

TEST_F(HilPlant, KillTheControllerActuatorsStopAfterTheCommandTimeoutRestartRecovers) {
  for (const std::string act : {"esc", "torque"}) {
    const bool esc = act == "esc";
    const test::ScratchDir dir("plant-" + act);
    test::BusLog bus(iface_, dir / "bus.log");
    const std::uint64_t start_us = test::realtime_now_us();
    ChildProcess plant(plant_argv(dir / "p", {"--actuation", act, "--duration", "0"}),
                       (dir / "plant.out").string());
    std::optional<ChildProcess> controller;
    controller.emplace(controller_argv(dir / "c1", {"--actuation", act}),
                       (dir / "controller1.out").string());
    // Given the loop closed and armed for 2 s (process start-up is slow in User-Mode Linux),
    ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 500, 60s)) << act;
    // when the controller dies and another one starts 1.5 s later,
    controller->signal(SIGKILL);
    ASSERT_TRUE(controller->wait_for(5s));
    std::this_thread::sleep_for(1500ms);
    const std::uint64_t restart_us = test::realtime_now_us();
    controller.emplace(controller_argv(dir / "c2", {"--actuation", act}),
                       (dir / "controller2.out").string());
    ASSERT_TRUE(test::wait_armed_and_running(bus, restart_us, 1000, 60s)) << act;
    controller->signal(SIGTERM);
    EXPECT_EQ(controller->wait_for(10s).value_or(-1), 0);
    plant.signal(SIGTERM);
    EXPECT_EQ(plant.wait_for(10s).value_or(-1), 0) << test::read_text(dir / "plant.out");

    // The plant's truth: the step that took the last command of the first controller, and the
    // first step after it whose actuator output is zero.
    const std::vector<PlantRecord> log = test::read_plant_log(dir / "p");
    ASSERT_GT(log.size(), 1000u);
    std::size_t last_cmd = 0;
    for (std::size_t k = 1; k < log.size(); ++k) {
      if (log[k].commands != log[k - 1].commands) last_cmd = k;
      // The gap: more than 0.5 s of plant time without a command.
      if (k > last_cmd && log[k].t_s - log[last_cmd].t_s > 0.5) break;
    }
    ASSERT_GT(last_cmd, 0u);
    ASSERT_FALSE(zero(log[last_cmd], esc)) << act << ": the vehicle was not driven before the kill";
    std::size_t first_zero = last_cmd;
    while (first_zero < log.size() && !zero(log[first_zero], esc)) ++first_zero;
    ASSERT_LT(first_zero, log.size());
    const double hold_s = log[first_zero].t_s - log[last_cmd].t_s;
    // The command was taken at the step of last_cmd (plant time); zero strictly after 250 ms, at
    // the next step: one period later, or the step's length if the loop overran there.
    const double step_s = kPeriod_s * static_cast<double>(1 + log[first_zero - 1].skipped_periods);
    EXPECT_GT(hold_s, 0.25 - 1e-9) << act;
    EXPECT_LE(hold_s, 0.25 + step_s + 1e-9) << act;
    std::printf("%s: last command at plant t = %.3f s, actuators zero at %.3f s: %.1f ms later\n",
                act.c_str(), log[last_cmd].t_s, log[first_zero].t_s, hold_s * 1e3);

    // The second controller arms on the running plant and converges.
    const std::vector<ControllerRecord> c2 = test::read_controller_log(dir / "c2");
    double max_qv = 0.0;
    std::size_t late = 0;
    for (const ControllerRecord& r : c2) {
      if (r.event != 0 || !r.armed || r.t_s < 3.0) continue;
      ++late;
      for (int i = 1; i < 4; ++i) max_qv = std::max(max_qv, std::abs(r.q_DB[i]));
    }
    EXPECT_GT(late, 100u) << act;
    EXPECT_LE(max_qv, 0.1) << act;
    const Json s = Json::parse(test::read_text(dir / "p" / "plant-summary.json"));
    EXPECT_EQ(s["ended_by"].get<std::string>(), "SIGTERM");
    EXPECT_TRUE(s["allocations"]["counted"].get<bool>());
    EXPECT_EQ(s["allocations"]["count"].get<int>(), 0);
    if (esc) {
      EXPECT_GE(s["escs"][0]["timeouts"].get<int>(), 1);
    }
  }
}

TEST_F(HilPlant, WithoutAControllerItExitsThreeAfterTheStartTimeout) {
  const test::ScratchDir dir("plant-alone");
  const auto start = std::chrono::steady_clock::now();
  ChildProcess plant(plant_argv(dir / "p", {"--start-timeout", "1"}), (dir / "plant.out").string());
  EXPECT_EQ(plant.wait_for(20s).value_or(-1), 3);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 1s);
  EXPECT_NE(test::read_text(dir / "plant.out").find("no frame from the controller"),
            std::string::npos)
      << test::read_text(dir / "plant.out");
}

TEST_F(HilPlant, LockstepWithTheControllerGoneExitsThreeNamingTheSample) {
  const test::ScratchDir dir("plant-lockstep-gone");
  // (600 s of plant time: a lockstep run of the paper's 30 s can end before the bus log has
  // seen 200 commands)
  ChildProcess plant(plant_argv(dir / "p", {"--mode", "lockstep", "--lockstep-timeout", "0.2",
                                            "--lockstep-retries", "2", "--duration", "600"}),
                     (dir / "plant.out").string());
  test::BusLog bus(iface_, dir / "bus.log");
  ChildProcess controller(controller_argv(dir / "c", {"--mode", "lockstep", "--duration", "600"}),
                          (dir / "controller.out").string());
  // Given a lockstep run going (200 samples answered),
  ASSERT_TRUE(bus.wait_for(
      [](const std::vector<test::BusLog::Entry>& f) {
        return test::count_after(f, 0, [](const RxEvent& e) {
                 return e.kind == RxEvent::Kind::bench &&
                        std::holds_alternative<can::bench::TorqueCommand>(e.bench);
               }) >= 200;
      },
      60s));
  controller.signal(SIGKILL);
  controller.wait_for(5s);
  const auto killed = std::chrono::steady_clock::now();
  EXPECT_EQ(plant.wait_for(30s).value_or(-1), 3);
  // Three tries of 0.2 s, plus the wait for the stop.
  EXPECT_LE(std::chrono::steady_clock::now() - killed, 5s);
  const std::string out = test::read_text(dir / "plant.out");
  EXPECT_NE(out.find("lockstep: IMU sample"), std::string::npos) << out;
  EXPECT_NE(out.find("was not answered"), std::string::npos) << out;
  const Json s = Json::parse(test::read_text(dir / "p" / "plant-summary.json"));
  EXPECT_EQ(s["status"].get<std::string>(), "lockstep_timeout");
  EXPECT_EQ(s["lockstep"]["resends"].get<int>(), 2);
}

}  // namespace
}  // namespace adrc::hil
