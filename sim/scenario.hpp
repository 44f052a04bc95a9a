// A bench scenario: everything the controller and the plant need, the rates, the duration, the
// settling time and the seed, loaded from a YAML file (docs/scenarios.md lists every key).
//
// ScenarioConfig is the aggregate the offline simulator (hil-sim) and the HIL processes share: the
// controller part is a control::AttitudeControllerParams, the plant part a plant::PlantConfig,
// both filled from the file and validated by their own code (the loader calls it and wraps its
// message with the file, the line and the YAML path):
//   scenarios/x.yaml:14: controller.law: BoundedLawParams: m1_Nm.x = -1 is out of range; ...
//   scenarios/x.yaml:31: disturbances[1].cable_load.length_m = 0 is not allowed (allowed: ...)
// Unknown keys, wrong types, missing required keys and bad nesting are rejected the same way.
// Loading is not real-time: it allocates and throws ScenarioError (a std::invalid_argument).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <optional>

#include "control/attitude_controller.hpp"
#include "fault/plan.hpp"
#include "plant/plant_config.hpp"
#include "sim/criteria.hpp"
#include "sim/yaml_reader.hpp"

namespace adrc::sim {

struct Rates {
  double control_rate_hz = 1000.0;    // controller (and log) rate [Hz], [1, 1e5]
  double imu_rate_hz = 1000.0;        // both IMU channels [Hz] (the controller uses the latest)
  double integrator_step_s = 2.5e-4;  // largest RK4 sub-step of the plant [s]
};

struct ScenarioConfig {
  std::string name;
  std::string description;
  std::string source;  // the file (or name) it was loaded from
  std::uint64_t seed = 1;
  double duration_s = 10.0;    // simulated time [s], (0, 86400]
  double settle_time_s = 0.0;  // metrics count samples at t >= settle_time_s, [0, duration_s)
  Rates rates;
  // The controller's part; period_s = 1 / rates.control_rate_hz, actuation from `actuation.mode`.
  control::AttitudeControllerParams controller;
  // The plant's part; integrator_step_s and the IMU rates come from `rates`.
  plant::PlantConfig plant;
  // Its pass/fail criteria (`expect:`, sim/criteria.hpp), in file order.
  std::vector<Criterion> expect;
  // Its bus faults (`faults:`, a fault plan: docs/faults.md), validated; nullopt without the
  // section. hil-sim has no bus and ignores them; hil-run puts hil-fault between the controller's
  // bus and the plant's to apply them (windows from the first frame on the controller's bus).
  std::optional<fault::FaultPlan> faults;
  // The scenario as YAML after --set overrides (what a run directory keeps next to its log).
  std::string effective_yaml;

  double control_period_s() const noexcept { return 1.0 / rates.control_rate_hz; }
  // Control steps in the run: round(duration_s * control_rate_hz), at t_k = k / rate.
  std::uint64_t num_steps() const noexcept;
};

// Copies `rates` into the parts: controller.period_s, plant.integrator_step_s, the IMU rates.
// The loader and the Simulation call it, so a test may change `rates` after loading. RT-safe.
void apply_rates(ScenarioConfig& s) noexcept;

// Reads, applies `overrides` ("path=value", value in YAML, e.g. "controller.eso={bandwidth_rad_s:
// [30, 30, 30]}" or "duration_s=2"; path keys separated by '.', sequence entries as [i]) and
// validates. Throws ScenarioError naming the file, line, path and what is wrong. Reads at most
// kMaxScenarioBytes (a folder, a device such as /dev/zero, a huge or binary file: a clear error).
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;
ScenarioConfig load_scenario(const std::string& path,
                             const std::vector<std::string>& overrides = {});
// The same from YAML text; `source_name` stands for the file in messages.
ScenarioConfig parse_scenario(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides = {});

}  // namespace adrc::sim
