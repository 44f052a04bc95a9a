#include "sim/simulation.hpp"

#include <chrono>

#include "common/config_error.hpp"

namespace adrc::sim {

namespace {

ScenarioConfig with_rates(ScenarioConfig s) {
  if (s.plant.actuation.escs == plant::EscSource::external) {
    // Offline there are no ESCs to measure: the motors would hold their initial speeds.
    throw ConfigError({s.source, "actuation.escs", -1, "external",
                       "emulated offline (external ESCs need hil-plant --escs external on a bus)",
                       ""});
  }
  apply_rates(s);
  return s;
}

}  // namespace

Simulation::Simulation(const ScenarioConfig& scenario)
    : scenario_(with_rates(scenario)),
      controller_(scenario_.controller),
      plant_(scenario_.plant),
      J_nominal_(scenario_.controller.inertia_kg_m2.asDiagonal()),
      period_s_(scenario_.control_period_s()),
      num_steps_(scenario_.num_steps()) {}

const LogRow& Simulation::step() noexcept {
  // The IMU's first instant is t = 0, so imu_ holds a real sample from the first step on.
  const std::uint64_t dropped_before = plant_.faults().counters().imu_dropout;
  if (const auto s = plant_.poll_imu()) imu_ = *s;
  // An imu_dropout fault (plant/faults.hpp) took this step's sample: the controller gets nothing
  // and its commands stay as they were (on the bus: no frame, no answer); its next step catches
  // up over the gap as after lost samples.
  const bool no_sample = plant_.faults().counters().imu_dropout != dropped_before;
  // The ESCs' speed report (esc.Status, if the scenario has them report) corrects the
  // controller's motor model at this step.
  if (const auto s = plant_.poll_esc_status()) {
    for (std::size_t i = 0; i < s->speed_rad_s.size(); ++i) {
      controller_.correct_motor_speed(i, s->speed_rad_s[i]);
    }
  }
  const control::ControllerOutput& out =
      no_sample ? controller_.last_output() : controller_.step(k_, imu_.q_WB, imu_.w_WB_B_rad_s);
  if (scenario_.controller.actuation == control::ActuationKind::esc) {
    plant_.set_esc_command(out.esc_raw);
  } else {
    plant_.set_torque_command(out.torque_applied_B_Nm);
  }
  const plant::PlantState& truth = plant_.state();
  LogRow& r = row_;
  r.t_s = static_cast<double>(k_) * period_s_;
  r.q_WB = truth.q_WB;
  r.q_WD = out.q_WD;
  r.q_DB = out.q_DB;
  r.w_WB_B = truth.w_WB_B;
  r.w_d_D = out.w_d_D;
  r.w_e_B = out.w_e_B;
  r.gamma_B_Nm = out.torque_cmd_B_Nm;
  r.gamma_act_B_Nm = plant_.torques().actuator_B_Nm;
  r.tau_ext_B_Nm = plant_.torques().external_B_Nm;
  r.xi_B_Nm = plant_.lumped_disturbance_Nm(out.q_WD, out.w_d_D, out.dw_d_D, J_nominal_,
                                           out.torque_delivered_B_Nm);
  r.xi_hat_B_Nm = out.xi_hat_Nm;
  r.esc_raw = out.esc_raw;
  r.status = static_cast<int>(out.status);
  plant_.step(period_s_);
  ++k_;
  return r;
}

MetricsSample metrics_sample(const LogRow& r) noexcept {
  MetricsSample s;
  s.t_s = r.t_s;
  s.gamma_B_Nm = r.gamma_B_Nm;
  s.q_DB_v = r.q_DB.tail<3>();
  s.w_e_B_rad_s = r.w_e_B;
  s.xi_B_Nm = r.xi_B_Nm;
  s.xi_hat_B_Nm = r.xi_hat_B_Nm;
  return s;
}

MetricsAccumulator make_metrics(const ScenarioConfig& scenario) {
  return MetricsAccumulator(scenario.controller.law.gamma_bar_Nm, scenario.settle_time_s);
}

RunResult run(const ScenarioConfig& scenario, CsvLogWriter* log, const ProgressFn& progress,
              double progress_period_s) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Simulation sim(scenario);
  MetricsAccumulator metrics = make_metrics(sim.scenario());
  RunProgress p;
  p.total_steps = sim.num_steps();
  p.total_s = static_cast<double>(p.total_steps) * sim.scenario().control_period_s();
  const auto report = [&] {
    p.steps = sim.steps_done();
    p.simulated_s = static_cast<double>(p.steps) * sim.scenario().control_period_s();
    p.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    progress(p);
  };
  auto next_report = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(progress_period_s));
  while (!sim.done()) {
    const LogRow& row = sim.step();
    metrics.add(metrics_sample(row));
    if (row.status != 0) ++p.faults;
    if (log != nullptr) log->write(row);
    // The clock is read every 1024 steps only (a few microseconds of simulated work each).
    if (progress && (sim.steps_done() & 1023u) == 0 && Clock::now() >= next_report) {
      report();
      next_report += std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(progress_period_s));
    }
  }
  if (progress) report();
  RunResult r;
  r.metrics = metrics.result();
  r.steps = sim.steps_done();
  r.simulated_s = static_cast<double>(r.steps) * sim.scenario().control_period_s();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::ordered_json run_json(const ScenarioConfig& s, const Metrics& metrics) {
  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["source"] = s.source;
  j["seed"] = s.seed;
  j["duration_s"] = s.duration_s;
  j["control_rate_hz"] = s.rates.control_rate_hz;
  j["imu_rate_hz"] = s.rates.imu_rate_hz;
  j["actuation"] = s.controller.actuation == control::ActuationKind::esc ? "esc" : "torque";
  j["metrics"] = metrics_json(metrics);
  return j;
}

}  // namespace adrc::sim
