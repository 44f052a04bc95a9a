// Pass/fail criteria of a scenario: its `expect:` section (docs/scenarios.md, "expect").
//
// A criterion bounds one metric of a run: a figure of metrics.json (sim/metrics.hpp) per body axis
// or over all three, after the settling time or over the whole run, or a counter or timing figure
// of a run on the bus (failsafes, lost samples, rejected frames, RT allocations, overruns,
// response p99). The catalogue below is the one list of what can be bounded: the loader rejects a
// name not in it, an axis on a scalar, a window the metric does not have, a NaN or infinite
// threshold. Judging a run against the criteria is verdict/ (verdict/evaluate.hpp).
//
// Not real-time: allocates, throws ScenarioError.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/yaml_reader.hpp"

namespace adrc::sim {

enum class MetricShape {
  per_axis,  // [x, y, z] in metrics.json
  scalar,    // one number
};

// Where a metric's value comes from.
enum class MetricSource {
  offline,  // metrics.json "metrics" (every run: hil-sim, and hil-run from its joined log)
  bus,      // metrics.json "bus_metrics" (runs on a CAN bus only: hil-run)
};

// Which samples a metric covers.
enum class MetricWindows {
  settled_and_run,  // `over: settled` (default) reads metrics.<key>, `over: run` whole_run.<key>
  settled_only,     // the key is after the settling time by definition
  run_only,         // the key is over the whole run by definition (gamma_over_bar_max, counters)
};

struct MetricInfo {
  const char* name;  // the key: "q_err_v.max" is metrics.json metrics.q_err_v.max
  MetricShape shape;
  MetricSource source;
  MetricWindows windows;
  const char* unit;  // "" for ratios and counts
  const char* what;  // for people (tables, JUnit messages)
};

// Every metric a criterion may name, in a fixed order.
std::span<const MetricInfo> metric_catalogue() noexcept;
// The entry of `name`, or nullptr.
const MetricInfo* find_metric(const std::string& name) noexcept;

enum class CriterionAxis { x, y, z, all };
enum class CriterionWindow { settled, run };

struct Criterion {
  std::string name;  // unique in the scenario; the JUnit testcase (default: made from the rest)
  std::string metric;                // a catalogue name
  CriterionAxis axis = CriterionAxis::all;      // per_axis metrics; `all`: every axis must hold
  CriterionWindow over = CriterionWindow::settled;
  std::optional<double> max;  // the value must be <= max ...
  std::optional<double> min;  // ... and >= min (at least one given, both finite)
  std::string claim;          // optional text for people ("the paper's torque bound, eq 11")
  std::string where;          // "file:line" of the criterion, for messages
};

const char* to_string(CriterionAxis a) noexcept;
const char* to_string(CriterionWindow w) noexcept;
// "q_err_v.max[all] <= 0.05 (after settle)" : a one-line statement of the criterion.
std::string describe(const Criterion& c);

// Reads the `expect:` sequence (absent: none). Every entry is a map:
//   {metric: NAME, axis: x|y|z|all, over: settled|run, max: N, min: N, name: TEXT, claim: TEXT}
// Throws ScenarioError (file:line: expect[i].field: what) on anything not allowed.
std::vector<Criterion> read_criteria(MapReader& document);

}  // namespace adrc::sim
