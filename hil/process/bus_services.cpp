#include "hil/process/bus_services.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hil/loop/can_bus.hpp"

namespace adrc::hil {
namespace {

namespace dc = can::dronecan;

constexpr std::uint64_t kSpinUs = 50'000;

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
  CLI::Option* require =
      app.add_option("--require-escs", o.require_escs,
                     "preflight: before arming, wait for uavcan.equipment.esc.Status from ESC "
                     "indices 0..N-1 and refuse to run (exit 4) naming the missing ones (0: no "
                     "check; default: every ESC the mixer drives in esc actuation, none in torque)")
          ->check(CLI::Range(0, 32));
  app.add_flag("!--no-esc-check", o.esc_check,
               "no preflight: run without waiting for the ESCs' esc.Status")
      ->excludes(require);
  app.add_option("--preflight-timeout", o.preflight_timeout_s,
                 "how long the preflight waits for the ESCs [s] (as long as hil-plant waits for the "
                 "controller: the two start together under hil-run, and slowly in User-Mode Linux)")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--esc-timeout", o.esc_timeout_s,
                 "esc actuation: an ESC whose esc.Status stops this long while armed is a silence "
                 "event (stderr, BenchStatus, controller-summary.json) [s]")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_flag("--esc-silence-failsafe", o.esc_silence_failsafe,
               "esc actuation: an ESC silence while armed is a failsafe (zero commands, "
               "ArmingStatus 0; re-arms once the ESC reports again, as after an IMU failsafe)");
}

int preflight_esc_count(const BusServiceOptions& o, bool esc_actuation, std::size_t mixer_escs) {
  if (!o.esc_check) return 0;
  if (o.require_escs >= 0) return o.require_escs;
  return esc_actuation ? static_cast<int>(mixer_escs) : 0;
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
                         std::uint8_t node_id, const std::string& log_dir, EscTelemetryConfig esc)
    : options_(options),
      iface_(iface),
      table_path_(dna_table_path(options, log_dir)),
      esc_(std::move(esc)) {
  if (esc_.esc_count > 0) {
    const auto timeout_ns = static_cast<std::int64_t>(std::llround(options_.esc_timeout_s * 1e9));
    watcher_.emplace(esc_.esc_count, timeout_ns);
    esc_csv_ = std::make_unique<CsvSink<EscStatusRecord>>(esc_.csv_path);
    // A poll at least 4 times per timeout, so that a silence is seen within 1.25 timeouts.
    spin_us_ = std::clamp<std::uint64_t>(static_cast<std::uint64_t>(timeout_ns / 4000), 1000,
                                         kSpinUs);
  }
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
            j["unique_id"] = dc::unique_id_text(ev.unique_id);
            j["preferred_node_id"] = ev.preferred_node_id;
            std::fprintf(stderr, "hil-controller: dna: node %u allocated to unique ID %s (asked for %u)\n",
                         ev.node_id, dc::unique_id_text(ev.unique_id).c_str(), ev.preferred_node_id);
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
    if (watcher_) on_esc_status(t, s);
  }
}

void BusServices::on_esc_status(const dc::RxTransfer& t, const dc::EscStatus& s) {
  EscStatusRecord r;
  r.seq = esc_seq_++;
  r.rx_ns = static_cast<std::int64_t>(t.timestamp_us) * 1000;
  r.t_s = static_cast<double>(static_cast<std::int64_t>(t.timestamp_us) -
                              static_cast<std::int64_t>(start_us_)) /
          1e6;
  r.esc_index = s.esc_index;
  r.node_id = t.source_node;
  std::int64_t& last = esc_last_ns_[s.esc_index % EscSilenceWatcher::kMaxEscs];
  r.interval_ns = last != 0 ? r.rx_ns - last : 0;
  last = r.rx_ns;
  r.voltage_V = s.voltage;
  r.current_A = s.current;
  r.temperature_K = s.temperature;
  r.rpm = s.rpm;
  r.power_rating_pct = s.power_rating_pct;
  r.error_count = s.error_count;
  r.armed = esc_.link != nullptr && esc_.link->armed.load(std::memory_order_relaxed);
  ++esc_statuses_;
  esc_csv_->consume(r);
  if (esc_.publish) esc_.publish(r);
  if (const std::optional<std::int64_t> lasted =
          watcher_->on_status(s.esc_index, t.source_node, r.rx_ns)) {
    const double lasted_s = static_cast<double>(*lasted) / 1e9;
    std::fprintf(stderr, "hil-controller: ESC %u (node %u) reports again after %.2f s of silence\n",
                 s.esc_index, t.source_node, lasted_s);
    esc_event({{"event", "back"}, {"t_s", r.t_s}, {"esc_index", s.esc_index},
               {"node_id", t.source_node}, {"silence_s", lasted_s}});
  }
  publish_watch();
}

