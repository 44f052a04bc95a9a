// From a scenario (sim::ScenarioConfig, loaded by sim::load_scenario with the programs' --set
// overrides) and the programs' own options to the node configurations. The controller runs once
// per IMU sample, so the bench needs rates.imu_rate_hz == rates.control_rate_hz; external ESCs
// (actuation.escs) need the plant in realtime. Throws
// std::invalid_argument naming the bad value. Not RT-safe.
#pragma once

#include <cstdint>

#include "hil/node/controller_node.hpp"
#include "hil/node/plant_node.hpp"
#include "hil/node/run_mode.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {

struct ControllerOptions {
  std::uint8_t node_id = can::bench::kControllerNodeId;
  bool fd = false;
  RunMode mode = RunMode::realtime;
  std::uint32_t imu_timeout_periods = 20;  // realtime: silence that trips the failsafe
  double lockstep_imu_timeout_s = 10.0;    // lockstep: the same, as a time
  std::uint32_t max_invalid_in_row = 5;
  std::uint32_t rearm_valid_samples = 50;
  std::uint32_t rearm_ramp_samples = 100;
  double max_throttle = 1.0;  // esc actuation: RawCommand cap, a fraction of full scale
  bool arm = false;           // esc actuation on a real (not virtual) CAN interface: required
};

struct PlantOptions {
  std::uint8_t node_id = can::bench::kPlantNodeId;
  std::uint8_t controller_node_id = can::bench::kControllerNodeId;
  std::uint8_t esc_node_id_base = can::bench::kEscNodeIdBase;
  bool static_esc_ids = false;  // the emulated ESCs: static node IDs, not anonymous and allocated
  bool fd = false;
  RunMode mode = RunMode::realtime;
  double plant_rate_hz = 0.0;       // realtime step rate; 0 = the IMU rate
  double command_timeout_s = 0.25;  // ESC and torque command timeout
  // External ESCs (actuation.escs = external): a report gap counted as late, and the silence
  // that fails the run [s].
  double esc_status_late_s = 0.1;
  double esc_silence_timeout_s = 0.5;
};

// rates.imu_rate_hz must equal rates.control_rate_hz. Throws std::invalid_argument.
void check_bench_rates(const sim::ScenarioConfig& scenario);

// External ESCs (actuation.escs = external) only in realtime; throws ConfigError for lockstep.
void check_escs_mode(const sim::ScenarioConfig& scenario, RunMode mode, const char* program);

ControllerNodeConfig controller_node_config(const sim::ScenarioConfig& scenario,
                                            const ControllerOptions& options);
PlantNodeConfig plant_node_config(const sim::ScenarioConfig& scenario, const PlantOptions& options);

const char* actuation_name(control::ActuationKind kind) noexcept;
const char* escs_name(plant::EscSource escs) noexcept;  // "emulated", "external"

}  // namespace adrc::hil
