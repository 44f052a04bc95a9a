// hil-campaign as a real process (label `process`): help, errors and exit codes, two shards run
// by GNU parallel and merged into the same files as one machine's run, a bus subset through a
// hil-run that fails (reported, not fatal), no progress line when the output is not a terminal.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "run_process.hpp"
#include "sim_test_support.hpp"

namespace adrc::campaign {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kCampaign = ADRC_HIL_CAMPAIGN_PATH;

std::string q(const std::string& s) {
  return "'" + s + "'";
}

adrc::test::ProcessResult run(const std::string& command) {
  return adrc::test::run_process(command);
}

// 12 points of 2 s: inertia x threshold of the one criterion x 2 draws; the strict threshold
// fails, so the campaign has passing and failing points.
void write_campaign(const std::filesystem::path& file) {
  sim::test::write_file(
      file, "name: small\nscenario: " + sim::test::scenario_file("paper") +
                "\nset: [duration_s=2, settle_time_s=1, 'expect=[{metric: q_err_v.max, max: "
                "0.5}]']\nseed: 3\ndraws: 2\nparameters:\n"
                "  - {name: inertia_scale, path: vehicle.J_B_kgm2, scale: [1.0947e-5, 1.1019e-5, "
                "2.112e-5], grid: [0.5, 1.0, 2.0]}\n"
                "  - {name: threshold, path: 'expect[0].max', grid: [0.5, 0.01]}\n"
                "  - {name: eq12_scale, path: 'disturbances[0].eq12.scale', uniform: [0.5, 1.5]}\n"
                "plot: {x: inertia_scale, y: eq12_scale, metric: q_err_v.max}\n");
}

TEST(HilCampaignProcess, HelpNamesTheOptionsAndExitsZero) {
  for (const std::string& cmd : {kCampaign + " --help", kCampaign + " merge --help"}) {
    const auto r = run(cmd);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_THAT(r.out, HasSubstr("--out"));
  }
  const auto r = run(kCampaign + " --help");
  for (const char* s : {"--jobs", "--shard", "--hil", "campaign.csv", "merge"}) {
    EXPECT_THAT(r.out, HasSubstr(s));
  }
}

TEST(HilCampaignProcess, BadArgumentsAndFilesExitTwoWithOneLine) {
  const sim::test::ScratchDir dir("campaign-bad");
  write_campaign(dir / "c.yaml");
  auto r = run(kCampaign + " " + q((dir / "c.yaml").string()) + " --out " +
               q((dir / "o").string()) + " --shard 3/2");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "hil-campaign: error: --shard '3/2': expected K/N with 1 <= K <= N\n");
  sim::test::write_file(dir / "bad.yaml", "name: x\nscenario: nowhere.yaml\n");
  r = run(kCampaign + " " + q((dir / "bad.yaml").string()) + " --out " + q((dir / "o").string()));
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.out, HasSubstr("bad.yaml:1: missing required key 'parameters'"));
  r = run(kCampaign + " merge --out " + q((dir / "m").string()) + " " + q((dir / "none").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.out, HasSubstr("hil-campaign merge: error:"));
}

