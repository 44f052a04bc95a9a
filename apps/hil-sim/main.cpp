// hil-sim SCENARIO --out DIR: runs a scenario offline, judges it against the scenario's `expect:`
// criteria and writes DIR/log.csv, DIR/metrics.json (metrics and verdict), DIR/junit.xml,
// DIR/scenario.yaml (the scenario after --set overrides) and DIR/report.html; prints the verdict
// table. Same scenario and seed, same bytes of log.csv, metrics.json and scenario.yaml.
// Exit status (docs/scenarios.md): 0 ran and every criterion passed, 3 ran and a criterion failed,
// 2 bad arguments or scenario, 1 any other failure (the run did not complete).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "verdict/report.hpp"
#include "verdict/run_dir.hpp"

namespace {

namespace fs = std::filesystem;
namespace verdict = adrc::verdict;

constexpr int kExitCriteriaFailed = 3;

// "t 12.0 / 30.0 s simulated, 190x real time, controller faults 0", rewritten in place.
void print_progress(const adrc::sim::RunProgress& p) {
  std::fprintf(stderr, "\r\033[Kt %.1f / %.1f s simulated (%.0f %%), %.0fx real time, "
               "controller faults %llu%s",
               p.simulated_s, p.total_s, 100.0 * p.simulated_s / std::max(p.total_s, 1e-12),
               p.wall_time_s > 0.0 ? p.simulated_s / p.wall_time_s : 0.0,
               static_cast<unsigned long long>(p.faults), p.steps == p.total_steps ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs a bench scenario offline: the ADRC attitude controller and the simulated multirotor in "
      "one process at fixed steps (no CAN, no threads), and judges it against the scenario's "
      "expect: criteria. Writes DIR/log.csv (one row per control step, a header row with units), "
      "DIR/metrics.json (metrics and verdict), DIR/junit.xml (one testcase per criterion), "
      "DIR/scenario.yaml and DIR/report.html. Exit status: 0 every criterion passed, 3 a "
      "criterion failed, 2 bad arguments or scenario, 1 the run failed. The scenario keys are "
      "listed in docs/scenarios.md.",
      "hil-sim"};
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  bool no_report = false;
  bool no_progress = false;
  app.add_option("SCENARIO", scenario_path, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--out,-o", out_dir, "output directory (created if missing)")->required();
  app.add_option("--set", overrides,
                 "override a scenario value, PATH=VALUE in YAML, e.g. --set duration_s=2 or "
                 "--set 'controller.eso={bandwidth_rad_s: [30, 30, 30]}' (repeatable)");
  app.add_flag("--no-report", no_report,
               "do not write report.html (it needs /usr/bin/python3 with matplotlib)");
  app.add_flag("--no-progress", no_progress, "no progress line (it is shown on a terminal only)");
  app.add_flag("--quiet,-q", quiet, "print only errors");
  CLI11_PARSE(app, argc, argv);

  adrc::sim::ScenarioConfig scenario;
  try {
    scenario = adrc::sim::load_scenario(scenario_path, overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-sim: error: %s\n", e.what());
    return 2;
  }

  const fs::path dir(out_dir);
  verdict::SuiteInfo suite =
      verdict::suite_info("hil-sim", scenario, verdict::RunKind::offline, 0.0, overrides);
  verdict::Verdict result_verdict;
  try {
    fs::create_directories(dir);
    verdict::remove_result_files(dir.string());  // nothing left that looks like a result
    adrc::sim::CsvLogWriter log((dir / "log.csv").string());
    const bool show_progress = !quiet && !no_progress && ::isatty(STDERR_FILENO) == 1;
    const adrc::sim::RunResult result =
        adrc::sim::run(scenario, &log, show_progress ? adrc::sim::ProgressFn(print_progress)
                                                     : adrc::sim::ProgressFn());
    log.close();
    verdict::write_text_file_atomic((dir / "scenario.yaml").string(), scenario.effective_yaml);
    const verdict::Json doc = adrc::sim::run_json(scenario, result.metrics);
    const verdict::RunFacts facts = verdict::offline_facts(doc, scenario.num_steps());
    result_verdict = verdict::evaluate(scenario.expect, facts);
    suite.time_s = result.wall_time_s;
    verdict::write_verdict_files(dir.string(), doc, facts, result_verdict, suite);
    if (!quiet) {
      std::printf("scenario %s (%s), seed %llu: %llu steps at %g Hz, %g s simulated\n",
                  scenario.name.c_str(), scenario.source.c_str(),
                  static_cast<unsigned long long>(scenario.seed),
                  static_cast<unsigned long long>(result.steps), scenario.rates.control_rate_hz,
                  result.simulated_s);
      std::printf("wall time %.3f s, real-time factor %.1f\n", result.wall_time_s,
                  result.simulated_s / result.wall_time_s);
      std::fputs(adrc::sim::metrics_summary(result.metrics).c_str(), stdout);
      std::fputs(verdict::verdict_table(result_verdict).c_str(), stdout);
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-sim: error: %s\n", e.what());
    // CI reads junit.xml: an error there, never a stale or missing report.
    try {
      verdict::remove_result_files(dir.string());
      if (fs::is_directory(dir)) {
        verdict::write_text_file_atomic((dir / "junit.xml").string(),
                                        verdict::junit_error_xml(suite, e.what()));
      }
    } catch (const std::exception&) {
    }
    return 1;
  }
  if (!no_report) {
    const std::string problem = verdict::write_report(dir.string(), {}, true);
    if (!problem.empty()) std::fprintf(stderr, "hil-sim: warning: %s\n", problem.c_str());
  }
  if (!quiet) {
    std::printf("wrote %s/{log.csv,metrics.json,junit.xml,scenario.yaml%s}\n", dir.c_str(),
                no_report ? "" : ",report.html");
  }
  return result_verdict.ok() ? 0 : kExitCriteriaFailed;
}
