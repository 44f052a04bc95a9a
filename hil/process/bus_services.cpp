#include "hil/process/bus_services.hpp"

#include <algorithm>
#include <cstdio>

#include "hil/loop/can_bus.hpp"

namespace adrc::hil {
namespace {

namespace dc = can::dronecan;

constexpr std::uint64_t kSpinUs = 50'000;

std::string uid_text(const dc::UniqueId& id) {
  char buf[33];
  dc::format_unique_id(id, buf);
  return buf;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

// Kernel filters of the services' socket: Allocation (anonymous requests carry only the type
// ID's two low bits; another allocator's answers the whole ID), NodeStatus, esc.Status, and
// service transfers addressed to this node.
std::vector<can::Filter> service_filters(std::uint8_t node_id) {
  using F = can::Filter;
  return {
      can::dronecan_anonymous_filter(dc::Allocation::kDataTypeId),
      dronecan_message_filter(dc::Allocation::kDataTypeId),
      dronecan_message_filter(dc::NodeStatus::kDataTypeId),
      dronecan_message_filter(dc::EscStatus::kDataTypeId),
      // service_not_message[7]=1, destination[14:8]
      F{0x80u | (std::uint32_t{node_id} << 8), 0x00007F80u, F::Format::extended, false},
  };
}

}  // namespace

void add_bus_service_options(CLI::App& app, BusServiceOptions& o) {
  app.add_flag("!--no-dna", o.dna,
               "no dynamic node-ID allocation server (uavcan.protocol.dynamic_node_id.Allocation): "
               "ESCs that start anonymous (AM32, libcanard's ESC) then get no ID");
  app.add_option("--dna-table", o.dna_table,
                 "allocation table file, kept across runs so that an ESC gets the same ID after a "
                 "power cycle (default: LOG_DIR/dna-table.txt; a corrupt file is an error)");
  app.add_option("--require-escs", o.require_escs,
                 "preflight: before arming, wait for uavcan.equipment.esc.Status from ESC indices "
                 "0..N-1 and refuse to run (exit 4) naming the missing ones (0: no check)")
      ->check(CLI::Range(0, 32))
      ->capture_default_str();
  app.add_option("--preflight-timeout", o.preflight_timeout_s,
                 "how long the preflight waits for the ESCs [s]")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
}

std::string dna_table_path(const BusServiceOptions& o, const std::string& log_dir) {
  return o.dna_table.empty() ? log_dir + "/dna-table.txt" : o.dna_table;
}

std::string PreflightResult::line(const std::string& iface) const {
  std::string seen;
  std::string missing;
  int n_missing = 0;
  for (const PreflightEsc& e : escs) {
    if (e.seen) {
      seen += (seen.empty() ? "" : ", ") + std::string("ESC ") + std::to_string(e.esc_index) +
              " (node " + std::to_string(e.node_id) + ")";
    } else {
      missing += (missing.empty() ? "" : ", ") + std::to_string(e.esc_index);
      ++n_missing;
    }
  }
  std::string ids;
  for (const PreflightNode& n : nodes) ids += (ids.empty() ? "" : " ") + std::to_string(n.node_id);
  if (ids.empty()) ids = "none";
  if (ok) {
    return "preflight: " + std::to_string(escs.size()) + " ESCs report: " + seen + " after " +
           seconds_text(waited_s) + "; nodes on " + iface + ": " + ids;
  }
  return "preflight: ESC " + missing + (n_missing > 1 ? " are" : " is") +
         " missing: no uavcan.equipment.esc.Status with that esc_index within " +
         seconds_text(timeout_s) + " on " + iface + "; seen: " + (seen.empty() ? "none" : seen) +
         "; nodes on the bus: " + ids +
         " (is the ESC powered, allocated (hil-can nodes), its ESC_INDEX set (hil-can param)?)";
}

Json PreflightResult::json() const {
  Json j;
  j["ok"] = ok;
  j["waited_s"] = waited_s;
  j["timeout_s"] = timeout_s;
  Json escs_j = Json::array();
  for (const PreflightEsc& e : escs) {
    escs_j.push_back({{"esc_index", e.esc_index},
                      {"seen", e.seen},
                      {"node_id", e.node_id},
                      {"statuses", e.statuses}});
  }
  j["escs"] = escs_j;
  Json nodes_j = Json::array();
  for (const PreflightNode& n : nodes) {
    nodes_j.push_back({{"node_id", n.node_id},
                       {"health", n.health},
                       {"mode", n.mode},
                       {"uptime_s", n.uptime_sec}});
  }
  j["nodes"] = nodes_j;
  return j;
}

BusServices::BusServices(const BusServiceOptions& options, const std::string& iface,
                         std::uint8_t node_id, const std::string& log_dir)
    : options_(options), iface_(iface), table_path_(dna_table_path(options, log_dir)) {
  dc::AllocationTable table;
  if (options_.dna) {
    store_ = std::make_unique<can::FileAllocationStore>(table_path_);
    store_->lock();          // another allocation server on this table stops this run here
    table = store_->load();  // a corrupt table too, with the line that is wrong
  }
  can::DronecanNodeOptions no;
  no.iface = iface;
  no.node_id = node_id;
  no.name = "org.adrc-hil.controller";
  no.send_node_status = false;  // the RT loop sends the controller's NodeStatus
  no.filters = service_filters(node_id);
  node_ = std::make_unique<can::DronecanNode>(no);
  start_us_ = can::DronecanNode::now_us();
  if (options_.dna) {
    dna_ = std::make_unique<can::DnaServer>(
        *node_, table, store_.get(), /*identify_unknown_nodes=*/true, [this](const can::DnaEvent& ev) {
          const double t = static_cast<double>(ev.timestamp_us - start_us_) / 1e6;
          Json j{{"event", can::to_string(ev.kind)}, {"t_s", t}, {"node_id", ev.node_id}};
          if (ev.kind == can::DnaEvent::Kind::allocated) {
            j["unique_id"] = uid_text(ev.unique_id);
            j["preferred_node_id"] = ev.preferred_node_id;
            std::fprintf(stderr, "hil-controller: dna: node %u allocated to unique ID %s (asked for %u)\n",
                         ev.node_id, uid_text(ev.unique_id).c_str(), ev.preferred_node_id);
          } else if (ev.kind == can::DnaEvent::Kind::other_allocator) {
            j["source_node"] = ev.source;
            std::fprintf(stderr,
                         "hil-controller: dna: warning: node %u answers allocation requests too; "
                         "two allocators on one bus can hand out conflicting IDs (--no-dna)\n",
                         ev.source);
          } else if (ev.kind == can::DnaEvent::Kind::save_failed) {
            j["text"] = ev.text;
            std::fprintf(stderr, "hil-controller: dna: error: %s\n", ev.text.c_str());
          }
          events_.push_back(std::move(j));
        });
  }
  node_->on_transfer([this](const dc::RxTransfer& t) { on_transfer(t); });
}

BusServices::~BusServices() { stop(); }

void BusServices::on_transfer(const dc::RxTransfer& t) {
  if (dna_) dna_->handle(t);
  if (t.kind != dc::TransferKind::message || t.anonymous) return;
  if (t.data_type_id == dc::NodeStatus::kDataTypeId && t.source_node != node_->node_id()) {
    dc::NodeStatus s;
    if (dc::decode(t.payload, s) != dc::DecodeStatus::ok) return;
    auto it = std::find_if(nodes_.begin(), nodes_.end(),
                           [&](const PreflightNode& n) { return n.node_id == t.source_node; });
    if (it == nodes_.end()) {
      nodes_.push_back({t.source_node, 0, 0, 0});
      std::sort(nodes_.begin(), nodes_.end(),
                [](const PreflightNode& a, const PreflightNode& b) { return a.node_id < b.node_id; });
      it = std::find_if(nodes_.begin(), nodes_.end(),
                        [&](const PreflightNode& n) { return n.node_id == t.source_node; });
    }
    it->health = s.health;
    it->mode = s.mode;
    it->uptime_sec = s.uptime_sec;
  } else if (t.data_type_id == dc::EscStatus::kDataTypeId) {
    dc::EscStatus s;
    if (dc::decode(t.payload, s) != dc::DecodeStatus::ok) return;
    for (PreflightEsc& e : escs_) {
      if (e.esc_index != s.esc_index) continue;
      e.seen = true;
      e.node_id = t.source_node;
      ++e.statuses;
    }
  }
}

void BusServices::spin(std::uint64_t max_wait_us) {
  node_->spin_once(max_wait_us);
  if (dna_) dna_->poll();
}

PreflightResult BusServices::preflight(int escs, double timeout_s,
                                       const std::function<bool()>& stop) {
  escs_.clear();
  for (int i = 0; i < escs; ++i) escs_.push_back({static_cast<std::uint8_t>(i), false, 0, 0});
  const std::uint64_t t0 = can::DronecanNode::now_us();
  const auto all_seen = [&] {
    return std::all_of(escs_.begin(), escs_.end(), [](const PreflightEsc& e) { return e.seen; });
  };
  const std::uint64_t budget = static_cast<std::uint64_t>(timeout_s * 1e6);
  while (!all_seen() && !stop()) {
    const std::uint64_t now = can::DronecanNode::now_us();
    if (now - t0 >= budget) break;
    spin(std::min<std::uint64_t>(kSpinUs, budget - (now - t0)));
  }
  PreflightResult r;
  r.ok = all_seen();
  r.waited_s = static_cast<double>(can::DronecanNode::now_us() - t0) / 1e6;
  r.timeout_s = timeout_s;
  r.escs = escs_;
  r.nodes = nodes_;
  return r;
}

void BusServices::start() {
  stop_.store(false);
  thread_ = std::thread([this] {
    try {
      while (!stop_.load(std::memory_order_relaxed)) spin(kSpinUs);
    } catch (const std::exception& e) {
      thread_error_ = e.what();
      std::fprintf(stderr, "hil-controller: dna: error: %s; allocation stopped\n", e.what());
    }
  });
}

void BusServices::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

std::uint64_t BusServices::allocations() const noexcept {
  return dna_ ? dna_->allocator().counters().allocations : 0;
}

Json BusServices::summary() const {
  Json j;
  j["dna"] = options_.dna;
  if (dna_) {
    const dc::AllocatorCounters& c = dna_->allocator().counters();
    j["table"] = table_path_;
    j["table_entries"] = dna_->allocator().table().size();
    j["requests"] = c.requests;
    j["allocations"] = c.allocations;
    j["new_entries"] = c.new_entries;
    j["exchange_timeouts"] = c.exchange_timeouts;
    j["malformed_requests"] = c.malformed_requests;
    j["unexpected_stage"] = c.unexpected_stage;
    j["other_allocator"] = c.other_allocator;
    j["save_failures"] = c.save_failures;
    j["events"] = events_;
  }
  j["error"] = thread_error_;
  return j;
}

}  // namespace adrc::hil
