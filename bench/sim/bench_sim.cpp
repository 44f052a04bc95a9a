// Costs of the offline simulator's parts: one controller step (reference + ESO + eq (10) law, and
// the mixer in esc mode), one 1 ms plant step (RK4 sub-steps of 0.25 ms), and the whole paper
// scenario (30 s at 1 kHz) with its real-time factor, with and without writing log.csv.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace {

using adrc::control::Quat;
using adrc::control::Vec3;

const std::string kPaper = std::string(ADRC_SOURCE_DIR) + "/scenarios/paper.yaml";

void BM_ControllerStep(benchmark::State& state) {
  adrc::control::AttitudeControllerParams p;
  p.actuation =
      state.range(0) ? adrc::control::ActuationKind::esc : adrc::control::ActuationKind::torque;
  adrc::control::AttitudeController controller(p);
  std::uint64_t k = 0;
  for (auto _ : state) {
    // A measurement that moves, so that no branch is always the same.
    const double t = static_cast<double>(k) * 1e-3;
    const Quat q = Quat(1.0, 0.01 * std::sin(t), 0.02 * std::cos(t), 0.005).normalized();
    const Vec3 w(0.1 * std::sin(0.5 * t), 0.1 * std::sin(t), 0.1 * std::sin(2.0 * t));
    benchmark::DoNotOptimize(controller.step(k++, q, w));
  }
  state.SetLabel(state.range(0) ? "esc (with mixer)" : "torque");
}
BENCHMARK(BM_ControllerStep)->Arg(0)->Arg(1);

void BM_PlantStep(benchmark::State& state) {
  // 0: torque mode with eq (12) (paper.yaml); 1: esc mode with eq (12) and a cable load.
  const adrc::sim::ScenarioConfig s = adrc::sim::load_scenario(
      kPaper, state.range(0) == 0
                  ? std::vector<std::string>{}
                  : std::vector<std::string>{"actuation={mode: esc}",
                                             "disturbances=[{eq12: {}}, {cable_load: {mass_kg: "
                                             "0.006, length_m: 0.25, hook_B_m: [0.01, 0, "
                                             "-0.03]}}]"});
  adrc::plant::Plant plant(s.plant);
  for (auto _ : state) {
    plant.step(1e-3);
    benchmark::DoNotOptimize(plant.state());
  }
  state.SetLabel(state.range(0) ? "esc, eq12 + cable load, 1 ms" : "torque, eq12, 1 ms");
}
BENCHMARK(BM_PlantStep)->Arg(0)->Arg(1);

void BM_PaperScenario(benchmark::State& state) {
  const adrc::sim::ScenarioConfig s = adrc::sim::load_scenario(kPaper);
  const bool with_log = state.range(0) != 0;
  const std::string log_path =
      (std::filesystem::temp_directory_path() / "adrc-bench-sim-log.csv").string();
  double simulated_s = 0.0;
  for (auto _ : state) {
    adrc::sim::RunResult r;
    if (with_log) {
      adrc::sim::CsvLogWriter log(log_path);
      r = adrc::sim::run(s, &log);
      log.close();
    } else {
      r = adrc::sim::run(s);
    }
    simulated_s += r.simulated_s;
    benchmark::DoNotOptimize(r.metrics);
  }
  if (with_log) std::filesystem::remove(log_path);
  // Simulated seconds per wall-clock second: the real-time factor.
  state.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.SetLabel(with_log ? "30 s at 1 kHz, log.csv written" : "30 s at 1 kHz, no log");
}
BENCHMARK(BM_PaperScenario)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
