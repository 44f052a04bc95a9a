#include "apps/hil-can/restart_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "can/bench_frames.hpp"
#include "can/interface.hpp"

namespace adrc::hil_can {
namespace {

namespace dc = can::dronecan;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

// The latest NodeStatus of one node.
struct Watched {
  std::optional<std::uint32_t> uptime;
  std::uint64_t last_seen_us = 0;
};

}  // namespace

int run_restart(const RestartOptions& o, std::ostream& out, std::ostream& err) {
  return run_bus_command("restart", err, [&]() -> int {
    // One attempt only: a node that restarts at once (AM32 does, before it answers) and comes
    // back quickly would restart again on a retry. A longer wait instead.
    BusOptions bus = o.bus;
    bus.attempts = 1;
    bus.timeout_ms = std::max(bus.timeout_ms, 1000u);
    auto node = open_node(bus, "restart");
    bool id_warned = false;
    const auto target = static_cast<std::uint8_t>(o.node);
    Watched w;
    bool restarted = false;
    std::uint32_t uptime_before = 0;
    bool request_sent = false;
    node->on_transfer([&](const dc::RxTransfer& t) {
      if (t.kind != dc::TransferKind::message || t.anonymous ||
          t.data_type_id != dc::NodeStatus::kDataTypeId || t.source_node != target) {
        return;
      }
      dc::NodeStatus ns;
      if (dc::decode(t.payload, ns) != dc::DecodeStatus::ok) return;
      // Back from a restart: a lower uptime, or silent for a while (it may have restarted
      // within the second it had been up).
      if (request_sent && w.uptime &&
          (ns.uptime_sec < uptime_before || t.timestamp_us > w.last_seen_us + 1'500'000)) {
        restarted = true;
      }
      w.uptime = ns.uptime_sec;
      w.last_seen_us = t.timestamp_us;
    });
    // Its uptime now, to recognise it when it comes back.
    node->spin_until([&] { return w.uptime.has_value(); }, 1'500'000);
    if (!w.uptime) {
      err << "hil-can restart: no NodeStatus from node " << o.node << " on " << o.bus.iface
          << " within 1.5 s; sending the request anyway\n";
    }
    uptime_before = w.uptime.value_or(0);
    request_sent = true;
    const std::uint64_t sent_us = can::DronecanNode::now_us();
    const auto r = node->call_blocking<dc::RestartNode>(target, dc::RestartNode::Request{});
    warn_once_on_id_conflict(*node, err, id_warned);
    if (r && !r.response->ok) {
      err << "hil-can restart: node " << o.node << " refused to restart (ok = false)\n";
      return 1;
    }
    if (r) {
      out << "node " << o.node << " accepted the restart\n" << std::flush;
    } else {
      err << "hil-can restart: " << r.error << " (some nodes restart before they answer)\n";
    }
    if (o.wait_s <= 0) return r ? 0 : 1;
    node->spin_until([&] { return restarted; },
                     static_cast<std::uint64_t>(o.wait_s * 1e6));
    const double after = static_cast<double>(w.last_seen_us - sent_us) / 1e6;
    if (restarted) {
      out << "node " << o.node << " is back after " << seconds_text(after) << " (uptime "
          << *w.uptime << " s, was " << uptime_before << " s)\n";
      return 0;
    }
    if (r) {
      err << "hil-can restart: warning: node " << o.node
          << " did not come back (no NodeStatus with a lower uptime) within "
          << seconds_text(o.wait_s)
          << "; a node that asks for a dynamic node ID needs an allocator (hil-can dna "
          << o.bus.iface << ")\n";
      return 0;
    }
    err << "hil-can restart: node " << o.node << " neither answered nor restarted\n";
    return 1;
  });
}

void add_restart_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<RestartOptions>();
  CLI::App* sub = app.add_subcommand(
      "restart",
      "Restart a node (uavcan.protocol.RestartNode, magic 0xACCE551B1E) and watch it come back");
  add_bus_options(sub, o->bus, can::kDefaultToolNodeId);
  sub->add_option("NODE", o->node, "the node's ID")->required()->check(CLI::Range(1u, 127u));
  sub->add_option("--wait", o->wait_s,
                  "seconds to wait for the node to come back (a lower uptime); 0: do not wait")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 600.0));
  sub->callback([o, &exit_code] { exit_code = run_restart(*o, std::cout, std::cerr); });
}

int raw_command_value(double throttle) noexcept {
  const double v = std::round(std::clamp(throttle, -1.0, 1.0) * dc::RawCommand::kCmdMax);
  return std::clamp(static_cast<int>(v), dc::RawCommand::kCmdMin, dc::RawCommand::kCmdMax);
}

