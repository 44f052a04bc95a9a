// hil-sim SCENARIO --out DIR: runs a scenario offline and writes DIR/log.csv, DIR/metrics.json
// and DIR/scenario.yaml (the scenario after --set overrides); prints a summary. Same scenario and
// seed, same bytes. Exit status: 0 done, 2 bad arguments or scenario, 1 any other failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Runs a bench scenario offline: the ADRC attitude controller and the simulated multirotor in "
      "one process at fixed steps (no CAN, no threads). Writes DIR/log.csv (one row per control "
      "step, a header row with units), DIR/metrics.json and DIR/scenario.yaml. The scenario keys "
      "are listed in docs/scenarios.md.",
      "hil-sim"};
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  app.add_option("SCENARIO", scenario_path, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--out,-o", out_dir, "output directory (created if missing)")->required();
  app.add_option("--set", overrides,
                 "override a scenario value, PATH=VALUE in YAML, e.g. --set duration_s=2 or "
                 "--set 'controller.eso={bandwidth_rad_s: [30, 30, 30]}' (repeatable)");
  app.add_flag("--quiet,-q", quiet, "print only errors");
  CLI11_PARSE(app, argc, argv);

  adrc::sim::ScenarioConfig scenario;
  try {
    scenario = adrc::sim::load_scenario(scenario_path, overrides);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-sim: error: %s\n", e.what());
    return 2;
  }

  try {
    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);
    adrc::sim::CsvLogWriter log((dir / "log.csv").string());
    const adrc::sim::RunResult result = adrc::sim::run(scenario, &log);
    log.close();
    write_text(dir / "metrics.json", adrc::sim::run_json(scenario, result.metrics).dump(2) + "\n");
    write_text(dir / "scenario.yaml", scenario.effective_yaml);
    if (!quiet) {
      std::printf("scenario %s (%s), seed %llu: %llu steps at %g Hz, %g s simulated\n",
                  scenario.name.c_str(), scenario.source.c_str(),
                  static_cast<unsigned long long>(scenario.seed),
                  static_cast<unsigned long long>(result.steps), scenario.rates.control_rate_hz,
                  result.simulated_s);
      std::printf("wall time %.3f s, real-time factor %.1f\n", result.wall_time_s,
                  result.simulated_s / result.wall_time_s);
      std::fputs(adrc::sim::metrics_summary(result.metrics).c_str(), stdout);
      std::printf("wrote %s, %s, %s\n", (dir / "log.csv").c_str(), (dir / "metrics.json").c_str(),
                  (dir / "scenario.yaml").c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
