// hil-sim and scripts/plot_run.py as real processes (label `process`): help, errors and exit
// codes, the files of a run, the same bytes from two processes, the PNGs of the paper's figures.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "run_process.hpp"
#include "sim_test_support.hpp"

#ifndef ADRC_HIL_SIM_PATH
#error "ADRC_HIL_SIM_PATH must name the hil-sim executable"
#endif

namespace adrc::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using adrc::test::ProcessResult;

ProcessResult run(const std::string& command) {
  return adrc::test::run_process(command);
}

const std::string kHilSim = ADRC_HIL_SIM_PATH;

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

// A short run (shorter than the ESO's start) fails the scenario's claims: the tests about files
// and bytes drop them (`--set expect=[]`); those about verdicts keep them.
std::string hil_sim(const std::string& scenario, const std::filesystem::path& out,
                    const std::string& extra = "") {
  return kHilSim + " " + quoted(scenario) + " --out " + quoted(out.string()) + " --no-report " +
         extra;
}

const std::string kNoClaims = " --set 'expect=[]'";

TEST(HilSimProcess, HelpNamesTheArgumentsAndExitsZero) {
  const ProcessResult r = run(kHilSim + " --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"SCENARIO", "--out", "--set", "log.csv", "metrics.json"}) {
    EXPECT_THAT(r.out, HasSubstr(s));
  }
}

TEST(HilSimProcess, MissingOrUnknownArgumentsFail) {
  for (const std::string& args :
       std::vector<std::string>{"", test::scenario_file("paper"), "--bogus x --out /tmp/x"}) {
    const ProcessResult r = run(kHilSim + " " + args);
    EXPECT_NE(r.status, 0) << args << "\n" << r.out;
  }
}

TEST(HilSimProcess, BadScenarioGivesOneClearLineAndExitTwo) {
  const test::ScratchDir dir("proc-bad");
  const std::string file = (dir / "bad.yaml").string();
  test::write_file(file, "name: bad\nduration_s: 2\ncontroller:\n  law: {m1_Nm: 1}\n");
  const ProcessResult r = run(hil_sim(file, dir / "out"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "hil-sim: error: " + file +
                       ":4: controller.law: missing required key 'lambda_Nm_s_rad'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing written
  const ProcessResult missing = run(hil_sim((dir / "none.yaml").string(), dir / "out"));
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.out, HasSubstr("none.yaml: cannot open the scenario file"));
  const ProcessResult bad_set =
      run(hil_sim(test::scenario_file("paper"), dir / "out", "--set duration_s=0"));
  EXPECT_EQ(bad_set.status, 2);
  EXPECT_THAT(bad_set.out, HasSubstr("duration_s = 0 s is out of range; allowed: (0, 86400] s"));
}

TEST(HilSimProcess, UnwritableOutputDirectoryExitsOne) {
  const test::ScratchDir dir("proc-unwritable");
  test::write_file(dir / "file", "x");  // a file where a directory should go
  const ProcessResult r = run(hil_sim(test::scenario_file("paper"), dir / "file" / "out",
                                      "--set duration_s=0.1 --set settle_time_s=0"));
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("hil-sim: error:"));
}

TEST(HilSimProcess, ARunWritesTheLogTheMetricsAndTheScenario) {
  const test::ScratchDir dir("proc-run");
  const ProcessResult r = run(hil_sim(test::scenario_file("paper"), dir / "run",
                                      "--set duration_s=0.5 --set settle_time_s=0.1" + kNoClaims));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("500 steps at 1000 Hz"));
  EXPECT_THAT(r.out, HasSubstr("real-time factor"));
  EXPECT_THAT(r.out, HasSubstr("max |q~_v|"));
  // log.csv: the header and one row per control step
  const std::string log = test::read_file(dir / "run" / "log.csv");
  EXPECT_EQ(log.rfind("t[s],q_WB.w[1],", 0), 0u);
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 501);
  // metrics.json: the scenario and the metrics
  const auto j = nlohmann::json::parse(test::read_file(dir / "run" / "metrics.json"));
  EXPECT_EQ(j["scenario"], "paper");
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["metrics"]["samples"], 500);
  EXPECT_EQ(j["metrics"]["gamma_bar_Nm"].size(), 3u);
  // scenario.yaml: the effective scenario, which runs again to the same log
  const std::string effective = (dir / "run" / "scenario.yaml").string();
  EXPECT_THAT(test::read_file(effective), HasSubstr("duration_s: 0.5"));
  ASSERT_EQ(run(hil_sim(effective, dir / "again", "--quiet")).status, 0);
  EXPECT_EQ(test::read_file(dir / "again" / "log.csv"), log);
}

