// Judging a run: the scenario's criteria (sim/criteria.hpp) against the run's metrics.json, one
// result per criterion, plus "run completed" first, so that a run that stopped early can never
// pass. Used by hil-sim, hil-campaign and hil-verdict; hil-run calls the same (docs/scenarios.md,
// "expect").
//
// Outcomes:
//   pass / fail     the value is within / outside the bounds; a NaN (diverged run) or a missing
//                   value fails;
//   not_applicable  a bus-only metric (failsafes, overruns, response p99...) on an offline run:
//                   it cannot be measured there, it is shown as such (JUnit <skipped>), and it
//                   neither passes nor fails the run. On a bus run a missing one fails.
// The run passes if it completed and no criterion failed.
//
// Not RT-safe (tool code): allocates, reads JSON.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/criteria.hpp"

namespace adrc::verdict {

using Json = nlohmann::ordered_json;

enum class RunKind { offline, bus };
enum class Outcome { pass, fail, not_applicable };

const char* to_string(RunKind k) noexcept;
const char* to_string(Outcome o) noexcept;

// What a run measured. `metrics` is metrics.json's "metrics" object (sim::metrics_json), `bus`
// its "bus_metrics" (verdict/bus_metrics.hpp) or null. The run is complete when
// `steps_done == steps_expected` and `incomplete_reason` is empty.
struct RunFacts {
  RunKind kind = RunKind::offline;
  Json metrics;
  Json bus;  // null on an offline run
  std::uint64_t steps_expected = 0;
  std::uint64_t steps_done = 0;
  std::string incomplete_reason;  // e.g. "hil-plant exited with status 3"
};

struct CriterionResult {
  std::string name;       // the JUnit testcase
  std::string statement;  // sim::describe(): "q_err_v.max[all] (after settle) <= 0.05"
  std::string metric;     // a catalogue name; "steps" for "run completed"
  std::string axis;       // "x", "y", "z", "all" or "" (scalar)
  std::string over;       // "settled", "run"
  std::optional<double> min, max;
  std::string unit;
  std::string claim;
  Outcome outcome = Outcome::fail;
  std::optional<double> value;  // the deciding value (the worst axis for `all`); none if missing
  std::string value_axis;       // the axis of `value` ("" for scalars)
  std::string message;          // "0.0331 (z) <= 0.05", "NaN: the run diverged", ...
};

struct Verdict {
  RunKind kind = RunKind::offline;
  bool completed = false;
  std::vector<CriterionResult> results;  // results[0] is "run completed"
  std::size_t passed = 0, failed = 0, not_applicable = 0;
  bool ok() const noexcept { return completed && failed == 0; }
  // "pass", "fail", or "incomplete" (did not complete: whatever the criteria say).
  const char* status() const noexcept;
};

Verdict evaluate(const std::vector<sim::Criterion>& criteria, const RunFacts& facts);

// metrics.json's "verdict" object: status, counts, then one entry per result.
Json verdict_json(const Verdict& v);

// The table for a terminal: criterion, value, threshold, result; then one line of totals.
std::string verdict_table(const Verdict& v);

// Several runs' verdicts side by side (e.g. "offline", "bus"): criterion, threshold, then value
// and result per run; a criterion one run lacks shows "-".
std::string side_by_side_table(const std::vector<std::pair<std::string, const Verdict*>>& runs);

// The node at a dotted path of a JSON object ("q_err_v.max" is j["q_err_v"]["max"]), or nullptr.
const Json* json_at_path(const Json& root, const std::string& path);

// Number as text, shortest form that reads back to the same double ("0.05", "1e-06", "nan").
std::string number_text(double v);

}  // namespace adrc::verdict
