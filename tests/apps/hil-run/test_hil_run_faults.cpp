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

// The first failsafe of `reason` after t0_s and the first arming after it, in seconds of the
// plant's clock (its first step is t = 0); nullopt where there is none before the plant's end.
struct FailsafeEpisode {
  std::optional<double> failsafe_s;
  std::optional<double> armed_again_s;
};
FailsafeEpisode episode(const Json& controller_summary, const std::vector<PlantRecord>& plant,
                        const std::string& reason, double t0_s) {
  FailsafeEpisode out;
  const std::int64_t start_ns = plant.front().tick_ns;
  const std::int64_t end_ns = plant.back().tick_ns;
  for (const Json& e : controller_summary["failsafe"]["events"]) {
    const auto t = e["time_ns"].get<std::int64_t>();
    const double t_s = static_cast<double>(t - start_ns) * 1e-9;
    if (t > end_ns || t_s < t0_s) continue;
    if (!out.failsafe_s && e["to"] == "failsafe" && e["reason"] == reason) out.failsafe_s = t_s;
    if (out.failsafe_s && !out.armed_again_s && e["to"] == "armed" && t_s > *out.failsafe_s) {
      out.armed_again_s = t_s;
    }
  }
  return out;
}

// hil-run of a shipped scenario on the first bus, realtime at the tests' rate, for duration_s,
// with the given plant_faults: (a YAML sequence) and more options; it must complete (exit 0, or
// 3: the scenario's claims may fail with the faults in it).
void run_with_plant_faults(const std::string& scenario, const test::ScratchDir& dir,
                           const std::string& duration_s, const std::string& faults,
                           const std::vector<std::string>& more = {}) {
  const std::string iface = bus_pair().first;
  const std::string problem = adrc::test::vcan_problem(iface);
  ASSERT_TRUE(problem.empty()) << problem << " Run it through scripts/vcan-sandbox.";
  std::vector<std::string> argv = {HIL_RUN_EXE, test::scenario_file(scenario), "--can", iface,
                                   "--out", (dir / "run").string(), "--mode", "realtime",
                                   "--set", "duration_s=" + duration_s,
                                   "--set", "plant_faults=" + faults};
  argv.insert(argv.end(), more.begin(), more.end());
  for (const std::string& s : test::rate_overrides()) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const int code = run(argv, dir / "hil-run.log", std::chrono::seconds(300));
  ASSERT_TRUE(code == 0 || code == 3) << code << "\n" << test::read_text(dir / "hil-run.log");
}

// Faults of the plant (a scenario's plant_faults:, plant/faults.hpp) through hil-run on one bus:
// an IMU that gives NaN for 0.3 s and then none for 0.5 s. Each trips its own failsafe in its
// window (not valid samples, then silence) and the controller re-arms after each; the plant's
// summary counts what each fault did.
TEST(HilRunFaults, ImuNanAndDropoutOfThePlantTripTheirFailsafesAndTheControllerRearms) {
  const test::ScratchDir dir("plant-faults-imu");
  ASSERT_NO_FATAL_FAILURE(run_with_plant_faults(
      "paper", dir, "9",
      "[{kind: imu_nan, start_s: 4.0, end_s: 4.3}, {kind: imu_dropout, start_s: 6.0, end_s: 6.5}]",
      {"--controller-arg=--imu-timeout-periods=50"}));
  const Json p = read_json(dir / "run" / "plant-summary.json");
  ASSERT_TRUE(p.contains("plant_faults")) << p.dump(2);
  const Json& pc = p["plant_faults"]["counters"];
  // 0.3 s and 0.5 s of samples at 250 Hz (fewer if the guest skipped periods).
  EXPECT_GE(pc["imu_nan_samples"].get<std::uint64_t>(), 60u);
  EXPECT_LE(pc["imu_nan_samples"].get<std::uint64_t>(), 76u);
  EXPECT_GE(pc["imu_dropped_samples"].get<std::uint64_t>(), 100u);
  EXPECT_LE(pc["imu_dropped_samples"].get<std::uint64_t>(), 126u);
  EXPECT_EQ(p["node"]["imu_not_valid_sent"], pc["imu_nan_samples"]);
  const Json c = read_json(dir / "run" / "controller-summary.json");
  EXPECT_GE(c["imu"]["not_valid"].get<std::uint64_t>(), 60u) << c["imu"].dump(2);
  const std::vector<PlantRecord> plant = test::read_plant_log(dir / "run");
  ASSERT_FALSE(plant.empty());
  const FailsafeEpisode nan = episode(c, plant, "imu_invalid", 3.9);
  const FailsafeEpisode dropout = episode(c, plant, "imu_timeout", 5.9);
  ASSERT_TRUE(nan.failsafe_s && nan.armed_again_s) << c["failsafe"].dump(2);
  ASSERT_TRUE(dropout.failsafe_s && dropout.armed_again_s) << c["failsafe"].dump(2);
  EXPECT_LE(*nan.failsafe_s, 4.35);
  EXPECT_GE(*dropout.failsafe_s, 6.0);
  EXPECT_LE(*dropout.failsafe_s, 6.5);
  EXPECT_GE(*dropout.armed_again_s, 6.5);
  std::printf("plant faults: imu_nan %llu samples, failsafe at %.3f s, armed again at %.3f s; "
              "imu_dropout %llu samples, failsafe at %.3f s, armed again at %.3f s\n",
              static_cast<unsigned long long>(pc["imu_nan_samples"].get<std::uint64_t>()),
              *nan.failsafe_s, *nan.armed_again_s,
              static_cast<unsigned long long>(pc["imu_dropped_samples"].get<std::uint64_t>()),
              *dropout.failsafe_s, *dropout.armed_again_s);
}

