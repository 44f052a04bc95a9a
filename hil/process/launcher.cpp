#include "hil/process/launcher.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "common/config_error.hpp"
#include "hil/log/run_join.hpp"
#include "hil/loop/can_bus.hpp"
#include "hil/process/child_process.hpp"
#include "hil/process/fault_stage.hpp"
#include "hil/process/options.hpp"
#include "hil/process/program.hpp"
#include "hil/process/scenario_nodes.hpp"
#include "rt/stop_signals.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario.hpp"
#include "verdict/report.hpp"
#include "verdict/run_dir.hpp"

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

// Why a file of the run is not there: the folder went away, or only the file.
std::string missing_reason(const std::string& dir, const std::string& file) {
  return std::filesystem::is_directory(dir)
             ? file + " is missing"
             : "the run folder " + dir + " was removed during the run";
}

void report_failure(std::FILE* err, const char* who, int code, const std::string& log,
                    const std::string& dir) {
  if (!std::filesystem::exists(log)) {
    std::fprintf(err, "hil-run: %s exited with status %d; its output is lost: %s\n", who, code,
                 missing_reason(dir, log).c_str());
    return;
  }
  std::fprintf(err, "hil-run: %s exited with status %d; last lines of %s:\n%s", who, code,
               log.c_str(), tail_lines(log, 8).c_str());
}

// What a short listen on the bus heard of another bench: a description, or "" if nothing. A bus
// that cannot be opened is left to the programs to report.
std::string bench_on_bus(const std::string& iface, bool fd, std::chrono::milliseconds listen) {
  std::optional<CanBus> bus;
  try {
    bus.emplace(CanBus::open(iface, BusRole::controller, fd));
  } catch (const std::exception&) {
    return "";
  }
  const BusListen l = listen_bus(*bus, std::chrono::nanoseconds(listen).count(), 0);
  if (l.imu_frames > 0) return "IMU frames (another hil-plant)";
  if (l.commands > 0) return "commands (another controller)";
  return "";
}

// The run folder: new, or empty, or emptied with --force (never a mix of two runs' files). Throws
// ConfigError (a usage error: nothing was started) for a non-empty folder without --force.
void prepare_run_dir(const LaunchConfig& c) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(c.out_dir, ec) && !fs::is_directory(c.out_dir, ec)) {
    throw ConfigError({"", "--out", -1, c.out_dir, "a folder", "", "is not a folder"});
  }
  if (fs::is_directory(c.out_dir, ec) && !fs::is_empty(c.out_dir, ec)) {
    if (!c.force) {
      throw ConfigError({"", "--out", -1, c.out_dir,
                         "a new or empty folder, or --force to empty it", "",
                         "is not empty (a previous run?)"});
    }
    for (const fs::directory_entry& e : fs::directory_iterator(c.out_dir)) {
      fs::remove_all(e.path(), ec);
      if (ec) {
        throw std::runtime_error(e.path().string() + ": cannot remove (--force): " + ec.message());
      }
    }
  }
  make_log_dir(c.out_dir);
  verdict::remove_result_files(c.out_dir);
}

// How the two processes ended.
struct RunEnd {
  int plant_code = 0;
  int controller_code = 0;
  std::optional<int> interrupted;  // the signal
  bool timed_out = false;
  bool controller_died = false;
  bool injector_died = false;  // hil-fault ended before the plant
  int fault_code = 0;          // hil-fault's exit status (0 without faults)
  double timeout_s = 0.0;
  double wall_s = 0.0;
};

// Why the run did not complete, as the launcher saw it ("" if it did not see a reason; the
// summaries and exit codes add theirs in verdict::bus_facts).
std::string launcher_reason(const RunEnd& e) {
  std::string why;
  const auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (e.interrupted) add(std::string("interrupted by ") + rt::StopSignals::name(*e.interrupted));
  if (e.timed_out) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the plant did not finish within the timeout (%.0f s)",
                  e.timeout_s);
    add(buf);
  }
  if (e.controller_died) add("the controller ended before the plant");
  if (e.injector_died) add("hil-fault ended before the plant");
  return why;
}

