// The launcher with both real processes on a vcan bus (labels vcan, process):
//   lockstep: scenarios/paper.yaml meets the offline test's thresholds (tests/sim), its records
//             equal the in-memory loopback's (so the bus and the timing change nothing), and it
//             matches hil-sim within the wire's quantisation bound (docs/hil.md);
//   realtime: 20 s at the rate the sandbox sustains (250 Hz), torque and esc actuation: the
//             attitude converges (max |q~_v| <= 0.1 after 5 s), no heap allocation in either RT
//             loop after its warm-up, no failsafe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "hil/log/csv.hpp"
#include "hil/node/loopback.hpp"
#include "hil/node/wire_bound.hpp"
#include "hil/process/scenario_nodes.hpp"
#include "process_support.hpp"
#include "sim/log_row.hpp"
#include "sim/scenario.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;

int run(const std::vector<std::string>& argv, const std::filesystem::path& log,
        std::chrono::seconds timeout) {
  return test::run_to_exit(argv, log, timeout);
}

using test::read_json;

std::vector<std::string> launcher(const std::string& scenario, const std::string& iface,
                                  const std::filesystem::path& out,
                                  const std::vector<std::string>& more) {
  std::vector<std::string> a = {HIL_RUN_EXE, scenario, "--can", iface, "--out", out.string()};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

double angle(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs(a.dot(b))));
}

struct Divergence {
  double attitude_rad = 0.0;
  double rate_rad_s = 0.0;
  std::size_t rows = 0;
};

// Row by row (the same t), true attitude and rate.
Divergence compare_logs(const std::filesystem::path& a, const std::filesystem::path& b) {
  const CsvTable ta = CsvTable::read(a.string());
  const CsvTable tb = CsvTable::read(b.string());
  const auto col = [](const CsvTable& t, const char* name) {
    const long c = t.column(name);
    if (c < 0) throw std::runtime_error(t.source() + ": no column " + name);
    return static_cast<std::size_t>(c);
  };
  const auto num = [](const CsvTable& t, std::size_t r, std::size_t c) {
    return std::stod(std::string(t.cell(r, c)));
  };
  const char* q[] = {"q_WB.w[1]", "q_WB.x[1]", "q_WB.y[1]", "q_WB.z[1]"};
  const char* w[] = {"w_WB_B.x[rad/s]", "w_WB_B.y[rad/s]", "w_WB_B.z[rad/s]"};
  Divergence d;
  d.rows = std::min(ta.rows(), tb.rows());
  EXPECT_EQ(ta.rows(), tb.rows());
  for (std::size_t r = 0; r < d.rows; ++r) {
    EXPECT_EQ(ta.cell(r, col(ta, "t[s]")), tb.cell(r, col(tb, "t[s]"))) << r;
    Eigen::Vector4d qa, qb;
    for (int i = 0; i < 4; ++i) {
      qa(i) = num(ta, r, col(ta, q[i]));
      qb(i) = num(tb, r, col(tb, q[i]));
    }
    d.attitude_rad = std::max(d.attitude_rad, angle(qa.normalized(), qb.normalized()));
    for (int i = 0; i < 3; ++i) {
      d.rate_rad_s =
          std::max(d.rate_rad_s, std::abs(num(ta, r, col(ta, w[i])) - num(tb, r, col(tb, w[i]))));
    }
  }
  return d;
}

double round9(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return std::strtod(buf, nullptr);
}

class HilRun : public ::adrc::test::VcanTest {};

