#include "apps/hil-can/dna_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/hil-can/message_json.hpp"
#include "can/allocation_file.hpp"

namespace adrc::hil_can {
namespace dc = can::dronecan;

std::string format_dna_event(const can::DnaEvent& ev, double t_s, bool json) {
  using Kind = can::DnaEvent::Kind;
  if (json) {
    Json j;
    j["event"] = can::to_string(ev.kind);
    j["t_s"] = t_s;
    switch (ev.kind) {
      case Kind::allocated:
        j["node_id"] = ev.node_id;
        j["unique_id"] = dc::unique_id_text(ev.unique_id);
        j["preferred_node_id"] = ev.preferred_node_id;
        j["new_entry"] = ev.new_entry;
        break;
      case Kind::identified:
      case Kind::mock_entry:
        j["node_id"] = ev.node_id;
        j["unique_id"] = dc::unique_id_text(ev.unique_id);
        j["text"] = ev.text;
        break;
      case Kind::other_allocator:
        j["source_node"] = ev.source;
        break;
      case Kind::save_failed:
        j["text"] = ev.text;
        break;
    }
    return j.dump();
  }
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "[%8.3f s] ", t_s);
  std::string s = stamp;
  switch (ev.kind) {
    case Kind::allocated:
      s += "allocated node " + std::to_string(ev.node_id) + " to unique ID " +
           dc::unique_id_text(ev.unique_id) + " (asked for " +
           (ev.preferred_node_id == 0 ? std::string("any") : std::to_string(ev.preferred_node_id)) +
           (ev.new_entry ? "; new entry)" : "; known unique ID)");
      break;
    case Kind::identified:
      s += "node " + std::to_string(ev.node_id) + " ('" + ev.text + "', unique ID " +
           dc::unique_id_text(ev.unique_id) + ") is on the bus: recorded, its ID is never handed out";
      break;
    case Kind::mock_entry:
      s += "node " + std::to_string(ev.node_id) + " is on the bus (" + ev.text +
           "): recorded as occupied without a unique ID";
      break;
    case Kind::other_allocator:
      s += "warning: node " + std::to_string(ev.source) +
           " answers allocation requests too: two allocators on one bus can hand out "
           "conflicting IDs; stop one of them";
      break;
    case Kind::save_failed:
      s += "error: " + ev.text + " (the allocation was not made; the node will ask again)";
      break;
  }
  return s;
}

int run_dna(const DnaOptions& o, std::ostream& out, std::ostream& err) {
  return run_bus_command("dna", err, [&] {
    std::unique_ptr<can::FileAllocationStore> store;
    dc::AllocationTable table;
    if (!o.table.empty()) {
      store = std::make_unique<can::FileAllocationStore>(o.table);
      store->lock();          // another server on this table stops this one here
      table = store->load();  // a corrupt table stops here, with the line that is wrong
    }
    auto node = open_node(o.bus, "dna");
    install_stop_handler();
    // Silent for a NodeStatus period: another node with this ID (another allocator?) is heard
    // before this one answers anything or announces itself, and this one is what stops.
    node->spin_for(kListenBeforeAnnouncingUs);
    if (node->id_conflicts() > 0) {
      err << "hil-can dna: error: " << id_conflict_text(*node) << "\n";
      return 1;
    }
    const std::uint64_t start = can::DronecanNode::now_us();
    can::DnaServer server(*node, table, store.get(), o.identify, [&](const can::DnaEvent& ev) {
      const double t = static_cast<double>(ev.timestamp_us - start) / 1e6;
      out << format_dna_event(ev, t, o.json) << std::endl;  // one flushed line per event
    });
    node->on_transfer([&](const dc::RxTransfer& t) { server.handle(t); });
    err << "hil-can dna: allocation server on " << o.bus.iface << " as node " << o.bus.node_id
        << "; "
        << (o.table.empty() ? std::string("no --table: the allocations are forgotten at exit")
                            : "table " + o.table + " (" + std::to_string(table.size()) +
                                  " entries)")
        << "; " << (o.duration_s ? "running " + number_text(*o.duration_s) + " s" : "Ctrl-C stops")
        << std::endl;
    const std::uint64_t end =
        o.duration_s ? start + static_cast<std::uint64_t>(*o.duration_s * 1e6) : UINT64_MAX;
    while (!stop_requested() && can::DronecanNode::now_us() < end) {
      node->spin_once(50'000);
      server.poll();
      if (node->id_conflicts() > 0) {
        err << "hil-can dna: error: " << id_conflict_text(*node) << "\n";
        return 1;
      }
    }
    const dc::AllocatorCounters& c = server.allocator().counters();
    err << "hil-can dna: " << c.allocations << " allocations (" << c.new_entries
        << " new unique IDs), " << c.identified + c.mock_entries << " nodes found on the bus; "
        << server.allocator().table().size() << " table entries"
        << (o.table.empty() ? std::string() : " in " + o.table) << "; ignored: "
        << c.malformed_requests << " malformed, " << c.unexpected_stage
        << " out-of-stage requests, " << c.exchange_timeouts << " timed-out exchanges\n";
    return c.save_failures > 0 ? 1 : 0;
  });
}

void add_dna_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<DnaOptions>();
  CLI::App* sub = app.add_subcommand(
      "dna",
      "Dynamic node-ID allocation server (uavcan.protocol.dynamic_node_id.Allocation) for "
      "bringing up nodes that start without an ID (AM32, libcanard's ESC node) without a "
      "controller; prints each allocation");
  add_bus_options(sub, o->bus, 126);
  sub->add_option("--table", o->table,
                  "allocation table file: kept across runs so that a node gets the same ID after a "
                  "power cycle (created if missing; a corrupt file is an error)");
  sub->add_option("--duration", o->duration_s, "stop after this many seconds (default: Ctrl-C)")
      ->check(CLI::Range(0.1, 1e7));
  sub->add_flag("!--no-identify", o->identify,
                "do not ask nodes found on the bus for GetNodeInfo (their IDs stay occupied)");
  sub->add_flag("--json", o->json, "one JSON object per event");
  sub->callback([o, &exit_code] { exit_code = run_dna(*o, std::cout, std::cerr); });
}

}  // namespace adrc::hil_can
