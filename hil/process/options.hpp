// What hil-controller and hil-plant share as programs: their common options (one definition, one
// help text), the scenario they load with the same overrides, and how a main ends (one mapping of
// outcomes to exit statuses). CLI11. Not RT-safe.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/attitude_controller.hpp"
#include "dds/cli.hpp"
#include "hil/bridge/dds_bridge.hpp"
#include "hil/node/run_mode.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {

// Exit statuses of the HIL programs (docs/hil.md).
enum class ExitStatus : int {
  ok = 0,            // finished, or stopped by a signal, cleanly
  failure = 1,       // a run-time failure: bus, files, DDS
  usage = 2,         // bad options or scenario: nothing was started
  run_failed = 3,    // the run itself failed (hil-plant: no controller, a sample left unanswered)
  interrupted = 130  // hil-run: stopped by SIGINT / SIGTERM before the end
};

// The options of both processes.
struct ProcessOptions {
  std::string scenario;                             // SCENARIO
  std::vector<std::string> overrides;               // --set PATH=VALUE
  std::string iface = "vcan0";                      // --can
  std::optional<control::ActuationKind> actuation;  // --actuation (else the scenario's)
  RunMode mode = RunMode::realtime;                 // --mode
  bool fd = false;                                  // --fd
  int node_id = 0;                                  // --node-id (the program's default)
  int priority = 80;                                // --priority (SCHED_FIFO, 0 = none)
  std::optional<int> cpu;                           // --cpu
  std::string log_dir = ".";                        // --log
  std::uint64_t warmup = 100;                       // --warmup
  DdsOptions dds;                                   // --dds/--no-dds, --vehicle-id, ...
  dds::BusOptions dds_bus;                          // --domain, --topic-prefix
};

// What differs between the two programs in the shared options.
struct ProgramTraits {
  const char* name;         // "hil-controller"
  const char* log_files;    // "controller.csv and controller-summary.json"
  const char* mode_help;    // what --mode means for this program
  const char* warmup_unit;  // "samples", "steps"
  const char* publishes;    // the DDS sample it writes: "Telemetry", "PlantTruth"
  bool takes_references;    // AttitudeReference (the controller): its limits become options
  int default_node_id;
};

// --mode realtime|lockstep and --actuation esc|torque, as every HIL program spells them.
CLI::Option* add_mode_option(CLI::App& app, RunMode& mode, const std::string& help);
CLI::Option* add_actuation_option(CLI::App& app, std::optional<control::ActuationKind>& actuation);

// Adds the shared options to `app`, writing into `o` (o.node_id gets the default). Not RT-safe.
void add_process_options(CLI::App& app, ProcessOptions& o, const ProgramTraits& traits);

// The scenario's overrides as both programs and the launcher apply them: the --set list, then
// --actuation as "actuation.mode=...".
std::vector<std::string> scenario_overrides(const std::vector<std::string>& overrides,
                                            std::optional<control::ActuationKind> actuation);

// Loads the scenario with those overrides; throws sim::ScenarioError.
sim::ScenarioConfig load_scenario(const ProcessOptions& o);

// A HIL program's main, after its options were added to `app`: parses (CLI11's own errors exit
// 2, --help 0), then `check()` (a std::exception there is a usage error: exit 2, nothing was
// started), then `run()` (a std::exception is a run-time failure: exit 1). Each error is one
// line on stderr, "NAME: error: ...".
int program_main(CLI::App& app, int argc, char** argv, const char* name,
                 const std::function<void()>& check, const std::function<ExitStatus()>& run);

}  // namespace adrc::hil
