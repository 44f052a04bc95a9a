// hil-controller's ESC side in esc actuation, with real processes on a vcan bus (labels vcan,
// dds, process): ESC-like DroneCAN nodes (dronecan_test_node, static node IDs, esc.Status at
// 20 Hz) and hil-plant.
//   - preflight by default from the mixer (4 ESCs): with ESC 2 missing the controller refuses
//     (exit 4) naming it; with the controller waiting, ESC 2 appears and the run goes on;
//   - lockstep with hil-plant's own ESCs, the controller started before and after the plant: the
//     preflight passes and the run finishes (no deadlock), esc.csv holds the plant's ESCs;
//   - realtime (hil-plant in torque actuation for the IMU only, the four test ESCs): ESC 2 is
//     killed while armed -> one silence event (stderr, summary, BenchStatus over DDS), with
//     --esc-silence-failsafe a failsafe (reason esc_silent) and a re-arm once it is back;
//     without the option an event only; `hil-telemetry echo` shows EscStatus of every ESC and
//     esc.csv has their rows.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_test_support.hpp"
#include "hil/log/csv.hpp"
#include "hil/node/failsafe.hpp"
#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr int kPreflightFailed = 4;

using test::read_json;

// Waits until `file` contains `needle`.
bool wait_for_text(const std::filesystem::path& file, const std::string& needle,
                   std::chrono::milliseconds timeout) {
  return test::wait_until(
      [&] { return test::read_text(file).find(needle) != std::string::npos; }, timeout);
}

// The rows of esc.csv, as the controller's own record type (the one field list).
std::vector<EscStatusRecord> read_esc_csv(const std::filesystem::path& dir) {
  return read_records<EscStatusRecord>(CsvTable::read((dir / "esc.csv").string()));
}

class HilControllerEscTelemetry : public ::adrc::test::VcanTest {
 protected:
  // An ESC-like node with a static node ID and ESC_INDEX `index`.
  std::unique_ptr<adrc::test::ChildProcess> esc_node(const std::filesystem::path& dir, int index,
                                                     int node_id) {
    const std::filesystem::path state = dir / ("esc" + std::to_string(index) + ".state");
    std::ofstream(state) << "ESC_INDEX " << index << "\n";
    char uid[33];
    std::snprintf(uid, sizeof uid, "e%01xe2e3e4e5e6e7e8e9eaebecedeeef10", index);
    return std::make_unique<adrc::test::ChildProcess>(std::vector<std::string>{
        DRONECAN_TEST_NODE, iface_, "--uid", uid, "--node-id", std::to_string(node_id), "--state",
        state.string()});
  }
  std::vector<std::string> controller_argv(const std::filesystem::path& log,
                                           std::vector<std::string> more) const {
    more.insert(more.end(), {"--actuation", "esc"});
    return test::with_sets(
        test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper"), iface_, log, more),
        test::rate_overrides());
  }
  std::vector<std::string> plant_argv(const std::filesystem::path& log,
                                      std::vector<std::string> more) const {
    more.insert(more.end(), {"--no-dds"});
    return test::with_sets(
        test::program_args(HIL_PLANT_EXE, test::scenario_file("paper"), iface_, log, more),
        test::rate_overrides());
  }
  std::vector<std::string> dds_args() const {
    return {"--domain", std::to_string(bus_.domain_id), "--topic-prefix", bus_.topic_prefix};
  }

  dds::BusConfig bus_ = ::adrc::test::test_bus("esc");
};

