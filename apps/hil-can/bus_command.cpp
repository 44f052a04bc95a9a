#include "apps/hil-can/bus_command.hpp"

#include <csignal>
#include <cstdio>
#include <iostream>

#include "can/interface.hpp"

namespace adrc::hil_can {
namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int) {
  g_stop = 1;
}

}  // namespace

void add_bus_options(CLI::App* sub, BusOptions& o, unsigned default_node_id) {
  o.node_id = default_node_id;
  sub->add_option("IFACE", o.iface, "CAN network interface, e.g. can0 or vcan0")->required();
  sub->add_option("--node-id", o.node_id,
                  "this tool's DroneCAN node ID (126 and 127 are reserved for maintenance tools)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 127u));
  sub->add_option("--timeout-ms", o.timeout_ms, "service call timeout per attempt [ms]")
      ->capture_default_str()
      ->check(CLI::Range(10u, 10000u));
  sub->add_option("--attempts", o.attempts, "service call attempts (first request + retries)")
      ->capture_default_str()
      ->check(CLI::Range(1u, 8u));
}

std::unique_ptr<can::DronecanNode> open_node(const BusOptions& o, const std::string& command) {
  can::DronecanNodeOptions n;
  n.iface = o.iface;
  n.node_id = static_cast<std::uint8_t>(o.node_id);
  n.name = "org.adrc-hil.hil-can." + command;
  n.service_timeout_us = std::uint64_t{o.timeout_ms} * 1000;
  n.service_attempts = static_cast<std::uint8_t>(o.attempts);
  n.software_version.major = 0;
  n.software_version.minor = 1;
  // Listen for a NodeStatus period before announcing: a node already using this ID is heard
  // first, and it is this newcomer that reports the conflict.
  n.first_node_status_delay_us = kFirstNodeStatusUs;
  return std::make_unique<can::DronecanNode>(n);
}

void install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() noexcept {
  return g_stop != 0;
}

int run_bus_command(const std::string& command, std::ostream& err,
                    const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    err << "hil-can " << command << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "hil-can " << command << ": error: " << e.what() << "\n";
    return 1;
  }
}

void warn_once_on_id_conflict(const can::DronecanNode& node, std::ostream& err, bool& warned) {
  if (warned || node.id_conflicts() == 0) return;
  warned = true;
  err << "hil-can: warning: " << id_conflict_text(node) << "\n";
}

std::string id_conflict_text(const can::DronecanNode& node) {
  return "another node on " + node.iface() + " uses node ID " + std::to_string(node.node_id()) +
         " (its NodeStatus was received): two nodes with one ID corrupt each other's transfers; "
         "run with another --node-id";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const char* mode_name(std::uint8_t mode) noexcept {
  switch (mode) {
    case 0:
      return "OPERATIONAL";
    case 1:
      return "INITIALIZATION";
    case 2:
      return "MAINTENANCE";
    case 3:
      return "SOFTWARE_UPDATE";
    case 7:
      return "OFFLINE";
    default:
      return "MODE?";
  }
}

const char* health_name(std::uint8_t health) noexcept {
  static constexpr const char* kNames[] = {"OK", "WARNING", "ERROR", "CRITICAL"};
  return kNames[health & 3u];
}

}  // namespace adrc::hil_can
