// The offline simulation: the controller and the plant in one process, at fixed steps, with no
// CAN and no threads. Per control period k (t_k = k T):
//   1. the IMU (plant model, its own rate) is polled at t_k; the controller uses the latest sample;
//   2. the controller runs one step (reference, errors, ESO, eq (10) law, mixer in esc mode);
//   3. its torque (torque mode) or RawCommand values (esc mode) go to the plant, zero-order held;
//   4. the log row is filled: plant truth at t_k, controller output, the external torque and the
//      true lumped disturbance xi of eq (7) (with the torque the ESO was fed);
//   5. the plant integrates one period T.
// Construction validates and allocates (throws std::invalid_argument); step() is noexcept and
// allocation free (RT-safe), like the controller and plant steps it calls.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "control/attitude_controller.hpp"
#include "plant/plant.hpp"
#include "sim/log_row.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario.hpp"

namespace adrc::sim {

class Simulation {
 public:
  explicit Simulation(const ScenarioConfig& scenario);

  // One control period (steps 1 to 5 above); returns the row of t_k. RT-safe.
  const LogRow& step() noexcept;

  bool done() const noexcept { return k_ >= num_steps_; }
  std::uint64_t steps_done() const noexcept { return k_; }
  std::uint64_t num_steps() const noexcept { return num_steps_; }
  const ScenarioConfig& scenario() const noexcept { return scenario_; }
  const control::AttitudeController& controller() const noexcept { return controller_; }
  const plant::Plant& plant() const noexcept { return plant_; }

 private:
  ScenarioConfig scenario_;
  control::AttitudeController controller_;
  plant::Plant plant_;
  Eigen::Matrix3d J_nominal_;
  double period_s_;
  std::uint64_t num_steps_;
  std::uint64_t k_ = 0;
  plant::ImuSample imu_;
  LogRow row_;
};

// The metrics sample of a log row. RT-safe.
MetricsSample metrics_sample(const LogRow& row) noexcept;

// A MetricsAccumulator for a scenario: the controller's Gamma_bar and the settling time.
MetricsAccumulator make_metrics(const ScenarioConfig& scenario);

struct RunResult {
  Metrics metrics;
  std::uint64_t steps = 0;
  double simulated_s = 0.0;
  double wall_time_s = 0.0;  // not part of any output file (it is not deterministic)
};

// How far a run is, for a progress line.
struct RunProgress {
  std::uint64_t steps = 0;
  std::uint64_t total_steps = 0;
  double simulated_s = 0.0;
  double total_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t faults = 0;  // controller steps whose status was not ok (control::StepStatus)
};
using ProgressFn = std::function<void(const RunProgress&)>;

// Runs the whole scenario; every row goes to `log` if given; `progress` (if set) is called about
// every `progress_period_s` of wall time and once at the end. Not RT-safe.
RunResult run(const ScenarioConfig& scenario, CsvLogWriter* log = nullptr,
              const ProgressFn& progress = {}, double progress_period_s = 1.0);

// metrics.json: the scenario (name, source, seed, durations, rates, actuation) and the metrics,
// in a fixed key order. Not RT-safe.
nlohmann::ordered_json run_json(const ScenarioConfig& scenario, const Metrics& metrics);

}  // namespace adrc::sim
