#include "hil/esc/esc_bench.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "common/config_error.hpp"
#include "common/data_files.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {
namespace {

namespace dc = can::dronecan;

constexpr std::uint64_t kMaxWaitUs = 100'000;

}  // namespace

void add_esc_bench_options(CLI::App& app, EscBenchOptions& o) {
  app.add_option("IFACE", o.iface, "SocketCAN interface (vcan0, can0)")->required();
  app.add_option("--count", o.count, "ESC nodes in this process")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  app.add_option("--first-index", o.first_index,
                 "ESC_INDEX of the first ESC (the others follow); also offsets the unique IDs")
      ->capture_default_str()
      ->check(CLI::Range(0, 19));
  app.add_option("--node-id", o.node_id,
                 "static node ID of the first ESC (the others follow); default: anonymous, "
                 "allocated by the bus's allocation server (hil-controller, hil-can dna)")
      ->check(CLI::Range(1, 127));
  app.add_option("--preferred-node-id", o.preferred_node_id,
                 "node ID the first ESC asks for in the allocation (the others follow)")
      ->check(CLI::Range(1, 127));
  app.add_option("--uid-base", o.uid_base,
                 "unique ID (32 hex digits) of ESC_INDEX 0; ESC k gets it + k")
      ->capture_default_str();
  app.add_option("--state", o.state_dir,
                 "folder of the ESCs' saved parameters (one file per unique ID); without it, "
                 "ExecuteOpcode SAVE answers not ok");
  app.add_option("--scenario", o.scenario,
                 "scenario whose vehicle.motor the motor model takes (w_max, tau, k_m)")
      ->capture_default_str();
  app.add_option("--status-rate-hz", o.status_rate_hz,
                 "uavcan.equipment.esc.Status per ESC [Hz] (TELEM_RATE_HZ's default)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--command-timeout-ms", o.command_timeout_ms,
                 "no RawCommand for this long: the output goes to zero (CMD_TIMEOUT_MS's default)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--battery-voltage", o.battery_voltage_V,
                 "voltage reported in esc.Status [V] (BATTERY_V's default)")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 100.0));
  app.add_option("--name", o.name, "node name in GetNodeInfo")->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the allocation request timing")->capture_default_str();
}

std::vector<EscNodeConfig> esc_node_configs(const EscBenchOptions& o) {
  constexpr const char* kOwner = "hil-esc";
  require_range(kOwner, "--count", o.count, 1, 20);
  require_range(kOwner, "--first-index", o.first_index, 0, 19);
  require_range(kOwner, "--first-index + --count - 1", o.first_index + o.count - 1, 0, 19);
  if (o.node_id != 0)
    require_range(kOwner, "--node-id + --count - 1", o.node_id + o.count - 1, 1, 125);
  if (o.preferred_node_id != 0) {
    require_range(kOwner, "--preferred-node-id + --count - 1", o.preferred_node_id + o.count - 1, 1,
                  125);
  }
  const auto base = dc::parse_unique_id(o.uid_base);
  if (!base) {
    throw ConfigError(
        {kOwner, "--uid-base", -1, o.uid_base, "32 hex digits", "", "is not a unique ID"});
  }
  if (!o.state_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.state_dir, ec);
    if (ec || !std::filesystem::is_directory(o.state_dir)) {
      throw ConfigError({kOwner, "--state", -1, o.state_dir, "a folder it can create or write", "",
                         "is not a folder (" + ec.message() + ")"});
    }
  }
  const sim::ScenarioConfig scenario =
      sim::load_scenario(find_data_file(o.scenario, "scenarios", ".yaml"));
  std::vector<EscNodeConfig> out;
  for (int k = 0; k < o.count; ++k) {
    EscNodeConfig c;
    c.iface = o.iface;
    c.unique_id = esc_unique_id(*base, static_cast<unsigned>(o.first_index + k));
    c.node_id = static_cast<std::uint8_t>(o.node_id == 0 ? 0 : o.node_id + k);
    c.preferred_node_id =
        static_cast<std::uint8_t>(o.preferred_node_id == 0 ? 0 : o.preferred_node_id + k);
    if (!o.state_dir.empty()) c.state_file = o.state_dir + "/" + dc::unique_id_text(c.unique_id) + ".params";
    c.name = o.name;
    c.esc_index = static_cast<std::uint8_t>(o.first_index + k);
    c.command_timeout_ms = o.command_timeout_ms;
    c.status_rate_hz = o.status_rate_hz;
    c.motor = scenario.plant.vehicle.motor;
    c.battery_voltage_V = o.battery_voltage_V;
    c.seed = o.seed * 1000 + static_cast<std::uint64_t>(o.first_index + k);
    c.validate();
    out.push_back(c);
  }
  return out;
}

int run_esc_bench(const std::vector<EscNodeConfig>& configs, int first_index,
                  rt::StopSignals& signals, std::ostream& out) {
  std::vector<std::unique_ptr<EscNode>> escs;
  for (std::size_t k = 0; k < configs.size(); ++k) {
    const std::string prefix = "esc " + std::to_string(first_index + static_cast<int>(k)) + ": ";
    const EscNodeConfig& c = configs[k];
    out << prefix << "unique ID " << dc::unique_id_text(c.unique_id) << ", ESC_INDEX " << int{c.esc_index}
        << (c.state_file.empty() ? std::string(", no state file") : ", state " + c.state_file)
        << ", motor w_max " << c.motor.w_max_rad_s << " rad/s tau " << c.motor.tau_motor_s * 1e3
        << " ms, on " << c.iface << std::endl;
    escs.push_back(std::make_unique<EscNode>(
        c, [&out, prefix](const std::string& line) { out << prefix << line << std::endl; }));
  }
  std::vector<pollfd> fds(escs.size() + 1);
  while (true) {
    std::uint64_t now = can::DronecanNode::now_us();
    std::uint64_t next = now + kMaxWaitUs;
    for (const auto& e : escs) next = std::min(next, e->next_event_us());
    const std::uint64_t wait_us = next > now ? next - now : 0;
    fds[0] = {signals.fd(), POLLIN, 0};
    for (std::size_t k = 0; k < escs.size(); ++k) fds[k + 1] = {escs[k]->fd(), POLLIN, 0};
    const timespec ts{static_cast<time_t>(wait_us / 1'000'000),
                      static_cast<long>(wait_us % 1'000'000) * 1000};
    if (::ppoll(fds.data(), fds.size(), &ts, nullptr) < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    if (signals.requested()) break;
    for (std::size_t k = 0; k < escs.size(); ++k) {
      if ((fds[k + 1].revents & (POLLIN | POLLERR)) != 0) escs[k]->on_readable();
    }
    now = can::DronecanNode::now_us();
    for (const auto& e : escs) e->poll(now);
  }
  for (std::size_t k = 0; k < escs.size(); ++k) {
    const EscNodeCounters& c = escs[k]->counters();
    const EscState& s = escs[k]->esc_state();
    out << "esc " << first_index + static_cast<int>(k) << ": stopped: node "
        << int{escs[k]->node_id()} << ", " << c.raw_commands << " RawCommand (" << s.commands
        << " applied, " << s.ignored_disarmed << " while disarmed), " << s.timeouts
        << " command timeouts, " << c.status_sent << " esc.Status, " << c.malformed
        << " malformed, " << c.restarts << " restarts; frames "
        << escs[k]->node_counters().frames_sent << " sent, "
        << escs[k]->node_counters().send_failures << " not sent, "
        << escs[k]->node_counters().frames_received << " received" << std::endl;
  }
  return 0;
}

}  // namespace adrc::hil
