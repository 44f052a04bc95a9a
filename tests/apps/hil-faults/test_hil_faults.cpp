// Issue 12 (fixes 1, 2, 5, 6, 8) against the real programs on a vcan bus, in realtime at the
// sandbox's rate, with a C++ sender (can::Socket) playing the hostile node:
//   replayed stale IMU pairs (counter 1) do not move the controller's clock; each is counted;
//   DroneCAN frames that miss their start are counted by kind in the summary;
//   a second hil-controller with the same node ID stops with a clear error before arming, the
//   running one counts the conflict; hil-run refuses a bus that already carries a bench;
//   a SIGKILLed controller leaves only whole rows; a log on a full file system is reported, the
//   summary is still written and the exit status says it failed.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "can/bench_frames.hpp"
#include "can/socketcan.hpp"
#include "hil/log/csv.hpp"
#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

class HilFaults : public ::adrc::test::VcanTest {
 protected:
  std::vector<std::string> argv(const char* exe, const std::filesystem::path& log,
                                std::vector<std::string> more) {
    more.push_back("--no-dds");
    return test::with_sets(test::program_args(exe, test::scenario_file("paper"), iface_, log, more),
                           test::rate_overrides());
  }
  void send(can::Socket& s, std::uint32_t id, bool extended, std::vector<std::uint8_t> bytes) {
    const can::Frame f = ::adrc::test::make_frame(id, extended, false, false, false,
                                                  static_cast<std::uint8_t>(bytes.size()), bytes);
    ASSERT_EQ(s.send(f), can::SendStatus::ok);
  }
  static Json read_json(const std::filesystem::path& p) {
    std::ifstream in(p);
    if (!in) return Json();
    return Json::parse(in, nullptr, false);
  }
  static std::uint64_t last_index(const std::filesystem::path& csv, bool controller) {
    std::uint64_t last = 0;
    if (controller) {
      for (const auto& r : read_records<ControllerRecord>(CsvTable::read(csv.string())))
        if (r.event == 0 && r.verdict == 0) last = r.sample_index;
    } else {
      for (const auto& r : read_records<PlantRecord>(CsvTable::read(csv.string())))
        if (r.imu_sent) last = r.imu_index;
    }
    return last;
  }
};

// Fixes 1 and 8.
TEST_F(HilFaults, ReplayedStaleImuPairsDoNotMoveTheClockAndRejectionsAreByKind) {
  const test::ScratchDir dir("faults-replay");
  test::BusLog bus(iface_, dir / "bus.log");
  const std::uint64_t start_us = test::realtime_now_us();
  ChildProcess controller(argv(HIL_CONTROLLER_EXE, dir / "c", {}),
                          (dir / "controller.out").string());
  ChildProcess plant(argv(HIL_PLANT_EXE, dir / "p", {"--duration", "5"}),
                     (dir / "plant.out").string());
  ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 250, 60s));
  can::Socket hostile = can::Socket::open(iface_, {});
  for (int i = 0; i < 5; ++i) {
    send(hostile, 0x080, false, {0, 0, 0, 0, 0, 0, 0, 1});  // ImuRate, counter 1
    send(hostile, 0x081, false, {0, 0, 0, 0, 0, 0, 0, 1});  // ImuAttitude, counter 1
    // A NodeStatus frame from node 50 whose tail byte has no start of transfer.
    send(hostile, 0x18015532u, true, {0, 0, 0, 0, 0, 0, 0, 0x41});
    std::this_thread::sleep_for(400ms);
  }
  ASSERT_TRUE(plant.wait_for(60s));
  controller.signal(SIGTERM);
  ASSERT_TRUE(controller.wait_for(10s));
  const std::uint64_t c_last = last_index(dir / "c" / "controller.csv", true);
  const std::uint64_t p_last = last_index(dir / "p" / "plant.csv", false);
  // Five replays used to push the controller 5 x ~256 samples ahead of the plant.
  EXPECT_LE(c_last, p_last + 10) << "controller " << c_last << " plant " << p_last;
  const Json s = read_json(dir / "c" / "controller-summary.json");
  ASSERT_TRUE(s.is_object()) << test::read_text(dir / "controller.out");
  // Samples really lost on a loaded sandbox are counted too (131 seen with the host's two cores
  // busy building); one replay read as a gap alone used to add ~255.
  EXPECT_LT(s["imu"]["lost"].get<std::uint64_t>(), 255u);
  ASSERT_TRUE(s["bus"].contains("dronecan_rejections")) << s["bus"].dump();
  EXPECT_GE(s["bus"]["dronecan_rejections"]["missed_start"].get<std::uint64_t>(), 5u);
  ASSERT_TRUE(s["bus"].contains("bench_rejections"));
}