TEST(HilSimProcess, TwoProcessesWriteTheSameBytes) {
  const test::ScratchDir dir("proc-det");
  for (const char* name : {"paper", "gust-noisy-imu"}) {
    for (const char* run_dir : {"a", "b"}) {
      ASSERT_EQ(run(hil_sim(test::scenario_file(name), dir / name / run_dir,
                            "--quiet --set duration_s=1 --set settle_time_s=0.5" + kNoClaims))
                    .status,
                0);
    }
    for (const char* file : {"log.csv", "metrics.json"}) {
      EXPECT_EQ(test::read_file(dir / name / "a" / file), test::read_file(dir / name / "b" / file))
          << name << " " << file;
    }
  }
}

TEST(PlotRunProcess, WritesThePapersFiguresAsPngs) {
  // Given a short run of the paper's scenario
  const test::ScratchDir dir("proc-plot");
  ASSERT_EQ(run(hil_sim(test::scenario_file("paper"), dir.path(),
                        "--quiet --set duration_s=1 --set settle_time_s=0.5" + kNoClaims))
                .status,
            0);
  // When plot_run.py plots it
  const std::string script = (test::source_dir() / "scripts" / "plot_run.py").string();
  const ProcessResult r = run(std::string(ADRC_PYTHON) + " " + quoted(script) + " " +
                              quoted(dir.path().string()) + " --dpi 50");
  ASSERT_EQ(r.status, 0) << r.out;
  // Then Figs. 4 to 10 are there, as PNG files with something in them
  for (const char* png : {"fig04_disturbance.png", "fig05_estimation_error.png",
                          "fig06_angular_velocity.png", "fig07_rate_error.png",
                          "fig08_attitude.png", "fig09_torque.png", "fig10_attitude_error.png"}) {
    SCOPED_TRACE(png);
    const std::filesystem::path path = dir / png;
    ASSERT_TRUE(std::filesystem::exists(path));
    EXPECT_THAT(r.out, HasSubstr(path.string()));
    const std::string bytes = test::read_file(path);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_GT(bytes.size(), 5000u);
  }
  // And a directory without a log is a clear error
  const test::ScratchDir empty("proc-plot-empty");
  const ProcessResult e =
      run(std::string(ADRC_PYTHON) + " " + quoted(script) + " " + quoted(empty.path().string()));
  EXPECT_EQ(e.status, 2);
  EXPECT_THAT(e.out, HasSubstr("log.csv not found"));
}

}  // namespace
}  // namespace adrc::sim

namespace adrc::sim {
namespace {

std::string check_junit(const std::filesystem::path& file) {
  const std::string script = (test::source_dir() / "tests" / "verdict" / "check_junit.py").string();
  const ProcessResult r = adrc::test::run_process(std::string(ADRC_PYTHON) + " " + quoted(script) +
                                                  " " + quoted(file.string()));
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

TEST(HilSimVerdict, ThePapersRunPassesItsClaimsAndSaysSoEverywhere) {
  // Given the paper's scenario as shipped, when hil-sim runs it
  const test::ScratchDir dir("verdict-pass");
  const ProcessResult r = run(hil_sim(test::scenario_file("paper"), dir / "run"));
  // Then it exits 0 and prints the verdict table
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("criterion"));
  EXPECT_THAT(r.out, HasSubstr("attitude error"));
  EXPECT_THAT(r.out, HasSubstr("0.03305 (z)"));
  EXPECT_THAT(r.out, HasSubstr("verdict: pass (5 passed, 0 failed, 5 not applicable)"));
  // metrics.json has the verdict, junit.xml one case per criterion (the bus ones skipped)
  const auto j = nlohmann::json::parse(test::read_file(dir / "run" / "metrics.json"));
  EXPECT_EQ(j["verdict"]["status"], "pass");
  EXPECT_EQ(j["verdict"]["criteria"].size(), 10u);
  const std::string cases = check_junit(dir / "run" / "junit.xml");
  EXPECT_THAT(cases, HasSubstr("tests=10 failures=0 errors=0 skipped=5"));
  EXPECT_THAT(cases, HasSubstr("skipped: no failsafe: not applicable: an offline run has no bus"));
}

TEST(HilSimVerdict, AFailedCriterionExitsThreeWithValueAndThresholdInJunit) {
  const test::ScratchDir dir("verdict-fail");
  const ProcessResult r =
      run(hil_sim(test::scenario_file("paper"), dir / "run", "--set 'expect[2].max=0.02'"));
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("FAIL"));
  EXPECT_THAT(r.out, HasSubstr("verdict: fail (4 passed, 1 failed, 5 not applicable)"));
  const auto j = nlohmann::json::parse(test::read_file(dir / "run" / "metrics.json"));
  EXPECT_EQ(j["verdict"]["status"], "fail");
  EXPECT_EQ(j["verdict"]["criteria"][3]["outcome"], "fail");
  EXPECT_EQ(j["verdict"]["criteria"][3]["value_axis"], "z");
  EXPECT_THAT(check_junit(dir / "run" / "junit.xml"),
              HasSubstr("failure: attitude error: q_err_v.max = 0.0330537 (z) > max 0.02"));
  // The log and the scenario are still written: the run did complete.
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "log.csv"));
}

