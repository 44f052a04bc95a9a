#include "hil/log/summary.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace adrc::hil {

namespace {

Json allocations_json(bool counted, std::uint64_t count, std::uint64_t after, std::uint64_t units,
                      const char* unit) {
  Json j;
  j["counted"] = counted;
  j["count"] = count;
  j["warmup"] = after;
  j[std::string("counted_") + unit] = units;
  return j;
}

}  // namespace

Json dronecan_rejections_json(const can::dronecan::RxCounters& c) {
  Json j = fields_json(c, [](const can::dronecan::RxCounters& r, auto&& v) { visit_rejections(r, v); });
  j["incomplete"] = c.incomplete;
  j["timeout"] = c.timeout;
  return j;
}

Json bench_rejections_json(const can::bench::BenchCounters& c) {
  return fields_json(c, [](const can::bench::BenchCounters& b, auto&& v) { visit_rejections(b, v); });
}

namespace {

Json bus_json(const CanBus& bus, const RxDispatcher& rx, const DronecanSender& tx) {
  Json j;
  j["sent"] = bus.tx_counters().sent;
  j["send_dropped"] = bus.tx_counters().dropped;
  j["send_errors"] = bus.tx_counters().errors;
  j["received"] = bus.rx_counters().frames;
  j["receive_errors"] = bus.rx_counters().errors;
  j["error_frames"] = bus.rx_counters().error_frames;
  j["kernel_rx_drops"] = bus.kernel_drops();
  j["bench_frames"] = rx.counters().bench;
  j["dronecan_transfers"] = rx.counters().dronecan;
  j["rejected_frames"] = rx.counters().rejected;
  j["dronecan_decode_errors"] = rx.counters().decode_errors;
  j["bench_rejected"] = rx.bench_counters().rejected();
  j["dronecan_rejected"] = rx.dronecan_counters().rejected_frames();
  j["dronecan_incomplete"] = rx.dronecan_counters().incomplete;
  j["bench_rejections"] = bench_rejections_json(rx.bench_counters());
  j["dronecan_rejections"] = dronecan_rejections_json(rx.dronecan_counters());
  j["dronecan_sent_transfers"] = tx.counters().transfers;
  j["dronecan_encode_errors"] = tx.counters().encode_errors;
  return j;
}

std::string ms(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", static_cast<double>(ns) * 1e-6);
  return buf;
}

}  // namespace

RunInfo run_info(std::string program, std::string scenario, std::string source, RunMode mode,
                 std::string iface, bool fd, std::string actuation, double rate_hz) {
  RunInfo r;
  r.program = std::move(program);
  r.scenario = std::move(scenario);
  r.source = std::move(source);
  r.mode = mode;
  r.iface = std::move(iface);
  r.fd = fd;
  r.actuation = std::move(actuation);
  r.rate_hz = rate_hz;
  return r;
}

Json log_health_json(const LogHealth& h) {
  Json j;
  j["failed"] = h.failed;
  j["error"] = h.error;
  j["rows_written"] = h.rows_written;
  j["rows_lost"] = h.rows_lost;
  return j;
}

Json latency_json(const rt::LatencySummary& s) {
  return fields_json(s, [](const rt::LatencySummary& l, auto&& v) { rt::visit_fields(l, v); });
}

Json rt_json(const rt::RtSetupReport& report) {
  Json j;
  j["report"] = report.to_string();
  j["degraded"] = report.degraded();
  j["sched_fifo"] = report[rt::RtFeature::kSchedFifo].outcome == rt::RtOutcome::kGranted;
  j["priority"] = report.priority;
  return j;
}

Json run_info_json(const RunInfo& info) {
  Json j;
  j["program"] = info.program;
  j["scenario"] = info.scenario;
  j["source"] = info.source;
  j["mode"] = to_string(info.mode);
  j["iface"] = info.iface;
  j["fd"] = info.fd;
  j["actuation"] = info.actuation;
  j["rate_hz"] = info.rate_hz;
  j["ended_by"] = info.ended_by;
  j["wall_time_s"] = info.wall_time_s;
  return j;
}

