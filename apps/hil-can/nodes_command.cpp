#include "apps/hil-can/nodes_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

namespace adrc::hil_can {
namespace {

namespace dc = can::dronecan;

constexpr std::uint64_t kOfflineUs = std::uint64_t{dc::NodeStatus::kOfflineTimeoutMs} * 1000;

bool online(const NodeList::Node& n, std::uint64_t now_us) {
  return now_us < n.last_seen_us + kOfflineUs;
}

}  // namespace

void NodeList::on_node_status(std::uint8_t node_id, const dc::NodeStatus& status,
                              std::uint64_t now_us) {
  auto [it, inserted] = nodes_.try_emplace(node_id);
  Node& n = it->second;
  if (inserted) n.first_seen_us = now_us;
  if (!inserted && status.uptime_sec < n.status.uptime_sec) {
    n.info.reset();  // it restarted: it may be another firmware now
    n.info_requested = false;
    n.info_failed = false;
  }
  n.status = status;
  n.last_seen_us = now_us;
  ++n.statuses;
}

void NodeList::on_info(std::uint8_t node_id, const dc::GetNodeInfo::Response& info) {
  Node& n = nodes_[node_id];
  n.info = info;
  n.info_failed = false;
}

void NodeList::on_info_failed(std::uint8_t node_id) {
  nodes_[node_id].info_failed = true;
}

std::optional<std::uint8_t> NodeList::next_to_ask() {
  for (auto& [id, n] : nodes_) {
    if (!n.info_requested) {
      n.info_requested = true;
      return id;
    }
  }
  return std::nullopt;
}

void NodeList::ask_later(std::uint8_t node_id) {
  if (auto it = nodes_.find(node_id); it != nodes_.end()) it->second.info_requested = false;
}

bool NodeList::settled() const {
  return std::all_of(nodes_.begin(), nodes_.end(), [](const auto& kv) {
    const Node& n = kv.second;
    return n.info_requested && (n.info || n.info_failed);
  });
}

std::string software_version_text(const dc::SoftwareVersion& v) {
  std::string s = std::to_string(v.major) + "." + std::to_string(v.minor);
  char buf[40];
  if ((v.optional_field_flags & dc::SoftwareVersion::kFlagVcsCommit) != 0) {
    std::snprintf(buf, sizeof buf, ".%08x", v.vcs_commit);
    s += buf;
  }
  if ((v.optional_field_flags & dc::SoftwareVersion::kFlagImageCrc) != 0) {
    std::snprintf(buf, sizeof buf, " crc %016llx", static_cast<unsigned long long>(v.image_crc));
    s += buf;
  }
  return s;
}

std::string uptime_text(std::uint32_t seconds) {
  char buf[32];
  const unsigned d = seconds / 86400, h = seconds / 3600 % 24, m = seconds / 60 % 60, s = seconds % 60;
  if (d > 0) {
    std::snprintf(buf, sizeof buf, "%ud %02u:%02u:%02u", d, h, m, s);
  } else {
    std::snprintf(buf, sizeof buf, "%u:%02u:%02u", h, m, s);
  }
  return buf;
}

std::string format_node_table(const NodeList& list, std::uint64_t now_us) {
  std::vector<std::vector<std::string>> rows = {
      {"NID", "NAME", "MODE", "HEALTH", "UPTIME", "VSSC", "SW", "HW", "UNIQUE ID"}};
  for (const auto& [id, n] : list.nodes()) {
    std::string name = "?", sw = "?", hw = "?", uid = "?";
    if (n.info) {
      name = std::string(n.info->name.str());
      sw = software_version_text(n.info->software_version);
      hw = std::to_string(n.info->hardware_version.major) + "." +
           std::to_string(n.info->hardware_version.minor);
      uid = dc::unique_id_text(n.info->hardware_version.unique_id);
    } else if (n.info_failed) {
      name = "(no GetNodeInfo answer)";
    }
    rows.push_back({std::to_string(id), name,
                    online(n, now_us) ? mode_name(n.status.mode) : "OFFLINE",
                    health_name(n.status.health), uptime_text(n.status.uptime_sec),
                    std::to_string(n.status.vendor_specific_status_code), sw, hw, uid});
  }
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
  }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c) {
      const std::string& cell = r[c];
      const std::string pad(width[c] - cell.size(), ' ');
      line += c == 0 ? pad + cell : cell + (c + 1 < r.size() ? pad : std::string());
      if (c + 1 < r.size()) line += "  ";
    }
    out += line + "\n";
  }
  return out;
}

Json node_list_json(const NodeList& list, std::uint64_t now_us) {
  Json arr = Json::array();
  for (const auto& [id, n] : list.nodes()) {
    Json j;
    j["node_id"] = id;
    j["online"] = online(n, now_us);
    j["health"] = health_name(n.status.health);
    j["mode"] = mode_name(n.status.mode);
    j["sub_mode"] = n.status.sub_mode;
    j["uptime_sec"] = n.status.uptime_sec;
    j["vendor_specific_status_code"] = n.status.vendor_specific_status_code;
    j["last_seen_s_ago"] = static_cast<double>(now_us - n.last_seen_us) / 1e6;
    if (n.info) {
      const auto& sw = n.info->software_version;
      const auto& hw = n.info->hardware_version;
      j["name"] = std::string(n.info->name.str());
      Json swj{{"major", sw.major}, {"minor", sw.minor}};
      if ((sw.optional_field_flags & dc::SoftwareVersion::kFlagVcsCommit) != 0) {
        swj["vcs_commit"] = sw.vcs_commit;
      }
      if ((sw.optional_field_flags & dc::SoftwareVersion::kFlagImageCrc) != 0) {
        swj["image_crc"] = sw.image_crc;
      }
      j["software_version"] = swj;
      j["hardware_version"] = Json{{"major", hw.major}, {"minor", hw.minor}};
      j["unique_id"] = dc::unique_id_text(hw.unique_id);
      j["certificate_of_authenticity_bytes"] = hw.certificate_of_authenticity.len;
    } else {
      j["name"] = nullptr;
      j["info_error"] = n.info_failed ? "no GetNodeInfo answer" : "not asked yet";
    }
    arr.push_back(j);
  }
  return arr;
}

