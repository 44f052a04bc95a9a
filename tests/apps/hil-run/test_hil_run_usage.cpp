// hil-run without a bus (label process): --help, bad arguments, a missing interface.
#include <gtest/gtest.h>

#include <csignal>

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
}

}  // namespace
}  // namespace adrc::hil
