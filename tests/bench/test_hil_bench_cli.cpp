// can_echo and can_rtt command lines without a bus: help, bad values, a missing interface.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace {

using adrc::test::run_command;

const std::string kEcho = ADRC_CAN_ECHO_PATH;
const std::string kRtt = ADRC_CAN_RTT_PATH;

TEST(HilBenchCli, HelpExitsZero) {
  EXPECT_EQ(run_command({kEcho, "-h"}), 0);
  EXPECT_EQ(run_command({kRtt, "--help"}), 0);
}

TEST(HilBenchCli, CanEchoRejectsBadUsageWithStatus2) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"-p", "100"},
                                               {"-p", "-1"},
                                               {"-p", "x"},
                                               {"-n", "1e3"},
                                               {"-t", "-5"},
                                               {"-z"},
                                               {"stray"}}) {
    std::vector<std::string> argv{kEcho};
    argv.insert(argv.end(), args.begin(), args.end());
    EXPECT_EQ(run_command(argv), 2) << args.front();
  }
}

TEST(HilBenchCli, CanRttRejectsValuesOutOfRange) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"-r", "0"},
                                               {"-r", "1e6"},
                                               {"--answer", "esc"},
                                               {"-p", "100"},
                                               {"--timeout-ms", "0"},
                                               {"-D", "0"},
                                               {"--bogus"}}) {
    std::vector<std::string> argv{kRtt};
    argv.insert(argv.end(), args.begin(), args.end());
    const int status = run_command(argv);
    EXPECT_NE(status, 0) << args.front();
    EXPECT_NE(status, 3) << args.front();  // a usage error, not "nothing measured"
  }
}

// No such interface (or no SocketCAN at all): status 1, before anything is sent.
TEST(HilBenchCli, MissingInterfaceIsAnErrorWithStatus1) {
  EXPECT_EQ(run_command({kEcho, "-i", "nosuchcan9"}), 1);
  EXPECT_EQ(run_command({kRtt, "-i", "nosuchcan9", "-n", "5"}), 1);
}

}  // namespace