int run_nodes(const NodesOptions& o, std::ostream& out, std::ostream& err) {
  return run_bus_command("nodes", err, [&] {
    auto node = open_node(o.bus, "nodes");
    bool id_warned = false;
    install_stop_handler();
    NodeList list;
    node->on_transfer([&](const dc::RxTransfer& t) {
      if (t.kind != dc::TransferKind::message) return;
      if (t.anonymous && t.data_type_id == dc::Allocation::kDataTypeId) {
        list.on_anonymous_request();
      } else if (!t.anonymous && t.data_type_id == dc::NodeStatus::kDataTypeId) {
        dc::NodeStatus ns;
        if (dc::decode(t.payload, ns) == dc::DecodeStatus::ok) {
          list.on_node_status(t.source_node, ns, t.timestamp_us);
        }
      }
    });
    const auto ask = [&] {
      while (const auto id = list.next_to_ask()) {
        const std::uint8_t target = *id;
        const int h = node->call(dc::GetNodeInfo::kDataTypeId, dc::GetNodeInfo::kSignature,
                                 target, {}, [&list, target](const dc::ServiceEvent& ev) {
                                   dc::GetNodeInfo::Response info;
                                   if (ev.kind == dc::ServiceEvent::Kind::response &&
                                       dc::decode(ev.payload, info) == dc::DecodeStatus::ok) {
                                     list.on_info(target, info);
                                   } else {
                                     list.on_info_failed(target);
                                   }
                                 });
        if (h < 0) {
          list.ask_later(target);  // every call slot busy: the next loop asks
          break;
        }
      }
    };
    const bool tty = ::isatty(STDOUT_FILENO) != 0 && &out == &std::cout;
    const std::uint64_t start = can::DronecanNode::now_us();
    const double listen_s = o.duration_s.value_or(o.watch ? 1e9 : 1.5);
    const std::uint64_t end = start + static_cast<std::uint64_t>(listen_s * 1e6);
    std::uint64_t next_refresh = start + 1'000'000;
    const auto print = [&](std::uint64_t now) {
      if (o.json) {
        out << node_list_json(list, now).dump() << std::endl;
      } else {
        if (o.watch && tty) out << "\033[H\033[J";
        if (o.watch) {
          out << "hil-can nodes " << o.bus.iface << ": " << list.nodes().size() << " node(s), "
              << static_cast<int>((now - start) / 1'000'000) << " s\n";
        }
        out << format_node_table(list, now) << (o.watch && !tty ? "\n" : "") << std::flush;
      }
    };
    while (!stop_requested() && can::DronecanNode::now_us() < end) {
      node->spin_once(50'000);
      ask();
      warn_once_on_id_conflict(*node, err, id_warned);
      const std::uint64_t now = can::DronecanNode::now_us();
      if (o.watch && now >= next_refresh) {
        print(now);
        next_refresh += 1'000'000;
      }
    }
    if (o.watch) return 0;
    // Let the GetNodeInfo calls in flight finish.
    node->spin_until([&] { return list.settled() || stop_requested(); },
                     std::uint64_t{o.bus.timeout_ms} * 1000 * (o.bus.attempts + 1));
    const std::uint64_t now = can::DronecanNode::now_us();
    if (list.nodes().empty() && !o.json) {
      err << "hil-can nodes: no NodeStatus on " << o.bus.iface << " within " << listen_s << " s";
      if (list.anonymous_requests() > 0) {
        err << "; " << list.anonymous_requests()
            << " anonymous node-ID allocation request(s) seen: nodes are waiting for an ID "
               "(run an allocator: hil-can dna " << o.bus.iface << ")";
      }
      err << "\n";
      return 0;
    }
    print(now);
    if (list.anonymous_requests() > 0 && !o.json) {
      err << "hil-can nodes: also " << list.anonymous_requests()
          << " anonymous allocation request(s): nodes without an ID (hil-can dna "
          << o.bus.iface << ")\n";
    }
    return 0;
  });
}

void add_nodes_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<NodesOptions>();
  CLI::App* sub = app.add_subcommand(
      "nodes",
      "List the DroneCAN nodes on a bus (NodeStatus + GetNodeInfo): ID, name, mode, health, "
      "uptime, vendor status, software / hardware version, unique ID");
  add_bus_options(sub, o->bus, can::kDefaultToolNodeId);
  sub->add_flag("--json", o->json, "a JSON array (with --watch: one per refresh, one per line)");
  sub->add_flag("--watch", o->watch, "refresh every second until Ctrl-C (or --duration)");
  sub->add_option("--duration", o->duration_s,
                  "listening time [s] (default 1.5; with --watch: until Ctrl-C)")
      ->check(CLI::Range(0.1, 1e7));
  sub->callback([o, &exit_code] { exit_code = run_nodes(*o, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
