// Costs of the offline simulator's parts: one controller step (reference + ESO + eq (10) law, and
// the mixer in esc mode), one 1 ms plant step (RK4 sub-steps of 0.25 ms), the libm calls the two
// cannot do without (their floor), and the whole paper scenario (30 s at 1 kHz) with its
// real-time factor, with and without writing log.csv.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "control/paper_constants.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace {

using adrc::control::Quat;
using adrc::control::Vec3;

const std::string kPaper = std::string(ADRC_SOURCE_DIR) + "/scenarios/paper.yaml";

// A measurement that moves, so that no branch is always the same: 1000 samples of a slow
// wobble, made before the loop (their sin and cos are not the controller's cost).
struct Measurement {
  Quat q_WB;
  Vec3 w_WB_B;
};
std::vector<Measurement> measurements() {
  std::vector<Measurement> m(1000);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    m[k].q_WB = Quat(1.0, 0.01 * std::sin(t), 0.02 * std::cos(t), 0.005).normalized();
    m[k].w_WB_B = Vec3(0.1 * std::sin(0.5 * t), 0.1 * std::sin(t), 0.1 * std::sin(2.0 * t));
  }
  return m;
}

void BM_ControllerStep(benchmark::State& state) {
  adrc::control::AttitudeControllerParams p;
  p.actuation =
      state.range(0) ? adrc::control::ActuationKind::esc : adrc::control::ActuationKind::torque;
  adrc::control::AttitudeController controller(p);
  const std::vector<Measurement> input = measurements();
  std::uint64_t k = 0;
  for (auto _ : state) {
    const Measurement& m = input[k % input.size()];
    benchmark::DoNotOptimize(controller.step(k++, m.q_WB, m.w_WB_B));
  }
  state.SetLabel(state.range(0) ? "esc (with mixer)" : "torque");
}
BENCHMARK(BM_ControllerStep)->Arg(0)->Arg(1);

// The libm calls that a step cannot leave out without changing its results, alone: the
// baseline the two steps above are measured against (docs/benchmarks.md).
//   0: one controller step with the paper's sinusoid reference: w_d at the two Gauss points of
//      the Magnus step and at the next step (9 sin), dw_d there (3 cos), the Magnus exponential
//      (1 sincos).
//   1: one 1 ms plant step with eq (12), 4 RK4 sub-steps: eq (12) at 8 distinct stage times
//      (sin, exp and 3 cos each).
void BM_LibmFloor(benchmark::State& state) {
  const bool plant = state.range(0) != 0;
  const adrc::control::Vec3 omega = adrc::control::paper::wd_omega_rad_s();
  const double early = 0.5 - std::sqrt(3.0) / 6.0, late = 0.5 + std::sqrt(3.0) / 6.0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k++) * 1e-3;
    double sum = 0.0;
    if (plant) {
      for (int j = 1; j <= 8; ++j)
        sum += adrc::control::paper::disturbance_eq12_Nm(t + j * 1.25e-4).sum();
    } else {
      for (int i = 0; i < 3; ++i) {
        sum += std::sin(omega(i) * (t + early * 1e-3)) + std::sin(omega(i) * (t + late * 1e-3));
        sum += std::sin(omega(i) * (t + 1e-3)) + std::cos(omega(i) * (t + 1e-3));
      }
      const double half = 5e-5 + 1e-9 * static_cast<double>(k % 1000);
      sum += std::sin(half) * std::cos(half);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetLabel(plant ? "of a plant step: 8 x eq (12)" : "of a controller step: 13 calls");
}
BENCHMARK(BM_LibmFloor)->Arg(0)->Arg(1);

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
