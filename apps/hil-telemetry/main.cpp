// hil-telemetry: watches the bench's DDS topics.
//   hil-telemetry echo               human-readable, rate-limited view of every topic
//   hil-telemetry record FILE.csv    controller telemetry joined with plant truth by time
//   hil-telemetry stats              rates, gaps by sample counter, latency
// SIGINT / SIGTERM end every command cleanly (record flushes and closes its file).
#include <algorithm>
#include <exception>
#include <iostream>

#include "commands.hpp"

namespace {

using adrc::tools::CommonOptions;

void add_common(CLI::App& cmd, CommonOptions& o) {
  adrc::dds::add_bus_options(cmd, o.bus);
  cmd.add_option("--vehicle", o.vehicle, "only this vehicle id (default: all)")
      ->check(CLI::Range(0, 65535));
  cmd.add_option("--timeout", o.timeout_s,
                 "fail if nothing arrives within this many seconds (0: wait forever)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--duration", o.duration_s, "stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hil-telemetry: watch, record and measure the adrc-hil DDS topics"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();

  adrc::tools::EchoOptions echo;
  CLI::App* echo_cmd =
      app.add_subcommand("echo", "print the latest sample of each topic, rate-limited");
  add_common(*echo_cmd, echo.common);
  echo_cmd->add_option("--rate", echo.rate_hz, "lines per second per topic, at most")
      ->check(CLI::Range(0.01, 1000.0));
  std::vector<std::string> topics;
  echo_cmd
      ->add_option("--topics", topics,
                   "topics to show: telemetry, truth, status, reference (default: all)")
      ->check(CLI::IsMember({"telemetry", "truth", "status", "reference"}))
      ->delimiter(',');

  adrc::tools::RecordOptions record;
  CLI::App* record_cmd =
      app.add_subcommand("record", "write Telemetry joined with PlantTruth (by stamp_ns) to CSV");
  add_common(*record_cmd, record.common);
  record_cmd->add_option("file", record.file, "output CSV file")->required();
  record_cmd->add_option("--count", record.count, "stop after this many rows (0: no limit)");
  record_cmd
      ->add_option("--join-tolerance-ms", record.join_tolerance_ms,
                   "largest |truth stamp - telemetry stamp| joined [ms]")
      ->check(CLI::Range(0.0, 1000.0));
  record_cmd->add_option("--hold-ms", record.hold_ms, "longest a row waits for plant truth [ms]")
      ->check(CLI::Range(0.0, 10000.0));
  record_cmd
      ->add_option("--idle-stop", record.idle_stop_s,
                   "stop when telemetry stops for this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);

  adrc::tools::StatsOptions stats;
  CLI::App* stats_cmd = app.add_subcommand(
      "stats", "rates, gaps by sample counter, latency (source timestamp to reception)");
  add_common(*stats_cmd, stats.common);
  stats_cmd->add_option("--interval", stats.interval_s, "progress line every N seconds (0: none)")
      ->check(CLI::NonNegativeNumber);

  stats_cmd
      ->add_option("--warmup", stats.warmup_s,
                   "leave the first N seconds (after the first sample) out of the latency figures "
                   "(discovery delays the first samples)")
      ->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  adrc::rt::StopSignals stop;  // before any thread (DDS starts its own)
  try {
    if (echo_cmd->parsed()) {
      if (!topics.empty()) {
        auto has = [&topics](const char* t) {
          return std::find(topics.begin(), topics.end(), t) != topics.end();
        };
        echo.telemetry = has("telemetry");
        echo.truth = has("truth");
        echo.status = has("status");
        echo.reference = has("reference");
      }
      return adrc::tools::run_echo(echo, stop);
    }
    if (record_cmd->parsed()) return adrc::tools::run_record(record, stop);
    return adrc::tools::run_stats(stats, stop);
  } catch (const std::invalid_argument& e) {
    std::cerr << "hil-telemetry: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hil-telemetry: " << e.what() << "\n";
    return 1;
  }
}
