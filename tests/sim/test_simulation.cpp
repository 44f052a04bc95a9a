// The offline loop on the shipped scenarios: the paper's claims on scenarios/paper.yaml, the
// bandwidth-tuned ESO ten times better, same bytes for the same seed, every scenario runs, the
// loop's timing and its truth (eq 7) at t = 0, no allocation per step.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "alloc_counter.hpp"
#include "sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string nums(const Vec3& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

ScenarioConfig shortened(ScenarioConfig s, double duration_s) {
  s.duration_s = duration_s;
  s.settle_time_s = 0.0;
  return s;
}

// Runs a scenario, writing log.csv and metrics.json into `dir`; returns the metrics.
Metrics run_into(const ScenarioConfig& s, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  CsvLogWriter log((dir / "log.csv").string());
  const RunResult r = run(s, &log);
  log.close();
  test::write_file(dir / "metrics.json", run_json(s, r.metrics).dump(2) + "\n");
  return r.metrics;
}

TEST(PaperScenario, MeetsThePapersClaimsAfterFiveSeconds) {
  // Given scenarios/paper.yaml (Section 5), run for its 30 s
  const ScenarioConfig s = load_scenario(test::scenario_file("paper"));
  ASSERT_EQ(s.settle_time_s, 5.0);
  Simulation sim(s);
  MetricsAccumulator acc = make_metrics(s);
  const Vec3 bar = s.controller.law.gamma_bar_Nm;
  std::uint64_t over_bound = 0, not_ok = 0;
  while (!sim.done()) {
    const LogRow& row = sim.step();
    acc.add(metrics_sample(row));
    // Then |Gamma_i| <= Gamma_bar_i at every sample (after 5 s; in fact from the start)
    for (int i = 0; i < 3; ++i) over_bound += std::abs(row.gamma_B_Nm(i)) > bar(i);
    not_ok += row.status != static_cast<int>(control::StepStatus::ok);
  }
  EXPECT_EQ(over_bound, 0u);
  EXPECT_EQ(not_ok, 0u);
  const Metrics m = acc.result();
  EXPECT_EQ(m.samples_after_settle, 25000u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(m.gamma_over_bar_max_settled(i), 1.0) << i;
    // the disturbance-estimation error stays within 5 % of the disturbance
    EXPECT_LE(m.xi_err_Nm.max_abs(i), 0.05 * m.xi_max_Nm(i)) << i;
    // |q~_v,i| <= 0.05 and RMS |w_e,i| <= 0.05 rad/s
    EXPECT_LE(m.q_err_v.max_abs(i), 0.05) << i;
    EXPECT_LE(m.w_e_rad_s.rms(i), 0.05) << i;
  }
  RecordProperty("gamma_over_bar_max", nums(m.gamma_over_bar_max));
  RecordProperty("xi_err_max_over_xi_max", nums(m.xi_err_max_over_xi_max));
  RecordProperty("q_err_v_max", nums(m.q_err_v.max_abs));
  RecordProperty("w_e_rms_rad_s", nums(m.w_e_rad_s.rms));
}

TEST(PaperScenario, BandwidthTunedEsoIsAtLeastTenTimesBetterInAttitudeError) {
  const ScenarioConfig paper = load_scenario(test::scenario_file("paper"));
  const ScenarioConfig bw = load_scenario(test::scenario_file("paper-bandwidth"));
  const Metrics a = run(paper).metrics;
  const Metrics b = run(bw).metrics;
  const double ratio = a.q_err_v.norm_rms / b.q_err_v.norm_rms;
  EXPECT_GE(ratio, 10.0);
  for (int i = 0; i < 3; ++i) EXPECT_GE(a.q_err_v.rms(i), 10.0 * b.q_err_v.rms(i)) << i;
  // It keeps the torque bound too.
  EXPECT_LE(b.gamma_over_bar_max.maxCoeff(), 1.0);
  RecordProperty("rms_q_err_v_paper", num(a.q_err_v.norm_rms));
  RecordProperty("rms_q_err_v_bandwidth", num(b.q_err_v.norm_rms));
  RecordProperty("ratio", num(ratio));
}

TEST(Determinism, SameScenarioAndSeedGiveTheSameBytes) {
  for (const char* name : {"paper", "gust-noisy-imu", "cable-load"}) {
    // Given a scenario (two of them random: IMU noise, gust), run twice
    const ScenarioConfig s = shortened(load_scenario(test::scenario_file(name)), 3.0);
    const test::ScratchDir dir(std::string("det-") + name);
    run_into(s, dir / "a");
    run_into(s, dir / "b");
    // Then log.csv and metrics.json are identical, byte for byte
    const std::string log_a = test::read_file(dir / "a" / "log.csv");
    EXPECT_EQ(log_a, test::read_file(dir / "b" / "log.csv")) << name;
    EXPECT_EQ(test::read_file(dir / "a" / "metrics.json"),
              test::read_file(dir / "b" / "metrics.json"))
        << name;
    EXPECT_EQ(std::count(log_a.begin(), log_a.end(), '\n'), 3001) << name;
  }
}

TEST(Determinism, AnotherSeedGivesAnotherRun) {
  const ScenarioConfig a = shortened(load_scenario(test::scenario_file("gust-noisy-imu")), 1.0);
  const ScenarioConfig b =
      shortened(load_scenario(test::scenario_file("gust-noisy-imu"), {"seed=8"}), 1.0);
  const test::ScratchDir dir("seed");
  run_into(a, dir / "a");
  run_into(b, dir / "b");
  EXPECT_NE(test::read_file(dir / "a" / "log.csv"), test::read_file(dir / "b" / "log.csv"));
}