TEST(HilCampaignProcess, TwoShardsByGnuParallelMergeIntoTheOneMachineRun) {
  const sim::test::ScratchDir dir("campaign-shards");
  const std::string c = (dir / "c.yaml").string();
  write_campaign(c);
  // Given the whole campaign on this machine
  const auto one = run(kCampaign + " " + q(c) + " --out " + q((dir / "one").string()) +
                       " --jobs 2 --no-report --no-plots");
  EXPECT_EQ(one.status, 3) << one.out;  // the strict threshold fails some points
  EXPECT_THAT(one.out, HasSubstr("12 points, 6 passed, 6 failed"));
  EXPECT_THAT(one.out, Not(HasSubstr("\r")));  // no progress line: not a terminal
  // When two shards run as GNU parallel jobs (as on two hosts) and are merged
  const auto shards = run("cd " + q(dir.path().string()) + " && parallel --will-cite --halt never " +
                          q(kCampaign) + " c.yaml --out shard{} --shard {}/2 --jobs 1 --quiet "
                          "--no-report --no-plots ::: 1 2");
  EXPECT_EQ(shards.status, 2) << shards.out;  // parallel: the number of jobs that failed (exit 3)
  const auto merged = run(kCampaign + " merge --out " + q((dir / "merged").string()) + " " +
                          q((dir / "shard2").string()) + " " + q((dir / "shard1").string()) +
                          " --no-report");
  EXPECT_EQ(merged.status, 3) << merged.out;
  // Then the merge wrote the same files, byte for byte
  for (const char* f : {"campaign.csv", "campaign.json", "summary.json", "summary.txt"}) {
    EXPECT_EQ(sim::test::read_file(dir / "merged" / f), sim::test::read_file(dir / "one" / f)) << f;
  }
  for (const char* f : {"campaign_verdict.png", "campaign_worst.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir / "merged" / f), 5000u) << f;
  }
  // and each shard holds its own half
  const std::string s1 = sim::test::read_file(dir / "shard1" / "campaign.csv");
  EXPECT_EQ(std::count(s1.begin(), s1.end(), '\n'), 7);  // header + points 0, 2, 4, 6, 8, 10
  EXPECT_THAT(sim::test::read_file(dir / "shard1" / "campaign.json"), HasSubstr("\"shard\": \"1/2\""));
  // merging one shard alone is refused
  const auto half = run(kCampaign + " merge --out " + q((dir / "half").string()) + " " +
                        q((dir / "shard1").string()));
  EXPECT_EQ(half.status, 1);
  EXPECT_THAT(half.out, HasSubstr("shard 2/2 is missing"));
}

TEST(HilCampaignProcess, ABusSubsetWhoseRunsFailIsReportedAndTheCampaignEnds) {
  const sim::test::ScratchDir dir("campaign-hil");
  write_campaign(dir / "c.yaml");
  // hil-run replaced by a program that fails at once (a bus run that could not start)
  const auto r = run(kCampaign + " " + q((dir / "c.yaml").string()) + " --out " +
                     q((dir / "o").string()) + " --shard 1/6 --hil 2 --hil-run /bin/false "
                     "--no-report --no-plots");
  // points 0 (threshold 0.5: passed offline) and 6 (0.01: failed): the offline verdicts decide
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("on the bus: 2 points, 0 with the offline verdict, 0 not, 2 errors"));
  const std::string hil = sim::test::read_file(dir / "o" / "hil.csv");
  EXPECT_THAT(hil, HasSubstr("index,inertia_scale,threshold,eq12_scale,offline_verdict,bus_verdict"));
  EXPECT_THAT(hil, HasSubstr("/bin/false exited with status 1"));
  EXPECT_EQ(std::count(hil.begin(), hil.end(), '\n'), 3);
}

TEST(HilCampaignProcess, ProgressOnATerminalOnly) {
  const sim::test::ScratchDir dir("campaign-progress");
  write_campaign(dir / "c.yaml");
  const std::string cmd = kCampaign + " " + q((dir / "c.yaml").string()) + " --out " +
                          q((dir / "o").string()) + " --no-report --no-plots --shard 1/3";
  // script(1) runs it on a pseudo-terminal
  const auto tty = run("script -qec \"" + cmd + "\" /dev/null");
  EXPECT_EQ(tty.status, 3) << tty.out;
  EXPECT_THAT(tty.out, HasSubstr("[hil-campaign] 4 / 4 points, 2 failed, 0 errors"));
  const auto quiet = run("script -qec \"" + cmd + " --quiet\" /dev/null");
  EXPECT_EQ(quiet.status, 3);
  EXPECT_EQ(quiet.out, "");
}

}  // namespace
}  // namespace adrc::campaign
