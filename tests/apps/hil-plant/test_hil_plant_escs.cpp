// hil-plant's ESCs as real processes on a vcan bus (labels vcan, process), candump observing:
//   lockstep          refused at start with external ESCs (exit 2, hil-plant and hil-run); with
//                     emulated ESCs their esc.Status keeps 50 Hz of plant time (the plant's
//                     count, and per ESC on candump against the IMU samples).
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

Json read_json(const std::filesystem::path& f) {
  return Json::parse(test::read_text(f));
}

std::vector<std::string> sets(std::vector<std::string> argv, double duration_s) {
  argv.push_back("--set");
  argv.push_back("duration_s=" + std::to_string(duration_s));
  for (const std::string& s : test::rate_overrides()) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

class HilPlantEscs : public ::adrc::test::VcanTest {};

TEST_F(HilPlantEscs, LockstepWithExternalEscsIsRefusedAtStart) {
  const test::ScratchDir dir("esc-lockstep-refused");
  ChildProcess plant(test::program_args(HIL_PLANT_EXE, test::scenario_file("paper-esc"), iface_,
                                        dir / "p",
                                        {"--no-dds", "--mode", "lockstep", "--escs", "external"}),
                     (dir / "plant.out").string());
  EXPECT_EQ(plant.wait_for(30s).value_or(-1), 2);
  const std::string out = test::read_text(dir / "plant.out");
  EXPECT_NE(out.find("--mode = lockstep"), std::string::npos) << out;
  EXPECT_NE(out.find("realtime with external ESCs"), std::string::npos) << out;
  // The scenario key, through the launcher: the same refusal before anything starts.
  ChildProcess run({HIL_RUN_EXE, test::scenario_file("paper-esc"), "--can", iface_, "--out",
                    (dir / "run").string(), "--mode", "lockstep", "--set",
                    "actuation.escs=external"},
                   (dir / "run.out").string());
  EXPECT_EQ(run.wait_for(30s).value_or(-1), 2);
  EXPECT_NE(test::read_text(dir / "run.out").find("realtime with external ESCs"),
            std::string::npos)
      << test::read_text(dir / "run.out");
}

TEST_F(HilPlantEscs, LockstepEmulatedEscsReportAtFiftyHertzOfPlantTime) {
  const test::ScratchDir dir("esc-lockstep-rate");
  test::BusLog bus(iface_, dir / "bus.log");
  constexpr double kPlant_s = 6.0;  // the scenario settles at 5 s
  const std::vector<std::string> argv =
      sets({HIL_RUN_EXE, test::scenario_file("paper-esc"), "--can", iface_, "--out",
            (dir / "run").string(), "--mode", "lockstep", "--no-dds"},
           kPlant_s);
  ChildProcess run(argv, (dir / "run.out").string());
  const std::optional<int> code = run.wait_for(300s);
  if (!code) run.signal(SIGKILL);
  ASSERT_EQ(code.value_or(-1), 0) << test::read_text(dir / "run.out");
  bus.stop();
  // The plant's count: kPlant_s of plant time at 50 Hz per ESC, plus the few sent on the wall
  // clock while it waited for the controller (at 50 Hz: at most the run's wall time).
  const Json p = read_json(dir / "run" / "plant-summary.json");
  const double wall_s = p["wall_time_s"].get<double>();
  const int sent = p["node"]["esc_status_sent"].get<int>();
  EXPECT_GE(sent, 4 * 50 * kPlant_s);
  EXPECT_LE(sent, 4 * 50 * (kPlant_s + wall_s) + 4);
  // On the bus, per ESC node, against the IMU samples (one ImuRate frame each, 250 Hz of plant
  // time) between the first and the last one: candump loses frames at this pace, both kinds
  // alike, so the ratio is what counts.
  const std::vector<test::BusLog::Entry> frames = bus.frames();
  std::uint64_t first_us = 0;
  std::uint64_t last_us = 0;
  int samples = 0;
  for (const test::BusLog::Entry& f : frames) {
    if (!test::is_imu_frame(f.event)) continue;
    if (first_us == 0) first_us = f.t_us;
    last_us = f.t_us;
    ++samples;
  }
  ASSERT_GT(samples, 100);
  std::map<int, int> status;
  for (const test::BusLog::Entry& f : frames) {
    if (f.t_us < first_us || f.t_us > last_us || f.event.kind != RxEvent::Kind::dronecan) continue;
    if (std::holds_alternative<can::dronecan::EscStatus>(f.event.dronecan)) {
      ++status[f.event.source_node];
    }
  }
  ASSERT_EQ(status.size(), 4u);
  const double plant_s = samples / test::kRealtimeRateHz;
  const double span_s = static_cast<double>(last_us - first_us) * 1e-6;
  for (const auto& [node, n] : status) {
    EXPECT_NEAR(n / plant_s, 50.0, 5.0) << "node " << node;
    std::printf("lockstep: ESC node %d: %d esc.Status on candump over %d IMU samples (%.2f s of "
                "plant time): %.1f Hz of plant time; %.1f Hz of wall time\n",
                node, n, samples, plant_s, n / plant_s, n / span_s);
  }
  std::printf("lockstep: the plant sent %d esc.Status in all: %.1f s of plant time, %.2f s of wall "
              "time\n",
              sent, kPlant_s, wall_s);
}

}  // namespace
}  // namespace adrc::hil
