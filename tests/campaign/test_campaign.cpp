// Campaigns: the file read strictly (errors with file, line, field), the points (grids crossed,
// draws reproducible and independent of sharding), shards disjoint and complete, rows that read
// back to the same cells, a point that cannot run reported and not fatal, merge's checks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
#include "campaign/table.hpp"
#include "sim_test_support.hpp"

namespace adrc::campaign {
namespace {

using ::testing::HasSubstr;

// A small campaign on the paper's scenario: 2 s runs, 3 grid values x 2 draws.
std::string small_campaign(const std::string& extra = "") {
  return "name: small\nscenario: " + sim::test::scenario_file("paper") +
         "\nset: [duration_s=2, settle_time_s=1, 'expect=[{metric: q_err_v.max, max: 0.5}]']\n"
         "seed: 5\ndraws: 2\nparameters:\n"
         "  - {name: inertia_scale, path: vehicle.J_B_kgm2, scale: [1.0947e-5, 1.1019e-5, "
         "2.112e-5], grid: [0.5, 1.0, 2.0]}\n"
         "  - {name: eq12_scale, path: 'disturbances[0].eq12.scale', uniform: [0.5, 1.5]}\n" +
         extra;
}

CampaignSpec load_text(const sim::test::ScratchDir& dir, const std::string& text) {
  sim::test::write_file(dir / "c.yaml", text);
  return load_campaign((dir / "c.yaml").string());
}

std::string load_error(const std::string& text) {
  const sim::test::ScratchDir dir("campaign-error");
  try {
    load_text(dir, text);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const std::string prefix = (dir / "c.yaml").string();
    return what.rfind(prefix, 0) == 0 ? "c.yaml" + what.substr(prefix.size()) : what;
  }
  return "(no error)";
}

TEST(Campaign, PointsCrossTheGridsTimesTheDrawsReproducibly) {
  const sim::test::ScratchDir dir("campaign-points");
  const CampaignSpec spec = load_text(dir, small_campaign());
  ASSERT_EQ(spec.num_points(), 6u);
  std::set<std::string> draws;
  const std::vector<std::string> grid{"0.5", "0.5", "1", "1", "2", "2"};
  for (std::uint64_t i = 0; i < spec.num_points(); ++i) {
    const Point p = make_point(spec, i);
    // the grid varies slowest, each value `draws` times
    EXPECT_EQ(p.values[0], grid[i]) << i;
    const double d = std::stod(p.values[1]);
    EXPECT_GE(d, 0.5);
    EXPECT_LT(d, 1.5);
    draws.insert(p.values[1]);
    // the fixed sets first, then one override per parameter, the scale applied
    ASSERT_EQ(p.overrides.size(), 5u);
    EXPECT_EQ(p.overrides[0], "duration_s=2");
    EXPECT_THAT(p.overrides[3], HasSubstr("vehicle.J_B_kgm2=["));
    EXPECT_EQ(p.overrides[4], "disturbances[0].eq12.scale=" + p.values[1]);
    // the same point again is the same
    EXPECT_EQ(make_point(spec, i).overrides, p.overrides);
  }
  EXPECT_EQ(draws.size(), 6u);  // every draw its own
  EXPECT_EQ(make_point(spec, 2).overrides[3], "vehicle.J_B_kgm2=[1.0947e-05, 1.1019e-05, 2.112e-05]");
  // any change of the file is another campaign for merge
  const CampaignSpec other = load_text(dir, small_campaign() + "\n");
  EXPECT_NE(other.fingerprint, spec.fingerprint);
}

TEST(Campaign, ShardsAreDisjointAndCoverEveryPoint) {
  for (std::uint64_t n = 1; n <= 5; ++n) {
    for (std::uint64_t i = 0; i < 37; ++i) {
      int owners = 0;
      for (std::uint64_t k = 1; k <= n; ++k) owners += Shard{k, n}.contains(i) ? 1 : 0;
      EXPECT_EQ(owners, 1) << i << " of " << n;
    }
  }
  EXPECT_EQ(parse_shard("2/3").k, 2u);
  for (const char* bad : {"0/2", "3/2", "1/0", "1", "a/b", "1/2/3", "-1/2", ""}) {
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  }
}

TEST(Campaign, BadCampaignFilesAreRejectedWithFileLineAndField) {
  const std::string head = "name: c\nscenario: " + sim::test::scenario_file("paper") + "\n";
  const std::pair<std::string, const char*> cases[] = {
      {head, "missing required key 'parameters'"},
      {head + "parameters: []\n", "c.yaml:3: parameters: at least one parameter"},
      {head + "parameters:\n  - {name: a, path: seed}\n",
       "c.yaml:4: parameters[0]: give exactly one of grid, uniform, integers, choice"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1], uniform: [0, 1]}\n",
       "give exactly one of"},
      {head + "parameters:\n  - {name: a, path: seed, uniform: [0, 1]}\n",
       "random parameters need 'draws'"},
      {head + "draws: 2\nparameters:\n  - {name: a, path: seed, uniform: [1, 0]}\n",
       "c.yaml:5: parameters[0].uniform: lo must be below hi"},
      {head + "draws: 2\nparameters:\n  - {name: a, path: seed, uniform: [0, .nan]}\n",
       "parameters[0].uniform[1]: nan is not allowed"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1, 2], colour: red}\n",
       "c.yaml:4: parameters[0]: unknown key 'colour'"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1]}\n  - {name: a, path: x, grid: [1]}\n",
       "c.yaml:5: parameters[1]: a second parameter named 'a'"},
      {head + "draws: 3\nparameters:\n  - {name: a, path: seed, grid: [1]}\n",
       "draws without a random parameter"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1]}\nplot: {x: b}\n",
       "c.yaml:5: plot.x: 'b' is not a parameter"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1]}\nplot: {metric: failsafes}\n",
       "plot.metric: 'failsafes' is not an offline metric"},
      {head + "parameters:\n  - {name: a, path: seed, grid: [1]}\nexpect:\n  - {metric: nope, max: 1}\n",
       "c.yaml:6: expect[0].metric: unknown metric 'nope'"},
      {head + "parameters:\n  - {name: a, path: 'nothing[3].x', grid: [1]}\n",
       "point 0 does not load"},
      {"name: c\nscenario: nowhere.yaml\nparameters:\n  - {name: a, path: seed, grid: [1]}\n",
       "nowhere.yaml: cannot open the scenario file"},
  };
  for (const auto& [text, message] : cases) {
    EXPECT_THAT(load_error(text), HasSubstr(message)) << text;
  }
}