// Cell `column` of the last complete row of plant.csv (1: plant time t [s], 2: tick [ns]) as
// text, or nullopt.
std::optional<std::string> last_plant_cell(const std::string& path, std::size_t column) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const std::size_t end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return std::nullopt;
  const std::size_t begin = tail.rfind('\n', end - 1);
  if (begin == std::string::npos) return std::nullopt;
  const std::string row = tail.substr(begin + 1, end - begin - 1);
  std::size_t cell = 0;
  for (std::size_t k = 0; k < column; ++k) {
    const std::size_t comma = row.find(',', cell);
    if (comma == std::string::npos) return std::nullopt;
    cell = comma + 1;
  }
  return row.substr(cell, row.find(',', cell) - cell);
}

template <class T>
std::optional<T> number_cell(const std::optional<std::string>& text) {
  if (!text || text->empty()) return std::nullopt;
  T v{};
  const auto r = std::from_chars(text->data(), text->data() + text->size(), v);
  if (r.ec != std::errc() || r.ptr != text->data() + text->size()) return std::nullopt;
  return v;
}

// "t 12.0 / 30.0 s plant time (40 %), 0.9x real time, 14 s wall", rewritten in place on a
// terminal once a second (plant.csv is written in blocks: the figure may lag).
void print_progress(std::FILE* out, const LaunchConfig& c, const sim::ScenarioConfig& s,
                    double wall_s) {
  const std::optional<double> t = number_cell<double>(last_plant_cell(c.out_dir + "/plant.csv", 1));
  if (t) {
    std::fprintf(out, "\r\033[Kt %.1f / %.1f s plant time (%.0f %%), %.2fx real time, %.0f s wall",
                 *t, s.duration_s, 100.0 * *t / std::max(s.duration_s, 1e-12),
                 wall_s > 0.0 ? *t / wall_s : 0.0, wall_s);
  } else {
    std::fprintf(out, "\r\033[Kwaiting for the plant's first rows, %.0f s wall", wall_s);
  }
  std::fflush(out);
}

nlohmann::ordered_json read_json_or_empty(const std::string& path) {
  if (!std::filesystem::exists(path)) return nlohmann::ordered_json::object();
  try {
    return nlohmann::ordered_json::parse(verdict::read_text_file(path));
  } catch (const std::exception&) {
    return nlohmann::ordered_json::object();  // a cut summary: its figures read as missing
  }
}

// A run that could not be judged (no logs to join, the join failed): metrics.json and junit.xml
// say so, so that nothing in the folder looks like a result.
void write_error_files(const LaunchConfig& c, const sim::ScenarioConfig& s, const RunEnd& e,
                       const std::string& message) {
  verdict::remove_result_files(c.out_dir);
  nlohmann::ordered_json doc;
  doc["scenario"] = s.name;
  doc["completed"] = false;
  doc["error"] = message;
  nlohmann::ordered_json v;
  v["status"] = "error";
  v["run_kind"] = "bus";
  v["completed"] = false;
  v["message"] = message;
  doc["verdict"] = v;
  verdict::write_text_file_atomic(c.out_dir + "/metrics.json", doc.dump(2) + "\n");
  verdict::write_text_file_atomic(
      c.out_dir + "/junit.xml",
      verdict::junit_error_xml(
          verdict::suite_info("hil-run", s, verdict::RunKind::bus, e.wall_s, c.overrides),
          message));
}

// Judges the joined run (metrics.json as join_run_dir wrote it) against the scenario's criteria,
// writes metrics.json (with bus_metrics and verdict) and junit.xml, prints the verdict table.
verdict::Verdict judge_run(const LaunchConfig& c, const sim::ScenarioConfig& s, const RunEnd& e,
                           std::FILE* out) {
  const std::string dir = c.out_dir;
  const verdict::Json doc = nlohmann::ordered_json::parse(
      verdict::read_text_file(dir + "/metrics.json"));
  verdict::RunFacts facts =
      verdict::bus_facts(doc, read_json_or_empty(dir + "/controller-summary.json"),
                         read_json_or_empty(dir + "/plant-summary.json"), s);
  const std::string mine = launcher_reason(e);
  if (!mine.empty()) {
    facts.incomplete_reason = facts.incomplete_reason.empty()
                                  ? mine
                                  : mine + "; " + facts.incomplete_reason;
  }
  const verdict::Verdict v = verdict::evaluate(s.expect, facts);
  verdict::write_verdict_files(
      dir, doc, facts, v,
      verdict::suite_info("hil-run", s, verdict::RunKind::bus, e.wall_s, c.overrides));
  if (!c.quiet) {
    std::fputs(verdict::verdict_table(v).c_str(), out);
    std::fflush(out);
  }
  return v;
}

