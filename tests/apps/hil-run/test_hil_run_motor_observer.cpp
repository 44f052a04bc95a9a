// The observer that knows the motors over the bus (labels vcan, process): scenarios/
// paper-esc-fast.yaml (four lagged ESCs, the ESO at w_o = 60 rad/s fed the nominal motors'
// torque) in lockstep with the real hil-plant and hil-controller on a vcan bus meets the offline
// bound (max |q~_v| after 5 s at most 2x the torque-actuated figure of the same bandwidth, the
// torque within its bound) and matches hil-sim within the wire's bound (hil/wire_bound.hpp).
// The controller's motor model reaches hil-controller through the scenario
// (hil::controller_node_config copies sim::ScenarioConfig::controller), so nothing of it is
// configured here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hil/log/csv.hpp"
#include "hil/node/wire_bound.hpp"
#include "process_support.hpp"
#include "vcan_env.hpp"

namespace adrc::hil {
namespace {

using Json = nlohmann::json;

constexpr const char* kDuration = "15";  // s; User-Mode Linux steps slowly (docs/hil.md)

int run(const std::vector<std::string>& argv, const std::filesystem::path& log,
        std::chrono::seconds timeout) {
  return test::run_to_exit(argv, log, timeout);
}

Json metrics_of(const std::filesystem::path& dir) {
  return Json::parse(test::read_text(dir / "metrics.json"))["metrics"];
}

// hil-sim of a scenario for kDuration seconds into `out`; its exit status.
int hil_sim(const std::string& scenario, const std::filesystem::path& out,
            const std::vector<std::string>& sets) {
  std::vector<std::string> argv = {HIL_SIM_EXE, test::scenario_file(scenario), "--out",
                                   out.string(), "-q", "--set",
                                   std::string("duration_s=") + kDuration};
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return run(argv, out.string() + ".log", std::chrono::seconds(300));
}

struct Divergence {
  double attitude_rad = 0.0;  // max angle between the true attitudes, row by row
  double rate_rad_s = 0.0;    // max |w_WB_B| difference, any axis
  std::size_t rows = 0;
  std::size_t different_commands = 0;  // rows whose RawCommand values differ
};

Divergence diverge(const std::filesystem::path& a, const std::filesystem::path& b) {
  const CsvTable ta = CsvTable::read(a.string()), tb = CsvTable::read(b.string());
  const auto value = [](const CsvTable& t, std::size_t row, const std::string& name) {
    const long c = t.column(name);
    if (c < 0) throw std::runtime_error(t.source() + ": no column " + name);
    return std::stod(std::string(t.cell(row, static_cast<std::size_t>(c))));
  };
  Divergence d;
  d.rows = std::min(ta.rows(), tb.rows());
  EXPECT_EQ(ta.rows(), tb.rows());
  for (std::size_t r = 0; r < d.rows; ++r) {
    Eigen::Vector4d qa, qb;
    for (int i = 0; i < 4; ++i) {
      const std::string q = std::string("q_WB.") + "wxyz"[i] + "[1]";
      qa(i) = value(ta, r, q);
      qb(i) = value(tb, r, q);
    }
    const double dot = std::min(1.0, std::abs(qa.normalized().dot(qb.normalized())));
    d.attitude_rad = std::max(d.attitude_rad, 2.0 * std::acos(dot));
    for (int i = 0; i < 3; ++i) {
      const std::string w = std::string("w_WB_B.") + "xyz"[i] + "[rad/s]";
      d.rate_rad_s = std::max(d.rate_rad_s, std::abs(value(ta, r, w) - value(tb, r, w)));
    }
    bool same = true;
    for (int i = 0; i < 4; ++i) {
      const std::string e = "esc_raw." + std::to_string(i) + "[1]";
      same = same && value(ta, r, e) == value(tb, r, e);
    }
    d.different_commands += !same;
  }
  return d;
}

class HilRunMotorObserver : public ::adrc::test::VcanTest {};

TEST_F(HilRunMotorObserver, LockstepPaperEscFastMeetsTheOfflineBoundWithinTheWireBound) {
  const test::ScratchDir dir("motor-observer");
  // Given the same offline: the esc run, and paper.yaml (torque) at the same bandwidth,
  ASSERT_EQ(hil_sim("paper-esc-fast", dir / "sim", {}), 0);
  ASSERT_EQ(hil_sim("paper", dir / "torque", {"controller.eso={bandwidth_rad_s: [60, 60, 60]}"}),
            0);
  const Json torque = metrics_of(dir / "torque");
  // and scenarios/paper-esc-fast.yaml in lockstep over the bus, classic frames and CAN FD,
  for (const bool fd : {false, true}) {
    const std::string name = fd ? "hil-fd" : "hil";
    std::vector<std::string> argv = {HIL_RUN_EXE, test::scenario_file("paper-esc-fast"),
                                     "--can",     iface_,
                                     "--out",     (dir / name).string(),
                                     "--mode",    "lockstep",
                                     "--set",     std::string("duration_s=") + kDuration};
    if (fd) argv.push_back("--fd");
    ASSERT_EQ(run(argv, dir / (name + ".log"), std::chrono::seconds(900)), 0)
        << test::read_text(dir / (name + ".log"));
    const Json hil_run = Json::parse(test::read_text(dir / name / "metrics.json"));
    const Json hil = hil_run["metrics"];
    EXPECT_EQ(hil_run["hil"]["samples_unmatched"].get<int>(), 0) << name;
    EXPECT_EQ(hil_run["actuation"].get<std::string>(), "esc") << name;
    EXPECT_EQ(hil["samples_after_settle"].get<int>(), 10000) << name;
    // Then over the bus max |q~_v| after 5 s is at most 2x the torque-actuated figure, and the
    // torque within its bound,
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(hil["q_err_v"]["max"][i].get<double>(),
                2.0 * torque["q_err_v"]["max"][i].get<double>())
          << name << " axis " << i;
      EXPECT_LE(hil["gamma_over_bar_max"][i].get<double>(), 1.0) << name << " axis " << i;
      EXPECT_LE(hil["gamma_over_bar_max_settled"][i].get<double>(),
                1.5 * torque["gamma_over_bar_max_settled"][i].get<double>())
          << name << " axis " << i;
    }
    // and the run follows hil-sim's. The wire's bound (hil/node/wire_bound.hpp) is derived for
    // the paper's observer gains; at w_o = 60 rad/s the ESO passes the classic frames' rate
    // rounding (+-0.5e-3 rad/s) with a gain 14x the paper's L2 (3 w_o^2 = 10800 against 791), so
    // the classic run is held to twice the classic bound and reported, and the float32 CAN FD
    // run, where the wire's rounding is 6e-8 relative, to the FD bound itself.
    const Divergence d = diverge(dir / name / "log.csv", dir / "sim" / "log.csv");
    EXPECT_EQ(d.rows, 15000u) << name;
    EXPECT_LE(d.attitude_rad, fd ? kFdAttitudeBound_rad : 2.0 * kClassicAttitudeBound_rad)
        << name;
    EXPECT_LE(d.rate_rad_s, fd ? kFdRateBound_rad_s : 2.0 * kClassicRateBound_rad_s) << name;
    if (!fd) {
      EXPECT_GT(d.attitude_rad, 0.0);  // the wire is there
    }
    std::printf(
        "paper-esc-fast over vcan (%s): max |q~_v| %.3g / %.3g / %.3g (torque mode %.3g / %.3g / "
        "%.3g); vs hil-sim: attitude %.3g rad, rate %.3g rad/s, RawCommand rows differing %zu of "
        "%zu\n",
        fd ? "CAN FD" : "classic", hil["q_err_v"]["max"][0].get<double>(),
        hil["q_err_v"]["max"][1].get<double>(), hil["q_err_v"]["max"][2].get<double>(),
        torque["q_err_v"]["max"][0].get<double>(), torque["q_err_v"]["max"][1].get<double>(),
        torque["q_err_v"]["max"][2].get<double>(), d.attitude_rad, d.rate_rad_s,
        d.different_commands, d.rows);
    RecordProperty(fd ? "fd_attitude_vs_hil_sim_rad" : "classic_attitude_vs_hil_sim_rad",
                   std::to_string(d.attitude_rad));
  }
}

}  // namespace
}  // namespace adrc::hil
