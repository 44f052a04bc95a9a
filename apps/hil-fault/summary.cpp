#include "apps/hil-fault/summary.hpp"

#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace adrc::hil_fault {

namespace {

const char* directions_name(fault::Directions d) {
  switch (d) {
    case fault::Directions::to_plant:
      return "to_plant";
    case fault::Directions::to_controller:
      return "to_controller";
    case fault::Directions::both:
      break;
  }
  return "both";
}

Json match_json(const fault::Match& m) {
  static const char* formats[] = {"any", "standard", "extended"};
  static const char* kinds[] = {"any", "classic", "fd"};
  // IDs as plain numbers: the plan files read them back (a quoted "0x80" would be a string).
  return Json{{"id", m.id},
              {"mask", m.mask},
              {"format", formats[static_cast<int>(m.format)]},
              {"kind", kinds[static_cast<int>(m.kind)]}};
}

Json babble_json(const fault::Babble& b) {
  static const char* patterns[] = {"fixed", "counter", "random"};
  std::string data;
  char byte[3];
  for (std::size_t i = 0; i < b.frame.len && !b.frame.rtr; ++i) {
    std::snprintf(byte, sizeof byte, "%02X", b.frame.data[i]);
    data += byte;
  }
  Json j{{"id", b.frame.id}, {"extended", b.frame.extended}, {"fd", b.frame.fd},
         {"brs", b.frame.brs},    {"remote", b.frame.rtr},         {"len", b.frame.len},
         {"data", data},          {"pattern", patterns[static_cast<int>(b.pattern)]}};
  if (b.load > 0) j["load"] = b.load;
  if (b.rate_hz > 0) j["rate_hz"] = b.rate_hz;
  j["bitrate_bps"] = b.bitrate_bps;
  if (b.data_bitrate_bps > 0) j["data_bitrate_bps"] = b.data_bitrate_bps;
  return j;
}

// A rule in the schema of the plan files (docs/faults.md): what --check prints reads back.
Json rule_json(const fault::Rule& r) {
  Json j;
  if (!r.name.empty()) j["name"] = r.name;
  j["direction"] = directions_name(r.directions);
  if (!r.babble) j["match"] = match_json(r.match);
  j["start_s"] = r.start_s;
  if (std::isfinite(r.end_s)) j["end_s"] = r.end_s;
  if (r.stuck) {
    j["stuck"] = {{"mode", r.stuck->mode == fault::Stuck::Mode::repeat ? "repeat" : "freeze"}};
    if (r.stuck->mode == fault::Stuck::Mode::repeat) j["stuck"]["period_s"] = r.stuck->period_s;
  }
  if (r.drop) {
    j["drop"] = {{"probability", r.drop->probability}};
    if (r.drop->p_enter_burst > 0) {
      j["drop"]["burst"] = {{"p_enter", r.drop->p_enter_burst},
                            {"p_exit", r.drop->p_exit_burst},
                            {"loss", r.drop->burst_loss}};
    }
  }
  if (r.corrupt) {
    j["corrupt"] = {{"probability", r.corrupt->probability},
                    {"target", fault::to_string(r.corrupt->target)},
                    {"bits", r.corrupt->bits}};
    if (r.corrupt->target == fault::CorruptTarget::payload) {
      j["corrupt"]["bytes"] = {r.corrupt->first_byte, r.corrupt->last_byte};
    }
  }
  if (r.delay) {
    j["delay"] = {{"delay_s", r.delay->delay_s},
                  {"jitter_s", r.delay->jitter_s},
                  {"probability", r.delay->probability},
                  {"keep_order", r.delay->keep_order}};
  }
  if (r.duplicate) {
    j["duplicate"] = {{"probability", r.duplicate->probability},
                      {"copies", r.duplicate->copies},
                      {"gap_s", r.duplicate->gap_s}};
  }
  if (r.reorder) {
    j["reorder"] = {{"probability", r.reorder->probability},
                    {"distance", r.reorder->distance},
                    {"max_hold_s", r.reorder->max_hold_s}};
  }
  if (r.babble) j["babble"] = babble_json(*r.babble);
  return j;
}

Json direction_json(const ForwarderConfig& config, const RunResult& result,
                    const fault::Injector& injector, fault::Direction d) {
  const fault::DirectionInjector& dir = injector.direction(d);
  const bool to_plant = d == fault::Direction::to_plant;
  Json j{{"from", to_plant ? config.controller_iface : config.plant_iface},
         {"to", to_plant ? config.plant_iface : config.controller_iface}};
  fault::visit_counters(dir.counters(), [&](const char* name, std::uint64_t v) { j[name] = v; });
  j["pending_at_exit"] = dir.pending();
  const SocketCounters& s = result.sockets[static_cast<std::size_t>(d)];
  j["kernel_drops"] = s.kernel_drops;
  j["send_dropped"] = s.send_dropped;
  j["send_invalid"] = s.send_invalid;
  j["send_errors"] = s.send_errors;
  if (s.last_send_errno != 0) j["last_send_error"] = std::strerror(s.last_send_errno);
  Json rules = Json::array();
  const auto& plan_rules = injector.plan().rules;
  for (std::size_t i = 0; i < plan_rules.size(); ++i) {
    if (!fault::includes(plan_rules[i].directions, d)) continue;
    Json r{{"rule", i}};
    if (!plan_rules[i].name.empty()) r["name"] = plan_rules[i].name;
    fault::visit_rule_counters(dir.rule_counters()[i],
                               [&](const char* name, std::uint64_t v) { r[name] = v; });
    rules.push_back(r);
  }
  j["rules"] = rules;
  return j;
}

const char* signal_name(int signo) {
  switch (signo) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

}  // namespace

Json plan_json(const fault::FaultPlan& plan) {
  Json rules = Json::array();
  for (const auto& r : plan.rules) rules.push_back(rule_json(r));
  return Json{{"seed", plan.seed}, {"queue_frames", plan.queue_frames}, {"rules", rules}};
}

Json summary_json(const ForwarderConfig& config, const RunInfo& info, const RunResult& result,
                  const fault::Injector& injector) {
  Json j{{"program", "hil-fault"},
         {"status", result.ended_by == RunResult::End::error ? "error" : "ok"}};
  if (result.ended_by == RunResult::End::error) j["error"] = result.error.data();
  switch (result.ended_by) {
    case RunResult::End::signal:
      j["ended_by"] = signal_name(result.signal_number);
      break;
    case RunResult::End::duration:
      j["ended_by"] = "duration";
      break;
    case RunResult::End::error:
      j["ended_by"] = "error";
      break;
  }
  j["controller_iface"] = config.controller_iface;
  j["plant_iface"] = config.plant_iface;
  j["fd"] = info.fd;
  j["config"] = info.config;
  if (!info.section.empty()) j["section"] = info.section;
  j["time_zero"] = info.time_zero == TimeZero::start ? "start" : "first_frame";
  j["started"] = result.started;
  j["run_s"] = result.run_s;
  j["wall_s"] = info.wall_s;
  j["loop"] = {{"iterations", result.iterations}, {"allocations", info.loop_allocations}};
  j["plan"] = plan_json(injector.plan());
  for (fault::Direction d : {fault::Direction::to_plant, fault::Direction::to_controller}) {
    j[fault::to_string(d)] = direction_json(config, result, injector, d);
  }
  return j;
}

std::string summary_line(const RunResult& result, const fault::Injector& injector) {
  char buf[512];
  format_progress(injector, result.run_s, buf, sizeof buf);
  std::string line = buf;
  if (result.ended_by == RunResult::End::error) line += std::string(" | ERROR: ") + result.error.data();
  return line;
}

void write_json_file(const std::string& path, const Json& j) {
  const std::string text = j.dump(2) + "\n";
  if (path == "-") {
    std::cout << text << std::flush;
    return;
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  }
}

}  // namespace adrc::hil_fault
