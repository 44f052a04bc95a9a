// hil-telemetry's commands. Each returns the process exit code: 0 success, 1 no data / runtime
// failure (the message says why), 2 bad configuration.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "dds/cli.hpp"
#include "rt/stop_signals.hpp"

namespace adrc::tools {

struct CommonOptions {
  dds::BusOptions bus;
  std::optional<int> vehicle;  // only this vehicle id (default: all)
  double timeout_s = 3.0;      // error if nothing arrives within this time (0: wait forever)
  double duration_s = 0.0;     // stop after this long (0: until SIGINT)
};

struct EchoOptions {
  CommonOptions common;
  double rate_hz = 2.0;  // lines per second per topic, at most
  bool telemetry = true, truth = true, status = true, reference = true;
};

struct RecordOptions {
  CommonOptions common;
  std::string file;
  std::uint64_t count = 0;         // stop after this many telemetry rows (0: no limit)
  double join_tolerance_ms = 5.0;  // largest |truth stamp - telemetry stamp| joined
  double hold_ms = 200.0;          // longest a row waits for plant truth
  double idle_stop_s = 0.0;        // stop when telemetry stops for this long (0: never)
};

struct StatsOptions {
  CommonOptions common;
  double interval_s = 1.0;  // progress line every interval (0: only the final summary)
  double warmup_s = 0.0;    // latency ignores the samples of the first warmup_s after the first
};

// Each runs until its end condition or a SIGINT/SIGTERM/SIGHUP taken through `stop`.
int run_echo(const EchoOptions& options, rt::StopSignals& stop);
int run_record(const RecordOptions& options, rt::StopSignals& stop);
int run_stats(const StatsOptions& options, rt::StopSignals& stop);

// Shared by the commands.
std::optional<std::uint16_t> vehicle_filter(const CommonOptions& options);
// "hil-telemetry: no data on <topics> for <t> s on <bus>: is hil-controller running?"
std::string no_data_message(const std::string& topics, double seconds, const dds::BusConfig& bus);

}  // namespace adrc::tools
