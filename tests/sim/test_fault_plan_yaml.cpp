// Fault plans from YAML: the shipped example maps onto fault::FaultPlan field by field, a
// scenario's `faults:` section and command-line rules read the same way, and every kind of bad
// input is refused naming the file (or --rule), the line, the YAML path and what is allowed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "sim/fault_plan_yaml.hpp"
#include "sim/scenario.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string example(const std::string& name) {
  return (test::source_dir() / "scenarios" / "faults" / (name + ".yaml")).string();
}

std::string error_of(const std::string& yaml, const std::string& section = "",
                     const std::vector<std::string>& rules = {}) {
  try {
    parse_fault_plan(yaml, "f.yaml", section, rules);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(FaultPlanYaml, TheExampleOfEveryFaultMapsOntoThePlan) {
  const fault::FaultPlan p = load_fault_plan(example("every-fault"));
  EXPECT_EQ(p.seed, 7u);
  EXPECT_EQ(p.queue_frames, 4096u);
  ASSERT_EQ(p.rules.size(), 8u);

  const fault::Rule& burst = p.rules[0];
  EXPECT_EQ(burst.name, "IMU drops in bursts");
  EXPECT_EQ(burst.directions, fault::Directions::to_controller);
  EXPECT_EQ(burst.match.id, 0x080u);
  EXPECT_EQ(burst.match.mask, 0x7F0u);
  EXPECT_EQ(burst.match.format, fault::Match::Format::standard);
  EXPECT_EQ(burst.match.kind, fault::Match::Kind::classic);
  EXPECT_EQ(burst.start_s, 2.0);
  EXPECT_EQ(burst.end_s, 4.0);
  ASSERT_TRUE(burst.drop);
  EXPECT_EQ(burst.drop->probability, 0.01);
  EXPECT_EQ(burst.drop->p_enter_burst, 0.005);
  EXPECT_EQ(burst.drop->p_exit_burst, 0.2);
  EXPECT_EQ(burst.drop->burst_loss, 1.0);

  const fault::Rule& late = p.rules[1];
  EXPECT_EQ(late.directions, fault::Directions::to_plant);
  EXPECT_EQ(late.match.mask, 0x1FFFFFFFu) << "an ID alone is exact";
  ASSERT_TRUE(late.delay);
  EXPECT_EQ(late.delay->delay_s, 2e-3);
  EXPECT_EQ(late.delay->jitter_s, 0.5e-3);
  EXPECT_TRUE(late.delay->keep_order);
  EXPECT_EQ(late.end_s, fault::kForever);

  const fault::Rule& copies = p.rules[2];
  const fault::Match raw = fault::Match::dronecan(1030, 10);
  EXPECT_EQ(copies.match.id, raw.id);
  EXPECT_EQ(copies.match.mask, raw.mask);
  EXPECT_EQ(copies.match.format, fault::Match::Format::extended);
  ASSERT_TRUE(copies.duplicate);
  EXPECT_EQ(copies.duplicate->copies, 1u);
  EXPECT_EQ(copies.duplicate->gap_s, 1e-4);

  ASSERT_TRUE(p.rules[3].reorder);
  EXPECT_EQ(p.rules[3].reorder->distance, 1u);
  EXPECT_EQ(p.rules[3].reorder->max_hold_s, 0.01);

  ASSERT_TRUE(p.rules[4].corrupt);
  EXPECT_EQ(p.rules[4].corrupt->target, fault::CorruptTarget::payload);
  EXPECT_EQ(p.rules[4].corrupt->first_byte, 0u);
  EXPECT_EQ(p.rules[4].corrupt->last_byte, 6u);
  EXPECT_EQ(p.rules[5].directions, fault::Directions::both);
  EXPECT_EQ(p.rules[5].corrupt->target, fault::CorruptTarget::toggle);

  ASSERT_TRUE(p.rules[6].stuck);
  EXPECT_EQ(p.rules[6].stuck->mode, fault::Stuck::Mode::freeze);

  ASSERT_TRUE(p.rules[7].babble);
  const fault::Babble& b = *p.rules[7].babble;
  EXPECT_EQ(b.frame.id, 0u);
  EXPECT_EQ(b.frame.len, 8u);
  EXPECT_EQ(b.frame.data[0], 0xDE);
  EXPECT_EQ(b.frame.data[3], 0xEF);
  EXPECT_EQ(b.frame.data[4], 0x00);
  EXPECT_EQ(b.pattern, fault::Babble::Pattern::counter);
  EXPECT_EQ(b.load, 0.3);
  EXPECT_EQ(b.bitrate_bps, 1e6);
}

TEST(FaultPlanYaml, ANameThatIsNotUtf8IsRefusedNotWrittenIntoJson) {
  // Found by fuzz_fault_plan (fuzz/regression/fault_plan/crash-b82ee608...): such a name made
  // the plan's JSON (hil-fault --check, its summary) throw.
  EXPECT_EQ(error_of("rules:\n  - name: IMU \x98" " drops\n    drop: {probability: 1}\n"),
            "f.yaml:2: rules[0].name: expected UTF-8 text, got other bytes");
  EXPECT_NE(error_of("rules:\n  - name: \xc0\xaf\n    drop: {probability: 1}\n"),
            "accepted");  // an overlong form
  EXPECT_EQ(error_of("rules:\n  - name: Bl\xc3\xa4" "ck\xe2\x80\x94" "out\n    drop: {probability: 1}\n"),
            "accepted");  // well-formed UTF-8 is a name like any other
}

TEST(FaultPlanYaml, EveryShippedPlanLoads) {
  for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / "scenarios" / "faults")) {
    EXPECT_NO_THROW(load_fault_plan(e.path().string())) << e.path();
  }
}

