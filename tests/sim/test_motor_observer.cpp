// The observer that knows the motors (docs/control.md, "ESO input in esc mode"), offline through
// the simulator's loop on the shipped scenarios (the plant's lagged ESCs, RawCommand, rotor
// inertia):
//   - paper-esc.yaml at w_o = 60 and 120 rad/s within 2x the torque-actuated figures of
//     paper.yaml at the same bandwidth, the torque within its bound, no ringing;
//   - the same checks fail with the old observer (nominal lag 0: the ESO fed the command);
//   - a grid of bandwidths x nominal time constants off by -50 % .. +100 %;
//   - measured speeds (the plant's ESCs reporting at 10 Hz) restoring motors 28 % slower than
//     nominal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

std::string eso_bandwidth(double w_o) {
  const std::string w = std::to_string(w_o);
  return "controller.eso={bandwidth_rad_s: [" + w + ", " + w + ", " + w + "]}";
}

struct ObserverRun {
  Metrics m;
  // RMS after the settling time of w_e minus its centred 0.25 s moving average, per axis: what
  // oscillates at 2 Hz and above (ringing), without the slow tracking error [rad/s].
  Vec3 ringing_rad_s = Vec3::Zero();
  std::uint64_t bad_rows = 0;  // status not ok or non-finite
};

ObserverRun run_scenario(const std::string& name, const std::vector<std::string>& overrides) {
  const ScenarioConfig s = load_scenario(test::scenario_file(name), overrides);
  Simulation sim(s);
  MetricsAccumulator acc = make_metrics(sim.scenario());
  ObserverRun r;
  std::vector<Vec3> w_e;
  while (!sim.done()) {
    const LogRow& row = sim.step();
    acc.add(metrics_sample(row));
    r.bad_rows += row.status != static_cast<int>(control::StepStatus::ok) ||
                  !row.w_e_B.allFinite() || !row.xi_hat_B_Nm.allFinite();
    if (row.t_s >= s.settle_time_s) w_e.push_back(row.w_e_B);
  }
  r.m = acc.result();
  const std::size_t half = static_cast<std::size_t>(0.125 * s.rates.control_rate_hz);
  Vec3 sum_sq = Vec3::Zero(), window = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < 2 * half + 1 && i < w_e.size(); ++i) window += w_e[i];
  for (std::size_t c = half; c + half + 1 < w_e.size(); ++c, ++n) {
    const Vec3 d = w_e[c] - window / static_cast<double>(2 * half + 1);
    sum_sq += d.cwiseProduct(d);
    window += w_e[c + half + 1] - w_e[c - half];
  }
  r.ringing_rad_s = (sum_sq / static_cast<double>(std::max<std::size_t>(n, 1))).cwiseSqrt();
  return r;
}

std::string figures(const Vec3& v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g / %.3g / %.3g", v.x(), v.y(), v.z());
  return buf;
}

constexpr double kRingingBound_rad_s = 1e-3;  // torque mode: < 1e-5; the old observer at 50: 0.3

// The checks of issue 15 for an esc run against the torque run of the same bandwidth.
void expect_like_torque_mode(const ObserverRun& esc, const ObserverRun& torque, const std::string& what) {
  EXPECT_EQ(esc.bad_rows, 0u) << what;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(esc.m.q_err_v.max_abs(i), 2.0 * torque.m.q_err_v.max_abs(i)) << what << " axis " << i;
    EXPECT_LE(esc.m.gamma_over_bar_max(i), 1.0) << what << " axis " << i;
    EXPECT_LE(esc.m.gamma_over_bar_max_settled(i), 1.5 * torque.m.gamma_over_bar_max_settled(i))
        << what << " axis " << i;
    EXPECT_LE(esc.ringing_rad_s(i), kRingingBound_rad_s) << what << " axis " << i;
  }
}

TEST(MotorObserver, PaperEscAtFastBandwidthsIsWithinTwiceTheTorqueActuatedFigures) {
  for (double w_o : {60.0, 120.0}) {
    // Given Section 5 through four lagged ESCs (tau = 20 ms), the ESO tuned to w_o
    const ObserverRun esc = run_scenario("paper-esc", {eso_bandwidth(w_o)});
    const ObserverRun torque = run_scenario("paper", {eso_bandwidth(w_o)});
    // Then after 5 s max |q~_v| is at most 2x the torque-actuated one, the torque within its
    // bound, and nothing rings
    const std::string what = "w_o " + std::to_string(w_o);
    expect_like_torque_mode(esc, torque, what);
    std::printf("%s: esc max |q~_v| %s (torque %s), ringing %s rad/s, max |Gamma|/Gamma_bar %s\n",
                what.c_str(), figures(esc.m.q_err_v.max_abs).c_str(),
                figures(torque.m.q_err_v.max_abs).c_str(), figures(esc.ringing_rad_s).c_str(),
                figures(esc.m.gamma_over_bar_max).c_str());
    RecordProperty("esc_q_err_v_max_w" + std::to_string(int(w_o)), figures(esc.m.q_err_v.max_abs));
    RecordProperty("torque_q_err_v_max_w" + std::to_string(int(w_o)),
                   figures(torque.m.q_err_v.max_abs));
  }
}