TEST_F(HilControllerEscTelemetry, PreflightFromTheMixerNamesTheMissingEscAndGoesOnWhenItAppears) {
  const test::ScratchDir dir("esc-preflight");
  // Given ESCs 0, 1 and 3 on the bus (nodes 30, 31, 33), none with index 2,
  std::vector<std::unique_ptr<adrc::test::ChildProcess>> escs;
  for (int i : {0, 1, 3}) escs.push_back(esc_node(dir.path(), i, 30 + i));
  {
    // when the controller starts in esc actuation with its defaults (no --require-escs),
    ChildProcess controller(
        controller_argv(dir / "c1", {"--no-dds", "--no-dna", "--duration", "4",
                                     "--preflight-timeout", "6"}),
        (dir / "refused.out").string());
    const std::optional<int> code = controller.wait_for(40s);
    ASSERT_TRUE(code);
    const std::string out = test::read_text(dir / "refused.out");
    // then it refuses to arm, naming ESC 2 and the ones it heard with their nodes,
    EXPECT_EQ(*code, kPreflightFailed) << out;
    EXPECT_NE(out.find("hil-controller: error: preflight: ESC 2 is missing"), std::string::npos)
        << out;
    EXPECT_NE(out.find("ESC 0 (node 30), ESC 1 (node 31), ESC 3 (node 33)"), std::string::npos)
        << out;
    EXPECT_NE(out.find("--no-esc-check runs without them"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "c1" / "controller.csv"));
  }
  // When the controller waits and ESC 2 appears meanwhile,
  ChildProcess controller(
      controller_argv(dir / "c2", {"--no-dds", "--no-dna", "--duration", "3",
                                   "--preflight-timeout", "60"}),
      (dir / "ran.out").string());
  std::this_thread::sleep_for(3s);
  ASSERT_FALSE(controller.wait_for(0ms)) << test::read_text(dir / "ran.out");
  escs.push_back(esc_node(dir.path(), 2, 32));
  // the preflight passes and the run goes on.
  const std::optional<int> code = controller.wait_for(60s);
  ASSERT_TRUE(code);
  const std::string out = test::read_text(dir / "ran.out");
  EXPECT_EQ(*code, 0) << out;
  EXPECT_NE(out.find("preflight: 4 ESCs report"), std::string::npos) << out;
  const Json s = read_json(dir / "c2" / "controller-summary.json");
  EXPECT_TRUE(s["preflight"]["ok"].get<bool>()) << s.dump(2);
  // ESC 2 came 3 s after the start; the preflight began after the program's start-up and its
  // 0.35 s listen for another bench (2.42 s waited measured in the sandbox).
  EXPECT_GE(s["preflight"]["waited_s"].get<double>(), 1.5) << s.dump(2);
  ASSERT_EQ(s["preflight"]["escs"].size(), 4u) << s.dump(2);
  EXPECT_EQ(s["preflight"]["escs"][2]["node_id"].get<int>(), 32) << s.dump(2);
  EXPECT_TRUE(std::filesystem::exists(dir / "c2" / "controller.csv"));
  // --no-esc-check with no ESC at all runs too.
  escs.clear();
  ChildProcess unchecked(
      controller_argv(dir / "c3", {"--no-dds", "--no-dna", "--duration", "2", "--no-esc-check"}),
      (dir / "unchecked.out").string());
  EXPECT_EQ(unchecked.wait_for(40s).value_or(-1), 0) << test::read_text(dir / "unchecked.out");
}

TEST_F(HilControllerEscTelemetry, LockstepWithThePlantsEscsPassesThePreflightInEitherStartOrder) {
  for (const bool controller_first : {true, false}) {
    const test::ScratchDir dir(controller_first ? "esc-lockstep-c" : "esc-lockstep-p");
    // Given hil-plant (esc actuation, its own four ESCs, anonymous at start as by default) and
    // hil-controller in lockstep with the default allocation server and preflight, started in
    // either order,
    const auto plant_args = plant_argv(
        dir / "p", {"--actuation", "esc", "--mode", "lockstep", "--duration", "2"});
    const auto controller_args =
        // (30 s: a process takes seconds to start in User-Mode Linux)
        controller_argv(dir / "c", {"--no-dds", "--mode", "lockstep",
                                    "--preflight-timeout", "30"});
    std::optional<ChildProcess> plant, controller;
    if (controller_first) {
      controller.emplace(controller_args, (dir / "controller.out").string());
      std::this_thread::sleep_for(1s);
      plant.emplace(plant_args, (dir / "plant.out").string());
    } else {
      plant.emplace(plant_args, (dir / "plant.out").string());
      std::this_thread::sleep_for(1s);
      controller.emplace(controller_args, (dir / "controller.out").string());
    }
    // then the controller allocates the plant's ESCs the IDs they ask for (20..23), and the
    // plant finishes its 2 s of plant time (no deadlock between the allocation, the preflight and
    // the plant's wait for the controller),
    const std::optional<int> plant_code = plant->wait_for(180s);
    ASSERT_TRUE(plant_code) << test::read_text(dir / "controller.out");
    EXPECT_EQ(*plant_code, 0) << test::read_text(dir / "plant.out");
    controller->signal(SIGTERM);
    EXPECT_EQ(controller->wait_for(20s).value_or(-1), 0) << test::read_text(dir / "controller.out");
    const std::string out = test::read_text(dir / "controller.out");
    EXPECT_NE(out.find("preflight: 4 ESCs report: ESC 0 (node 20), ESC 1 (node 21), ESC 2 (node "
                       "22), ESC 3 (node 23)"),
              std::string::npos)
        << out;
    const Json s = read_json(dir / "c" / "controller-summary.json");
    EXPECT_EQ(s["bus_services"]["allocations"].get<int>(), 4) << s.dump(2);
    const Json p = read_json(dir / "p" / "plant-summary.json");
    ASSERT_EQ(p["esc_nodes"].size(), 4u) << p.dump(2);
    for (const Json& e : p["esc_nodes"]) {
      EXPECT_EQ(e["id"].get<std::string>(), "allocated") << e.dump();
      EXPECT_EQ(e["node_id"].get<int>(), 20 + e["index"].get<int>()) << e.dump();
    }
    EXPECT_GE(s["node"]["steps"].get<int>(), 495) << s.dump(2);  // 2 s at 250 Hz
    // and esc.csv has the plant's ESCs (nodes 20..23).
    const std::vector<EscStatusRecord> rows = read_esc_csv(dir / "c");
    std::set<int> indices;
    for (const EscStatusRecord& r : rows) {
      indices.insert(r.esc_index);
      EXPECT_EQ(r.node_id, 20 + r.esc_index);
    }
    EXPECT_EQ(indices, (std::set<int>{0, 1, 2, 3}));
    EXPECT_EQ(s["esc_telemetry"]["silences"].get<int>(), 0) << s.dump(2);
    std::printf("lockstep, %s first: preflight passed after %.2f s, %zu esc.csv rows\n",
                controller_first ? "controller" : "plant", s["preflight"]["waited_s"].get<double>(),
                rows.size());
  }
}

