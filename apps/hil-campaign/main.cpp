// hil-campaign CAMPAIGN.yaml --out DIR [--jobs N] [--shard K/N] [--hil N ...]: runs a campaign
// (campaign/campaign.hpp) and writes DIR/campaign.csv, campaign.json, summary.json, summary.txt,
// the plots and report.html. hil-campaign merge --out DIR SHARD_DIR...: the same files from the
// shards' folders. Exit status: 0 every point passed, 3 a point failed its criteria or could not
// run, 2 bad arguments or campaign file, 1 any other failure (docs/campaigns.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
#include "campaign/table.hpp"
#include "common/data_files.hpp"
#include "verdict/report.hpp"

namespace {

namespace fs = std::filesystem;
namespace cp = adrc::campaign;

constexpr int kExitPointsFailed = 3;

struct OutputOptions {
  std::string out_dir;
  bool no_plots = false;
  bool no_report = false;
  bool quiet = false;
};

void add_output_options(CLI::App& app, OutputOptions& o) {
  app.add_option("--out,-o", o.out_dir, "output folder (created)")->required();
  app.add_flag("--no-plots", o.no_plots, "do not plot (the plots need /usr/bin/python3 with matplotlib)");
  app.add_flag("--no-report", o.no_report, "do not write report.html");
  app.add_flag("--quiet,-q", o.quiet, "print only errors");
}

void remove_outputs(const fs::path& dir) {
  for (const char* name : {"campaign.csv", "campaign.json", "summary.json", "summary.txt",
                           "report.html", "hil.csv", "campaign_verdict.png",
                           "campaign_worst.png"}) {
    std::error_code ignored;
    fs::remove(dir / name, ignored);
  }
}

// The files every campaign folder gets, from its table; returns the exit status.
int finish(const cp::Table& table, const OutputOptions& o) {
  cp::write_table(o.out_dir, table);
  const std::string py = adrc::verdict::python_interpreter();
  if (!o.no_plots) {
    const auto r = adrc::verdict::run_command(
        {py, adrc::verdict::script_path("plot_campaign.py"), o.out_dir}, true);
    if (r.status != 0) std::fprintf(stderr, "hil-campaign: warning: plots not made: %s\n", r.error.c_str());
  }
  if (!o.no_report) {
    const std::string problem = adrc::verdict::write_report(o.out_dir, {}, true);
    if (!problem.empty()) std::fprintf(stderr, "hil-campaign: warning: %s\n", problem.c_str());
  }
  const cp::Json s = cp::summary_json(table);
  if (!o.quiet) {
    std::fputs(cp::summary_text(table, s).c_str(), stdout);
    std::printf("wrote %s/{campaign.csv,campaign.json,summary.json,summary.txt%s%s}\n",
                o.out_dir.c_str(), o.no_plots ? "" : ",campaign_*.png",
                o.no_report ? "" : ",report.html");
  }
  return s["passed"].get<std::size_t>() == table.rows.size() ? 0 : kExitPointsFailed;
}

int merge_main(int argc, char** argv) {
  CLI::App app{"Merges the folders of the shards of one campaign (hil-campaign --shard K/N) into "
               "the files a single machine writes: campaign.csv (the same rows), campaign.json, "
               "summary.json, summary.txt, the plots and report.html. Checks that the shards are "
               "of one campaign and scenario, each shard once, and that every point is there.",
               "hil-campaign merge"};
  OutputOptions o;
  std::vector<std::string> shards;
  app.add_option("SHARD_DIR", shards, "the shards' --out folders")->required();
  add_output_options(app, o);
  CLI11_PARSE(app, argc, argv);
  std::vector<cp::Table> tables;
  try {
    for (const std::string& d : shards) tables.push_back(cp::read_table(d));
    const cp::Table merged = cp::merge_tables(tables, shards);
    fs::create_directories(o.out_dir);
    remove_outputs(o.out_dir);
    return finish(merged, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-campaign merge: error: %s\n", e.what());
    return 1;
  }
}

void print_progress(const cp::CampaignProgress& p) {
  const double left = p.done > 0 ? p.wall_time_s * static_cast<double>(p.total - p.done) /
                                       static_cast<double>(p.done)
                                 : 0.0;
  std::fprintf(stderr, "\r\033[K[hil-campaign] %zu / %zu points, %zu failed, %zu errors, %.0f s",
               p.done, p.total, p.failed, p.errors, p.wall_time_s);
  if (p.done < p.total && p.done > 0) std::fprintf(stderr, ", about %.0f s left", left);
  if (p.done == p.total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "merge") return merge_main(argc - 1, argv + 1);
  CLI::App app{
      "Runs a campaign: a base scenario over a grid and/or seeded random draws of any of its "
      "values (docs/campaigns.md), offline on every core, each point judged by the scenario's "
      "criteria. Writes DIR/campaign.csv (one row per point: parameters, verdict, metrics), "
      "campaign.json, summary.json and summary.txt (pass rate, worst case of each metric with "
      "its point), campaign_verdict.png and campaign_worst.png, report.html. --shard K/N runs "
      "one of N disjoint slices; 'hil-campaign merge --out DIR SHARD_DIR...' combines them into "
      "the same files. Exit status: 0 every point passed, 3 a point failed or could not run, 2 "
      "bad arguments or campaign, 1 other failures.",
      "hil-campaign"};
  OutputOptions o;
  std::string file;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::string shard_text = "1/1";
  cp::HilOptions hil;
  hil.hil_run = adrc::sibling_program("hil-run", ADRC_HIL_RUN_EXE);  // installed: next to this one
  app.add_option("CAMPAIGN", file, "campaign file (YAML), e.g. scenarios/campaigns/paper-robustness.yaml")
      ->required();
  add_output_options(app, o);
  app.add_option("--jobs,-j", jobs, "points run at once (default: the number of cores)")
      ->check(CLI::Range(1u, 4096u))
      ->capture_default_str();
  app.add_option("--shard", shard_text, "run only the K-th of N disjoint slices of the points")
      ->capture_default_str();
  app.add_option("--hil", hil.count,
                 "also run this many points (the worst by the plot metric) on the bus through "
                 "hil-run, in lockstep, into DIR/hil/ and DIR/hil.csv");
  app.add_option("--hil-run", hil.hil_run, "the hil-run program")->capture_default_str();
  app.add_option("--hil-arg", hil.args,
                 "an argument passed on to hil-run (repeatable), e.g. --hil-arg=--can "
                 "--hil-arg=vcan0")
      ->allow_extra_args(false);
  app.add_option("--hil-mode", hil.mode, "hil-run's mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  cp::CampaignSpec spec;
  cp::Shard shard;
  try {
    shard = cp::parse_shard(shard_text);
    spec = cp::load_campaign(file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-campaign: error: %s\n", e.what());
    return 2;
  }
  try {
    fs::create_directories(o.out_dir);
    remove_outputs(o.out_dir);
    std::vector<std::uint64_t> indices;
    for (std::uint64_t i = 0; i < spec.num_points(); ++i) {
      if (shard.contains(i)) indices.push_back(i);
    }
    if (!o.quiet) {
      std::printf("campaign %s: %zu of %llu points (shard %s) on %u threads\n", spec.name.c_str(),
                  indices.size(), static_cast<unsigned long long>(spec.num_points()),
                  shard.text().c_str(), jobs);
      std::fflush(stdout);
    }
    const bool progress = !o.quiet && ::isatty(STDERR_FILENO) == 1;
    cp::Table table;
    table.manifest = cp::manifest(spec, shard);
    table.header = cp::table_header(spec);
    table.rows = cp::run_points(spec, indices, jobs,
                                progress ? std::function<void(const cp::CampaignProgress&)>(print_progress)
                                         : nullptr);
    if (hil.count > 0) {
      hil.quiet = o.quiet;
      const cp::HilOutcome h = cp::run_hil_subset(spec, table, o.out_dir, hil);
      if (!o.quiet) {
        std::printf("on the bus: %zu points, %zu with the offline verdict, %zu not, %zu errors "
                    "(%s/hil.csv)\n",
                    h.runs, h.agreed, h.disagreed, h.errors, o.out_dir.c_str());
      }
    }
    return finish(table, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-campaign: error: %s\n", e.what());
    return 1;
  }
}