TEST_F(HilRun, LockstepPaperMeetsTheOfflineThresholdsAndMatchesHilSimWithinTheWireBound) {
  for (bool fd : {false, true}) {
    const test::ScratchDir dir(fd ? "lockstep-fd" : "lockstep");
    // The classic run is the paper's 30 s; the CAN FD one 10 s (User-Mode Linux steps slowly).
    const std::string duration = fd ? "10" : "30";
    std::vector<std::string> more = {"--mode", "lockstep", "--set", "duration_s=" + duration};
    if (fd) more.push_back("--fd");
    // Given scenarios/paper.yaml in lockstep over the bus,
    ASSERT_EQ(run(launcher(test::scenario_file("paper"), iface_, dir / "hil", more),
                  dir / "hil-run.log", std::chrono::seconds(900)),
              0)
        << test::read_text(dir / "hil-run.log");
    // then it judged itself (issue 13): every claim of paper.yaml passed, in metrics.json and
    // junit.xml,
    const Json m = read_json(dir / "hil" / "metrics.json");
    EXPECT_EQ(m["verdict"]["status"].get<std::string>(), "pass") << m["verdict"].dump(1);
    EXPECT_EQ(m["verdict"]["run_kind"].get<std::string>(), "bus");
    EXPECT_EQ(m["bus_metrics"]["failsafes"].get<int>(), 0) << m["bus_metrics"].dump();
    const std::string junit = test::read_text(dir / "hil" / "junit.xml");
    EXPECT_NE(junit.find("<testsuite name=\"hil-run paper\""), std::string::npos) << junit;
    EXPECT_NE(junit.find("failures=\"0\" errors=\"0\""), std::string::npos) << junit;
    EXPECT_NE(junit.find("classname=\"paper.bus\""), std::string::npos) << junit;
    // it meets the thresholds of the offline test (tests/sim/test_simulation.cpp),
    const Json& mm = m["metrics"];
    EXPECT_EQ(m["hil"]["samples_unmatched"].get<int>(), 0);
    EXPECT_EQ(mm["samples_after_settle"].get<int>(), fd ? 5000 : 25000);
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(mm["gamma_over_bar_max_settled"][i].get<double>(), 1.0) << i;
      EXPECT_LE(mm["xi_err_Nm"]["max"][i].get<double>(), 0.05 * mm["xi_max_Nm"][i].get<double>());
      EXPECT_LE(mm["q_err_v"]["max"][i].get<double>(), 0.05) << i;
      EXPECT_LE(mm["w_e_rad_s"]["rms"][i].get<double>(), 0.05) << i;
    }
    // its records are the in-memory loopback's (nothing of the bus or timing got in),
    const sim::ScenarioConfig s =
        sim::load_scenario(test::scenario_file("paper"), {"duration_s=" + duration});
    ControllerOptions co;
    co.fd = fd;
    co.mode = RunMode::lockstep;
    PlantOptions po;
    po.fd = fd;
    po.mode = RunMode::lockstep;
    const LoopbackRun mem =
        run_loopback(controller_node_config(s, co), plant_node_config(s, po), s.num_steps());
    const std::vector<PlantRecord> plant = test::read_plant_log(dir / "hil");
    ASSERT_EQ(plant.size(), mem.plant.size());
    for (std::size_t k = 0; k < plant.size(); ++k) {
      for (int i = 0; i < 4; ++i) ASSERT_EQ(plant[k].q_WB[i], round9(mem.plant[k].q_WB[i])) << k;
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(plant[k].w_WB_B[i], round9(mem.plant[k].w_WB_B[i])) << k;
        ASSERT_EQ(plant[k].torque_actuator_B[i], round9(mem.plant[k].torque_actuator_B[i])) << k;
      }
    }
    // and it matches hil-sim within the bound of the wire's quantisation.
    ASSERT_EQ(run({HIL_SIM_EXE, test::scenario_file("paper"), "--out", (dir / "sim").string(),
                   "--set", "duration_s=" + duration, "-q"},
                  dir / "hil-sim.log", std::chrono::seconds(300)),
              0);
    const Divergence d = compare_logs(dir / "hil" / "log.csv", dir / "sim" / "log.csv");
    EXPECT_EQ(d.rows, fd ? 10000u : 30000u);
    EXPECT_LE(d.attitude_rad, fd ? kFdAttitudeBound_rad : kClassicAttitudeBound_rad);
    EXPECT_LE(d.rate_rad_s, fd ? kFdRateBound_rad_s : kClassicRateBound_rad_s);
    EXPECT_GT(d.attitude_rad, 0.0);  // the wire is there
    std::printf("lockstep %s vs hil-sim: max attitude difference %.3g rad, max rate %.3g rad/s\n",
                fd ? "CAN FD" : "classic", d.attitude_rad, d.rate_rad_s);
    RecordProperty(fd ? "fd_attitude_rad" : "classic_attitude_rad", std::to_string(d.attitude_rad));
  }
}