TEST_F(HilControllerEscTelemetry, AnEscThatStopsWhileArmedIsAnEventAndWithTheOptionAFailsafe) {
  for (const bool failsafe : {true, false}) {
    const test::ScratchDir dir(failsafe ? "esc-silence-fs" : "esc-silence");
    // Given the four test ESCs (nodes 40..43), the plant as the IMU source (torque actuation: it
    // has no ESCs of its own) and the controller in esc actuation, realtime, with DDS,
    std::map<int, std::unique_ptr<adrc::test::ChildProcess>> escs;
    for (int i = 0; i < 4; ++i) escs[i] = esc_node(dir.path(), i, 40 + i);
    ChildProcess plant(plant_argv(dir / "p", {"--actuation", "torque", "--duration", "0"}),
                       (dir / "plant.out").string());
    // --esc-timeout 2: in User-Mode Linux the test nodes (ordinary processes on one loaded CPU)
    // were measured pausing up to 0.78 s, which the default 0.5 s takes for silences.
    std::vector<std::string> more = {"--no-dna", "--duration", "30", "--esc-timeout", "2",
                                     "--rearm-samples", "50"};
    if (failsafe) more.push_back("--esc-silence-failsafe");
    for (const std::string& a : dds_args()) more.push_back(a);
    const std::filesystem::path out = dir / "controller.out";
    ChildProcess controller(controller_argv(dir / "c", more), out.string());
    ::adrc::test::Child echo(
        [&] {
          std::vector<std::string> a = {HIL_TELEMETRY_EXE, "echo", "--topics", "esc,status",
                                        "--rate", "4", "--duration", "32", "--timeout", "30"};
          for (const std::string& s : dds_args()) a.push_back(s);
          return a;
        }(),
        (dir / "echo.out").string(), (dir / "echo.err").string());
    // (once) hil-telemetry record: the EscStatus samples into run-esc.csv,
    std::optional<::adrc::test::Child> record;
    if (!failsafe) {
      // (it stops 3 s after the controller's telemetry does)
      std::vector<std::string> a = {HIL_TELEMETRY_EXE, "record", (dir / "run.csv").string(),
                                    "--idle-stop", "3", "--timeout", "30"};
      for (const std::string& d : dds_args()) a.push_back(d);
      record.emplace(a, (dir / "record.out").string(), (dir / "record.err").string());
    }
    ASSERT_TRUE(wait_for_text(out, "preflight: 4 ESCs report", 30s)) << test::read_text(out);
    std::this_thread::sleep_for(4s);  // armed, with every ESC reporting
    // when ESC 2 dies while armed,
    escs[2]->signal(SIGKILL);
    escs[2]->wait(5s);
    // then the controller says so once,
    ASSERT_TRUE(wait_for_text(out, "ESC 2 (node 42) is silent", 15s)) << test::read_text(out);
    std::this_thread::sleep_for(2s);
    // and when it comes back, that it reports again.
    escs[2] = esc_node(dir.path(), 2, 42);
    EXPECT_TRUE(wait_for_text(out, "ESC 2 (node 42) reports again", 25s)) << test::read_text(out);
    const std::optional<int> code = controller.wait_for(60s);
    ASSERT_TRUE(code);
    const std::string text = test::read_text(out);
    EXPECT_EQ(*code, 0) << text;
    plant.signal(SIGTERM);
    EXPECT_EQ(plant.wait_for(10s).value_or(-1), 0) << test::read_text(dir / "plant.out");
    EXPECT_EQ(echo.wait(30s), 0) << test::read_text((dir / "echo.err").string());
    if (record) {
      EXPECT_EQ(record->wait(30s), 0) << test::read_text((dir / "record.err").string());
      // every ESC's samples, from its node: vehicle_id,esc_index,seq,stamp_ns,interval_ns,node_id,...
      std::ifstream csv(dir / "run-esc.csv");
      std::string line;
      ASSERT_TRUE(std::getline(csv, line)) << "run-esc.csv is empty";
      EXPECT_EQ(line.rfind("vehicle_id,esc_index,seq,stamp_ns,interval_ns,node_id,", 0), 0u) << line;
      std::map<int, std::size_t> recorded;
      while (std::getline(csv, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
        ASSERT_GE(f.size(), 6u) << line;
        const int index = std::stoi(f[1]);
        EXPECT_EQ(std::stoi(f[5]), 40 + index) << line;
        ++recorded[index];
      }
      ASSERT_EQ(recorded.size(), 4u);
      for (int i : {0, 1, 3}) EXPECT_GT(recorded[i], 100u) << i;
    }

    // The summary counts one episode of ESC 2, longer than the timeout,
    const Json s = read_json(dir / "c" / "controller-summary.json");
    const Json& e = s["esc_telemetry"];
    EXPECT_EQ(e["silences"].get<int>(), 1) << e.dump(2);
    EXPECT_EQ(e["escs"][2]["silences"].get<int>(), 1) << e.dump(2);
    EXPECT_GT(e["escs"][2]["longest_silence_s"].get<double>(), 2.0) << e.dump(2);
    for (int i : {0, 1, 3}) EXPECT_EQ(e["escs"][i]["silences"].get<int>(), 0) << e.dump(2);
    ASSERT_GE(e["events"].size(), 2u) << e.dump(2);
    EXPECT_EQ(e["events"][0]["event"], "silent") << e.dump(2);
    EXPECT_EQ(e["events"][1]["event"], "back") << e.dump(2);
    EXPECT_EQ(text.find("is silent", text.find("is silent") + 1), std::string::npos)
        << "one line per episode\n" << text;
    // a failsafe only with the option (reason esc_silent in the log), re-armed after it (the
    // sandbox's load may add IMU-timeout failsafes: they are not counted here),
    const Json& fs = s["failsafe"];
    const std::vector<ControllerRecord> log = test::read_controller_log(dir / "c");
    std::size_t esc_failsafe_rows = 0;
    for (const ControllerRecord& r : log)
      esc_failsafe_rows += r.failsafe == static_cast<std::uint8_t>(FailsafeReason::esc_silent);
    if (failsafe) {
      EXPECT_EQ(fs["esc_faults"].get<int>(), 1) << fs.dump(2);
      EXPECT_GE(fs["rearms"].get<int>(), 1) << fs.dump(2);
      EXPECT_GT(esc_failsafe_rows, 0u);
      EXPECT_NE(text.find("; failsafe"), std::string::npos) << text;
    } else {
      EXPECT_EQ(fs["esc_faults"].get<int>(), 0) << fs.dump(2);
      EXPECT_EQ(esc_failsafe_rows, 0u);
      EXPECT_EQ(text.find("; failsafe"), std::string::npos) << text;
    }
    // esc.csv has every ESC's statuses from its node, about 20 Hz each,
    const std::vector<EscStatusRecord> rows = read_esc_csv(dir / "c");
    std::map<int, std::size_t> per_index;
    for (const EscStatusRecord& r : rows) {
      ++per_index[r.esc_index];
      EXPECT_EQ(r.node_id, 40 + r.esc_index);
    }
    ASSERT_EQ(per_index.size(), 4u);
    for (int i : {0, 1, 3}) EXPECT_GT(per_index[i], 100u) << i;  // > 5 s of 20 Hz
    EXPECT_EQ(e["rows"].get<std::size_t>(), rows.size()) << e.dump(2);
    // and over DDS: EscStatus of every ESC, BenchStatus with the episode counted.
    const std::string echo_out = test::read_text((dir / "echo.out").string());
    for (int i = 0; i < 4; ++i) {
      EXPECT_NE(echo_out.find("EscStatus v1 ESC " + std::to_string(i) + " (node " +
                              std::to_string(40 + i) + ")"),
                std::string::npos)
          << echo_out;
    }
    EXPECT_NE(echo_out.find("esc_silences=1"), std::string::npos) << echo_out;
    EXPECT_EQ(s["dds"]["esc_status_written"].get<std::size_t>(), rows.size()) << s["dds"].dump(2);
    std::printf("%s: ESC 2 silent %.2f s; %zu esc.csv rows; failsafes %d, re-arms %d\n",
                failsafe ? "--esc-silence-failsafe" : "event only",
                e["escs"][2]["longest_silence_s"].get<double>(), rows.size(),
                fs["failsafes"].get<int>(), fs["rearms"].get<int>());
  }
}

}  // namespace
}  // namespace adrc::hil
