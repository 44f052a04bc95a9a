// hil-fault's JSON summary: the run (how it ended, the interfaces, the seed), the plan's rules,
// and per direction every counter of the fault core (fault::visit_counters, one description of
// the fields) plus what the sockets saw, with each rule's counters. docs/faults.md shows one.
// Not RT-safe (allocates): written once, after the loop.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "apps/hil-fault/bus_forwarder.hpp"
#include "fault/injector.hpp"

namespace adrc::hil_fault {

using Json = nlohmann::ordered_json;

struct RunInfo {
  std::string config;  // the plan's file ("" when only --rule), its section
  std::string section;
  TimeZero time_zero = TimeZero::start;
  bool fd = false;
  double wall_s = 0.0;
  std::size_t loop_allocations = 0;  // heap allocations counted in the forwarding loop
};

// status "ok" unless the run ended with an error ("error": what).
Json summary_json(const ForwarderConfig& config, const RunInfo& info, const RunResult& result,
                  const fault::Injector& injector);

// One line for stderr: "hil-fault: 12.0 s, to_plant 12000 seen ..., to_controller ...".
std::string summary_line(const RunResult& result, const fault::Injector& injector);

// Writes `j` to `path` through a temporary file and a rename (a reader never sees half a file);
// "-" writes to stdout. Throws std::runtime_error naming the path and errno text.
void write_json_file(const std::string& path, const Json& j);

}  // namespace adrc::hil_fault
