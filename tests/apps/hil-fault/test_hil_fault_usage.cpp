// hil-fault's command line without a bus: help, every kind of bad usage (exit 2 and one line
// that says what is wrong), a bad plan named by file, line and path, and --check, whose output
// is a plan that reads back to the same plan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_process.hpp"
#include "sim/fault_plan_yaml.hpp"

namespace {

using adrc::test::run_process;
using ::testing::HasSubstr;

const std::string kExe = HIL_FAULT_EXE;
const std::string kPlans = std::string(ADRC_SOURCE_DIR) + "/scenarios/faults/";

TEST(HilFaultUsage, HelpSaysWhatItDoesAndExitsZero) {
  const auto r = run_process(kExe + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.out, HasSubstr("CONTROLLER_IFACE PLANT_IFACE"));
  EXPECT_THAT(r.out, HasSubstr("docs/faults.md"));
  for (const char* option : {"--config", "--rule", "--seed", "--summary", "--duration",
                             "--time-zero", "--check", "--section", "--fd", "--priority"}) {
    EXPECT_THAT(r.out, HasSubstr(option));
  }
}

TEST(HilFaultUsage, BadUsageExitsTwoWithOneClearLine) {
  struct Case {
    std::string args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"", "CONTROLLER_IFACE is required"},
      {"vcan0", "PLANT_IFACE is required"},
      {"vcan0 vcan0", "both 'vcan0'"},
      {"vcan0 vcan1 --duration -5", "--duration: '-5' is not a number in [0, 1e+07]"},
      {"vcan0 vcan1 --duration nan", "'nan' is not a number"},
      {"vcan0 vcan1 --progress inf", "'inf' is not a number"},
      {"vcan0 vcan1 --fd maybe", "--fd"},
      {"vcan0 vcan1 --time-zero later", "--time-zero"},
      {"vcan0 vcan1 --priority 100", "--priority"},
      {"vcan0 vcan1 --seed -1", "--seed"},
      {"vcan0 vcan1 --bogus", "--bogus"},
      {"vcan0 vcan1 --section faults", "--section needs --config FILE"},
      {"vcan0 vcan1 --config /nonexistent.yaml", "/nonexistent.yaml: cannot read the fault plan: no such file"},
      {"vcan0 vcan1 --config /dev/zero", "not a regular file"},
      {"vcan0 vcan1 --rule '{drop: {probability: 2}}'",
       "--rule 1:1: drop.probability = 2 is not allowed (allowed: [0, 1])"},
      {"vcan0 vcan1 --rule '{dorp: {}}'", "unknown key 'dorp'"},
      {"vcan0 vcan1 --config " + kPlans + "lossy-imu.yaml --section faults", "no 'faults' section"},
  };
  for (const Case& c : cases) {
    const auto r = run_process(kExe + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.says)) << c.args;
    EXPECT_THAT(r.out, HasSubstr("hil-fault: ")) << c.args;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << "\n" << r.out;
  }
}

TEST(HilFaultUsage, ABadPlanFileIsNamedByLineAndPath) {
  const std::string file = testing::TempDir() + "/bad-plan.yaml";
  std::ofstream(file) << "rules:\n  - direction: to_plant\n    delay: {delay_s: 20}\n";
  const auto r = run_process(kExe + " vcan0 vcan1 --config " + file);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.out, HasSubstr(file + ":3: rules[0].delay.delay_s = 20 is not allowed (allowed: "
                                      "[0, 10] s)"));
}

TEST(HilFaultUsage, CheckPrintsThePlanAndItReadsBackTheSame) {
  for (const char* name : {"every-fault", "lossy-imu"}) {
    const std::string file = kPlans + name + ".yaml";
    const auto r = run_process(kExe + " vcan0 vcan1 --config " + file + " --seed 99 --check");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["seed"], 99);
    // JSON is YAML: the printed plan is a plan file.
    const adrc::fault::FaultPlan again = adrc::sim::parse_fault_plan(r.out, "check output");
    adrc::fault::FaultPlan original = adrc::sim::load_fault_plan(file);
    original.seed = 99;
    ASSERT_EQ(again.rules.size(), original.rules.size());
    EXPECT_EQ(again.seed, original.seed);
    // And the plan read back prints the same text: nothing was lost on the way.
    const std::string twice = testing::TempDir() + "/plan-twice.json";
    std::ofstream(twice) << r.out;
    const auto r2 = run_process(kExe + " vcan0 vcan1 --config " + twice + " --check");
    ASSERT_EQ(r2.status, 0) << r2.out;
    EXPECT_EQ(r2.out, r.out) << name;
  }
  const auto cli = run_process(kExe +
                               " vcan0 vcan1 --rule '{direction: to_plant, match: {id: 0x0C0}, "
                               "drop: {probability: 0.25}}' --check");
  ASSERT_EQ(cli.status, 0) << cli.out;
  const auto j = nlohmann::json::parse(cli.out);
  ASSERT_EQ(j["rules"].size(), 1u);
  EXPECT_EQ(j["rules"][0]["direction"], "to_plant");
  EXPECT_EQ(j["rules"][0]["match"]["id"], 0x0C0);
  EXPECT_EQ(j["rules"][0]["drop"]["probability"], 0.25);
}

TEST(HilFaultUsage, WithoutTheBusItFailsWithASummaryThatSaysSo) {
  // On a host without these interfaces (or without SocketCAN), the start fails: exit 1, and the
  // summary file says "error", never something that looks like a run.
  const std::string summary = testing::TempDir() + "/no-bus-summary.json";
  std::filesystem::remove(summary);
  const auto r = run_process(kExe + " adrcnone0 adrcnone1 --summary " + summary);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("hil-fault: error: "));
  std::ifstream in(summary);
  ASSERT_TRUE(in) << "no summary written";
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "error");
  EXPECT_FALSE(j["error"].get<std::string>().empty());
}

}  // namespace
