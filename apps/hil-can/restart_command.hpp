// `hil-can restart IFACE NODE`: uavcan.protocol.RestartNode (magic 0xACCE551B1E), then watch
// the node come back (a NodeStatus with a lower uptime).
//
// `hil-can esc-test IFACE INDEX THROTTLE SECONDS`: the motor test of ground-station software:
// ArmingStatus (armed) and RawCommand with THROTTLE at index INDEX (zeros for the lower
// indices) at a fixed rate, then zeros and disarm. The throttle is capped (--max-throttle);
// on an interface that is not virtual it runs only with --arm, after a warning to remove the
// propellers.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>

#include "apps/hil-can/bus_command.hpp"

namespace adrc::hil_can {

struct RestartOptions {
  BusOptions bus;
  unsigned node = 0;
  double wait_s = 5.0;  // for the node to come back; 0: do not wait
};

int run_restart(const RestartOptions& options, std::ostream& out, std::ostream& err);
void add_restart_command(CLI::App& app, int& exit_code);

struct EscTestOptions {
  BusOptions bus;
  unsigned index = 0;      // RawCommand index (ESC index) 0..19
  double throttle = 0.0;   // fraction of full scale, -1..1 (negative: reverse, where supported)
  double seconds = 0.0;
  double rate_hz = 100.0;  // RawCommand rate
  double max_throttle = 0.3;
  bool arm = false;        // needed on an interface that is not virtual
  double countdown_s = 3.0;  // after the warning, on a real interface
};

// RawCommand value for a throttle fraction: round(throttle * 8191), clamped. Pure.
int raw_command_value(double throttle) noexcept;

int run_esc_test(const EscTestOptions& options, std::ostream& out, std::ostream& err);
void add_esc_test_command(CLI::App& app, int& exit_code);

}  // namespace adrc::hil_can
