// hil-esc as a whole: a bench of emulated DroneCAN ESCs (hil/esc/esc_node.hpp) in one process on
// one SocketCAN interface, in one poll loop (one thread), until SIGINT / SIGTERM
// (docs/real-escs.md, "Emulated ESCs: hil-esc").
//
//   ESC k (k = 0..count-1) has ESC_INDEX first_index + k by default, the unique ID
//   uid_base + first_index + k (so processes with different --first-index differ), the static
//   node ID node_id + k when node_id > 0 (else it starts anonymous and asks for
//   preferred_node_id + k, or no preference), and the state file
//   STATE_DIR/<unique ID in hex>.params.
//   The motor model's parameters are the scenario's vehicle.motor (default
//   scenarios/paper-esc.yaml), so that the ESCs spin up as hil-plant's emulated ones do.
//
// Every event is one line on `out`: "esc K: allocated node 125", "esc K: set ESC_INDEX = 2",
// "esc K: saved", "esc K: restarting", ... Not RT-safe.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "hil/esc/esc_node.hpp"
#include "rt/stop_signals.hpp"

namespace adrc::hil {

struct EscBenchOptions {
  std::string iface;
  int count = 1;              // [1, 20]
  int first_index = 0;        // ESC_INDEX of the first ESC, [0, 19]
  int node_id = 0;            // static node ID of the first ESC; 0: anonymous, allocated
  int preferred_node_id = 0;  // asked for by the first ESC in the allocation; 0: none
  std::string uid_base = "68696c2d657363000000000000000000";  // "hil-esc" + zeros
  std::string state_dir;  // "": nothing persists (SAVE answers not ok)
  std::string scenario = "paper-esc";
  int status_rate_hz = 50;         // esc.Status per ESC (hil-plant's ESCs: 50 Hz)
  int command_timeout_ms = 250;    // AM32's
  double battery_voltage_V = 4.0;  // hil-plant's
  std::string name = "org.adrc-hil.hil-esc";
  std::uint64_t seed = 1;
};

void add_esc_bench_options(CLI::App& app, EscBenchOptions& o);

// The nodes' configurations: checks the options and loads the scenario's motor. Throws
// ConfigError (an option) or sim::ScenarioError.
std::vector<EscNodeConfig> esc_node_configs(const EscBenchOptions& o);

// Runs the nodes until a signal (returns 0) or the interface fails (throws). Opening them throws
// SocketError (no such interface: the message says how to create it).
int run_esc_bench(const std::vector<EscNodeConfig>& configs, int first_index,
                  rt::StopSignals& signals, std::ostream& out);

}  // namespace adrc::hil
