#include "hil/process/launcher.hpp"

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "hil/log/run_join.hpp"
#include "hil/process/child_process.hpp"
#include "hil/process/fault_stage.hpp"
#include "hil/process/options.hpp"
#include "hil/process/program.hpp"
#include "hil/process/scenario_nodes.hpp"
#include "rt/stop_signals.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {

namespace {

std::vector<std::string> common_args(const LaunchConfig& c) {
  std::vector<std::string> a = {c.scenario,        "--can", c.iface,  "--mode",
                                to_string(c.mode), "--log", c.out_dir};
  if (c.fd) a.push_back("--fd");
  if (c.actuation) {
    a.push_back("--actuation");
    a.push_back(actuation_name(*c.actuation));
  }
  for (const std::string& s : c.overrides) {
    a.push_back("--set");
    a.push_back(s);
  }
  if (!c.dds) a.push_back("--no-dds");
  const auto option = [&a](const char* name, const auto& value) {
    if (!value) return;
    a.push_back(name);
    if constexpr (std::is_same_v<std::decay_t<decltype(*value)>, std::string>) {
      a.push_back(*value);
    } else {
      a.push_back(std::to_string(*value));
    }
  };
  option("--domain", c.dds_domain);
  option("--topic-prefix", c.dds_topic_prefix);
  option("--dds-security", c.dds_security);
  option("--vehicle-id", c.vehicle_id);
  option("--telemetry-decimation", c.telemetry_decimation);
  return a;
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b,
                                const std::vector<std::string>& c) {
  a.insert(a.end(), b.begin(), b.end());
  a.insert(a.end(), c.begin(), c.end());
  return a;
}

// SIGTERM, then SIGKILL after `grace`; returns the exit code.
int stop(ChildProcess& p, std::chrono::milliseconds grace) {
  if (auto code = p.exit_code()) return *code;
  p.signal(SIGTERM);
  if (auto code = p.wait_for(grace)) return *code;
  p.signal(SIGKILL);
  return p.wait_for(std::chrono::seconds(5)).value_or(137);
}

void report_failure(std::FILE* err, const char* who, int code, const std::string& log) {
  std::fprintf(err, "hil-run: %s exited with status %d; last lines of %s:\n%s", who, code,
               log.c_str(), tail_lines(log, 8).c_str());
}

}  // namespace