void expect_realtime_run(const std::string& iface, const std::string& actuation) {
  const test::ScratchDir dir("realtime-" + actuation);
  // The IMU timeout is 50 periods (200 ms) here, not the default 20: a loaded host stalls the
  // User-Mode Linux guest for up to ~90 ms, which is not what this test is about (the failsafe's
  // timing is the kill tests' subject, tests/apps/hil-controller).
  std::vector<std::string> more = {"--mode",
                                   "realtime",
                                   "--actuation",
                                   actuation,
                                   "--set",
                                   "duration_s=20",
                                   "--controller-arg=--imu-timeout-periods=50"};
  for (const std::string& s : test::rate_overrides()) {
    more.push_back("--set");
    more.push_back(s);
  }
  // The paper's claims at 1 kHz are not this test's subject at 250 Hz in User-Mode Linux (lost
  // samples, the attitude bound): the run completes (0, or 3 when a claim fails), and it converges.
  more.push_back("--no-report");
  const int code = run(launcher(test::scenario_file("paper"), iface, dir / "run", more),
                       dir / "hil-run.log", std::chrono::seconds(300));
  ASSERT_TRUE(code == 0 || code == 3) << code << "\n" << test::read_text(dir / "hil-run.log");
  const Json m = read_json(dir / "run" / "metrics.json");
  EXPECT_TRUE(m["verdict"]["completed"].get<bool>()) << m["verdict"].dump(1);
  const Json& mm = m["metrics"];
  // The failsafe the controller trips when the IMU stops at the plant's end is not the run's.
  EXPECT_EQ(m["bus_metrics"]["failsafes"].get<int>(), 0) << m["bus_metrics"].dump();
  // The attitude converges: max |q~_v| <= 0.1 after 5 s (the scenario's settle_time_s).
  EXPECT_DOUBLE_EQ(mm["settle_time_s"].get<double>(), 5.0);
  // At least half the samples of the 15 s after settling were used: User-Mode Linux overruns
  // (the plant then steps several periods at once, the counter shows the gap) lose some.
  EXPECT_GT(mm["samples_after_settle"].get<int>(), 0.5 * 15 * test::kRealtimeRateHz);
  EXPECT_LE(mm["q_err_v"]["norm_max"].get<double>(), 0.1) << actuation;
  // No heap allocation in either RT loop after its warm-up; no failsafe.
  const Json c = read_json(dir / "run" / "controller-summary.json");
  const Json p = read_json(dir / "run" / "plant-summary.json");
  EXPECT_TRUE(c["allocations"]["counted"].get<bool>());
  EXPECT_EQ(c["allocations"]["count"].get<int>(), 0);
  EXPECT_GT(c["allocations"]["counted_samples"].get<int>(), 3000);
  EXPECT_TRUE(p["allocations"]["counted"].get<bool>());
  EXPECT_EQ(p["allocations"]["count"].get<int>(), 0);
  EXPECT_GT(p["allocations"]["counted_steps"].get<int>(), 3000);
  // No failsafe while the plant ran (the controller does trip one after the plant's end, before
  // the launcher's SIGTERM reaches it: the IMU did go silent).
  const std::vector<PlantRecord> plant = test::read_plant_log(dir / "run");
  ASSERT_FALSE(plant.empty());
  for (const Json& e : c["failsafe"]["events"]) {
    if (e["to"] == "failsafe" && e["reason"] == "imu_timeout") {
      EXPECT_GT(e["time_ns"].get<std::int64_t>(), plant.back().tick_ns) << e.dump();
    }
  }
  EXPECT_LE(c["failsafe"]["failsafes"].get<int>(), 1);
  EXPECT_EQ(c["ended_by"].get<std::string>(), "SIGTERM");
  EXPECT_EQ(p["status"].get<std::string>(), "finished");
  std::printf(
      "realtime %s at %g Hz: max |q_v| after 5 s %.4f, controller wake-up p50 %.0f us "
      "p99 %.0f us, plant overruns %d, lost samples %d\n",
      actuation.c_str(), test::kRealtimeRateHz, mm["q_err_v"]["norm_max"].get<double>(),
      c["timing"]["wake_latency"]["p50_ns"].get<double>() / 1e3,
      c["timing"]["wake_latency"]["p99_ns"].get<double>() / 1e3, p["timing"]["overruns"].get<int>(),
      c["imu"]["lost"].get<int>());
}