TEST(MotorObserver, TheOldObserverFedTheCommandFailsTheSameChecks) {
  // Given the nominal motor lag set to 0 (the ESO fed the commanded torque, as before the motor
  // model), at w_o = 60 rad/s
  const ObserverRun old = run_scenario(
      "paper-esc", {eso_bandwidth(60.0), "controller.mixer.motor.tau_motor_s=0"});
  const ObserverRun torque = run_scenario("paper", {eso_bandwidth(60.0)});
  // Then it rings, with the torque on its bound, far outside 2x the torque-actuated figures
  EXPECT_GT(old.ringing_rad_s.maxCoeff(), 100.0 * kRingingBound_rad_s);
  EXPECT_GE(old.m.gamma_over_bar_max.head<2>().minCoeff(), 0.999);
  EXPECT_GT(old.m.q_err_v.max_abs.x(), 100.0 * torque.m.q_err_v.max_abs.x());
  // and at w_o = 40 (below 1 / tau) it is still fine: the checks do not reject every esc run.
  const ObserverRun old40 = run_scenario(
      "paper-esc", {eso_bandwidth(40.0), "controller.mixer.motor.tau_motor_s=0"});
  EXPECT_LE(old40.m.q_err_v.max_abs.maxCoeff(), 2e-3);
}

TEST(MotorObserver, StaysStableOverAGridOfBandwidthsAndWrongNominalTimeConstants) {
  // Property over a grid: w_o in {40, 60, 120} rad/s, the nominal tau at 0.5x, 1x and 2x the
  // plant's 20 ms; 15 s runs, after 5 s.
  const std::string shorter = "duration_s=15";
  for (double w_o : {40.0, 60.0, 120.0}) {
    const ObserverRun torque = run_scenario("paper", {eso_bandwidth(w_o), shorter});
    for (double factor : {0.5, 1.0, 2.0}) {
      const double tau = 0.02 * factor;
      const ObserverRun esc = run_scenario(
          "paper-esc",
          {eso_bandwidth(w_o), shorter, "controller.mixer.motor.tau_motor_s=" + std::to_string(tau)});
      const std::string what = "w_o " + std::to_string(w_o) + ", nominal tau " + std::to_string(tau);
      expect_like_torque_mode(esc, torque, what);
      std::printf("%s: max |q~_v| %s (torque %s), ringing %s rad/s\n", what.c_str(),
                  figures(esc.m.q_err_v.max_abs).c_str(), figures(torque.m.q_err_v.max_abs).c_str(),
                  figures(esc.ringing_rad_s).c_str());
    }
  }
}

TEST(MotorObserver, MeasuredSpeedsRestoreMotorsSlowerThanNominal) {
  // Given motors that turn 28 % slower than the nominal model for the same command (w_max 1800
  // instead of 2500 rad/s), w_o = 60 rad/s, 15 s
  const std::vector<std::string> slow = {eso_bandwidth(60.0), "duration_s=15",
                                         "vehicle.motor.w_max_rad_s=1800"};
  const ObserverRun blind = run_scenario("paper-esc", slow);
  std::vector<std::string> reported = slow;
  reported.push_back("actuation.esc_status_rate_hz=10");
  const ScenarioConfig s = load_scenario(test::scenario_file("paper-esc"), reported);
  const ObserverRun with_reports = run_scenario("paper-esc", reported);
  const ObserverRun matched = run_scenario("paper-esc", {eso_bandwidth(60.0), "duration_s=15"});
  // When the ESCs report their speed at 10 Hz, then the error falls back to the matched model's
  EXPECT_EQ(with_reports.bad_rows, 0u);
  EXPECT_LT(with_reports.m.q_err_v.norm_max, blind.m.q_err_v.norm_max / 1.5);
  EXPECT_LE(with_reports.m.q_err_v.norm_max, 1.1 * matched.m.q_err_v.norm_max);
  EXPECT_LE(with_reports.ringing_rad_s.maxCoeff(), kRingingBound_rad_s);
  // and each motor's speed gain has found 1800 / 2500
  Simulation sim(s);
  while (!sim.done()) sim.step();
  const control::ControllerOutput& out = sim.controller().last_output();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(out.motor_speed_gain[i], 0.72, 0.005) << i;
  EXPECT_EQ(sim.controller().counters().motor_speed_corrections, 4u * 150u);
  EXPECT_EQ(sim.controller().counters().rejected_motor_speeds, 0u);
  std::printf("w_max 1800: max |q~_v| blind %s, reported at 10 Hz %s, matched %s\n",
              figures(blind.m.q_err_v.max_abs).c_str(),
              figures(with_reports.m.q_err_v.max_abs).c_str(),
              figures(matched.m.q_err_v.max_abs).c_str());
}

}  // namespace
}  // namespace adrc::sim
