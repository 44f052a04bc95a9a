// hil-controller and real-firmware-like ESCs on a vcan bus (labels vcan, process): nodes that
// start anonymous and ask for an ID, as AM32 and libcanard's example ESC do.
//   - the allocation server runs in hil-controller by default: an independent python-can
//     allocatee gets an ID during a run, the table file keeps it (same ID on the next run), the
//     RT loop still allocates nothing after its warm-up;
//   - --no-dna: the same allocatee stays anonymous;
//   - --require-escs N: two ESC nodes (dronecan_test_node, ESC_INDEX 0 and 1) allocated by the
//     controller during the preflight; asked for three, the controller refuses (exit 4) naming
//     ESC 2 and leaves no controller.csv; asked for two, it runs.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr int kPreflightFailed = 4;

using test::read_json;

using ::adrc::test::wait_for_line;

class HilControllerEscs : public ::adrc::test::VcanTest {
 protected:
  std::vector<std::string> controller_argv(const std::filesystem::path& log,
                                           const std::vector<std::string>& more) {
    std::vector<std::string> extra = {"--actuation", "esc", "--no-dds"};
    extra.insert(extra.end(), more.begin(), more.end());
    return test::with_sets(
        test::program_args(HIL_CONTROLLER_EXE, test::scenario_file("paper"), iface_, log, extra),
        test::rate_overrides());
  }
  std::unique_ptr<adrc::test::ChildProcess> python_allocatee(const std::string& uid,
                                                             double timeout_s) {
    return std::make_unique<adrc::test::ChildProcess>(std::vector<std::string>{
        ADRC_PYTHON3, PYTHON_ALLOCATEE, iface_, uid, "0", std::to_string(timeout_s)});
  }
};

TEST_F(HilControllerEscs, AllocatesAnAnonymousNodeDuringARunAndKeepsItsIdInTheTable) {
  const test::ScratchDir dir("ctrl-dna");
  const std::string uid = "a1a2a3a4a5a6a7a8a9aaabacadaeaf10";
  int first_id = -1;
  for (int run = 0; run < 2; ++run) {
    const std::filesystem::path log = dir / ("run" + std::to_string(run));
    // Given hil-controller running in esc actuation with its defaults but the ESC preflight (no
    // ESC in run 1; the table of run 0 is given to run 1),
    std::vector<std::string> more = {"--duration", "24", "--no-esc-check"};
    if (run == 1)
      more = {"--duration", "24", "--no-esc-check", "--dna-table",
              (dir / "run0" / "dna-table.txt").string()};
    ChildProcess controller(controller_argv(log, more),
                            (dir / ("controller" + std::to_string(run) + ".out")).string());
    // and the plant closing the loop in run 0 (so that the RT loop's allocations are counted),
    std::optional<ChildProcess> plant;
    if (run == 0) {
      plant.emplace(test::with_sets(test::program_args(HIL_PLANT_EXE, test::scenario_file("paper"),
                                                       iface_, log / "plant",
                                                       {"--actuation", "esc", "--duration", "0",
                                                        "--no-dds", "--static-esc-ids"}),
                                    test::rate_overrides()),
                    (dir / "plant.out").string());
    }
    // when an anonymous node asks for an ID,
    auto allocatee = python_allocatee(uid, 20.0);
    const std::optional<std::string> line = wait_for_line(*allocatee, "allocated", 21s);
    // then it gets one, the same one in both runs,
    ASSERT_TRUE(line) << "no allocation in run " << run << "\n"
                      << test::read_text(dir / ("controller" + std::to_string(run) + ".out"));
    const int id = std::stoi(line->substr(line->find(' ') + 1));
    EXPECT_GE(id, 1);
    EXPECT_LE(id, 125);
    if (run == 0) first_id = id;
    EXPECT_EQ(id, first_id) << "the table file did not keep the allocation";
    const std::optional<int> code = controller.wait_for(40s);
    ASSERT_TRUE(code);
    ASSERT_EQ(*code, 0) << test::read_text(dir / ("controller" + std::to_string(run) + ".out"));
    if (plant) {
      plant->signal(SIGTERM);
      EXPECT_EQ(plant->wait_for(10s).value_or(-1), 0) << test::read_text(dir / "plant.out");
    }
    // the controller says so and records it, and (run 0, with the plant) its RT loop allocated
    // nothing meanwhile.
    const Json s = read_json(log / "controller-summary.json");
    ASSERT_TRUE(s.contains("bus_services")) << s.dump(2);
    EXPECT_GE(s["bus_services"]["allocations"].get<int>(), 1) << s.dump(2);
    if (run == 0) {
      EXPECT_TRUE(s["allocations"]["counted"].get<bool>()) << s.dump(2);
      EXPECT_EQ(s["allocations"]["count"].get<int>(), 0) << s.dump(2);
    }
  }
  const std::string table = test::read_text(dir / "run0" / "dna-table.txt");
  EXPECT_NE(table.find(std::to_string(first_id) + " " + uid), std::string::npos) << table;
  EXPECT_NE(test::read_text(dir / "controller0.out").find("dna: node " + std::to_string(first_id)),
            std::string::npos)
      << test::read_text(dir / "controller0.out");
}