TEST(HilSimVerdict, ARunThatFailsLeavesAnErrorNotAStaleResult) {
  // Given the results of an earlier, passing run in the folder
  const test::ScratchDir dir("verdict-error");
  ASSERT_EQ(run(hil_sim(test::scenario_file("paper"), dir.path(),
                        "--quiet --set duration_s=0.2 --set settle_time_s=0" + kNoClaims))
                .status,
            0);
  test::write_file(dir / "report.html", "<html>old</html>");
  // When the next run cannot write its log (log.csv is a directory now)
  std::filesystem::remove(dir / "log.csv");
  std::filesystem::create_directories(dir / "log.csv");
  const ProcessResult r = run(hil_sim(test::scenario_file("paper"), dir.path(), "--quiet"));
  // Then it fails with status 1, no metrics.json or report.html survive, junit.xml is an error
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("hil-sim: error:"));
  EXPECT_FALSE(std::filesystem::exists(dir / "metrics.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
  EXPECT_THAT(check_junit(dir / "junit.xml"), HasSubstr("tests=1 failures=0 errors=1"));
}

TEST(HilSimVerdict, BadCriteriaAreRejectedBeforeTheRunWithExitTwo) {
  const test::ScratchDir dir("verdict-bad");
  const std::string file = (dir / "bad.yaml").string();
  test::write_file(file, "name: bad\nduration_s: 2\nexpect:\n  - {metric: q_err_v.max, axis: w, "
                         "max: 0.1}\n  - {metric: nothing, max: 1}\n");
  const ProcessResult r = run(hil_sim(file, dir / "out"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "hil-sim: error: " + file + ":4: expect[0].axis: 'w' is not one of: x, y, z, "
                                               "all\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace adrc::sim

namespace adrc::sim {
namespace {

TEST(HilSimProgress, OnATerminalOnlyAndNotWithQuiet) {
  const test::ScratchDir dir("progress");
  const std::string cmd =
      hil_sim(test::scenario_file("paper"), dir / "run", "--set duration_s=2 --set settle_time_s=1" + kNoClaims);
  // Not a terminal (a pipe): no progress line.
  const ProcessResult piped = run(cmd);
  ASSERT_EQ(piped.status, 0) << piped.out;
  EXPECT_THAT(piped.out, Not(HasSubstr("s simulated (")));
  // A terminal (script(1) gives the program a pseudo-terminal): the line, ending at 100 %.
  const ProcessResult tty = run("script -qec \"" + cmd + "\" /dev/null");
  ASSERT_EQ(tty.status, 0) << tty.out;
  EXPECT_THAT(tty.out, HasSubstr("t 2.0 / 2.0 s simulated (100 %)"));
  EXPECT_THAT(tty.out, HasSubstr("x real time, controller faults 0"));
  // --quiet on a terminal: nothing at all.
  const ProcessResult quiet = run("script -qec \"" + cmd + " --quiet\" /dev/null");
  ASSERT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out, "");
}

}  // namespace
}  // namespace adrc::sim
