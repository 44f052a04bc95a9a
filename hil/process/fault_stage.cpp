#include "hil/process/fault_stage.hpp"

#include <signal.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace adrc::hil {

namespace {

std::string summary_path(const LaunchConfig& c) { return c.out_dir + "/faults-summary.json"; }
std::string log_path(const LaunchConfig& c) { return c.out_dir + "/faults.log"; }

bool log_says_forwarding(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("hil-fault: forwarding", 0) == 0) return true;
  }
  return false;
}

}  // namespace

const std::string& plant_iface_of(const LaunchConfig& c, const sim::ScenarioConfig& scenario) {
  return scenario.faults && !c.plant_iface.empty() ? c.plant_iface : c.iface;
}

std::vector<std::string> with_can(std::vector<std::string> args, const std::string& iface) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--can") args[i + 1] = iface;
  }
  return args;
}

std::string check_fault_stage(const LaunchConfig& c, const sim::ScenarioConfig& scenario) {
  if (!scenario.faults) {
    if (!c.plant_iface.empty() && c.plant_iface != c.iface) {
      return "--plant-can " + c.plant_iface + ": the scenario has no faults: section, so there is "
             "no fault injector to put between two buses";
    }
    return "";
  }
  if (c.plant_iface.empty()) {
    return "the scenario has a faults: section: give the plant's interface with --plant-can "
           "IFACE (hil-fault goes between --can " + c.iface + " and it; e.g. --plant-can vcan1)";
  }
  if (c.plant_iface == c.iface) {
    return "--can and --plant-can are both '" + c.iface +
           "': the fault injector sits between two buses";
  }
  return "";
}

void start_fault_stage(const LaunchConfig& c, const sim::ScenarioConfig& scenario,
                       std::optional<ChildProcess>& injector) {
  if (!scenario.faults) return;
  std::vector<std::string> argv = {c.fault_exe,      c.iface,         c.plant_iface,
                                   "--config",       c.out_dir + "/scenario.yaml",
                                   "--section",      "faults",        "--time-zero",
                                   "first-controller-frame", "--summary", summary_path(c),
                                   "--fd",           c.fd ? "on" : "off"};
  argv.insert(argv.end(), c.fault_args.begin(), c.fault_args.end());
  ChildProcess& p = injector.emplace(argv, log_path(c));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (;;) {
    if (log_says_forwarding(log_path(c))) return;
    if (auto code = p.wait_for(std::chrono::milliseconds(20))) {
      throw std::runtime_error("hil-fault exited with status " + std::to_string(*code) +
                               " before forwarding; last lines of " + log_path(c) + ":\n" +
                               tail_lines(log_path(c), 8));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      p.signal(SIGKILL);
      p.wait_for(std::chrono::seconds(2));
      throw std::runtime_error("hil-fault did not start forwarding within 5 s; last lines of " +
                               log_path(c) + ":\n" + tail_lines(log_path(c), 8));
    }
  }
}

int stop_fault_stage(ChildProcess& injector, const LaunchConfig& c, std::FILE* err) {
  int code = 0;
  if (auto done = injector.exit_code()) {
    code = *done;
  } else {
    injector.signal(SIGTERM);
    if (auto e = injector.wait_for(std::chrono::seconds(10))) {
      code = *e;
    } else {
      injector.signal(SIGKILL);
      code = injector.wait_for(std::chrono::seconds(5)).value_or(137);
    }
  }
  if (code != 0) {
    std::fprintf(err, "hil-run: hil-fault exited with status %d; last lines of %s:\n%s", code,
                 log_path(c).c_str(), tail_lines(log_path(c), 8).c_str());
  }
  return code;
}

nlohmann::ordered_json fault_stage_json(const LaunchConfig& c, int exit_code) {
  using Json = nlohmann::ordered_json;
  Json j{{"exit", exit_code}, {"summary", "faults-summary.json"}};
  Json s;
  try {
    std::ifstream in(summary_path(c));
    s = Json::parse(in);
  } catch (const std::exception&) {
    j["status"] = "missing";
    return j;
  }
  j["status"] = s.value("status", "unknown");
  std::uint64_t injected = 0;
  std::uint64_t affected = 0;
  for (const char* d : {"to_plant", "to_controller"}) {
    if (!s.contains(d) || !s[d].is_object()) continue;
    Json counters = Json::object();
    for (const auto& [k, v] : s[d].items()) {
      if (v.is_number_unsigned()) counters[k] = v;
    }
    const auto n = [&counters](const char* k) { return counters.value(k, std::uint64_t{0}); };
    injected += n("duplicates_sent") + n("injected_sent");
    affected += n("dropped") + n("absorbed") + n("delayed") + n("corrupted") + n("stuck") +
                n("reordered") + n("queue_full");
    j[d] = counters;
  }
  j["frames_injected"] = injected;
  j["frames_affected"] = affected;
  return j;
}

}  // namespace adrc::hil
