// `hil-can nodes IFACE [--json] [--watch] [--duration S]`: the nodes on a bus, as the DroneCAN
// GUI tool's node list shows them: from NodeStatus (ID, health, mode, uptime, vendor status)
// and GetNodeInfo (name, software and hardware versions, unique ID).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>

#include "apps/hil-can/bus_command.hpp"
#include "apps/hil-can/message_json.hpp"
#include "can/dronecan/protocol_types.hpp"

namespace adrc::hil_can {

struct NodesOptions {
  BusOptions bus;
  bool json = false;
  bool watch = false;
  std::optional<double> duration_s;  // listening time (default 1.5 s; with --watch: until Ctrl-C)
};

// What the tool knows of the nodes it heard. Pure logic (times given by the caller).
class NodeList {
 public:
  struct Node {
    can::dronecan::NodeStatus status;
    std::uint64_t first_seen_us = 0;
    std::uint64_t last_seen_us = 0;
    std::optional<can::dronecan::GetNodeInfo::Response> info;
    bool info_requested = false;
    bool info_failed = false;
    std::uint64_t statuses = 0;
  };

  // A NodeStatus from node_id at now_us. A node whose uptime went down restarted: its info is
  // asked again.
  void on_node_status(std::uint8_t node_id, const can::dronecan::NodeStatus& status,
                      std::uint64_t now_us);
  void on_info(std::uint8_t node_id, const can::dronecan::GetNodeInfo::Response& info);
  void on_info_failed(std::uint8_t node_id);
  // A node heard but not asked GetNodeInfo yet (marked as asked).
  std::optional<std::uint8_t> next_to_ask();
  // It could not be asked now (every call slot busy): next_to_ask() hands it out again.
  void ask_later(std::uint8_t node_id);
  // Every node asked has answered or given up.
  bool settled() const;
  void on_anonymous_request() { ++anonymous_requests_; }

  const std::map<std::uint8_t, Node>& nodes() const { return nodes_; }
  std::uint64_t anonymous_requests() const { return anonymous_requests_; }

 private:
  std::map<std::uint8_t, Node> nodes_;
  std::uint64_t anonymous_requests_ = 0;
};

// The table (one line per node, offline after 3 s without NodeStatus) and its JSON form. Pure.
std::string format_node_table(const NodeList& list, std::uint64_t now_us);
Json node_list_json(const NodeList& list, std::uint64_t now_us);
// "1.2", "1.2.deadbeef", "1.2 crc 0123456789abcdef". Pure.
std::string software_version_text(const can::dronecan::SoftwareVersion& v);
// "0:01:05" (h:mm:ss; days as "3d 04:05:06"). Pure.
std::string uptime_text(std::uint32_t seconds);

int run_nodes(const NodesOptions& options, std::ostream& out, std::ostream& err);

void add_nodes_command(CLI::App& app, int& exit_code);

}  // namespace adrc::hil_can