TEST(FaultPlanYaml, AScenarioSectionReadsTheSameWithItsPathInMessages) {
  const std::string doc =
      "name: x\nduration_s: 2\nfaults:\n  seed: 3\n  rules:\n    - drop: {probability: 0.5}\n";
  const fault::FaultPlan p = parse_fault_plan(doc, "s.yaml", "faults");
  EXPECT_EQ(p.seed, 3u);
  ASSERT_EQ(p.rules.size(), 1u);
  EXPECT_EQ(p.rules[0].drop->probability, 0.5);

  const std::string bad = "name: x\nfaults:\n  rules:\n    - drop: {probability: 2}\n";
  EXPECT_EQ(error_of(bad, "faults"),
            "f.yaml:4: faults.rules[0].drop.probability = 2 is not allowed (allowed: [0, 1])");
  EXPECT_EQ(error_of("name: x\n", "faults"),
            "f.yaml: no 'faults' section (a map of the fault plan)");
}

TEST(FaultPlanYaml, TheScenarioLoaderReadsAndChecksTheFaultsSection) {
  const ScenarioConfig s = parse_scenario(
      "name: x\nduration_s: 2\nfaults:\n  seed: 3\n  rules:\n"
      "    - {direction: to_controller, match: {id: 0x080, mask: 0x7F0}, start_s: 1, end_s: 1.5,"
      " drop: {probability: 1}}\n",
      "s.yaml");
  ASSERT_TRUE(s.faults.has_value());
  EXPECT_EQ(s.faults->seed, 3u);
  ASSERT_EQ(s.faults->rules.size(), 1u);
  EXPECT_EQ(s.faults->rules[0].end_s, 1.5);
  EXPECT_FALSE(parse_scenario("name: x\nduration_s: 2\n", "s.yaml").faults.has_value());
  try {
    parse_scenario("name: x\nduration_s: 2\nfaults:\n  rules:\n    - drop: {probability: 2}\n",
                   "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(),
                 "s.yaml:5: faults.rules[0].drop.probability = 2 is not allowed (allowed: [0, 1])");
  }
  // The shipped scenario with faults, and its effective YAML (what a run folder keeps, and what
  // hil-fault reads there) reads back to the same plan.
  const ScenarioConfig b = load_scenario(test::scenario_file("paper-imu-blackout"));
  ASSERT_TRUE(b.faults.has_value());
  EXPECT_EQ(fault_plan_json(parse_fault_plan(b.effective_yaml, "scenario.yaml", "faults")),
            fault_plan_json(*b.faults));
}

TEST(FaultPlanYaml, CommandLineRulesFollowTheFilesRules) {
  const fault::FaultPlan p =
      parse_fault_plan("rules:\n  - drop: {probability: 0.1}\n", "f.yaml", "",
                       {"{direction: to_plant, match: {id: 0x0C0}, delay: {delay_s: 1e-3}}",
                        "{babble: {id: 0x7FF, len: 0, rate_hz: 100}}"});
  ASSERT_EQ(p.rules.size(), 3u);
  EXPECT_EQ(p.rules[1].directions, fault::Directions::to_plant);
  EXPECT_EQ(p.rules[1].match.id, 0x0C0u);
  EXPECT_EQ(p.rules[1].delay->delay_s, 1e-3);
  EXPECT_EQ(p.rules[2].babble->frame.id, 0x7FFu);
  EXPECT_EQ(p.rules[2].babble->frame.len, 0u);

  EXPECT_EQ(error_of("", "", {"{drop: {probability: 0.1}}", "{drop: {probability: -1}}"}),
            "--rule 2:1: drop.probability = -1 is not allowed (allowed: [0, 1])");
  EXPECT_EQ(error_of("", "", {"{drop: {probabilty: 0.1}}"}),
            "--rule 1:1: drop: unknown key 'probabilty' (did you mean 'probability'?) (allowed here: probability, burst)");
  EXPECT_THAT(error_of("", "", {"{drop: "}), StartsWith("--rule 1:1: not valid YAML"));
}