void BusServices::watch_escs(std::uint64_t now_us) {
  const auto now_ns = static_cast<std::int64_t>(now_us) * 1000;
  const bool armed = esc_.link != nullptr && esc_.link->armed.load(std::memory_order_relaxed);
  const std::int64_t last_sample_ns =
      esc_.link != nullptr ? esc_.link->last_sample_ns.load(std::memory_order_relaxed) : 0;
  const std::uint32_t started = watcher_->poll(armed, last_sample_ns, now_ns);
  if (started == 0) return;
  const double t_s =
      static_cast<double>(static_cast<std::int64_t>(now_us) - static_cast<std::int64_t>(start_us_)) /
      1e6;
  for (std::size_t i = 0; i < watcher_->esc_count(); ++i) {
    if ((started & (std::uint32_t{1} << i)) == 0) continue;
    const EscWatchState& e = watcher_->esc(i);
    const double silent_s = static_cast<double>(now_ns - e.silent_from_ns) / 1e9;
    std::string node = e.seen ? "node " + std::to_string(e.node_id) : "never heard";
    std::fprintf(stderr,
                 "hil-controller: ESC %zu (%s) is silent: no uavcan.equipment.esc.Status for "
                 "%.2f s while armed (--esc-timeout %.2f s)%s\n",
                 i, node.c_str(), silent_s, options_.esc_timeout_s,
                 options_.esc_silence_failsafe ? "; failsafe" : "");
    esc_event({{"event", "silent"}, {"t_s", t_s}, {"esc_index", i}, {"node_id", e.node_id},
               {"silent_for_s", silent_s}, {"failsafe", options_.esc_silence_failsafe}});
  }
  publish_watch();
}

void BusServices::publish_watch() {
  if (esc_.link == nullptr) return;
  const std::uint32_t mask = watcher_->silent_mask();
  esc_.link->silent_mask.store(mask, std::memory_order_relaxed);
  esc_.link->silences.store(watcher_->silences(), std::memory_order_relaxed);
  esc_.link->statuses.store(esc_statuses_, std::memory_order_relaxed);
  if (options_.esc_silence_failsafe) {
    esc_.link->esc_fault.store(mask != 0, std::memory_order_relaxed);
  }
}

void BusServices::esc_event(Json j) {
  constexpr std::size_t kMaxEvents = 1000;
  if (esc_events_.size() >= kMaxEvents) {
    ++esc_events_dropped_;
    return;
  }
  esc_events_.push_back(std::move(j));
}

void BusServices::spin(std::uint64_t max_wait_us) {
  node_->spin_once(max_wait_us);
  if (dna_) dna_->poll();
  if (watcher_) watch_escs(can::DronecanNode::now_us());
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
    spin(std::min<std::uint64_t>(spin_us_, budget - (now - t0)));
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
      while (!stop_.load(std::memory_order_relaxed)) spin(spin_us_);
    } catch (const std::exception& e) {
      thread_error_ = e.what();
      std::fprintf(stderr, "hil-controller: dna: error: %s; allocation stopped\n", e.what());
    }
  });
}

void BusServices::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (esc_csv_) {
    try {
      esc_csv_->flush();
    } catch (const std::exception& e) {
      if (thread_error_.empty()) thread_error_ = e.what();
      std::fprintf(stderr, "hil-controller: error: %s\n", e.what());
    }
  }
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

Json BusServices::esc_summary() const {
  if (!watcher_) return Json::object();
  Json j;
  j["csv"] = esc_.csv_path;
  j["statuses"] = esc_statuses_;
  j["rows"] = esc_csv_->rows();
  j["timeout_s"] = options_.esc_timeout_s;
  j["silence_failsafe"] = options_.esc_silence_failsafe;
  j["silences"] = watcher_->silences();
  j["silent_at_end"] = watcher_->silent_mask();
  j["other_indices"] = watcher_->ignored();  // statuses from indices the mixer does not drive
  Json escs = Json::array();
  for (std::size_t i = 0; i < watcher_->esc_count(); ++i) {
    const EscWatchState& e = watcher_->esc(i);
    escs.push_back({{"esc_index", i},
                    {"seen", e.seen},
                    {"node_id", e.node_id},
                    {"statuses", e.statuses},
                    {"silences", e.silences},
                    {"silent", e.silent},
                    {"longest_silence_s", static_cast<double>(e.longest_silence_ns) / 1e9}});
  }
  j["escs"] = escs;
  j["events"] = esc_events_;
  j["events_dropped"] = esc_events_dropped_;
  return j;
}

}  // namespace adrc::hil
