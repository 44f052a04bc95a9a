// The processes' plumbing (hil/process/child_process.hpp): a child's exit code, signal and output,
// and a clean signal mask in the child of a process that blocks the stop signals.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/process/child_process.hpp"
#include "rt/stop_signals.hpp"

namespace adrc::hil {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("adrc-hil-unit-" + std::to_string(::getpid()) + "-" + name);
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
    rt::StopSignals blocked;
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
