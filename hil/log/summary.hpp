// The summary each HIL process writes next to its CSV log when it exits (and prints one line
// of): what ran, how it ended, the real-time set-up it got, the timing statistics, the heap
// allocations counted in its RT loop after the warm-up, the failsafe events, and every counter
// of the bus, the decoders and the node. Keys in a fixed order. Not RT-safe.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hil/log/record_log.hpp"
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

// A JSON object of every field a visitor lists (visit_counters, visit_rejections, visit_fields
// beside each struct), in its order, under the names it gives: the one description of the
// struct's fields, so that a new counter is one line there and appears here by itself.
template <class T, class Visit>
Json fields_json(const T& fields, Visit visit) {
  Json j = Json::object();
  visit(fields, [&j](const char* name, const auto& value) { j[name] = value; });
  return j;
}
template <class T>
Json counters_json(const T& counters) {
  return fields_json(counters, [](const T& c, auto&& v) { visit_counters(c, v); });
}

// Every rejection of the decoders by kind (can/dronecan/reassembler.hpp, can/bench_frames.hpp),
// in the summaries' "bus" part next to their totals.
Json dronecan_rejections_json(const can::dronecan::RxCounters& counters);
Json bench_rejections_json(const can::bench::BenchCounters& counters);

// The log's part of a summary: whether writing the CSV failed, why, and what it lost.
Json log_health_json(const LogHealth& health);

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
