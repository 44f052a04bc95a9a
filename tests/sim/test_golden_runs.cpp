// Bit-identity guard: short runs of the shipped scenarios, and variants that reach the plant's
// shortcuts (held on/off times, world-frame torques, payload events in esc mode, a gust with a
// cable load, other rates), give the bytes they gave on main at 35ac1d7, before the offline
// speed-up (FNV-1a hashes below):
// - log.csv: the whole file, every byte (the CsvLogWriter's output).
// - metrics.json: the document of sim::run_json (scenario, rates, actuation, the settled metrics),
//   dumped as hil-sim dumps it, without what main added after 35ac1d7 and which 35ac1d7 therefore
//   cannot vouch for: metrics.whole_run (the same figures over the whole run, for `over: run`
//   criteria) and the verdict that hil-sim appends (it judges the scenario's `expect:` claims,
//   which did not exist then). Both are computed from the same samples as the settled figures.
// A change that is meant to alter results updates them:
// ADRC_PRINT_GOLDEN=1 build/tests/sim/test_sim --gtest_filter='GoldenRuns*' prints the new table.
//
// The bytes depend on the C library's libm as well as on our code: glibc 2.36 (Debian 12)
// chooses its FMA variants of sin, cos and exp on a CPU with FMA and AVX2, and those may round a
// last bit differently from the others. The hashes are of that libm; elsewhere the test is
// skipped, saying why. gcc (-O2) and clang (-O2, with ASan and UBSan) give the same bytes.
#include <gnu/libc-version.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

struct Golden {
  const char* name;
  const char* scenario;
  std::vector<std::string> overrides;
  std::uint64_t log_fnv1a;
  std::uint64_t metrics_fnv1a;
};

const std::vector<std::string> kShort = {"duration_s=1.5", "settle_time_s=0.5"};

// The three esc-mode runs (paper-esc, attitude-step, payload events, esc) changed on purpose with
// the motor-aware ESO (issue 15: the ESO takes the nominal motors' torque); the torque-mode ones
// are still the bytes of 35ac1d7.
std::vector<Golden> golden_runs() {
  return {
      {"paper", "paper", {}, 0xbeb5f5b650a053c6, 0x8479e401ab71e688},
      {"paper-esc", "paper-esc", {}, 0x3263545e93e5e806, 0xbd47fd77ee419c21},
      {"cable-load", "cable-load", {}, 0x3ba7da2cf3904567, 0x7f87285b46286fb8},
      {"gripper", "gripper", {}, 0x709315afaf4b8b5d, 0xd180f0ee7ca6c3e0},
      {"gust-noisy-imu", "gust-noisy-imu", {}, 0xb7089d7ff55134c0, 0x7132413d337be0bd},
      {"attitude-step", "attitude-step", {}, 0x7600df61414f16fa, 0x7474ea853b417ace},
      {"held inputs",
       "paper",
       {"disturbances=[{eq12: {start_s: 0.2504, scale: 0.7}}, {step_torque: {torque_Nm: [0.002, "
        "-0.001, 0.0005], start_s: 0.30013, end_s: 1.1}}]"},
       0xdb8b832f5bba9dd1,
       0x7821089e40752b00},
      {"world frame",
       "paper",
       {"disturbances=[{step_torque: {torque_Nm: [0.002, -0.001, 0.0005], frame: world, start_s: "
        "0.1, end_s: 0.9}}, {constant_torque: {torque_Nm: [0.0, 0.0005, 0.0], frame: world}}]"},
       0xda4fb20d5ea246c7,
       0xa5a284e1ddd765e7},
      {"payload events, esc",
       "paper-esc",
       {"disturbances=[{eq12: {}}, {payload: {mass_kg: 0.005, position_B_m: [0.004, 0.002, "
        "-0.02], inertia_B_kgm2: [1.0e-7, 1.0e-7, 1.0e-7], attach_s: 0.40005, release_s: 1.1}}]"},
       0x25c553d9b9e6da9e,
       0x6fb8a7b1f618814a},
      {"gust and cable",
       "cable-load",
       {"disturbances=[{eq12: {}}, {gust: {std_Nm: [3.0e-4, 3.0e-4, 1.5e-4], seed: 9}}, "
        "{cable_load: {mass_kg: 0.004, length_m: 0.2, hook_B_m: [0.01, 0.0, -0.03]}}]"},
       0x9aa142adcda3f4cc,
       0x302e561e60c25277},
      {"other rates",
       "paper",
       {"rates={control_rate_hz: 700, imu_rate_hz: 350, integrator_step_s: 3.0e-4}"},
       0x92fd62d5a0ccb053,
       0x7004d4de3f758844},
  };
}

// Why the hashes cannot apply here, or "" if they can.
std::string libm_mismatch() {
  if (std::strcmp(gnu_get_libc_version(), "2.36") != 0) {
    return std::string("glibc ") + gnu_get_libc_version() + ", the hashes are of 2.36";
  }
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("fma") || !__builtin_cpu_supports("avx2")) {
    return "a CPU without FMA and AVX2: libm takes its other variants";
  }
  return "";
}

TEST(GoldenRuns, LogAndMetricsAreByteForByteThoseOfMain) {
  const bool print = std::getenv("ADRC_PRINT_GOLDEN") != nullptr;
  if (const std::string why = libm_mismatch(); !why.empty() && !print) {
    GTEST_SKIP() << "golden hashes not comparable here: " << why;
  }
  const test::ScratchDir dir("golden");
  for (const Golden& g : golden_runs()) {
    std::vector<std::string> overrides = g.overrides;
    overrides.insert(overrides.end(), kShort.begin(), kShort.end());
    ScenarioConfig s = load_scenario(test::scenario_file(g.scenario), overrides);
    const std::string path = (dir / "log.csv").string();
    CsvLogWriter log(path);
    const RunResult r = run(s, &log);
    log.close();
    s.source = "golden";  // metrics.json names the file it was loaded from
    const std::uint64_t log_hash = fnv1a(test::read_file(path));
    nlohmann::ordered_json doc = run_json(s, r.metrics);
    doc["metrics"].erase("whole_run");  // not in 35ac1d7's metrics.json (see the top)
    const std::uint64_t metrics_hash = fnv1a(doc.dump(2) + "\n");
    if (print) {
      std::printf("%-22s 0x%016llx, 0x%016llx\n", g.name,
                  static_cast<unsigned long long>(log_hash),
                  static_cast<unsigned long long>(metrics_hash));
      continue;
    }
    EXPECT_EQ(log_hash, g.log_fnv1a) << g.name << ": log.csv differs from main's";
    EXPECT_EQ(metrics_hash, g.metrics_fnv1a) << g.name << ": metrics.json differs from main's";
  }
}

}  // namespace
}  // namespace adrc::sim
