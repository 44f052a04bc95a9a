// The bus fault stage of a run (hil-run with a scenario that has `faults:`): hil-fault between the
// controller's interface (LaunchConfig::iface) and the plant's (LaunchConfig::plant_iface), reading
// the plan from the run folder's scenario.yaml (its `faults:` section, so the plan applied is the
// one kept), with its windows counted from the first frame it forwards (the controller's first
// frame, which is also what starts the plant's t = 0: docs/faults.md, "In a scenario"). Its
// summary is DIR/faults-summary.json and its output DIR/faults.log. Kept apart from the launcher's
// body so that the launcher only calls these. Not RT-safe.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/process/child_process.hpp"
#include "hil/process/launcher.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {

// The interface hil-plant is started on: the plant's when there is a fault stage, else iface.
const std::string& plant_iface_of(const LaunchConfig& c, const sim::ScenarioConfig& scenario);

// `args` with the value after "--can" replaced by `iface` (the plant's arguments).
std::vector<std::string> with_can(std::vector<std::string> args, const std::string& iface);

// "" when the configuration can run the scenario's faults (or it has none), else why not (a usage
// error: no --plant-can, or the same interface twice).
std::string check_fault_stage(const LaunchConfig& c, const sim::ScenarioConfig& scenario);

// Starts hil-fault into `injector` when the scenario has faults and waits (up to 5 s) until it
// forwards; leaves it empty when there are none. Throws std::runtime_error (with the last lines
// of its log) when it cannot start or ends before forwarding.
void start_fault_stage(const LaunchConfig& c, const sim::ScenarioConfig& scenario,
                       std::optional<ChildProcess>& injector);

// SIGTERM to hil-fault (it writes its summary), then its exit code; reports a failure on err.
int stop_fault_stage(ChildProcess& injector, const LaunchConfig& c, std::FILE* err);

// metrics.json "faults": the injector's exit code and, per direction, its counters (seen,
// forwarded, dropped, corrupted, ... : docs/faults.md) with the totals of frames injected (extra
// frames sent: duplicates, stuck repeats, babble) and affected; {"status": "missing"} when the
// summary could not be read.
nlohmann::ordered_json fault_stage_json(const LaunchConfig& c, int exit_code);

}  // namespace adrc::hil
