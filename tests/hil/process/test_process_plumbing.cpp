// The processes' plumbing (hil/process/shutdown.hpp, hil/process/child_process.hpp): the blocked
// stop signals are taken by wait(); a child's exit code, signal and output.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/process/child_process.hpp"
#include "hil/process/shutdown.hpp"

namespace adrc::hil {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("adrc-hil-unit-" + std::to_string(::getpid()) + "-" + name);
}

TEST(ShutdownSignals, BlockedSignalsAreTakenByWait) {
  ShutdownSignals signals;
  EXPECT_FALSE(signals.wait(std::chrono::milliseconds(10)));
  for (int s : {SIGTERM, SIGINT, SIGHUP}) {
    ::kill(::getpid(), s);  // blocked: pending, not delivered
    const std::optional<int> got = signals.wait(std::chrono::milliseconds(1000));
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, s);
  }
  EXPECT_STREQ(ShutdownSignals::name(SIGTERM), "SIGTERM");
}

TEST(ChildProcess, ExitCodesSignalsOutputAndAMissingProgram) {
  const auto out = temp_file("child.log");
  {
    ChildProcess p({"/bin/sh", "-c", "echo to-out; echo to-err >&2; exit 3"}, out.string());
    EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 3);
  }
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("to-out"), std::string::npos);
  EXPECT_NE(text.str().find("to-err"), std::string::npos);
  EXPECT_EQ(tail_lines(out.string(), 1), "to-err\n");
  {
    // The launcher blocks SIGTERM; the child must not inherit that.
    ShutdownSignals blocked;
    ChildProcess p({"/bin/sleep", "30"}, out.string());
    EXPECT_FALSE(p.wait_for(std::chrono::milliseconds(50)));
    p.signal(SIGTERM);
    EXPECT_EQ(p.wait_for(std::chrono::seconds(10)), 128 + SIGTERM);
  }
  EXPECT_THROW(ChildProcess({"/nonexistent/program"}, out.string()), std::runtime_error);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace adrc::hil
