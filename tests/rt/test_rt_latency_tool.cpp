// The rt-latency program as a real process (label `process`): its output line, its errors, and
// its fallback when run unprivileged (setpriv to nobody, RLIMIT_RTPRIO 0, RLIMIT_MEMLOCK 64 KiB).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <regex>
#include <string>

#include "run_process.hpp"

#ifndef ADRC_RT_LATENCY_PATH
#error "ADRC_RT_LATENCY_PATH must name the rt-latency executable"
#endif

namespace {

using adrc::test::ProcessResult;

ProcessResult run(const std::string& command) {
  return adrc::test::run_process(command);
}

const std::string kTool = ADRC_RT_LATENCY_PATH;

// T: 0 (tid) P:80 I:1000 C: 200 Min: 3 Act: 5 Avg: 4 Max: 52 P50: 4 P99: 10 P99.9: 30 ...
const std::regex kLine(
    R"(T: 0 \(\s*\d+\) P:\s*(\d+) I:(\d+) C:\s*(\d+) Min:\s*(\d+) Act:\s*(\d+) Avg:\s*(\d+) )"
    R"(Max:\s*(\d+) P50:\s*(\d+) P99:\s*(\d+) P99.9:\s*(\d+) Overruns:\s*(\d+) Skipped:\s*(\d+))");

TEST(RtLatencyTool, HelpExplainsTheComparisonWithCyclictest) {
  const ProcessResult r = run(kTool + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("cyclictest -q"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--interval"), std::string::npos);
}

TEST(RtLatencyTool, RejectsOutOfRangeArguments) {
  for (const char* args : {"-p 120", "-i 0", "-D -1", "--bogus"}) {
    const ProcessResult r = run(kTool + " " + args);
    EXPECT_NE(r.status, 0) << args << "\n" << r.out;
  }
}

TEST(RtLatencyTool, PrintsOneCyclictestStyleLineWithOrderedPercentiles) {
  for (const char* interval : {"500", "2000"}) {
    const ProcessResult r =
        run(kTool + " -q -p 0 --no-mlock --no-dma-latency -l 150 -i " + interval);
    ASSERT_EQ(r.status, 0) << r.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.out, m, kLine)) << r.out;
    EXPECT_EQ(m[1].str(), "0");
    EXPECT_EQ(m[2].str(), interval);
    EXPECT_EQ(m[3].str(), "150");
    const long min = std::stol(m[4]), avg = std::stol(m[6]), max = std::stol(m[7]);
    const long p50 = std::stol(m[8]), p99 = std::stol(m[9]), p999 = std::stol(m[10]);
    EXPECT_LE(min, p50);
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, p999);
    EXPECT_LE(p999, max);
    EXPECT_LE(min, avg);
    EXPECT_LE(avg, max);
    // The start-up report is there too, once.
    EXPECT_NE(r.out.find("rt thread 'rt-latency': running SCHED_OTHER"), std::string::npos);
  }
}

TEST(RtLatencyTool, UnprivilegedRunFallsBackAndSaysWhat) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to switch to nobody";
  if (run("command -v setpriv && command -v prlimit").status != 0) GTEST_SKIP() << "no setpriv";
  const std::string drop =
      "prlimit --rtprio=0 --memlock=65536 -- setpriv --reuid=65534 --regid=65534 --clear-groups "
      "--inh-caps=-all -- ";
  const ProcessResult r = run(drop + kTool + " -q -p 80 -i 1000 -l 50");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("WARNING: real-time setup incomplete, running anyway on SCHED_OTHER; "
                       "refused: SCHED_FIFO priority 80 (pthread_setschedparam: Operation not "
                       "permitted)"),
            std::string::npos)
      << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, kLine)) << r.out;
  EXPECT_EQ(m[1].str(), "0");  // the priority it really ran with
  EXPECT_EQ(m[3].str(), "50");
  // With --require-rt the same refusal is an error.
  const ProcessResult strict = run(drop + kTool + " -q -p 80 -l 10 --require-rt");
  EXPECT_EQ(strict.status, 2) << strict.out;
  EXPECT_NE(strict.out.find("--require-rt"), std::string::npos) << strict.out;
}

}  // namespace