// Fix 2.
TEST_F(HilFaults, ASecondControllerWithTheSameIdStopsAndHilRunRefusesTheBus) {
  const test::ScratchDir dir("faults-id");
  test::BusLog bus(iface_, dir / "bus.log");
  const std::uint64_t start_us = test::realtime_now_us();
  ChildProcess controller(argv(HIL_CONTROLLER_EXE, dir / "c", {}),
                          (dir / "controller.out").string());
  ChildProcess plant(argv(HIL_PLANT_EXE, dir / "p", {"--duration", "0"}),
                     (dir / "plant.out").string());
  ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 250, 60s));
  // A second controller with the same (default) node ID stops with a clear error.
  ChildProcess second(argv(HIL_CONTROLLER_EXE, dir / "c2", {}), (dir / "second.out").string());
  const std::optional<int> code = second.wait_for(30s);
  if (!code) second.signal(SIGKILL);
  ASSERT_TRUE(code) << "the second controller ran on";
  EXPECT_EQ(*code, 1);
  EXPECT_NE(test::read_text(dir / "second.out").find("node ID"), std::string::npos)
      << test::read_text(dir / "second.out");
  // (It heard the bench in its listen before start and sent nothing.) A node that does not
  // listen first and sends NodeStatus from the running controller's ID is counted by it.
  can::Socket other = can::Socket::open(iface_, {});
  for (std::uint8_t tid = 0; tid < 3; ++tid) {
    // uavcan.protocol.NodeStatus (341) from node kControllerNodeId, priority 24, single frame.
    send(other, (24u << 24) | (341u << 8) | can::bench::kControllerNodeId, true,
         {1, 0, 0, 0, 0, 0, 0, static_cast<std::uint8_t>(0xC0u | tid)});
    std::this_thread::sleep_for(100ms);
  }
  // hil-run refuses the bus that carries this bench.
  ChildProcess run({HIL_RUN_EXE, test::scenario_file("paper"), "--can", iface_, "--out",
                    (dir / "run").string(), "--no-dds"},
                   (dir / "run.out").string());
  const std::optional<int> run_code = run.wait_for(30s);
  if (!run_code) run.signal(SIGKILL);
  ASSERT_TRUE(run_code);
  EXPECT_EQ(*run_code, 1);
  EXPECT_NE(test::read_text(dir / "run.out").find("already carries a bench"), std::string::npos)
      << test::read_text(dir / "run.out");
  controller.signal(SIGTERM);
  ASSERT_TRUE(controller.wait_for(10s));
  plant.signal(SIGTERM);
  ASSERT_TRUE(plant.wait_for(10s));
  // The running controller counted the other node.
  const Json s = read_json(dir / "c" / "controller-summary.json");
  ASSERT_TRUE(s.is_object());
  EXPECT_GT(s["node"]["id_conflicts"].get<std::uint64_t>() +
                s["node"]["foreign_commands"].get<std::uint64_t>(),
            0u);
}

// Fixes 5 and 6.
TEST_F(HilFaults, AKilledControllerLeavesWholeRowsAFullDiskIsReportedAndSummarised) {
  const test::ScratchDir dir("faults-log");
  std::filesystem::create_directories(dir / "full");
  std::filesystem::create_symlink("/dev/full", dir / "full" / "controller.csv");
  test::BusLog bus(iface_, dir / "bus.log");
  const std::uint64_t start_us = test::realtime_now_us();
  ChildProcess killed(argv(HIL_CONTROLLER_EXE, dir / "c", {}), (dir / "killed.out").string());
  ChildProcess plant(argv(HIL_PLANT_EXE, dir / "p", {"--duration", "0"}),
                     (dir / "plant.out").string());
  ASSERT_TRUE(test::wait_armed_and_running(bus, start_us, 250, 60s));
  std::this_thread::sleep_for(1500ms);
  killed.signal(SIGKILL);
  ASSERT_TRUE(killed.wait_for(10s));
  const std::string text = test::read_text(dir / "c" / "controller.csv");
  ASSERT_FALSE(text.empty()) << "nothing flushed before the kill";
  EXPECT_EQ(text.back(), '\n') << "cut mid-row after " << text.size() << " bytes";
  EXPECT_GT(CsvTable::parse(text, "controller.csv").rows(), 100u);

  // A controller whose CSV is on a full file system.
  ChildProcess full(argv(HIL_CONTROLLER_EXE, dir / "full", {}), (dir / "full.out").string());
  std::this_thread::sleep_for(4s);
  full.signal(SIGTERM);
  const std::optional<int> code = full.wait_for(10s);
  plant.signal(SIGTERM);
  ASSERT_TRUE(plant.wait_for(10s));
  ASSERT_TRUE(code);
  const std::string out = test::read_text(dir / "full.out");
  EXPECT_EQ(*code, 1) << out;
  const std::size_t first = out.find("log: error");
  ASSERT_NE(first, std::string::npos) << out;
  EXPECT_EQ(out.find("log: error", first + 1), std::string::npos) << "reported more than once";
  const Json s = read_json(dir / "full" / "controller-summary.json");
  ASSERT_TRUE(s.is_object()) << out;
  EXPECT_TRUE(s["log"]["failed"].get<bool>());
  EXPECT_GT(s["log"]["rows_lost"].get<std::uint64_t>(), 0u);
  EXPECT_GT(s["node"]["samples"].get<std::uint64_t>(), 0u);  // counting went on
}

}  // namespace
}  // namespace adrc::hil
