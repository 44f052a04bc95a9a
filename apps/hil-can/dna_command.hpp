// `hil-can dna IFACE [--table FILE]`: the dynamic node-ID allocation server for bringing nodes
// up without a controller (docs/protocol.md, "Node-ID allocation").
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>

#include "apps/hil-can/bus_command.hpp"
#include "can/dna_server.hpp"

namespace adrc::hil_can {

struct DnaOptions {
  BusOptions bus;
  std::string table;                // empty: in memory only
  std::optional<double> duration_s;  // run this long; default until Ctrl-C
  bool identify = true;             // GetNodeInfo of nodes seen without an entry
  bool json = false;
};

// One event as a line of text or JSON (t_s: seconds since start). Pure.
std::string format_dna_event(const can::DnaEvent& ev, double t_s, bool json);

int run_dna(const DnaOptions& options, std::ostream& out, std::ostream& err);

void add_dna_command(CLI::App& app, int& exit_code);

}  // namespace adrc::hil_can