Json controller_summary(const RunInfo& info, const rt::RtSetupReport& report,
                        const ControllerNode& node, const ControllerLoopResult& loop,
                        const CanBus& bus, std::uint64_t records_dropped) {
  Json j = run_info_json(info);
  j["rt"] = rt_json(report);
  j["allocations"] =
      allocations_json(loop.allocations_counted, loop.allocations,
                       loop.samples - loop.counted_samples, loop.counted_samples, "samples");
  Json t;
  t["wake_latency"] = latency_json(loop.wake.latency.summary());
  t["response"] = latency_json(loop.response.summary());
  t["timeouts"] = loop.wake.timeouts;
  t["missed_samples"] = loop.wake.skipped_periods;
  t["overruns"] = loop.overruns;
  t["wakeups"] = loop.wakeups;
  j["timing"] = t;
  Json n = counters_json(node.counters());
  n["records_dropped"] = records_dropped;
  n["conflict_before_arming"] = node.conflict_before_arming();
  j["node"] = n;
  Json imu = counters_json(node.checker().counters());
  imu["unpaired_halves"] = node.pairer().counters().unpaired;
  j["imu"] = imu;
  const Failsafe& f = node.failsafe();
  Json fs;
  fs["state"] = to_string(f.state());
  fs["reason"] = to_string(f.reason());
  fs.update(counters_json(f.counters()));
  Json events = Json::array();
  for (std::size_t i = 0; i < f.event_count(); ++i) {
    const FailsafeEvent& e = f.event(i);
    events.push_back(Json{{"time_ns", e.time_ns},
                          {"from", to_string(e.from)},
                          {"to", to_string(e.to)},
                          {"reason", to_string(e.reason)}});
  }
  fs["events"] = events;
  j["failsafe"] = fs;
  j["bus"] = bus_json(bus, node.dispatcher(), node.sender());
  return j;
}

Json plant_summary(const RunInfo& info, const rt::RtSetupReport& report, const PlantNode& node,
                   const PlantLoopResult& loop, const CanBus& bus, std::uint64_t records_dropped) {
  Json j = run_info_json(info);
  j["status"] = to_string(loop.status);
  if (loop.status == PlantLoopStatus::lockstep_timeout) j["failed_step"] = loop.failed_step;
  if (loop.status == PlantLoopStatus::esc_silent) {
    const EscSilence& e = loop.esc_silence;
    j["failed_esc"] = Json{{"esc_index", e.esc_index},
                           {"silent_s", static_cast<double>(e.silent_ns) * 1e-9},
                           {"at_plant_time_s", static_cast<double>(e.at_ns) * 1e-9},
                           {"never_reported", e.never_reported},
                           {"last_node_id", e.last_node_id}};
  }
  j["rt"] = rt_json(report);
  j["allocations"] = allocations_json(loop.allocations_counted, loop.allocations,
                                      loop.steps - loop.counted_steps, loop.counted_steps, "steps");
  Json t;
  t["wake_latency"] = latency_json(loop.wake.latency.summary());
  t["overruns"] = loop.wake.overruns;
  t["skipped_periods"] = loop.wake.skipped_periods;
  j["timing"] = t;
  Json n = counters_json(node.counters());
  n["plant_time_s"] = static_cast<double>(node.plant_time_ns()) * 1e-9;
  n["records"] = loop.records;
  n["records_dropped"] = records_dropped;
  j["node"] = n;
  Json esc = Json::array();
  for (std::size_t i = 0; i < node.escs().config().count; ++i) {
    const EscState& e = node.escs().esc(i);
    Json one{{"index", i}, {"armed", e.armed}};
    one.update(counters_json(e));
    esc.push_back(one);
  }
  j["escs"] = esc;
  j["esc_source"] = node.external_escs() ? "external" : "emulated";
  if (node.config().plant.actuation.mode == plant::ActuationMode::esc && !node.external_escs()) {
    // The emulated ESCs' nodes: static, allocated, or still anonymous at the end.
    Json nodes = Json::array();
    for (std::size_t i = 0; i < node.escs().config().count; ++i) {
      const EscNodeState& e = node.esc_node(i);
      nodes.push_back(Json{{"index", i},
                           {"node_id", e.node_id == 0 ? Json(nullptr) : Json(e.node_id)},
                           {"id", node.config().esc_static_node_ids
                                      ? "static"
                                      : (e.allocated ? "allocated" : "anonymous")}});
    }
    j["esc_nodes"] = nodes;
  }
  if (node.external_escs()) {
    // What the real ESCs reported: the motor speeds of this run came from these.
    Json ext = Json::array();
    for (std::size_t i = 0; i < node.escs().config().count; ++i) {
      const ExternalEscState& e = node.external_esc(i);
      ext.push_back(Json{{"index", i},
                         {"node_id", e.node_id},
                         {"statuses", e.statuses},
                         {"late", e.late},
                         {"stale_steps", e.stale_steps},
                         {"max_gap_s", static_cast<double>(e.max_gap_ns) * 1e-9},
                         {"last_rpm", e.last_rpm},
                         {"last_plant_time_s",
                          e.last_ns < 0 ? Json(nullptr) : Json(static_cast<double>(e.last_ns) * 1e-9)}});
    }
    j["external_escs"] = ext;
    j["external_esc_config"] = Json{
        {"late_s", static_cast<double>(node.config().esc_status_late_ns) * 1e-9},
        {"silence_timeout_s", static_cast<double>(node.config().esc_silence_timeout_ns) * 1e-9}};
  }
  Json ls;
  ls["matched"] = loop.lockstep.matched;
  ls["stale"] = loop.lockstep.stale;
  ls["unsolicited"] = loop.lockstep.unsolicited;
  ls["resends"] = loop.lockstep_resends;
  j["lockstep"] = ls;
  j["plant"] = counters_json(node.plant().counters());
  const plant::PlantFaults& pf = node.plant().faults();
  if (!pf.empty()) {
    // The plant's sensor and actuator faults (scenario plant_faults:) and what each did.
    Json list = Json::array();
    for (std::size_t i = 0; i < pf.size(); ++i) {
      const plant::PlantFault& f = pf.fault(i);
      Json one{{"kind", plant::to_string(f.kind)},
               {"start_s", f.start_s},
               {"end_s", std::isfinite(f.end_s) ? Json(f.end_s) : Json(nullptr)}};
      if (plant::is_imu_fault(f.kind)) one["samples"] = pf.hits(i);
      if (plant::is_motor_fault(f.kind)) one["motor"] = f.motor;
      list.push_back(one);
    }
    j["plant_faults"] = Json{{"faults", list}, {"counters", counters_json(pf.counters())}};
  }
  j["bus"] = bus_json(bus, node.dispatcher(), node.sender());
  return j;
}

