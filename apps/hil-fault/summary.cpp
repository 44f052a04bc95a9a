#include "apps/hil-fault/summary.hpp"

#include "sim/fault_plan_yaml.hpp"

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
  j["before_time_zero"] = s.before_time_zero;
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

// "SIGTERM", ...
std::string signal_name(int signo) {
  const char* abbrev = ::sigabbrev_np(signo);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(signo);
}

}  // namespace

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
  j["time_zero"] = info.time_zero == TimeZero::start        ? "start"
                   : info.time_zero == TimeZero::first_frame ? "first_frame"
                                                             : "first_controller_frame";
  j["started"] = result.started;
  j["run_s"] = result.run_s;
  j["wall_s"] = info.wall_s;
  j["loop"] = {{"iterations", result.iterations}, {"allocations", info.loop_allocations}};
  j["plan"] = sim::fault_plan_json(injector.plan());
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
