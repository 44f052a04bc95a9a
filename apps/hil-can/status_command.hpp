// `hil-can status IFACE`: what the interface is (vcan / real controller), up or down, CAN FD
// capability, and for a real controller its bit rate, bus state, error counters and restart-ms;
// optionally restarts a bus-off controller or sets restart-ms / the bit rate (CAP_NET_ADMIN).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "can/interface.hpp"

namespace adrc::hil_can {

struct StatusOptions {
  std::string iface;
  bool json = false;
  bool restart = false;
  std::optional<std::uint32_t> restart_ms;
  std::optional<std::uint32_t> bitrate_bps;
};

// The interface's facts as one JSON object (keys: name, kind, virtual, up, mtu, fd_capable, and
// for real controllers state, bitrate_bps, sample_point_permille, tx_errors, rx_errors,
// restart_ms). Pure.
std::string status_json(const can::InterfaceInfo& info);

// Applies the requested changes, then prints the status. Returns the exit status; errors go to
// err as one line naming the interface and what to do.
int run_status(const StatusOptions& options, std::ostream& out, std::ostream& err);

void add_status_command(CLI::App& app, int& exit_code);

}  // namespace adrc::hil_can
