// What hil-can's commands that join a bus as a DroneCAN node share (dna, nodes, param, restart,
// esc-test): the interface and node options, opening the node with clear errors, Ctrl-C, and
// the wording of the usual failures.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "can/dronecan_node.hpp"

namespace adrc::hil_can {

struct BusOptions {
  std::string iface;
  unsigned node_id = can::kDefaultToolNodeId;
  unsigned timeout_ms = 500;  // per service attempt
  unsigned attempts = 3;
};

// IFACE (positional, required), --node-id, --timeout-ms, --attempts.
void add_bus_options(CLI::App* sub, BusOptions& o, unsigned default_node_id);

// How long a command's node listens for another node with its ID [us] (a NodeStatus period and a
// margin), and when it sends its own first NodeStatus: after the listening has been judged.
inline constexpr std::uint64_t kListenBeforeAnnouncingUs = 1'100'000;
inline constexpr std::uint64_t kFirstNodeStatusUs = kListenBeforeAnnouncingUs + 400'000;

// The node the command runs as. Throws can::SocketError (missing interface, no SocketCAN...).
std::unique_ptr<can::DronecanNode> open_node(const BusOptions& o, const std::string& command);

// Ctrl-C / SIGTERM: set a flag the command loops poll (the first signal stops cleanly).
void install_stop_handler();
bool stop_requested() noexcept;

// Runs a bus command: catches the node's errors and prints them as one line
// "hil-can COMMAND: error: ..." (exit status 1). Bad usage found by the body returns 2.
int run_bus_command(const std::string& command, std::ostream& err, const std::function<int()>& body);

// "another node on IFACE uses node ID N ...": the error for a NodeStatus from our own ID.
std::string id_conflict_text(const can::DronecanNode& node);
// For the short-lived tools (nodes, param, restart, esc-test): a conflict is a warning (printed
// once): their calls still match their own transfer IDs, but answers may be lost.
void warn_once_on_id_conflict(const can::DronecanNode& node, std::ostream& err, bool& warned);

// A usage error found after parsing (e.g. a VALUE that does not fit the parameter): exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number for messages: "0.5", "3", "1e+06" (%g). Pure.
std::string number_text(double v);

// "OPERATIONAL", "INITIALIZATION", ... / "OK", "WARNING", ... Pure.
const char* mode_name(std::uint8_t mode) noexcept;
const char* health_name(std::uint8_t health) noexcept;

}  // namespace adrc::hil_can
