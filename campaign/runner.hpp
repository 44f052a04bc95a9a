// Running a campaign's points: the offline simulator on every core, and a subset on the bus.
//
// Offline: in-process threads (`jobs`), each taking the next point: parse the base scenario with
// the point's overrides, sim::run without a log, judge it (verdict/). The simulation is pure
// computation with no shared state, so threads are as safe as processes and cost nothing to
// start; a point that cannot run (a value its validation refuses, anything thrown) becomes a row
// with verdict "error" and its message, and the campaign goes on. Not RT-safe.
//
// On the bus (--hil N): N points of the table (the worst by the plot metric) through the hil-run
// program as a subprocess, each into DIR/hil/point-<index>/, judged there like any hil-run folder
// (verdict/run_dir.hpp); DIR/hil.csv compares the two verdicts and metrics.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"
#include "campaign/table.hpp"

namespace adrc::campaign {

// Runs one point: never throws (an error is the row's verdict).
Row run_point(const CampaignSpec& spec, std::uint64_t index);

struct CampaignProgress {
  std::size_t done = 0, total = 0, failed = 0, errors = 0;
  double wall_time_s = 0.0;
};

// Runs `indices` on `jobs` threads; rows in the order of `indices`. `progress` (if set) is called
// about once a second from the calling thread, and once at the end.
std::vector<Row> run_points(const CampaignSpec& spec, const std::vector<std::uint64_t>& indices,
                            unsigned jobs, const std::function<void(const CampaignProgress&)>& progress);

struct HilOptions {
  std::size_t count = 0;
  std::string hil_run;            // the program
  std::vector<std::string> args;  // passed on (e.g. --can vcan0)
  std::string mode = "lockstep";
  bool quiet = false;
};

struct HilOutcome {
  std::size_t runs = 0, agreed = 0, disagreed = 0, errors = 0;  // verdicts: bus vs offline
};

// Runs the subset; writes DIR/hil.csv (index, parameters, offline and bus verdicts, the plot
// metric of both and their difference, the bus run's folder, its error).
HilOutcome run_hil_subset(const CampaignSpec& spec, const Table& table, const std::string& dir,
                          const HilOptions& options);

}  // namespace adrc::campaign