TEST_F(HilControllerEscs, NoDnaLeavesAnAnonymousNodeWithoutAnId) {
  const test::ScratchDir dir("ctrl-no-dna");
  ChildProcess controller(controller_argv(dir / "c", {"--duration", "8", "--no-dna", "--no-esc-check"}),
                          (dir / "controller.out").string());
  auto allocatee = python_allocatee("b1b2b3b4b5b6b7b8b9babbbcbdbebf10", 5.0);
  EXPECT_FALSE(wait_for_line(*allocatee, "allocated", 7s));
  EXPECT_EQ(allocatee->wait(15s).value_or(-1), 1);  // "timeout" (python starts slowly in UML)
  ASSERT_EQ(controller.wait_for(30s).value_or(-1), 0) << test::read_text(dir / "controller.out");
  EXPECT_FALSE(std::filesystem::exists(dir / "c" / "dna-table.txt"));
}

TEST_F(HilControllerEscs, PreflightRefusesWithAMissingEscAndRunsWhenTheyAllReport) {
  const test::ScratchDir dir("ctrl-preflight");
  // Given two anonymous ESC nodes with ESC_INDEX 0 and 1 on the bus,
  std::vector<std::unique_ptr<adrc::test::ChildProcess>> escs;
  for (int i = 0; i < 2; ++i) {
    const std::filesystem::path state = dir / ("esc" + std::to_string(i) + ".state");
    std::ofstream(state) << "ESC_INDEX " << i << "\n";
    escs.push_back(std::make_unique<adrc::test::ChildProcess>(std::vector<std::string>{
        DRONECAN_TEST_NODE, iface_, "--uid", "c" + std::to_string(i) + "c2c3c4c5c6c7c8c9cacbcccdcecf10",
        "--state", state.string(), "--seed", std::to_string(7 + i)}));
  }
  const std::string table = (dir / "dna-table.txt").string();
  {
    // when the controller is told to expect three ESCs,
    ChildProcess controller(
        controller_argv(dir / "c1", {"--duration", "10", "--dna-table", table, "--require-escs",
                                     "3", "--preflight-timeout", "8"}),
        (dir / "refused.out").string());
    const std::optional<int> code = controller.wait_for(40s);
    ASSERT_TRUE(code);
    const std::string out = test::read_text(dir / "refused.out");
    // it refuses to run, naming the missing one and the ones it saw (allocated by itself),
    EXPECT_EQ(*code, kPreflightFailed) << out;
    EXPECT_NE(out.find("hil-controller: error: preflight: ESC 2 is missing"), std::string::npos)
        << out;
    EXPECT_NE(out.find("ESC 0 (node "), std::string::npos) << out;
    EXPECT_NE(out.find("ESC 1 (node "), std::string::npos) << out;
    // and leaves nothing that looks like a run.
    EXPECT_FALSE(std::filesystem::exists(dir / "c1" / "controller.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "c1" / "controller-summary.json"));
  }
  // When it is told to expect the two that are there, it runs.
  ChildProcess controller(
      controller_argv(dir / "c2", {"--duration", "4", "--dna-table", table, "--require-escs", "2",
                                   "--preflight-timeout", "8"}),
      (dir / "ran.out").string());
  const std::optional<int> code = controller.wait_for(40s);
  ASSERT_TRUE(code);
  const std::string out = test::read_text(dir / "ran.out");
  EXPECT_EQ(*code, 0) << out;
  EXPECT_NE(out.find("preflight: 2 ESCs report"), std::string::npos) << out;
  const Json s = read_json(dir / "c2" / "controller-summary.json");
  EXPECT_TRUE(s["preflight"]["ok"].get<bool>()) << s.dump(2);
  EXPECT_EQ(s["preflight"]["escs"].size(), 2u) << s.dump(2);
  // Both ESCs are in the table, allocated by the controller.
  const std::string t = test::read_text(table);
  EXPECT_NE(t.find("c0c2c3c4c5c6c7c8c9cacbcccdcecf10"), std::string::npos) << t;
  EXPECT_NE(t.find("c1c2c3c4c5c6c7c8c9cacbcccdcecf10"), std::string::npos) << t;
}

}  // namespace
}  // namespace adrc::hil