// ESC actuation with the plant's emulated ESCs: ESC 1 reboots for 20 ms (silent, its motor
// spinning down) and comes back disarmed, as after a power cycle, until the controller's next
// ArmingStatus (10 Hz) arms it again; then it drives its motor again. The vehicle is not asserted
// to survive: one motor's torque is most of Gamma_bar on this small vehicle, and 20 ms off plus up
// to 100 ms disarmed flips it (hil-sim, without the disarmed time, survives 20 ms: max |q~_v| 0.22).
TEST(HilRunFaults, AnEscOfThePlantThatRebootsComesBackDisarmedAndIsArmedAgain) {
  const test::ScratchDir dir("plant-faults-esc");
  ASSERT_NO_FATAL_FAILURE(run_with_plant_faults(
      "paper-esc", dir, "8", "[{kind: esc_reboot, start_s: 5.0, end_s: 5.02, motor: 1}]"));
  const Json p = read_json(dir / "run" / "plant-summary.json");
  ASSERT_TRUE(p.contains("plant_faults")) << p.dump(2);
  const Json& esc1 = p["escs"][1];
  EXPECT_EQ(esc1["reboots"].get<std::uint64_t>(), 1u) << p["escs"].dump(2);
  EXPECT_GT(esc1["arms"].get<std::uint64_t>(), p["escs"][0]["arms"].get<std::uint64_t>())
      << "ESC 1 was armed again after its reboot: " << p["escs"].dump(2);
  EXPECT_EQ(p["escs"][0]["reboots"].get<std::uint64_t>(), 0u);
  // The plant's log: ESC 1 applied nothing from the reboot until it was armed again (at most
  // one ArmingStatus period, 100 ms, and a command later), then drove its motor again.
  const std::vector<PlantRecord> plant = test::read_plant_log(dir / "run");
  ASSERT_FALSE(plant.empty());
  std::optional<double> back_s;
  for (const PlantRecord& r : plant) {
    if (r.t_s > 5.0005 && r.t_s < 5.0195) {  // the CSV's times are rounded
      EXPECT_EQ(r.esc_applied[1], 0) << r.t_s;
    }
    if (!back_s && r.t_s > 5.0195 && r.esc_applied[1] > 0) back_s = r.t_s;
  }
  ASSERT_TRUE(back_s) << "ESC 1 never drove its motor again";
  EXPECT_LE(*back_s, 5.02 + 0.2);
  const Json m = read_json(dir / "run" / "metrics.json");
  std::printf("plant faults (esc): ESC 1 off at 5.000 s, driving again at %.3f s; max |q~_v| "
              "after 5 s %.4f\n",
              *back_s, m["metrics"]["q_err_v"]["norm_max"].get<double>());
}

}  // namespace
}  // namespace adrc::hil