void write_report(const LaunchConfig& c, std::FILE* out, std::FILE* err) {
  if (!c.report) return;
  const std::string problem = verdict::write_report(c.out_dir, {}, true);
  if (!problem.empty()) {
    std::fprintf(err, "hil-run: warning: report.html: %s\n", problem.c_str());
  } else if (!c.quiet) {
    std::fprintf(out, "report: %s/report.html\n", c.out_dir.c_str());
  }
}

// The scenario with the run's overrides, checked against the options, and the run folder
// prepared with the effective scenario in it; the exit status when that failed (2: bad options
// or scenario, 1: the folder).
std::optional<int> load_run(const LaunchConfig& c, sim::ScenarioConfig& scenario, std::FILE* err) {
  try {
    scenario =
        sim::load_scenario(c.scenario, scenario_overrides(c.overrides, c.actuation, c.escs));
    check_escs_mode(scenario, c.mode, "hil-run");
    if (const std::string why = check_fault_stage(c, scenario); !why.empty()) {
      throw std::invalid_argument(why);
    }
    prepare_run_dir(c);
    std::ofstream(c.out_dir + "/scenario.yaml", std::ios::trunc) << scenario.effective_yaml;
  } catch (const std::invalid_argument& e) {  // ScenarioError, ConfigError
    std::fprintf(err, "hil-run: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(err, "hil-run: error: %s\n", e.what());
    return 1;
  }
  return std::nullopt;
}

// The run's processes: the fault injector (the scenario's bus faults, fault_stage.hpp), the plant
// and the controller, and their logs.
struct RunProcesses {
  std::optional<ChildProcess> injector;
  std::optional<ChildProcess> plant;
  std::optional<ChildProcess> controller;
  std::string plant_log;
  std::string controller_log;
};

std::vector<std::string> plant_arguments(const LaunchConfig& c) {
  std::vector<std::string> plant_args = c.plant_args;  // --escs is the plant's alone
  if (c.escs) plant_args.insert(plant_args.begin(), {"--escs", escs_name(*c.escs)});
  // Without the controller's allocation server the plant's ESCs could never leave the anonymous
  // state: they take their static IDs instead.
  if (std::find(c.controller_args.begin(), c.controller_args.end(), "--no-dna") !=
      c.controller_args.end()) {
    plant_args.push_back("--static-esc-ids");
  }
  return plant_args;
}

// Starts them (the injector first, the controller last); false, with the error files written,
// when one could not be started.
bool start_processes(const LaunchConfig& c, const sim::ScenarioConfig& scenario,
                     const RunEnd& end, RunProcesses& p, std::FILE* err) {
  const std::vector<std::string> args = common_args(c);
  p.plant_log = c.out_dir + "/plant.log";
  p.controller_log = c.out_dir + "/controller.log";
  try {
    start_fault_stage(c, scenario, p.injector);
    p.plant.emplace(concat({c.plant_exe}, with_can(args, plant_iface_of(c, scenario)),
                           plant_arguments(c)),
                    p.plant_log);
    p.controller.emplace(concat({c.controller_exe}, args, c.controller_args), p.controller_log);
  } catch (const std::exception& e) {
    std::fprintf(err, "hil-run: error: %s\n", e.what());
    if (p.plant) stop(*p.plant, std::chrono::seconds(2));
    if (p.injector) stop(*p.injector, std::chrono::seconds(2));
    try {
      write_error_files(c, scenario, end, std::string("cannot start: ") + e.what());
    } catch (const std::exception&) {
    }
    return false;
  }
  return true;
}

void print_started(const LaunchConfig& c, const sim::ScenarioConfig& scenario,
                   const RunProcesses& p, std::FILE* out) {
  if (c.quiet) return;
  std::fprintf(out,
               "hil-run: %s (%s) on %s, %s, %s actuation%s%s: plant pid %d, controller pid %d\n",
               scenario.name.c_str(), c.scenario.c_str(), c.iface.c_str(), to_string(c.mode),
               scenario.controller.actuation == control::ActuationKind::esc ? "esc" : "torque",
               scenario.plant.actuation.escs == plant::EscSource::external ? " (external ESCs)"
                                                                           : "",
               c.fd ? ", CAN FD" : "", p.plant->pid(), p.controller->pid());
  if (p.injector) {
    std::fprintf(out, "hil-run: faults: hil-fault pid %d between %s (controller) and %s (plant)\n",
                 p.injector->pid(), c.iface.c_str(), c.plant_iface.c_str());
  }
  std::fflush(out);
}

// Waits for the plant to end (or the controller or injector to die, a signal, the timeout),
// with a progress line on a terminal, then stops all three; what happened goes into `end`.
void supervise(const LaunchConfig& c, const sim::ScenarioConfig& scenario, RunProcesses& p,
               rt::StopSignals& signals, RunEnd& end, std::FILE* out, std::FILE* err) {
  const bool show_progress = c.progress && !c.quiet && ::isatty(::fileno(out)) == 1;
  const auto start = std::chrono::steady_clock::now();
  const auto wall_s = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double next_progress_s = 1.0;
  for (;;) {
    if (p.injector && p.injector->wait_for(std::chrono::milliseconds(0))) {
      end.injector_died = true;
      break;
    }
    if (p.plant->wait_for(std::chrono::milliseconds(0))) break;
    if (p.controller->wait_for(std::chrono::milliseconds(0))) {
      end.controller_died = true;
      break;
    }
    if (auto s = signals.wait(std::chrono::milliseconds(50))) {
      end.interrupted = *s;
      break;
    }
    if (wall_s() > end.timeout_s) {
      end.timed_out = true;
      break;
    }
    if (show_progress && wall_s() >= next_progress_s) {
      print_progress(out, c, scenario, wall_s());
      next_progress_s += 1.0;
    }
  }
  if (show_progress) std::fputs("\r\033[K", out);
  end.wall_s = wall_s();
  // The controller goes last (its SIGTERM handling zeroes and disarms on the bus).
  end.plant_code = stop(*p.plant, std::chrono::seconds(10));
  end.controller_code = stop(*p.controller, std::chrono::seconds(10));
  end.fault_code = p.injector ? stop_fault_stage(*p.injector, c, err) : 0;
}

// Says how the processes ended; the exit status so far (0 when all is well).
int report_end(const LaunchConfig& c, const RunEnd& end, const RunProcesses& p, std::FILE* err) {
  int status = 0;
  if (end.interrupted) {
    std::fprintf(err, "hil-run: %s: both processes stopped; logs in %s\n",
                 rt::StopSignals::name(*end.interrupted), c.out_dir.c_str());
    status = 130;
  }
  if (end.timed_out) {
    std::fprintf(err, "hil-run: the plant did not finish within %.0f s (use --timeout)\n",
                 end.timeout_s);
    status = 1;
  }
  if (end.injector_died) {
    std::fprintf(err, "hil-run: hil-fault ended before the plant\n");
    status = 1;
  }
  if (end.fault_code != 0) status = 1;
  if (end.controller_died) {
    std::fprintf(err, "hil-run: the controller ended before the plant\n");
    status = 1;
  }
  if (end.plant_code != 0) {
    report_failure(err, "hil-plant", end.plant_code, p.plant_log, c.out_dir);
    if (status == 0) status = 1;
  }
  if (end.controller_code != 0) {
    report_failure(err, "hil-controller", end.controller_code, p.controller_log, c.out_dir);
    if (status == 0) status = 1;
  }
  return status;
}

// Joins the logs, judges the run and writes its files; the exit status (the processes' `status`
// first, then "did not complete" 1, then the criteria's).
int join_and_judge(const LaunchConfig& c, const sim::ScenarioConfig& scenario, const RunEnd& end,
                   const RunProcesses& p, int status, std::FILE* out, std::FILE* err) {
  const auto fail_unjudged = [&](const std::string& message) {
    std::fprintf(err, "hil-run: error: %s\n", message.c_str());
    try {
      write_error_files(c, scenario, end, message);
    } catch (const std::exception& e) {
      std::fprintf(err, "hil-run: error: %s\n", e.what());
    }
    return status != 0 ? status : 1;
  };
  if (!std::filesystem::exists(c.out_dir + "/controller.csv") ||
      !std::filesystem::exists(c.out_dir + "/plant.csv")) {
    const std::string missing = std::filesystem::exists(c.out_dir + "/controller.csv")
                                    ? c.out_dir + "/plant.csv"
                                    : c.out_dir + "/controller.csv";
    return fail_unjudged("no logs to join: " + missing_reason(c.out_dir, missing));
  }
  verdict::Verdict v;
  try {
    nlohmann::ordered_json extra;
    extra["mode"] = to_string(c.mode);
    extra["iface"] = c.iface;
    extra["fd"] = c.fd;
    extra["plant_exit"] = end.plant_code;
    extra["controller_exit"] = end.controller_code;
    if (p.injector) extra["faults"] = fault_stage_json(c, end.fault_code);
    // The plant's last step (+ one period): the failsafe the controller trips after it, when
    // the IMU stops, is not one of the run (verdict::bus_facts).
    if (const auto tick =
            number_cell<std::int64_t>(last_plant_cell(c.out_dir + "/plant.csv", 2))) {
      extra["plant_end_ns"] =
          *tick + static_cast<std::int64_t>(std::llround(scenario.control_period_s() * 1e9));
    }
    const RunFiles r = join_run_dir(c.out_dir, scenario, c.fd, extra);
    if (r.join.controller_rows_dropped + r.join.plant_rows_dropped > 0) {
      std::fprintf(err,
                   "hil-run: the join left out rows cut by a killed process: controller.csv %llu, "
                   "plant.csv %llu\n",
                   static_cast<unsigned long long>(r.join.controller_rows_dropped),
                   static_cast<unsigned long long>(r.join.plant_rows_dropped));
    }
    if (!c.quiet) {
      std::fprintf(out, "%s%s", tail_lines(p.plant_log, 1).c_str(),
                   tail_lines(p.controller_log, 1).c_str());
      std::fprintf(out, "joined %zu rows (%llu samples unmatched)\n", r.join.rows.size(),
                   static_cast<unsigned long long>(r.join.unmatched));
      std::fputs(sim::metrics_summary(r.metrics).c_str(), out);
    }
    v = judge_run(c, scenario, end, out);
  } catch (const std::exception& e) {
    return fail_unjudged(std::string("joining the logs: ") + e.what());
  }
  write_report(c, out, err);
  if (!c.quiet) {
    const bool esc_csv = std::filesystem::exists(c.out_dir + "/esc.csv");  // esc actuation
    std::fprintf(out,
                 "wrote %s/{log.csv,metrics.json,junit.xml,plant.csv,controller.csv,%s"
                 "*-summary.json%s}\n",
                 c.out_dir.c_str(), esc_csv ? "esc.csv," : "", c.report ? ",report.html" : "");
  }
  if (status != 0) return status;
  if (!v.completed) {
    std::fprintf(err, "hil-run: the run did not complete: %s\n",
                 v.results.front().message.c_str());
    return 1;
  }
  return v.ok() ? 0 : static_cast<int>(ExitStatus::criteria_failed);
}

}  // namespace