struct Bad {
  const char* what;
  const char* yaml;
  const char* message;  // the whole message after "f.yaml:"
};

class BadFaultPlan : public ::testing::TestWithParam<Bad> {};

TEST_P(BadFaultPlan, IsRefusedNamingLinePathAndRange) {
  EXPECT_EQ(error_of(GetParam().yaml), std::string("f.yaml:") + GetParam().message)
      << GetParam().what;
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadFaultPlan,
    ::testing::Values(
        Bad{"unknown top-level key", "seed: 1\nrule: []\n",
            "2: unknown key 'rule' (did you mean 'rules'?) (allowed here: seed, queue_frames, rules)"},
        Bad{"rules not a list", "rules: {drop: 1}\n",
            "1: rules: expected a sequence (a list of entries), got a map"},
        Bad{"rule not a map", "rules:\n  - 3\n", "2: rules[0]: expected a map of keys, got '3'"},
        Bad{"unknown fault", "rules:\n  - name: a\n    dorp: {probability: 1}\n",
            "3: rules[0]: unknown key 'dorp' (allowed here: name, direction, match, start_s, "
            "end_s, stuck, drop, corrupt, delay, duplicate, reorder, babble)"},
        Bad{"no fault", "rules:\n  - name: a\n", "2: rules[0]: no fault: give one or more of stuck, "
            "drop, corrupt, delay, duplicate, reorder, babble"},
        Bad{"bad direction", "rules:\n  - direction: up\n    drop: {probability: 1}\n",
            "2: rules[0].direction: 'up' is not one of: to_plant, to_controller, both"},
        Bad{"probability is text", "rules:\n  - drop: {probability: half}\n",
            "2: rules[0].drop.probability: expected a number, got 'half'"},
        Bad{"probability out of range", "rules:\n  - drop:\n      probability: 1.5\n",
            "3: rules[0].drop.probability = 1.5 is not allowed (allowed: [0, 1])"},
        Bad{"nan", "rules:\n  - drop: {probability: .nan}\n",
            "2: rules[0].drop.probability = nan is not allowed (allowed: [0, 1])"},
        Bad{"drop with nothing", "rules:\n  - drop: {}\n",
            "2: rules[0].drop: give probability, burst or both"},
        Bad{"burst without p_exit", "rules:\n  - drop: {burst: {p_enter: 0.1}}\n",
            "2: rules[0].drop.burst: missing required key 'p_exit'"},
        Bad{"window backwards", "rules:\n  - start_s: 3\n    end_s: 1\n    drop: {probability: 1}\n",
            "3: rules[0].end_s = 1 is not allowed (allowed: > start_s = 3 s)"},
        Bad{"id too big for standard",
            "rules:\n  - match: {id: 0x800, format: standard}\n    drop: {probability: 1}\n",
            "2: rules[0].match.id: 0x800 is out of range (allowed: [0x0, 0x7FF])"},
        Bad{"id outside mask", "rules:\n  - match: {id: 0x081, mask: 0x7F0}\n    drop: {probability: 1}\n",
            "2: rules[0].match.id: 0x81 has bits outside the mask 0x7F0 (they would never be compared)"},
        Bad{"id is quoted", "rules:\n  - match: {id: \"0x80\"}\n    drop: {probability: 1}\n",
            "2: rules[0].match.id: expected an integer (decimal or 0x hex), got '0x80'"},
        Bad{"id is negative", "rules:\n  - match: {id: -1}\n    drop: {probability: 1}\n",
            "2: rules[0].match.id: expected an integer (decimal or 0x hex), got '-1'"},
        Bad{"dronecan type with id",
            "rules:\n  - match: {dronecan_type: 1030, id: 5}\n    drop: {probability: 1}\n",
            "2: rules[0].match.id: give either dronecan_type (and source_node) or id, mask and "
            "format"},
        Bad{"source node alone", "rules:\n  - match: {source_node: 10}\n    drop: {probability: 1}\n",
            "2: rules[0].match.source_node: only with dronecan_type"},
        Bad{"source node 128",
            "rules:\n  - match: {dronecan_type: 1, source_node: 128}\n    drop: {probability: 1}\n",
            "2: rules[0].match.source_node: 128 is out of range (allowed: [0, 127])"},
        Bad{"bad target", "rules:\n  - corrupt: {probability: 1, target: crc16}\n",
            "2: rules[0].corrupt.target: 'crc16' is not one of: payload, tail_byte, toggle, "
            "transfer_id, crc"},
        Bad{"bytes not a pair", "rules:\n  - corrupt: {probability: 1, bytes: 3}\n",
            "2: rules[0].corrupt.bytes: expected [first, last] (byte numbers, 0 is the first), "
            "got '3'"},
        Bad{"byte 64", "rules:\n  - corrupt: {probability: 1, bytes: [0, 64]}\n",
            "2: rules[0].corrupt.bytes.last: 64 is out of range (allowed: [0, 63])"},
        Bad{"too many bits", "rules:\n  - corrupt: {probability: 1, target: tail_byte, bits: 9}\n",
            "2: rules[0].corrupt.bits = 9 is not allowed (allowed: [1, 8])"},
        Bad{"keep_order not a bool", "rules:\n  - delay: {delay_s: 0.1, keep_order: maybe}\n",
            "2: rules[0].delay.keep_order: 'maybe' is not one of: true, false"},
        Bad{"delay without delay_s", "rules:\n  - delay: {jitter_s: 0.1}\n",
            "2: rules[0].delay: missing required key 'delay_s'"},
        Bad{"a typo is an unknown key, not a missing one", "rules:\n  - delay: {delay: 0.1}\n",
            "2: rules[0].delay: unknown key 'delay' (did you mean 'delay_s'?) (allowed here: "
            "delay_s, jitter_s, probability, keep_order)"},
        Bad{"copies 0", "rules:\n  - duplicate: {probability: 1, copies: 0}\n",
            "2: rules[0].duplicate.copies = 0 is not allowed (allowed: [1, 16])"},
        Bad{"stuck mode", "rules:\n  - stuck: {mode: stop}\n",
            "2: rules[0].stuck.mode: 'stop' is not one of: freeze, repeat"},
        Bad{"repeat without period", "rules:\n  - stuck: {mode: repeat}\n",
            "2: rules[0].stuck.period_s = 0 is not allowed (allowed: [1e-05, 10] s)"},
        Bad{"babble data not hex", "rules:\n  - babble: {data: XYZ, rate_hz: 10}\n",
            "2: rules[0].babble.data: expected hex bytes such as \"DEADBEEF\" or \"DE AD BE EF\", "
            "got 'XYZ'"},
        Bad{"babble data too long", "rules:\n  - babble: {len: 2, data: \"010203\", rate_hz: 10}\n",
            "2: rules[0].babble.data: 3 bytes do not fit len = 2"},
        Bad{"babble classic len 9", "rules:\n  - babble: {len: 9, rate_hz: 10}\n",
            "2: rules[0].babble.len: 9 is out of range (allowed: [0, 8])"},
        Bad{"babble fd len 9", "rules:\n  - babble: {fd: true, len: 9, rate_hz: 10}\n",
            "2: rules[0].babble.len: 9 is not a CAN FD length (0..8, 12, 16, 20, 24, 32, 48, 64)"},
        Bad{"babble extended id as standard", "rules:\n  - babble: {id: 0x1000, rate_hz: 10}\n",
            "2: rules[0].babble.id: 0x1000 is out of range (allowed: [0x0, 0x7FF])"},
        Bad{"babble load and rate", "rules:\n  - babble: {load: 0.1, rate_hz: 10}\n",
            "2: rules[0].babble: give exactly one of load (a share of the bus time) and rate_hz"},
        Bad{"babble with a match", "rules:\n  - match: {id: 1}\n    babble: {rate_hz: 10}\n",
            "2: rules[0].match: a babble rule matches no frames: leave match out"},
        Bad{"queue too small", "queue_frames: 2\n",
            "1: queue_frames: 2 is out of range (allowed: [16, 1000000])"},
        Bad{"not YAML", "rules: [\n", "2: not valid YAML: end of sequence flow not found"}));

TEST(FaultPlanYaml, FilesThatAreNotPlansAreRefusedWithoutReadingThemWhole) {
  EXPECT_THAT([] {
    try {
      load_fault_plan("/nonexistent/plan.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  }(), "/nonexistent/plan.yaml: cannot read the fault plan: no such file");
  const test::ScratchDir dir("faults");
  for (const auto& [path, why] : {std::pair{dir.path().string(), "it is a directory"},
                                  std::pair{std::string("/dev/zero"), "not a regular file"}}) {
    try {
      load_fault_plan(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const ScenarioError& e) {
      EXPECT_THAT(e.what(), HasSubstr(why));
    }
  }
  const std::string big = (dir / "big.yaml").string();
  test::write_file(big, "# " + std::string(2 << 20, 'x') + "\n");
  try {
    load_fault_plan(big);
    ADD_FAILURE() << "a 2 MiB plan accepted";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("more than the 1048576 allowed"));
  }
  EXPECT_THAT(error_of(std::string(5000, '[')), HasSubstr("f.yaml:1: not valid YAML: nested more than"));
}

}  // namespace
}  // namespace adrc::sim