TEST_F(HilRun, ScriptsHilRunsTheLauncherOfTheBuildTree) {
  const test::ScratchDir dir("script");
  ASSERT_EQ(run({"/usr/bin/env", std::string("ADRC_BUILD_DIR=") + ADRC_BINARY_DIR, "bash",
                 test::source_dir() + "/scripts/hil", test::scenario_file("paper"), "--can", iface_,
                 "--mode", "lockstep", "--out", (dir / "run").string(), "--set", "duration_s=6",
                 "--set", "expect=[]", "--no-report"},
                dir / "script.log", std::chrono::seconds(300)),
            0)
      << test::read_text(dir / "script.log");
  const Json m = read_json(dir / "run" / "metrics.json");
  EXPECT_EQ(m["hil"]["rows"].get<int>(), 6000);
  EXPECT_EQ(m["hil"]["mode"].get<std::string>(), "lockstep");
  EXPECT_NE(test::read_text(dir / "script.log").find("max |q~_v|"), std::string::npos);
}

// Issue 13: a criterion the run cannot meet: status 3 (ran, criteria failed), the value and the
// threshold in junit.xml and in the printed table.
TEST_F(HilRun, AnImpossibleCriterionExitsThreeWithTheValueAndThresholdInJunit) {
  const test::ScratchDir dir("impossible");
  const int code = run(launcher(test::scenario_file("paper"), iface_, dir / "run",
                                {"--mode", "lockstep", "--set", "duration_s=2", "--set",
                                 "settle_time_s=0", "--no-report", "--set",
                                 "expect=[{name: impossible, metric: q_err_v.max, max: 1e-9}]"}),
                       dir / "hil-run.log", std::chrono::seconds(300));
  const std::string log = test::read_text(dir / "hil-run.log");
  ASSERT_EQ(code, 3) << log;
  const Json m = read_json(dir / "run" / "metrics.json");
  EXPECT_EQ(m["verdict"]["status"].get<std::string>(), "fail");
  EXPECT_TRUE(m["verdict"]["completed"].get<bool>());
  double worst = 0.0;
  for (const Json& v : m["metrics"]["q_err_v"]["max"]) worst = std::max(worst, v.get<double>());
  char value[32];
  std::snprintf(value, sizeof value, "%.6g", worst);
  const std::string junit = test::read_text(dir / "run" / "junit.xml");
  EXPECT_NE(junit.find(std::string("<failure message=\"q_err_v.max = ") + value),
            std::string::npos)
      << value << "\n" << junit;
  EXPECT_NE(junit.find("&gt; max 1e-09"), std::string::npos) << junit;
  EXPECT_NE(log.find("impossible"), std::string::npos) << log;
}

// Issue 12, 4: a run stopped by --timeout is incomplete in metrics.json and junit.xml, status 1.
TEST_F(HilRun, ATimedOutRunIsMarkedIncompleteAndFails) {
  const test::ScratchDir dir("timeout");
  const int code = run(launcher(test::scenario_file("paper"), iface_, dir / "run",
                                {"--mode", "lockstep", "--set", "duration_s=30", "--timeout", "2",
                                 "--no-report"}),
                       dir / "hil-run.log", std::chrono::seconds(120));
  const std::string log = test::read_text(dir / "hil-run.log");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("did not finish within 2 s"), std::string::npos) << log;
  const Json m = read_json(dir / "run" / "metrics.json");
  EXPECT_FALSE(m["verdict"]["completed"].get<bool>()) << m.dump(1);
  EXPECT_NE(m["verdict"]["status"].get<std::string>(), "pass");
  const std::string junit = test::read_text(dir / "run" / "junit.xml");
  EXPECT_NE(junit.find("<error"), std::string::npos) << junit;
  EXPECT_NE(junit.find("errors=\"1\""), std::string::npos) << junit;
}

TEST_F(HilRun, RealtimeTorqueTwentySecondsConverges) {
  expect_realtime_run(iface_, "torque");
}
TEST_F(HilRun, RealtimeEscTwentySecondsConverges) {
  expect_realtime_run(iface_, "esc");
}

}  // namespace
}  // namespace adrc::hil
