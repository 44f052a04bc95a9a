// hil-controller and hil-plant's DDS options without a bus (labels dds, process): a DDS failure at
// start-up is a clear error naming the domain and the configuration and pointing to --no-dds,
// before anything touches the bus; --no-dds starts no participant (the bus error comes instead);
// bad DDS options are refused with their value (exit 2); --help lists them and no test-only option.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dds_test_support.hpp"

namespace {

using namespace std::chrono_literals;

const std::vector<std::string> kPrograms = {HIL_CONTROLLER_EXE, HIL_PLANT_EXE};

std::vector<std::string> argv_of(const std::string& exe, const std::vector<std::string>& more) {
  std::vector<std::string> a = {exe,     ADRC_SOURCE_DIR "/scenarios/paper.yaml",
                                "--can", "adrcnone0",
                                "--log", adrc::test::temp_path("dds-usage")};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// The log folder the programs create before they fail, removed after each test.
class HilDdsUsage : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove_all(adrc::test::temp_path("dds-usage")); }
};

// A Cyclone configuration that cannot start: an interface that does not exist.
class BadDdsConfig {
 public:
  BadDdsConfig() : old_(getenv("CYCLONEDDS_URI") ? getenv("CYCLONEDDS_URI") : "") {
    setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"adrcnoif0\"/>"
           "</Interfaces></General></Domain></CycloneDDS>",
           1);
  }
  ~BadDdsConfig() { setenv("CYCLONEDDS_URI", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST_F(HilDdsUsage, ADdsFailureAtStartUpIsAClearErrorBeforeTheBus) {
  const BadDdsConfig bad;
  for (const std::string& exe : kPrograms) {
    const adrc::test::RunResult r = adrc::test::run(argv_of(exe, {}), 60s);
    EXPECT_EQ(r.exit_code, 1) << exe << ": " << r.err;
    EXPECT_NE(r.err.find("error: DDS: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("CYCLONEDDS_URI="), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--no-dds runs without it"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("adrcnone0"), std::string::npos) << "the bus came first: " << r.err;
    // With --no-dds there is no participant: the same run fails on the bus instead.
    const adrc::test::RunResult n = adrc::test::run(argv_of(exe, {"--no-dds"}), 60s);
    EXPECT_EQ(n.exit_code, 1) << exe << ": " << n.err;
    EXPECT_EQ(n.err.find("DDS"), std::string::npos) << n.err;
    EXPECT_NE(n.err.find("adrcnone0"), std::string::npos) << n.err;
  }
}

TEST_F(HilDdsUsage, BadDdsOptionsAreRefusedWithTheirValue) {
  struct Case {
    std::vector<std::string> args;
    std::string text;
  };
  const std::vector<Case> cases = {
      {{"--telemetry-queue", "1000"}, "--telemetry-queue = 1000"},
      {{"--telemetry-queue", "8"}, "--telemetry-queue = 8"},
      {{"--topic-prefix", "bad prefix"}, "bad prefix"},
  };
  for (const std::string& exe : kPrograms) {
    for (const Case& c : cases) {
      const adrc::test::RunResult r = adrc::test::run(argv_of(exe, c.args), 60s);
      EXPECT_EQ(r.exit_code, 2) << exe << " " << c.text << ": " << r.err;
      EXPECT_NE(r.err.find(c.text), std::string::npos) << r.err;
    }
    if (exe == HIL_CONTROLLER_EXE) {  // the reference limits: the controller's only
      const adrc::test::RunResult r =
          adrc::test::run(argv_of(exe, {"--reference-max-rate", "-1"}), 60s);
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_NE(r.err.find("max_rate_rad_s"), std::string::npos) << r.err;
      EXPECT_NE(adrc::test::run(argv_of(exe, {"--reference-max-tilt-deg", "200"}), 60s).exit_code,
                0);
    } else {
      EXPECT_NE(adrc::test::run(argv_of(exe, {"--reference-max-rate", "1"}), 60s).exit_code, 0)
          << "hil-plant takes no references";
    }
    // Out of CLI11's ranges: usage errors, exit 2 like every other bad option (not CLI11's own
    // codes).
    for (const std::vector<std::string>& a : std::vector<std::vector<std::string>>{
             {"--telemetry-decimation", "0"}, {"--domain", "231"}, {"--vehicle-id", "70000"}}) {
      const adrc::test::RunResult r = adrc::test::run(argv_of(exe, a), 60s);
      EXPECT_EQ(r.exit_code, 2) << exe << " " << a[0] << ": " << r.err;
    }
  }
}

TEST_F(HilDdsUsage, HelpListsTheDdsOptions) {
  for (const std::string& exe : kPrograms) {
    const adrc::test::RunResult r = adrc::test::run({exe, "--help"}, 30s);
    EXPECT_EQ(r.exit_code, 0);
    for (const char* opt : {"--no-dds", "--domain", "--topic-prefix", "--vehicle-id",
                            "--telemetry-decimation", "--telemetry-queue"})
      EXPECT_NE(r.out.find(opt), std::string::npos) << exe << " " << opt;
    // The stalled-writer test uses a test program with a seam (tests/hil/bridge), not an option.
    for (const char* opt : {"stall", "TEST ONLY"})
      EXPECT_EQ(r.out.find(opt), std::string::npos) << exe << " " << opt;
    EXPECT_EQ(r.out.find("--reference-max-tilt-deg") != std::string::npos,
              exe == HIL_CONTROLLER_EXE)
        << exe;
  }
}

}  // namespace