int launch(const LaunchConfig& c, std::FILE* out, std::FILE* err) {
  sim::ScenarioConfig scenario;
  if (const std::optional<int> failed = load_run(c, scenario, err)) return *failed;
  RunEnd end;
  end.timeout_s = c.timeout_s > 0.0             ? c.timeout_s
                  : c.mode == RunMode::lockstep ? 60.0 + 20.0 * scenario.duration_s
                                                : 60.0 + scenario.duration_s;
  if (const std::string other = bench_on_bus(c.iface, c.fd, std::chrono::milliseconds(300));
      !other.empty()) {
    const std::string message = c.iface + " already carries a bench: " + other +
                                " heard in 0.3 s; stop it or use another --can";
    std::fprintf(err, "hil-run: error: %s\n", message.c_str());
    try {
      write_error_files(c, scenario, end, message);
    } catch (const std::exception&) {
    }
    return 1;
  }
  rt::StopSignals signals;  // the children get a clean mask (ChildProcess)
  RunProcesses p;
  if (!start_processes(c, scenario, end, p, err)) return 1;
  print_started(c, scenario, p, out);
  supervise(c, scenario, p, signals, end, out, err);
  const int status = report_end(c, end, p, err);
  return join_and_judge(c, scenario, end, p, status, out, err);
}

}  // namespace adrc::hil
