#include "apps/hil-can/status_command.hpp"

#include <iostream>
#include <memory>

#include "apps/hil-can/message_json.hpp"

namespace adrc::hil_can {

std::string status_json(const can::InterfaceInfo& info) {
  Json j;
  j["name"] = info.name;
  j["kind"] = can::to_string(info.kind);
  j["virtual"] = info.is_virtual();
  j["up"] = info.up;
  j["mtu"] = info.mtu;
  j["fd_capable"] = info.fd_capable();
  if (info.state) j["state"] = can::to_string(*info.state);
  if (info.bit_timing) {
    j["bitrate_bps"] = info.bit_timing->bitrate_bps;
    j["sample_point_permille"] = info.bit_timing->sample_point_permille;
  }
  if (info.error_counters) {
    j["tx_errors"] = info.error_counters->tx;
    j["rx_errors"] = info.error_counters->rx;
  }
  if (info.restart_ms) j["restart_ms"] = *info.restart_ms;
  return j.dump();
}

int run_status(const StatusOptions& o, std::ostream& out, std::ostream& err) {
  try {
    if (o.bitrate_bps) can::set_bitrate(o.iface, *o.bitrate_bps);
    if (o.restart_ms) can::set_restart_ms(o.iface, *o.restart_ms);
    if (o.restart) can::restart_controller(o.iface);
    const can::InterfaceInfo info = can::query_interface(o.iface);
    if (!info.is_can()) {
      err << "hil-can status: " << o.iface << " is not a CAN interface (" << info.kind_name
          << ")\n";
      return 2;
    }
    out << (o.json ? status_json(info) : can::format_interface_info(info)) << '\n';
    return 0;
  } catch (const can::SocketError& e) {
    err << "hil-can status: " << e.what() << '\n';
    return 1;
  }
}

void add_status_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* sub = app.add_subcommand(
      "status",
      "show an interface: virtual or real, up/down, CAN FD; for a real controller its bit rate, "
      "bus state (error-active / warning / passive / bus-off), error counters and restart-ms");
  sub->add_option("IFACE", o->iface, "CAN network interface, e.g. can0 or vcan0")->required();
  sub->add_flag("--json", o->json, "one JSON object instead of the sentence");
  sub->add_flag("--restart", o->restart, "restart a bus-off controller first (CAP_NET_ADMIN)");
  sub->add_option("--restart-ms", o->restart_ms,
                  "set automatic restart after bus-off [ms], 0 = off (CAP_NET_ADMIN)")
      ->check(CLI::Range(0u, 60000u));
  sub->add_option("--bitrate", o->bitrate_bps,
                  "set the nominal bit rate [bit/s]; the interface must be down (CAP_NET_ADMIN)")
      ->check(CLI::Range(10000u, 1000000u));
  sub->callback([o, &exit_code] { exit_code = run_status(*o, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
