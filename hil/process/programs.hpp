// hil-controller and hil-plant as programs: their options (the shared set of
// hil/process/options.hpp plus each one's own), the wiring of one process (DDS first, then the
// bus, the log thread, the node, the RT loop and its thread), its end (a signal, the loop
// finishing, a duration) and its summary. The mains in apps/ only call controller_main() /
// plant_main(). Not RT-safe (the RT loops run on their own thread).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "hil/process/bus_services.hpp"
#include "hil/process/options.hpp"
#include "hil/process/scenario_nodes.hpp"

namespace adrc::hil {

// Seams for tests (tests/hil/bridge): the shipped programs leave them empty.
struct ProgramHooks {
  // Called by the DDS writer thread after each sample it wrote, with the time since its first
  // write [ns] (a test stalls the writer here).
  std::function<void(std::int64_t since_first_write_ns)> dds_writer;
};

struct ControllerProgramOptions {
  ProcessOptions process;
  double duration_s = 0.0;  // --duration: stop after this long on the wall clock, 0 = on a signal
  ControllerOptions node;   // node_id, fd and mode are taken from `process`
  BusServiceOptions services;  // --no-dna, --dna-table, --require-escs, --no-esc-check, ...
};

struct PlantProgramOptions {
  ProcessOptions process;
  std::optional<double> duration_s;  // --duration: plant time [s] (default: the scenario's)
  bool no_wait = false;              // --no-wait: start without waiting for the controller
  double start_timeout_s = 30.0;     // --start-timeout
  double lockstep_timeout_s = 0.5;   // --lockstep-timeout
  std::uint32_t lockstep_retries = 5;
  std::optional<plant::EscSource> escs;  // --escs: overrides the scenario's actuation.escs
  PlantOptions node;  // node_id, fd and mode are taken from `process`
};

void add_controller_options(CLI::App& app, ControllerProgramOptions& o);
// Why hil-controller refuses to start: esc actuation on a real (not virtual) CAN interface
// without --arm; "" when it may. Pure.
std::string real_bus_arming_refusal(const std::string& iface, bool esc_actuation,
                                    bool real_can_interface, bool arm);
void add_plant_options(CLI::App& app, PlantProgramOptions& o);

// One run of the process with a loaded scenario; the exit status (docs/hil.md). Throws
// std::exception on a run-time failure (bus, files, DDS).
ExitStatus run_controller(const ControllerProgramOptions& o, const sim::ScenarioConfig& scenario,
                          const ProgramHooks& hooks = {});
ExitStatus run_plant(const PlantProgramOptions& o, const sim::ScenarioConfig& scenario,
                     const ProgramHooks& hooks = {});

// The whole program: options, checks, run; returns the exit status.
int controller_main(int argc, char** argv, const ProgramHooks& hooks = {});
int plant_main(int argc, char** argv, const ProgramHooks& hooks = {});

}  // namespace adrc::hil
