#include "hil/process/scenario_nodes.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::hil {

void check_bench_rates(const sim::ScenarioConfig& s) {
  if (s.rates.imu_rate_hz != s.rates.control_rate_hz) {
    // On the bench the controller runs once per IMU sample.
    throw ConfigError({s.source, "rates.imu_rate_hz", -1, value_text(s.rates.imu_rate_hz),
                       "rates.control_rate_hz = " + value_text(s.rates.control_rate_hz) +
                           " (the controller runs once per IMU sample: set both to the same rate)",
                       "Hz"});
  }
  if (s.plant.actuation.esc_status_rate_hz != 0.0) {
    // The ESCs' speed reports feed the controller's motor model in hil-sim only so far.
    throw ConfigError({s.source, "actuation.esc_status_rate_hz", -1,
                       value_text(s.plant.actuation.esc_status_rate_hz),
                       "0 on the bench (esc.Status does not reach the controller yet; hil-sim only)",
                       "Hz"});
  }
}

const char* actuation_name(control::ActuationKind kind) noexcept {
  return kind == control::ActuationKind::esc ? "esc" : "torque";
}

void check_escs_mode(const sim::ScenarioConfig& s, RunMode mode, const char* program) {
  if (s.plant.actuation.escs == plant::EscSource::external && mode == RunMode::lockstep) {
    // Real ESCs answer on their own clock: nothing could hold them to the plant's steps.
    throw ConfigError({program, "--mode", -1, "lockstep",
                       "realtime with external ESCs (actuation.escs = external, --escs "
                       "external): real ESCs run on the wall clock",
                       ""});
  }
}

const char* escs_name(plant::EscSource escs) noexcept {
  return escs == plant::EscSource::external ? "external" : "emulated";
}

ControllerNodeConfig controller_node_config(const sim::ScenarioConfig& s,
                                            const ControllerOptions& o) {
  check_bench_rates(s);
  ControllerNodeConfig c;
  c.controller = s.controller;
  c.node_id = o.node_id;
  c.fd = o.fd;
  c.mode = o.mode;
  require_range("hil-controller", "--max-throttle", o.max_throttle, 1e-3, 1.0, "");
  c.max_throttle = o.max_throttle;
  require_range("hil-controller", "--imu-timeout-periods", o.imu_timeout_periods, 1, 100'000);
  require_range("hil-controller", "--lockstep-imu-timeout", o.lockstep_imu_timeout_s, 0.001, 60.0,
                "s");
  const double period_s = s.control_period_s();
  c.failsafe.imu_timeout_ns =
      o.mode == RunMode::lockstep
          ? static_cast<std::int64_t>(std::llround(o.lockstep_imu_timeout_s * 1e9))
          : static_cast<std::int64_t>(std::llround(o.imu_timeout_periods * period_s * 1e9));
  c.failsafe.max_invalid_in_row = o.max_invalid_in_row;
  c.failsafe.rearm_valid_samples = o.rearm_valid_samples;
  c.failsafe.rearm_ramp_samples = o.rearm_ramp_samples;
  c.validate();
  return c;
}

PlantNodeConfig plant_node_config(const sim::ScenarioConfig& s, const PlantOptions& o) {
  check_bench_rates(s);
  PlantNodeConfig c;
  c.plant = s.plant;
  c.controller = s.controller;
  c.imu_rate_hz = s.rates.imu_rate_hz;
  double rate = s.rates.imu_rate_hz;
  if (o.mode == RunMode::realtime && o.plant_rate_hz > 0.0) {
    require_range("hil-plant", "--plant-rate", o.plant_rate_hz, s.rates.imu_rate_hz, 1e5, "Hz");
    rate = o.plant_rate_hz;
  }
  c.step_period_s = 1.0 / rate;
  c.node_id = o.node_id;
  c.controller_node_id = o.controller_node_id;
  c.esc_node_id_base = o.esc_node_id_base;
  c.esc_static_node_ids = o.static_esc_ids;
  c.fd = o.fd;
  require_range("hil-plant", "--command-timeout", o.command_timeout_s, 0.001, 10.0, "s");
  c.esc.command_timeout_ns = static_cast<std::int64_t>(std::llround(o.command_timeout_s * 1e9));
  c.torque_command_timeout_ns = c.esc.command_timeout_ns;
  check_escs_mode(s, o.mode, "hil-plant");
  if (s.plant.actuation.escs == plant::EscSource::external) {
    require_range("hil-plant", "--esc-status-late", o.esc_status_late_s, 0.001, 10.0, "s");
    require_range("hil-plant", "--esc-silence-timeout", o.esc_silence_timeout_s, 0.001, 60.0,
                  "s");
    c.esc_status_late_ns = static_cast<std::int64_t>(std::llround(o.esc_status_late_s * 1e9));
    c.esc_silence_timeout_ns =
        static_cast<std::int64_t>(std::llround(o.esc_silence_timeout_s * 1e9));
  }
  c.validate();
  return c;
}

}  // namespace adrc::hil
