// The launcher (hil-run, scripts/hil): one scenario on one bus with both processes. It starts
// hil-plant, then hil-controller (the plant waits for the controller before its t = 0, so the
// order does not matter for the run), waits for the plant to finish (its duration on the wall
// clock in realtime, all samples in lockstep), stops the controller with SIGTERM, checks both
// exit codes, and gathers in the run folder:
//   scenario.yaml                the scenario after the overrides
//   plant.csv, plant-summary.json, plant.log              from hil-plant
//   controller.csv, controller-summary.json, controller.log  from hil-controller
//   log.csv, metrics.json        the two logs joined (hil/log/run_join.hpp) in hil-sim's format,
//                                the metrics computed from it by sim's code, the bus metrics and
//                                the verdict of the scenario's `expect:` (verdict/run_dir.hpp)
//   junit.xml                    the verdict as JUnit XML (an <error> when the run failed)
//   report.html                  scripts/report.py (unless --no-report)
// The run folder must be new or empty; --force empties it first. A run that did not complete
// (a process failed, the timeout, a signal, no sample) is judged "incomplete": metrics.json says
// so (verdict.status, verdict.completed) and junit.xml carries the failure.
// SIGINT / SIGTERM to the launcher stop both processes the same way. Not RT-safe.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "control/attitude_controller.hpp"
#include "hil/node/run_mode.hpp"
#include "plant/plant_config.hpp"

namespace adrc::hil {

struct LaunchConfig {
  std::string scenario;                // file
  std::vector<std::string> overrides;  // --set PATH=VALUE
  std::string iface = "vcan0";
  // The plant's interface when the scenario has faults: hil-fault goes between iface (the
  // controller's) and it (hil/process/fault_stage.hpp). "" without faults.
  std::string plant_iface;
  std::string fault_exe;
  std::vector<std::string> fault_args;  // passed on to hil-fault as they are
  RunMode mode = RunMode::realtime;
  std::string out_dir;
  std::optional<control::ActuationKind> actuation;  // nullopt: the scenario's
  std::optional<plant::EscSource> escs;             // --escs, for hil-plant; nullopt: the scenario's
  bool fd = false;
  std::string plant_exe;
  std::string controller_exe;
  std::vector<std::string> plant_args;       // passed on as they are
  std::vector<std::string> controller_args;  // idem
  // DDS, passed to both programs (docs/dds.md): --no-dds when off, the rest when set.
  bool dds = true;
  std::optional<int> dds_domain;
  std::optional<std::string> dds_topic_prefix;
  std::optional<std::string> dds_security;  // DIR: the roles controller and plant from it
  std::optional<int> vehicle_id;
  std::optional<std::uint32_t> telemetry_decimation;
  double timeout_s = 0.0;  // for the plant to finish; 0: automatic from the duration and mode
  bool force = false;      // empty a non-empty out_dir (else refused)
  bool report = true;      // write report.html
  bool progress = true;    // a progress line on a terminal (never with quiet)
  bool quiet = false;
};

// Exit status: 0 run done, both processes ended well and every criterion passed; 1 a process
// failed or the run did not complete (the message and its log's last lines are printed); 2 a bad
// scenario or option, or a non-empty run folder without force; 3 the run completed and a
// criterion failed; 130 interrupted by a signal.
int launch(const LaunchConfig& config, std::FILE* out, std::FILE* err);

}  // namespace adrc::hil