TEST(Campaign, RowsReadBackToTheSameCellsAndAPointThatCannotRunIsAnErrorRow) {
  const sim::test::ScratchDir dir("campaign-rows");
  // A choice with a value the plant refuses (a negative inertia): that point is an error row.
  const CampaignSpec spec = load_text(
      dir, "name: rows\nscenario: " + sim::test::scenario_file("paper") +
               "\nset: [duration_s=0.5, settle_time_s=0]\nparameters:\n"
               "  - {name: w_o, path: 'controller.eso', grid: ['{}', '{bandwidth_rad_s: "
               "[-1, 1, 1]}']}\n");
  const std::vector<Row> rows = run_points(spec, {0, 1}, 2, nullptr);
  Table t;
  t.manifest = manifest(spec, Shard{});
  t.header = table_header(spec);
  t.rows = rows;
  const int verdict = column_of(t.header, "verdict");
  const int error = column_of(t.header, "error");
  // 0.5 s is too short for paper.yaml's claims: the point ran and failed them.
  EXPECT_EQ(rows[0][static_cast<std::size_t>(verdict)], "fail");
  EXPECT_EQ(rows[1][static_cast<std::size_t>(verdict)], "error");
  EXPECT_THAT(rows[1][static_cast<std::size_t>(error)], HasSubstr("bandwidth_rad_s"));
  write_table(dir.path().string(), t);
  const Table back = read_table(dir.path().string());
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.rows, t.rows);
  EXPECT_EQ(back.manifest, t.manifest);
  const Json s = summary_json(back);
  EXPECT_EQ(s["errors"], 1);
  ASSERT_EQ(s["failures"].size(), 2u);
  EXPECT_EQ(s["failures"][1]["index"], 1);
  EXPECT_THAT(summary_text(back, s), HasSubstr("#1 w_o={bandwidth_rad_s: [-1, 1, 1]}: error: "));
}

TEST(Campaign, MergeRefusesMissingDoubledAndForeignShards) {
  const sim::test::ScratchDir dir("campaign-merge");
  const CampaignSpec spec = load_text(dir, small_campaign());
  const auto shard_table = [&](std::uint64_t k, std::uint64_t n) {
    Table t;
    t.manifest = manifest(spec, Shard{k, n});
    t.header = table_header(spec);
    for (std::uint64_t i = 0; i < spec.num_points(); ++i) {
      if (Shard{k, n}.contains(i)) t.rows.push_back(make_row(make_point(spec, i), "pass", "", Json(), ""));
    }
    return t;
  };
  const Table a = shard_table(1, 2), b = shard_table(2, 2);
  const Table merged = merge_tables({b, a}, {"b", "a"});
  EXPECT_EQ(merged.rows.size(), 6u);
  EXPECT_EQ(merged.manifest, manifest(spec, Shard{}));
  EXPECT_EQ(merged.rows.front()[0], "0");
  const auto error = [](const std::vector<Table>& ts) {
    try {
      std::vector<std::string> names;
      for (std::size_t i = 0; i < ts.size(); ++i) names.push_back("s" + std::to_string(i));
      merge_tables(ts, names);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error({a}), HasSubstr("shard 2/2 is missing"));
  EXPECT_THAT(error({a, a}), HasSubstr("shard 1/2 given twice"));
  Table foreign = b;
  foreign.manifest["fingerprint"] = "0";
  EXPECT_THAT(error({a, foreign}), HasSubstr("of another campaign"));
  Table short_b = b;
  short_b.rows.pop_back();
  EXPECT_THAT(error({a, short_b}), HasSubstr("a shard did not finish?"));
  Table wrong = b;
  wrong.rows.push_back(a.rows.front());
  EXPECT_THAT(error({a, wrong}), HasSubstr("which is not in shard 2/2"));
}

TEST(Campaign, CsvQuotesWhatNeedsItAndParsesItBack) {
  const Row r{"1", "a,b", "say \"hi\"", "line\nbreak", "", "plain"};
  EXPECT_EQ(csv_line(r), "1,\"a,b\",\"say \"\"hi\"\"\",\"line\nbreak\",,plain\n");
  EXPECT_EQ(parse_csv(csv_line(r) + csv_line(r)), (std::vector<Row>{r, r}));
  EXPECT_THROW(parse_csv("\"open"), std::runtime_error);
}

}  // namespace
}  // namespace adrc::campaign