int run_esc_test(const EscTestOptions& o, std::ostream& out, std::ostream& err) {
  return run_bus_command("esc-test", err, [&]() -> int {
    if (std::abs(o.throttle) > o.max_throttle) {
      throw UsageError("throttle " + number_text(o.throttle) + " is above --max-throttle " +
                       number_text(o.max_throttle) + " (raise the cap explicitly if you mean it)");
    }
    const can::InterfaceInfo info = can::query_interface(o.bus.iface);
    if (!info.is_can()) throw UsageError(o.bus.iface + " is not a CAN interface");
    const int pct = static_cast<int>(std::lround(o.throttle * 100));
    err << "WARNING: esc-test spins the motor of ESC index " << o.index << " at " << pct
        << " % for " << o.seconds << " s on " << o.bus.iface
        << ". REMOVE THE PROPELLERS. Ctrl-C stops it.\n";
    if (!info.is_virtual() && !o.arm) {
      throw UsageError("refusing to run a motor on " + o.bus.iface +
                       ", a real CAN interface, without --arm (remove the propellers first)");
    }
    auto node = open_node(o.bus, "esc-test");
    bool id_warned = false;
    install_stop_handler();
    if (!info.is_virtual()) {
      for (double left = o.countdown_s; left > 0 && !stop_requested(); left -= 1.0) {
        err << "starting in " << static_cast<int>(std::ceil(left)) << " s...\n";
        node->spin_for(static_cast<std::uint64_t>(std::min(left, 1.0) * 1e6));
      }
      if (stop_requested()) {
        err << "hil-can esc-test: stopped before the start\n";
        return 0;
      }
    }
    std::uint64_t statuses = 0;
    std::optional<dc::EscStatus> last;
    std::uint8_t status_node = 0;
    node->on_transfer([&](const dc::RxTransfer& t) {
      if (t.kind != dc::TransferKind::message || t.data_type_id != dc::EscStatus::kDataTypeId) return;
      dc::EscStatus s;
      if (dc::decode(t.payload, s) != dc::DecodeStatus::ok || s.esc_index != o.index) return;
      ++statuses;
      last = s;
      status_node = t.source_node;
    });
    dc::RawCommand cmd;
    cmd.count = static_cast<std::uint8_t>(o.index + 1);
    dc::ArmingStatus armed;
    armed.status = dc::ArmingStatus::kFullyArmed;
    const std::uint64_t period = static_cast<std::uint64_t>(1e6 / o.rate_hz);
    const std::uint64_t start = can::DronecanNode::now_us();
    const std::uint64_t end = start + static_cast<std::uint64_t>(o.seconds * 1e6);
    std::uint64_t next_cmd = start, next_arm = start, next_print = start + 1'000'000;
    std::uint64_t commands = 0;
    const auto spin_to = [&](std::uint64_t t) {
      const std::uint64_t now = can::DronecanNode::now_us();
      node->spin_once(t > now ? t - now : 0);
    };
    while (!stop_requested()) {
      const std::uint64_t now = can::DronecanNode::now_us();
      if (now >= end) break;
      if (now >= next_arm) {
        node->broadcast(armed, can::bench::kArmingStatusPriority);
        next_arm += 100'000;
      }
      if (now >= next_cmd) {
        cmd.cmd[o.index] = raw_command_value(o.throttle);
        commands += node->broadcast(cmd, can::bench::kRawCommandPriority);
        next_cmd += period;
        if (next_cmd <= now) next_cmd = now + period;  // late (e.g. in the sandbox): no burst
      }
      if (now >= next_print) {
        char line[160];
        if (last) {
          std::snprintf(line, sizeof line,
                        "t=%.1f s: ESC %u (node %u): rpm %d, %.2f V, %.2f A, %.1f K, power %u %%",
                        static_cast<double>(now - start) / 1e6, o.index, status_node, last->rpm,
                        last->voltage, last->current, last->temperature, last->power_rating_pct);
        } else {
          std::snprintf(line, sizeof line, "t=%.1f s: no esc.Status from ESC index %u yet",
                        static_cast<double>(now - start) / 1e6, o.index);
        }
        out << line << std::endl;
        next_print += 1'000'000;
      }
      spin_to(std::min({next_cmd, next_arm, next_print, end}));
    }
    // Stop: zeros for a moment, then disarm.
    cmd.cmd[o.index] = 0;
    for (int i = 0; i < 5; ++i) {
      node->broadcast(cmd, can::bench::kRawCommandPriority);
      node->spin_for(20'000);
    }
    dc::ArmingStatus disarmed;
    for (int i = 0; i < 3; ++i) {
      node->broadcast(disarmed, can::bench::kArmingStatusPriority);
      node->spin_for(20'000);
    }
    err << "hil-can esc-test: " << commands << " RawCommand sent, then zero and disarmed; "
        << statuses << " esc.Status from ESC index " << o.index;
    if (statuses == 0) {
      err << " (is an ESC's ESC_INDEX " << o.index << "? hil-can nodes " << o.bus.iface
          << ", then hil-can param " << o.bus.iface << " NODE ESC_INDEX)";
    }
    err << "\n";
    warn_once_on_id_conflict(*node, err, id_warned);
    return 0;
  });
}

void add_esc_test_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<EscTestOptions>();
  CLI::App* sub = app.add_subcommand(
      "esc-test",
      "Motor test: arm and command one ESC index at a fixed throttle for some seconds "
      "(ArmingStatus + RawCommand), then zero and disarm. REMOVE THE PROPELLERS");
  add_bus_options(sub, o->bus, can::kDefaultToolNodeId);
  sub->add_option("INDEX", o->index, "ESC index (RawCommand array index)")
      ->required()
      ->check(CLI::Range(0u, static_cast<unsigned>(can::dronecan::RawCommand::kMaxCmd - 1)));
  sub->add_option("THROTTLE", o->throttle, "throttle as a fraction of full scale (0.1 = 10 %)")
      ->required()
      ->check(CLI::Range(-1.0, 1.0));
  sub->add_option("SECONDS", o->seconds, "how long")->required()->check(CLI::Range(0.1, 600.0));
  sub->add_option("--rate", o->rate_hz, "RawCommand rate [Hz]")
      ->capture_default_str()
      ->check(CLI::Range(5.0, 1000.0));
  sub->add_option("--max-throttle", o->max_throttle, "refuse a THROTTLE above this")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_flag("--arm", o->arm,
                "needed on a real (not virtual) CAN interface: you have removed the propellers");
  sub->callback([o, &exit_code] { exit_code = run_esc_test(*o, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