TEST(Scenarios, EveryShippedScenarioLoadsAndRuns) {
  const std::vector<std::string> files = test::shipped_scenarios();
  ASSERT_GE(files.size(), 8u);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const ScenarioConfig full = load_scenario(file);
    EXPECT_FALSE(full.name.empty());
    EXPECT_FALSE(full.description.empty());
    EXPECT_GT(full.settle_time_s, 0.0);
    const ScenarioConfig s = shortened(full, 0.5);
    Simulation sim(s);
    std::uint64_t rows = 0, bad = 0;
    while (!sim.done()) {
      const LogRow& r = sim.step();
      ++rows;
      bad += r.status != static_cast<int>(control::StepStatus::ok) || !r.q_WB.allFinite() ||
             !r.xi_B_Nm.allFinite() || !r.xi_hat_B_Nm.allFinite();
      for (int i = 0; i < 3; ++i) {
        bad += std::abs(r.gamma_B_Nm(i)) > s.controller.law.gamma_bar_Nm(i);
      }
    }
    EXPECT_EQ(rows, s.num_steps());
    EXPECT_EQ(rows, static_cast<std::uint64_t>(0.5 * s.rates.control_rate_hz));
    EXPECT_EQ(bad, 0u);
    EXPECT_EQ(sim.plant().counters().non_finite_steps, 0u);
  }
}

TEST(Loop, RowsAreOnTheControlGridAndTheTruthAtRestIsTheExternalTorque) {
  // Given the paper's scenario, at rest on the reference at t = 0
  const ScenarioConfig s = shortened(load_scenario(test::scenario_file("paper")), 0.1);
  Simulation sim(s);
  const LogRow first = sim.step();
  // Then at t = 0: no error yet, so Gamma = 0, and xi of eq (7) = J dw_e/dt - Gamma is the
  // external torque (eq 12) minus J dw_d/dt (R = I, w = w_d = 0)
  EXPECT_EQ(first.t_s, 0.0);
  EXPECT_EQ(first.gamma_B_Nm, Vec3::Zero());
  const Vec3 dw_d(0.1 * 0.5, 0.1 * 1.0, 0.1 * 2.0);  // d/dt 0.1 sin(omega t) at t = 0
  const Vec3 J = s.controller.inertia_kg_m2;
  EXPECT_LT((first.xi_B_Nm - (first.tau_ext_B_Nm - J.cwiseProduct(dw_d))).norm(), 1e-15);
  EXPECT_LT((first.tau_ext_B_Nm - Vec3(0.002, 0.002, 0.001)).norm(), 1e-15);
  // and the rows follow t_k = k T, the plant one period behind the step
  for (int k = 1; k < 100; ++k) {
    const LogRow& r = sim.step();
    EXPECT_EQ(r.t_s, k * 1e-3);
    EXPECT_NEAR(sim.plant().state().t_s, (k + 1) * 1e-3, 1e-12);
  }
  EXPECT_TRUE(sim.done());
}

TEST(Loop, ASlowerImuIsHeldBetweenItsSamples) {
  // Given an ideal 250 Hz IMU under a 1 kHz controller
  const ScenarioConfig s =
      shortened(load_scenario(test::scenario_file("paper"), {"rates.imu_rate_hz=250"}), 1.0);
  Simulation sim(s);
  Vec3 sampled = Vec3::Zero();
  for (int k = 0; !sim.done(); ++k) {
    const LogRow& r = sim.step();
    // The rate the controller used: w_e + w_r = the measured w.
    const control::ControllerOutput& out = sim.controller().last_output();
    const Vec3 measured = out.w_e_B + out.w_r_B;
    if (k % 4 == 0) sampled = r.w_WB_B;  // a fresh sample of the true rate at t_k
    // Then between samples the controller sees the last one, held
    EXPECT_LT((measured - sampled).norm(), 1e-15) << "k = " << k;
  }
  EXPECT_EQ(sim.plant().imu().gyro().samples(), 250u);
  EXPECT_EQ(sim.plant().imu().gyro().missed(), 0u);
  EXPECT_EQ(sim.controller().counters().steps, 1000u);
}

TEST(Loop, StepAllocatesNothingWithEveryModelInBothModes) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  for (const char* mode : {"torque", "esc"}) {
    // (esc: the motor model, and the ESCs reporting their speed at 50 Hz)
    const std::string actuation = std::string(mode) == "esc"
                                      ? std::string("{mode: esc, esc_status_rate_hz: 50}")
                                      : std::string("{mode: torque}");
    const ScenarioConfig s = parse_scenario(std::string(R"(
name: everything
duration_s: 1
actuation: )") + actuation + R"(
imu: {preset: mems}
disturbances:
  - eq12: {}
  - step_torque: {torque_Nm: [1e-4, 0, 0], start_s: 0.2, end_s: 0.3}
  - cog_offset: {r_c_B_m: [-0.001, 0, 0]}
  - payload: {mass_kg: 0.005, position_B_m: [0, 0, -0.01], attach_s: 0.4, release_s: 0.6}
  - cable_load: {mass_kg: 0.004, length_m: 0.2, hook_B_m: [0, 0, -0.02]}
  - gust: {std_Nm: [1e-4, 1e-4, 1e-4]}
)",
                                            "everything.yaml");
    Simulation sim(s);
    MetricsAccumulator acc = make_metrics(s);
    adrc::test::AllocationCounter counter;
    while (!sim.done()) acc.add(metrics_sample(sim.step()));
    EXPECT_EQ(counter.count(), 0u) << mode;
    EXPECT_EQ(sim.steps_done(), 1000u);
    if (std::string(mode) == "esc") {
      EXPECT_EQ(sim.controller().counters().motor_speed_corrections, 4u * 50u);
    }
  }
}

}  // namespace
}  // namespace adrc::sim
