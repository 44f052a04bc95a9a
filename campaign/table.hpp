// The files of a campaign folder, and merging shards into them (docs/campaigns.md):
//   campaign.csv   one row per point: index, the parameters, verdict (pass, fail, incomplete,
//                  error), failed_criteria (names, ';'-separated), every offline metric of the
//                  catalogue (per axis .x .y .z; after the settling time except the keys that are
//                  over the whole run by definition), error (the message of a point that could not
//                  run). Numbers in their shortest exact form, so a row reads back to the same
//                  doubles; rows in index order.
//   campaign.json  what ran: campaign, scenario, fingerprint, points, shard, parameters, plot.
//   summary.json   pass rate, counts, the worst case of each metric with its point, failures.
//   summary.txt    the same for people.
// Everything but campaign.csv is computed from campaign.csv's cells and campaign.json, so a merge
// of shards writes the same bytes as one machine. Not RT-safe.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace adrc::campaign {

using Json = nlohmann::ordered_json;
using Row = std::vector<std::string>;

struct Table {
  Json manifest;
  std::vector<std::string> header;
  std::vector<Row> rows;  // index order
};

// The metric columns of campaign.csv, in catalogue order.
std::vector<std::string> metric_columns();
std::vector<std::string> table_header(const CampaignSpec& spec);
Json manifest(const CampaignSpec& spec, const Shard& shard);

// The point's row: its parameters, the run's verdict and metrics (the "metrics" object of
// metrics.json; null if it did not run), the error message if any.
Row make_row(const Point& point, const std::string& verdict, const std::string& failed,
             const Json& metrics, const std::string& error);

Json summary_json(const Table& t);
std::string summary_text(const Table& t, const Json& summary);

// Writes campaign.csv, campaign.json, summary.json, summary.txt into dir (created).
void write_table(const std::string& dir, const Table& t);
// Reads a campaign folder's campaign.csv and campaign.json. Throws std::runtime_error.
Table read_table(const std::string& dir);
// Shards of one campaign (same fingerprint, each of N shards once, disjoint rows, every point)
// into the table a single run writes. Throws std::runtime_error saying what does not fit.
Table merge_tables(const std::vector<Table>& shards, const std::vector<std::string>& names);

// CSV cells: quoted when they hold a comma, a quote or a line break.
std::string csv_line(const Row& cells);
std::vector<Row> parse_csv(const std::string& text);

// Column `name` of `header`, or -1.
int column_of(const std::vector<std::string>& header, const std::string& name);
// The worst (largest; NaN counts as worst) value of `metric` over its axes in a row, or NaN.
double worst_of_metric(const Table& t, const Row& row, const std::string& metric);

}  // namespace adrc::campaign
