// The summary each HIL process writes next to its CSV log when it exits (and prints one line
// of): what ran, how it ended, the real-time set-up it got, the timing statistics, the heap
// allocations counted in its RT loop after the warm-up, the failsafe events, and every counter
// of the bus, the decoders and the node. Keys in a fixed order. Not RT-safe.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hil/loop/controller_loop.hpp"
#include "hil/loop/plant_loop.hpp"
#include "hil/node/controller_node.hpp"
#include "hil/node/plant_node.hpp"
#include "hil/node/run_mode.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/rt_setup_report.hpp"

namespace adrc::hil {

using Json = nlohmann::ordered_json;

// What ran (the process's own description, filled by its main).
struct RunInfo {
  std::string program;   // "hil-controller", "hil-plant"
  std::string scenario;  // name
  std::string source;    // file
  RunMode mode = RunMode::realtime;
  std::string iface;
  bool fd = false;
  std::string actuation;  // "torque", "esc"
  double rate_hz = 0.0;   // IMU / control rate
  std::string ended_by;   // "SIGTERM", "finished", "duration", "error: ..."
  double wall_time_s = 0.0;
};

RunInfo run_info(std::string program, std::string scenario, std::string source, RunMode mode,
                 std::string iface, bool fd, std::string actuation, double rate_hz);

Json latency_json(const rt::LatencySummary& s);
Json rt_json(const rt::RtSetupReport& report);
Json run_info_json(const RunInfo& info);

Json controller_summary(const RunInfo& info, const rt::RtSetupReport& report,
                        const ControllerNode& node, const ControllerLoopResult& loop,
                        const CanBus& bus, std::uint64_t records_dropped);
Json plant_summary(const RunInfo& info, const rt::RtSetupReport& report, const PlantNode& node,
                   const PlantLoopResult& loop, const CanBus& bus, std::uint64_t records_dropped);

// The one line printed at exit, e.g. "hil-controller: SIGTERM after 20.1 s: 5000 samples,
// failsafes 0, RT allocations after warm-up 0, ...".
std::string controller_line(const RunInfo& info, const ControllerNode& node,
                            const ControllerLoopResult& loop);
std::string plant_line(const RunInfo& info, const PlantNode& node, const PlantLoopResult& loop);

// Writes json.dump(2) + "\n" to path; throws std::runtime_error naming it on failure.
void write_json(const std::string& path, const Json& json);

}  // namespace adrc::hil
