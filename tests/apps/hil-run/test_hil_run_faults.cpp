// hil-run with a scenario that has bus faults (scenarios/paper-imu-blackout.yaml: every IMU frame
// lost on the way to the controller for 0.5 s at t = 4 s), with both real processes and hil-fault
// between two vcan buses (ADRC_CAN_IFACES, default "vcan0 vcan1"; labels vcan, process):
//   - without --plant-can the launcher refuses the scenario (exit 2, saying what to give);
//   - with it, the injector forwards everything else, drops the IMU frames of the window only
//     (its counters in metrics.json "hil"."faults" and faults-summary.json), the controller
//     fails safe on the IMU timeout inside the window and re-arms after it, and the run ends well.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;

std::pair<std::string, std::string> bus_pair() {
  const char* env = std::getenv("ADRC_CAN_IFACES");
  std::istringstream in(env != nullptr ? env : "");
  std::vector<std::string> names;
  for (std::string n; in >> n;) names.push_back(n);
  if (names.size() < 2) return {names.empty() ? "vcan0" : names[0], "vcan1"};
  return {names[0], names[1]};
}

int run(const std::vector<std::string>& argv, const std::filesystem::path& log,
        std::chrono::seconds timeout) {
  return test::run_to_exit(argv, log, timeout);
}

using test::read_json;

TEST(HilRunFaults, AScenarioWithFaultsNeedsThePlantsInterface) {
  const test::ScratchDir dir("faults-usage");
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper-imu-blackout"), "--can", "vcan0",
                 "--out", (dir / "run").string()},
                dir / "hil-run.log", std::chrono::seconds(60)),
            2);
  EXPECT_NE(test::read_text(dir / "hil-run.log").find("--plant-can"), std::string::npos)
      << test::read_text(dir / "hil-run.log");
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper-imu-blackout"), "--can", "vcan0",
                 "--plant-can", "vcan0", "--out", (dir / "run2").string()},
                dir / "hil-run2.log", std::chrono::seconds(60)),
            2);
  EXPECT_NE(test::read_text(dir / "hil-run2.log").find("two buses"), std::string::npos)
      << test::read_text(dir / "hil-run2.log");
}

TEST(HilRunFaults, AnImuBlackoutTripsTheFailsafeInItsWindowAndTheControllerRearms) {
  const auto [controller_iface, plant_iface] = bus_pair();
  for (const auto& iface : {controller_iface, plant_iface}) {
    const std::string problem = adrc::test::vcan_problem(iface);
    ASSERT_TRUE(problem.empty()) << problem
                                 << " Two buses: scripts/vcan-sandbox --iface vcan0 --iface vcan1";
  }
  const test::ScratchDir dir("faults-blackout");
  // The IMU timeout of 50 periods (200 ms at 250 Hz), as the realtime tests of test_hil_run: a
  // loaded host stalls the guest for up to ~90 ms; the blackout lasts 500 ms.
  std::vector<std::string> argv = {HIL_RUN_EXE, test::scenario_file("paper-imu-blackout"),
                                   "--can", controller_iface, "--plant-can", plant_iface,
                                   "--out", (dir / "run").string(), "--mode", "realtime",
                                   "--controller-arg=--imu-timeout-periods=50"};
  for (const std::string& s : test::rate_overrides()) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  ASSERT_EQ(run(argv, dir / "hil-run.log", std::chrono::seconds(300)), 0)
      << test::read_text(dir / "hil-run.log") << test::read_text(dir / "run" / "faults.log");
  const Json m = read_json(dir / "run" / "metrics.json");
  const Json& f = m["hil"]["faults"];
  ASSERT_TRUE(f.is_object()) << m["hil"].dump(2);
  EXPECT_EQ(f["exit"].get<int>(), 0);
  EXPECT_EQ(f["status"].get<std::string>(), "ok");
  // 0.5 s of both IMU frames at 250 Hz: 250 frames, fewer when the guest overran.
  const auto dropped = f["to_controller"]["dropped"].get<std::uint64_t>();
  EXPECT_GE(dropped, 100u);
  EXPECT_LE(dropped, 260u);
  EXPECT_EQ(f["to_plant"]["dropped"].get<std::uint64_t>(), 0u);
  EXPECT_GT(f["to_plant"]["forwarded"].get<std::uint64_t>(), 1000u);  // the commands went through
  EXPECT_EQ(f["frames_affected"].get<std::uint64_t>(), dropped);
  const Json s = read_json(dir / "run" / "faults-summary.json");
  EXPECT_EQ(s["to_controller"]["dropped"], f["to_controller"]["dropped"]);
  // The controller failed safe on the IMU timeout and re-armed before the plant's end.
  const Json c = read_json(dir / "run" / "controller-summary.json");
  const std::vector<PlantRecord> plant = test::read_plant_log(dir / "run");
  ASSERT_FALSE(plant.empty());
  const std::int64_t end_ns = plant.back().tick_ns;
  std::optional<std::int64_t> failsafe_ns, armed_after_ns;
  for (const Json& e : c["failsafe"]["events"]) {
    const auto t = e["time_ns"].get<std::int64_t>();
    if (t > end_ns) continue;
    if (!failsafe_ns && e["to"] == "failsafe" && e["reason"] == "imu_timeout") failsafe_ns = t;
    if (failsafe_ns && !armed_after_ns && e["to"] == "armed" && t > *failsafe_ns) {
      armed_after_ns = t;
    }
  }
  ASSERT_TRUE(failsafe_ns) << c["failsafe"].dump(2);
  ASSERT_TRUE(armed_after_ns) << c["failsafe"].dump(2);
  // In the scenario's window: its times count from the bench's start (the first frame, which also
  // starts the plant's t = 0); the timeout is 200 ms, the window [4, 4.5) s.
  const double failsafe_t_s = (*failsafe_ns - plant.front().tick_ns) * 1e-9;
  EXPECT_GE(failsafe_t_s, 3.9);
  EXPECT_LE(failsafe_t_s, 5.0);
  // The plant still flies at the end: its last samples came after the re-arming.
  EXPECT_LT(*armed_after_ns, end_ns);
  std::printf("IMU blackout: %llu frames dropped, failsafe at t = %.3f s, armed "
              "again %.3f s after it, max |q~_v| after 5 s %.4f\n",
              static_cast<unsigned long long>(dropped), failsafe_t_s,
              (*armed_after_ns - *failsafe_ns) * 1e-9,
              m["metrics"]["q_err_v"]["norm_max"].get<double>());
}

}  // namespace
}  // namespace adrc::hil