std::string controller_line(const RunInfo& info, const ControllerNode& node,
                            const ControllerLoopResult& loop) {
  const rt::LatencySummary w = loop.wake.latency.summary();
  const rt::LatencySummary r = loop.response.summary();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %s after %.1f s: %llu samples, %llu law steps, failsafes %llu (re-arms %llu), "
                "lost samples %llu, discontinuities %llu, node ID conflicts %llu, RT allocations "
                "after warm-up %s%llu, wake-up p50 %s max %s, "
                "response p50 %s max %s",
                info.program.c_str(), info.ended_by.c_str(), info.wall_time_s,
                static_cast<unsigned long long>(node.counters().samples),
                static_cast<unsigned long long>(node.counters().steps),
                static_cast<unsigned long long>(node.failsafe().counters().failsafes),
                static_cast<unsigned long long>(node.failsafe().counters().rearms),
                static_cast<unsigned long long>(node.checker().counters().lost),
                static_cast<unsigned long long>(node.checker().counters().discontinuities),
                static_cast<unsigned long long>(node.counters().id_conflicts +
                                                node.counters().foreign_commands),
                loop.allocations_counted ? "" : "(not counted) ",
                static_cast<unsigned long long>(loop.allocations), ms(w.p50_ns).c_str(),
                ms(w.max_ns).c_str(), ms(r.p50_ns).c_str(), ms(r.max_ns).c_str());
  return buf;
}

std::string plant_line(const RunInfo& info, const PlantNode& node, const PlantLoopResult& loop) {
  const rt::LatencySummary w = loop.wake.latency.summary();
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "%s: %s after %.1f s: %llu steps (%.3f s plant time), %llu commands, overruns %llu, "
      "RT allocations after warm-up %s%llu, wake-up p50 %s max %s",
      info.program.c_str(), info.ended_by.c_str(), info.wall_time_s,
      static_cast<unsigned long long>(loop.steps), static_cast<double>(node.plant_time_ns()) * 1e-9,
      static_cast<unsigned long long>(node.counters().torque_commands +
                                      node.counters().raw_commands),
      static_cast<unsigned long long>(loop.wake.overruns),
      loop.allocations_counted ? "" : "(not counted) ",
      static_cast<unsigned long long>(loop.allocations), ms(w.p50_ns).c_str(),
      ms(w.max_ns).c_str());
  std::string line = buf;
  if (node.external_escs()) {
    std::uint64_t late = 0;
    std::uint64_t stale = 0;
    for (std::size_t i = 0; i < node.escs().config().count; ++i) {
      late += node.external_esc(i).late;
      stale += node.external_esc(i).stale_steps;
    }
    std::snprintf(buf, sizeof buf,
                  ", external ESCs: %llu esc.Status (%llu late), %llu steps on a stale speed",
                  static_cast<unsigned long long>(node.counters().esc_status_received),
                  static_cast<unsigned long long>(late), static_cast<unsigned long long>(stale));
    line += buf;
  }
  return line;
}

void write_json(const std::string& path, const Json& json) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << json.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace adrc::hil
