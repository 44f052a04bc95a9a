// hil-run without a bus (label process): --help, bad arguments, a missing interface.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process_support.hpp"

namespace adrc::hil {
namespace {

int run(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  ChildProcess p(argv, log.string());
  const std::optional<int> code = p.wait_for(std::chrono::seconds(60));
  if (!code) {
    p.signal(SIGKILL);
    p.wait_for(std::chrono::seconds(5));
    ADD_FAILURE() << argv[0] << " did not finish";
    return -1;
  }
  return *code;
}

TEST(HilRunUsage, HelpBadArgumentsAndAMissingInterface) {
  const test::ScratchDir dir("usage");
  EXPECT_EQ(run({HIL_RUN_EXE, "--help"}, dir / "help.log"), 0);
  EXPECT_NE(test::read_text(dir / "help.log").find("--mode"), std::string::npos);
  EXPECT_EQ(run({"/usr/bin/env", std::string("ADRC_BUILD_DIR=") + ADRC_BINARY_DIR, "bash",
                 test::source_dir() + "/scripts/hil", "--help"},
                dir / "script-help.log"),
            0);
  EXPECT_NE(test::read_text(dir / "script-help.log").find("scripts/vcan-sandbox -- scripts/hil"),
            std::string::npos);
  EXPECT_NE(test::read_text(dir / "script-help.log").find("--controller-arg"), std::string::npos);
  EXPECT_NE(run({HIL_RUN_EXE, test::scenario_file("paper"), "--mode", "fast"}, dir / "mode.log"),
            0);
  EXPECT_EQ(run({HIL_RUN_EXE, (dir / "none.yaml").string(), "--out", (dir / "x").string()},
                dir / "none.log"),
            2);
  EXPECT_NE(test::read_text(dir / "none.log").find("none.yaml"), std::string::npos);
  // An interface that does not exist: status 1, and the program that failed first says why
  // with the socket's message (hil-run then stops the other one, which may still be starting its
  // DDS participant and so never reach the bus).
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--can", "nosuchcan0", "--out",
                 (dir / "run").string(), "--set", "duration_s=6"},
                dir / "nosuch.log"),
            1);
  const std::string plant_log = test::read_text(dir / "run" / "plant.log");
  const std::string controller_log = test::read_text(dir / "run" / "controller.log");
  const bool plant_said = plant_log.find("hil-plant: error:") != std::string::npos;
  const bool controller_said = controller_log.find("hil-controller: error:") != std::string::npos;
  EXPECT_TRUE(plant_said || controller_said) << plant_log << controller_log;
  EXPECT_NE((plant_said ? plant_log : controller_log).find("nosuchcan0"), std::string::npos)
      << plant_log << controller_log;
  EXPECT_NE(test::read_text(dir / "nosuch.log").find("exited with status 1"), std::string::npos)
      << test::read_text(dir / "nosuch.log");
  // What the failed run leaves says it failed (issue 12, 3): junit.xml an <error>, metrics.json
  // not completed.
  const std::string junit = test::read_text(dir / "run" / "junit.xml");
  EXPECT_TRUE(junit.find("<error") != std::string::npos ||
              junit.find("<failure") != std::string::npos)
      << junit;
  const nlohmann::json m = nlohmann::json::parse(test::read_text(dir / "run" / "metrics.json"));
  EXPECT_FALSE(m["verdict"]["completed"].get<bool>()) << m.dump();
  EXPECT_NE(m["verdict"]["status"].get<std::string>(), "pass") << m.dump();
}

// Issue 12, 3: a run folder is new or emptied with --force; a stale one is refused (status 2) and
// left as it is.
TEST(HilRunUsage, ANonEmptyRunFolderIsRefusedUnlessForced) {
  const test::ScratchDir dir("stale");
  std::filesystem::create_directories(dir / "old");
  { std::ofstream(dir / "old" / "controller.csv") << "stale\n"; }
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--can", "nosuchcan0", "--out",
                 (dir / "old").string(), "--set", "duration_s=6"},
                dir / "refused.log"),
            2);
  const std::string refused = test::read_text(dir / "refused.log");
  EXPECT_NE(refused.find("is not empty"), std::string::npos) << refused;
  EXPECT_NE(refused.find("--force"), std::string::npos) << refused;
  EXPECT_EQ(test::read_text(dir / "old" / "controller.csv"), "stale\n");
  // With --force the folder is emptied first: the stale log is gone whatever the run does.
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--can", "nosuchcan0", "--out",
                 (dir / "old").string(), "--set", "duration_s=6", "--force"},
                dir / "forced.log"),
            1);
  const std::filesystem::path old_log = dir / "old" / "controller.csv";
  EXPECT_TRUE(!std::filesystem::exists(old_log) ||
              test::read_text(old_log).find("stale") == std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "old" / "junit.xml"));
  // A file in the way is not a folder.
  { std::ofstream(dir / "file") << "x"; }
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--out", (dir / "file").string()},
                dir / "file.log"),
            2);
  EXPECT_NE(test::read_text(dir / "file.log").find("is not a folder"), std::string::npos);
}

// Issue 12, 7: bad option values exit 2 with a message, never become the default; a folder or a
// device as the scenario is read bounded and named.
TEST(HilRunUsage, BadTimeoutsAndScenariosThatAreNotFilesExitTwo) {
  const test::ScratchDir dir("bad-values");
  for (const char* t : {"-5", "nan", "0", "inf", "abc"}) {
    EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--timeout", t, "--out",
                   (dir / "t").string()},
                  dir / "timeout.log"),
              2)
        << t;
    EXPECT_NE(test::read_text(dir / "timeout.log").find("--timeout"), std::string::npos) << t;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "t"));  // nothing was started
  EXPECT_EQ(run({HIL_RUN_EXE, "/tmp", "--out", (dir / "d").string()}, dir / "dir.log"), 2);
  EXPECT_NE(test::read_text(dir / "dir.log").find("is a folder"), std::string::npos);
  EXPECT_EQ(run({HIL_RUN_EXE, "/dev/zero", "--out", (dir / "z").string()}, dir / "zero.log"), 2);
  EXPECT_NE(test::read_text(dir / "zero.log").find("larger than 1 MiB"), std::string::npos);
  EXPECT_EQ(run({HIL_RUN_EXE, test::scenario_file("paper"), "--no-such-option"}, dir / "o.log"),
            2);
}

}  // namespace
}  // namespace adrc::hil
