// A campaign: one base scenario run many times with some of its values changed (docs/campaigns.md).
//
//   name: paper-robustness
//   scenario: ../paper.yaml            # relative to the campaign file
//   set: [duration_s=20]               # --set overrides for every point (optional)
//   expect: [...]                      # replaces the scenario's criteria (optional)
//   seed: 1                            # of the random draws
//   draws: 20                          # random draws per grid point (needs a random parameter)
//   parameters:
//     - {name: inertia_scale, path: vehicle.J_B_kgm2, scale: [1.0947e-5, 1.1019e-5, 2.112e-5],
//        grid: [0.7, 1.0, 1.3]}
//     - {name: payload_kg, path: disturbances[1].payload.mass_kg, uniform: [0.0, 0.02]}
//   plot: {x: inertia_scale, y: payload_kg, metric: q_err_v.max}
//
// A parameter sets one scenario value through sim's --set path (docs/scenarios.md) with one of
//   grid: [v...]      every value (numbers, or any YAML value), the grids crossed;
//   uniform: [lo, hi] a number drawn uniformly in [lo, hi) per point;
//   integers: [lo, hi] an integer drawn uniformly in [lo, hi] per point (e.g. path: seed);
//   choice: [v...]    one of the values drawn per point;
// and optional `scale` (a number or [x, y, z]): the value set is scale times the parameter (so a
// column reads "0.7" for 70 % of the nominal inertia).
//
// The points: the grids' product (the first parameter varies slowest) times `draws`; point i's
// draws depend only on (seed, i, the parameter's position), so a point is the same in a
// one-machine run, in any shard, and with any number of jobs. Not RT-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/criteria.hpp"
#include "sim/yaml_reader.hpp"

namespace adrc::campaign {

enum class DrawKind { grid, uniform, integers, choice };

struct Parameter {
  std::string name;  // the campaign.csv column
  std::string path;  // a --set path
  DrawKind kind = DrawKind::grid;
  std::vector<std::string> values;  // grid, choice: each value as YAML (flow) text
  std::vector<double> numbers;      // grid, choice: the values, if all are numbers
  double lo = 0.0, hi = 0.0;        // uniform, integers
  std::vector<double> scale;        // empty, one number or three
};

struct PlotSpec {
  std::string x, y;     // parameter names
  std::string metric;   // a metric of the catalogue (offline)
};

struct CampaignSpec {
  std::string name;
  std::string description;
  std::string file;           // the campaign file
  std::string scenario_file;  // the base scenario, resolved against the campaign's folder
  std::string scenario_text;
  std::vector<std::string> sets;  // fixed overrides, `expect` last if the campaign has one
  std::uint64_t seed = 1;
  std::uint64_t draws = 1;
  std::vector<Parameter> parameters;
  PlotSpec plot;
  std::string fingerprint;  // of the campaign and scenario texts (hex), checked by merge

  std::uint64_t num_points() const noexcept;
  bool has_random() const noexcept;
};

// Reads and checks a campaign file: the keys (strict, as scenario files), the parameters, the
// plot, and that the base scenario with the fixed overrides and point 0 loads. Throws
// sim::ScenarioError naming the file, line and field.
CampaignSpec load_campaign(const std::string& path);

struct Point {
  std::uint64_t index = 0;
  std::vector<std::string> values;     // per parameter, as written in campaign.csv
  std::vector<std::string> overrides;  // sets + one PATH=VALUE per parameter
};

// Point `index` (< num_points()). Pure.
Point make_point(const CampaignSpec& spec, std::uint64_t index);

// --shard K/N: point i belongs to shard K when i % N == K - 1 (interleaved, so each shard gets
// a similar mix of the grid).
struct Shard {
  std::uint64_t k = 1;
  std::uint64_t n = 1;
  bool contains(std::uint64_t index) const noexcept { return index % n == k - 1; }
  std::string text() const { return std::to_string(k) + "/" + std::to_string(n); }
};
// "K/N" with 1 <= K <= N; throws std::invalid_argument with the reason.
Shard parse_shard(const std::string& text);

// Shortest text that reads back to the same double ("0.7", "1e-05"); "nan", "inf", "-inf".
std::string number_text(double v);

}  // namespace adrc::campaign
