// A run folder judged and written: the facts of an offline or a bus run, the verdict files
// (metrics.json's "verdict" part and junit.xml), and the judging of a folder that is already on
// disk (hil-verdict; a hil-run folder before hil-run judges its own runs). Not RT-safe.
//
// The files of a folder: scenario.yaml (the scenario as run, with its `expect:`), metrics.json
// (sim::run_json; a bus run also has "hil", written by hil-run), for a bus run also
// controller-summary.json and plant-summary.json. Written here: metrics.json gets
// "bus_metrics" (bus runs) and "verdict" (last), and junit.xml is written next to it. Both are
// written to a temporary name and renamed, so a crash leaves the old file or the new one.
#pragma once

#include <cstdint>
#include <string>

#include "sim/scenario.hpp"
#include "verdict/evaluate.hpp"
#include "verdict/junit.hpp"

namespace adrc::verdict {

// An offline run (hil-sim): complete when metrics.samples == expected_steps.
RunFacts offline_facts(const Json& run_document, std::uint64_t expected_steps);

// A bus run (hil-run): its metrics.json document with the "hil" part, the two summaries. Complete
// when both programs exited 0, the plant's loop says "finished" and its plant time covers the
// scenario's steps.
RunFacts bus_facts(const Json& run_document, const Json& controller_summary,
                   const Json& plant_summary, const sim::ScenarioConfig& scenario);

struct JudgedRun {
  sim::ScenarioConfig scenario;
  Json document;  // metrics.json as read, without a previous "verdict"
  RunFacts facts;
  Verdict verdict;
};

// Reads and judges DIR. Throws std::runtime_error (a file missing or not JSON) or
// sim::ScenarioError (scenario.yaml, its criteria).
JudgedRun judge_run_dir(const std::string& dir);

// Writes DIR/metrics.json (document + bus_metrics + verdict) and DIR/junit.xml.
void write_verdict_files(const std::string& dir, Json document, const RunFacts& facts,
                         const Verdict& verdict, const SuiteInfo& suite);

// Removes DIR/metrics.json, DIR/junit.xml and DIR/report.html if present: a run starts by
// removing what could be mistaken for its result.
void remove_result_files(const std::string& dir);

// The testsuite description of a run: name "<program> <scenario>", seed, source, overrides.
SuiteInfo suite_info(const std::string& program, const sim::ScenarioConfig& scenario,
                     RunKind kind, double time_s,
                     const std::vector<std::string>& overrides = {});

std::string read_text_file(const std::string& path);
// Writes `text` to path.tmp, then renames it to path. Throws std::runtime_error naming path.
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace adrc::verdict
