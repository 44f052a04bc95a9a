// Fuzzes the scenario loader (sim/scenario): any text as a scenario file, with up to four --set
// overrides taken from leading "#set PATH=VALUE" lines. It may only ever throw ScenarioError (any
// other exception, or a crash, is a finding). A scenario that loads is within the documented
// ranges, and its effective YAML (what a run folder keeps) loads again to the same scenario
// (checked for one input in four: yaml-cpp's parser and emitter are most of the time here). A
// text that names `faults` is also read for a faults: section (sim/fault_plan_yaml).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "sim/fault_plan_yaml.hpp"
#include "sim/scenario.hpp"

namespace sim = adrc::sim;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  while (overrides.size() < 4 && text.rfind("#set ", 0) == 0) {
    const std::size_t nl = text.find('\n');
    overrides.push_back(text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5));
    text.erase(0, nl == std::string::npos ? text.size() : nl + 1);
  }
  try {
    const sim::ScenarioConfig s = sim::parse_scenario(text, "fuzz.yaml", overrides);
    ADRC_FUZZ_CHECK(!s.name.empty());
    ADRC_FUZZ_CHECK(std::isfinite(s.duration_s) && s.duration_s > 0 && s.duration_s <= 86400);
    ADRC_FUZZ_CHECK(s.settle_time_s >= 0 && s.settle_time_s < s.duration_s);
    ADRC_FUZZ_CHECK(s.rates.control_rate_hz >= 1 && s.rates.control_rate_hz <= 1e5);
    ADRC_FUZZ_CHECK(std::isfinite(s.controller.period_s) && s.controller.period_s > 0);
    std::uint32_t h = 2166136261u;  // FNV-1a of the input: the same inputs are checked each run
    for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
    if (h % 4 == 0) {
      const sim::ScenarioConfig again = sim::parse_scenario(s.effective_yaml, "effective.yaml");
      ADRC_FUZZ_CHECK(again.name == s.name && again.seed == s.seed);
      ADRC_FUZZ_CHECK(again.duration_s == s.duration_s);
      ADRC_FUZZ_CHECK(again.rates.control_rate_hz == s.rates.control_rate_hz);
      ADRC_FUZZ_CHECK(again.plant.disturbances.size() == s.plant.disturbances.size());
    }
  } catch (const sim::ScenarioError&) {
  }
  if (text.find("faults") != std::string::npos) {
    try {
      const auto plan = sim::parse_fault_plan(text, "fuzz.yaml", "faults");
      plan.validate();
    } catch (const sim::ScenarioError&) {
    }
  }
  return 0;
}
