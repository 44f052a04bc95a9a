// hil-verdict DIR...: judges run folders (hil-sim's or hil-run's) by the criteria of their own
// scenario.yaml: a hil-run folder by its joined metrics and, for the bus counters, by its two
// summaries (verdict/bus_metrics.hpp). Writes each folder's metrics.json "verdict" (and
// "bus_metrics") and junit.xml unless --no-write, prints one verdict table, or the folders side by
// side. Exit status: 0 every folder passed, 3 a folder failed or did not complete, 2 a folder
// cannot be judged (no metrics.json, a bad scenario.yaml), 1 a write failed.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "verdict/run_dir.hpp"

int main(int argc, char** argv) {
  namespace verdict = adrc::verdict;
  CLI::App app{"Judges run folders (hil-sim --out, hil-run --out) by the expect: criteria of their "
               "scenario.yaml, writes the verdict into each folder's metrics.json and junit.xml, "
               "and prints the verdicts, side by side for several folders. Exit status: 0 all "
               "passed, 3 a folder failed or did not complete, 2 a folder cannot be judged, 1 a "
               "write failed.",
               "hil-verdict"};
  std::vector<std::string> dirs;
  std::vector<std::string> labels;
  bool no_write = false;
  bool quiet = false;
  app.add_option("DIR", dirs, "run folders")->required();
  app.add_option("--label", labels, "a column name per folder (default: the folder's name)");
  app.add_flag("--no-write", no_write, "only print; leave the folders as they are");
  app.add_flag("--quiet,-q", quiet, "print only errors");
  CLI11_PARSE(app, argc, argv);
  if (!labels.empty() && labels.size() != dirs.size()) {
    std::fprintf(stderr, "hil-verdict: error: %zu --label for %zu folders\n", labels.size(),
                 dirs.size());
    return 2;
  }
  std::vector<verdict::JudgedRun> judged;
  for (const std::string& d : dirs) {
    try {
      judged.push_back(verdict::judge_run_dir(d));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hil-verdict: error: %s\n", e.what());
      return 2;
    }
  }
  bool all_ok = true;
  std::vector<std::pair<std::string, const verdict::Verdict*>> columns;
  for (std::size_t i = 0; i < judged.size(); ++i) {
    const verdict::JudgedRun& j = judged[i];
    all_ok = all_ok && j.verdict.ok();
    std::string label = labels.empty() ? std::filesystem::path(dirs[i]).filename().string() +
                                             " (" + verdict::to_string(j.facts.kind) + ")"
                                       : labels[i];
    columns.emplace_back(label, &j.verdict);
    if (no_write) continue;
    try {
      verdict::write_verdict_files(dirs[i], j.document, j.facts, j.verdict,
                                   verdict::suite_info(j.facts.kind == verdict::RunKind::bus
                                                           ? "hil-run"
                                                           : "hil-sim",
                                                       j.scenario, j.facts.kind, 0.0));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hil-verdict: error: %s\n", e.what());
      return 1;
    }
  }
  if (!quiet) {
    if (judged.size() == 1) {
      std::fputs(verdict::verdict_table(judged.front().verdict).c_str(), stdout);
    } else {
      std::fputs(verdict::side_by_side_table(columns).c_str(), stdout);
    }
  }
  return all_ok ? 0 : 3;
}