int launch(const LaunchConfig& c, std::FILE* out, std::FILE* err) {
  sim::ScenarioConfig scenario;
  try {
    scenario = sim::load_scenario(c.scenario, scenario_overrides(c.overrides, c.actuation));
    if (const std::string why = check_fault_stage(c, scenario); !why.empty()) {
      throw std::invalid_argument(why);
    }
    make_log_dir(c.out_dir);
    std::ofstream(c.out_dir + "/scenario.yaml", std::ios::trunc) << scenario.effective_yaml;
  } catch (const std::exception& e) {
    std::fprintf(err, "hil-run: error: %s\n", e.what());
    return 2;
  }
  const double timeout_s = c.timeout_s > 0.0             ? c.timeout_s
                           : c.mode == RunMode::lockstep ? 60.0 + 20.0 * scenario.duration_s
                                                         : 60.0 + scenario.duration_s;
  rt::StopSignals signals;  // the children get a clean mask (ChildProcess)
  const std::vector<std::string> args = common_args(c);
  const std::string plant_log = c.out_dir + "/plant.log";
  const std::string controller_log = c.out_dir + "/controller.log";
  std::optional<ChildProcess> injector;  // the scenario's bus faults (fault_stage.hpp)
  std::optional<ChildProcess> plant;
  std::optional<ChildProcess> controller;
  try {
    start_fault_stage(c, scenario, injector);
    plant.emplace(concat({c.plant_exe}, with_can(args, plant_iface_of(c, scenario)), c.plant_args),
                  plant_log);
    controller.emplace(concat({c.controller_exe}, args, c.controller_args), controller_log);
  } catch (const std::exception& e) {
    std::fprintf(err, "hil-run: error: %s\n", e.what());
    return 1;
  }
  if (!c.quiet) {
    std::fprintf(out,
                 "hil-run: %s (%s) on %s, %s, %s actuation%s: plant pid %d, controller pid %d\n",
                 scenario.name.c_str(), c.scenario.c_str(), c.iface.c_str(), to_string(c.mode),
                 scenario.controller.actuation == control::ActuationKind::esc ? "esc" : "torque",
                 c.fd ? ", CAN FD" : "", plant->pid(), controller->pid());
    if (injector) {
      std::fprintf(out, "hil-run: faults: hil-fault pid %d between %s (controller) and %s (plant)\n",
                   injector->pid(), c.iface.c_str(), c.plant_iface.c_str());
    }
    std::fflush(out);
  }
  const auto start = std::chrono::steady_clock::now();
  std::optional<int> interrupted;
  bool timed_out = false;
  bool controller_died = false;
  bool injector_died = false;
  for (;;) {
    if (injector && injector->wait_for(std::chrono::milliseconds(0))) {
      injector_died = true;
      break;
    }
    if (plant->wait_for(std::chrono::milliseconds(0))) break;
    if (controller->wait_for(std::chrono::milliseconds(0))) {
      controller_died = true;
      break;
    }
    if (auto s = signals.wait(std::chrono::milliseconds(50))) {
      interrupted = *s;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        timeout_s) {
      timed_out = true;
      break;
    }
  }
  // The controller goes last (its SIGTERM handling zeroes and disarms on the bus).
  const int plant_code = stop(*plant, std::chrono::seconds(10));
  const int controller_code = stop(*controller, std::chrono::seconds(10));
  const int fault_code = injector ? stop_fault_stage(*injector, c, err) : 0;
  if (interrupted) {
    std::fprintf(err, "hil-run: %s: both processes stopped; logs in %s\n",
                 rt::StopSignals::name(*interrupted), c.out_dir.c_str());
    return 130;
  }
  int status = 0;
  if (timed_out) {
    std::fprintf(err, "hil-run: the plant did not finish within %.0f s (use --timeout)\n",
                 timeout_s);
    status = 1;
  }
  if (injector_died) {
    std::fprintf(err, "hil-run: hil-fault ended before the plant\n");
    status = 1;
  }
  if (fault_code != 0) status = 1;
  if (controller_died) {
    std::fprintf(err, "hil-run: the controller ended before the plant\n");
    status = 1;
  }
  if (plant_code != 0) {
    report_failure(err, "hil-plant", plant_code, plant_log);
    status = 1;
  }
  if (controller_code != 0) {
    report_failure(err, "hil-controller", controller_code, controller_log);
    status = 1;
  }
  if (!std::filesystem::exists(c.out_dir + "/controller.csv") ||
      !std::filesystem::exists(c.out_dir + "/plant.csv")) {
    std::fprintf(err, "hil-run: no logs to join in %s\n", c.out_dir.c_str());
    return status != 0 ? status : 1;
  }
  try {
    nlohmann::ordered_json extra;
    extra["mode"] = to_string(c.mode);
    extra["iface"] = c.iface;
    extra["fd"] = c.fd;
    extra["plant_exit"] = plant_code;
    extra["controller_exit"] = controller_code;
    if (injector) extra["faults"] = fault_stage_json(c, fault_code);
    const RunFiles r = join_run_dir(c.out_dir, scenario, c.fd, extra);
    if (!c.quiet) {
      std::fprintf(out, "%s%s", tail_lines(plant_log, 1).c_str(),
                   tail_lines(controller_log, 1).c_str());
      std::fprintf(out, "joined %zu rows (%llu samples unmatched)\n", r.join.rows.size(),
                   static_cast<unsigned long long>(r.join.unmatched));
      std::fputs(sim::metrics_summary(r.metrics).c_str(), out);
      std::fprintf(out, "wrote %s/{log.csv,metrics.json,plant.csv,controller.csv,*-summary.json}\n",
                   c.out_dir.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(err, "hil-run: error: joining the logs: %s\n", e.what());
    return 1;
  }
  return status;
}

}  // namespace adrc::hil
