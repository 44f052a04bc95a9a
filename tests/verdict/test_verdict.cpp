// Criteria and verdicts: the `expect:` section read and rejected like the rest of a scenario,
// every shipped scenario judged offline, the evaluation over synthetic metrics (pass, fail, NaN,
// missing, the worst axis, bus metrics not applicable offline and required on the bus, an
// incomplete run never passing), the bus metrics of two summaries, JUnit XML.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim_test_support.hpp"
#include "verdict/bus_metrics.hpp"
#include "verdict/evaluate.hpp"
#include "verdict/junit.hpp"
#include "verdict/run_dir.hpp"

namespace adrc::verdict {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kHead = "name: t\nduration_s: 1\n";

sim::ScenarioConfig with_expect(const std::string& expect_yaml) {
  return sim::parse_scenario(kHead + "expect:\n" + expect_yaml, "x.yaml");
}

std::string load_error(const std::string& expect_yaml) {
  try {
    with_expect(expect_yaml);
  } catch (const sim::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Criteria, PaperCarriesThePapersClaimsWithTheTestsThresholds) {
  const sim::ScenarioConfig s = sim::load_scenario(sim::test::scenario_file("paper"));
  const auto find = [&](const std::string& metric) -> const sim::Criterion* {
    for (const sim::Criterion& c : s.expect) {
      if (c.metric == metric) return &c;
    }
    return nullptr;
  };
  // tests/sim (PaperScenario.MeetsThePapersClaimsAfterFiveSeconds), tests/apps/hil-run.
  const std::pair<const char*, double> claims[] = {{"gamma_over_bar_max", 1.0},
                                                   {"xi_err_max_over_xi_max", 0.05},
                                                   {"q_err_v.max", 0.05},
                                                   {"w_e_rad_s.rms", 0.05}};
  for (const auto& [metric, max] : claims) {
    const sim::Criterion* c = find(metric);
    ASSERT_NE(c, nullptr) << metric;
    EXPECT_EQ(c->max, max) << metric;
    EXPECT_FALSE(c->min) << metric;
    EXPECT_EQ(c->axis, sim::CriterionAxis::all) << metric;
  }
  EXPECT_EQ(find("gamma_over_bar_max")->over, sim::CriterionWindow::run);
  EXPECT_EQ(find("q_err_v.max")->over, sim::CriterionWindow::settled);
  for (const char* bus : {"failsafes", "lost_samples", "rejected_frames", "rt_allocations"}) {
    ASSERT_NE(find(bus), nullptr) << bus;
    EXPECT_EQ(find(bus)->max, 0.0) << bus;
  }
}

TEST(Criteria, EveryShippedScenarioCarriesClaimsAndMeetsThemOffline) {
  for (const std::string& file : sim::test::shipped_scenarios()) {
    const sim::ScenarioConfig s = sim::load_scenario(file);
    ASSERT_GE(s.expect.size(), 3u) << file;
    const sim::RunResult r = sim::run(s);
    const Json doc = sim::run_json(s, r.metrics);
    const Verdict v = evaluate(s.expect, offline_facts(doc, s.num_steps()));
    EXPECT_TRUE(v.ok()) << file << "\n" << verdict_table(v);
    EXPECT_GE(v.passed, 4u) << file;  // "run completed" and at least three claims measured
  }
}

TEST(Criteria, DefaultsAndExplicitFieldsAreRead) {
  const sim::ScenarioConfig s = with_expect(
      "  - {metric: q_err_v.max, axis: y, over: run, min: 0, max: 0.1, name: n, claim: c}\n"
      "  - {metric: samples, min: 1000}\n");
  ASSERT_EQ(s.expect.size(), 2u);
  const sim::Criterion& a = s.expect[0];
  EXPECT_EQ(a.name, "n");
  EXPECT_EQ(a.axis, sim::CriterionAxis::y);
  EXPECT_EQ(a.over, sim::CriterionWindow::run);
  EXPECT_EQ(a.min, 0.0);
  EXPECT_EQ(a.max, 0.1);
  EXPECT_EQ(a.claim, "c");
  EXPECT_EQ(a.where, "x.yaml:4");
  const sim::Criterion& b = s.expect[1];
  EXPECT_EQ(b.name, "samples >= 1000");  // a made-up name: the statement
  EXPECT_EQ(b.over, sim::CriterionWindow::run);  // samples is over the run by definition
  EXPECT_TRUE(sim::parse_scenario(kHead, "x.yaml").expect.empty());
}

TEST(Criteria, BadCriteriaAreRejectedWithFileLineAndField) {
  struct Case {
    const char* yaml;
    const char* message;
  };
  const Case cases[] = {
      {"  - {metric: q_err.max, max: 1}\n",
       "x.yaml:4: expect[0].metric: unknown metric 'q_err.max' (allowed: gamma_over_bar_max, "},
      {"  - {metric: q_err_v.max, axis: w, max: 1}\n",
       "x.yaml:4: expect[0].axis: 'w' is not one of: x, y, z, all"},
      {"  - {metric: q_err_v.norm_max, axis: x, max: 1}\n",
       "x.yaml:4: expect[0].axis: metric 'q_err_v.norm_max' is one number, it has no axis"},
      {"  - {metric: failsafes, axis: all, max: 0}\n",
       "x.yaml:4: expect[0].axis: metric 'failsafes' is one number"},
      {"  - {metric: q_err_v.max, max: .nan}\n",
       "x.yaml:4: expect[0].max: nan is not allowed (allowed: a finite number)"},
      {"  - {metric: q_err_v.max, min: -.inf}\n",
       "x.yaml:4: expect[0].min: -inf is not allowed (allowed: a finite number)"},
      {"  - {metric: q_err_v.max, max: '0.05'}\n",
       "x.yaml:4: expect[0].max: expected a number, got the quoted string '0.05'"},
      {"  - {metric: q_err_v.max}\n",
       "x.yaml:4: expect[0]: a criterion needs a threshold: 'max', 'min' or both"},
      {"  - {metric: q_err_v.max, min: 2, max: 1}\n", "x.yaml:4: expect[0].min: min 2 is above max 1"},
      {"  - {metric: gamma_over_bar_max, over: settled, max: 1}\n",
       "x.yaml:4: expect[0].over: metric 'gamma_over_bar_max' is only over the whole run"},
      {"  - {metric: gamma_over_bar_max_settled, over: run, max: 1}\n",
       "x.yaml:4: expect[0].over: metric 'gamma_over_bar_max_settled' is only after the settling"},
      {"  - {metric: q_err_v.max, over: later, max: 1}\n",
       "x.yaml:4: expect[0].over: 'later' is not one of: settled, run"},
      {"  - {metric: q_err_v.max, max: 1, maximum: 2}\n",
       "x.yaml:4: expect[0]: unknown key 'maximum' (allowed here: metric, axis, over, max, min, "},
      {"  - {max: 1}\n", "expect[0]: missing required key 'metric'"},
      {"  - {metric: q_err_v.max, max: 1}\n  - {metric: q_err_v.max, max: 1}\n",
       "x.yaml:5: expect[1]: a second criterion named 'q_err_v.max[all] (after settle) <= 1'"},
      {"  - {metric: q_err_v.max, max: 1, name: ''}\n", "x.yaml:4: expect[0].name: empty name"},
      {"  q_err_v.max: 1\n", "x.yaml:4: expect: expected a sequence (a list of entries), got a map"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(load_error(c.yaml), HasSubstr(c.message)) << c.yaml;
  }
}

// A metrics.json "metrics" object with every offline key, per-axis values v (x, y, z).
Json metrics_with(const Json& q_err_v_max) {
  Json m;
  m["samples"] = 100;
  m["samples_after_settle"] = 50;
  m["gamma_over_bar_max"] = Json::array({0.1, 0.2, 0.3});
  m["q_err_v"] = Json{{"max", q_err_v_max}, {"rms", Json::array({0.01, 0.01, 0.01})},
                      {"norm_max", 0.04}, {"norm_rms", 0.02}};
  m["whole_run"] = Json{{"q_err_v", Json{{"max", Json::array({0.5, 0.6, 0.7})}}}};
  return m;
}

RunFacts offline(const Json& metrics) {
  RunFacts f;
  f.metrics = metrics;
  f.steps_expected = 100;
  f.steps_done = 100;
  return f;
}

std::vector<sim::Criterion> criteria(const std::string& yaml) {
  return with_expect(yaml).expect;
}

TEST(Evaluate, TheWorstAxisDecidesAndTheMessageNamesValueAndThreshold) {
  const auto c = criteria("  - {metric: q_err_v.max, max: 0.05}\n");
  const Verdict pass = evaluate(c, offline(metrics_with(Json::array({0.01, 0.04, 0.02}))));
  ASSERT_EQ(pass.results.size(), 2u);
  EXPECT_EQ(pass.results[0].name, "run completed");
  EXPECT_EQ(pass.results[1].outcome, Outcome::pass);
  EXPECT_EQ(pass.results[1].value, 0.04);
  EXPECT_EQ(pass.results[1].value_axis, "y");
  EXPECT_TRUE(pass.ok());
  EXPECT_STREQ(pass.status(), "pass");

  const Verdict fail = evaluate(c, offline(metrics_with(Json::array({0.06, 0.04, 0.09}))));
  EXPECT_EQ(fail.results[1].outcome, Outcome::fail);
  EXPECT_EQ(fail.results[1].value, 0.09);
  EXPECT_EQ(fail.results[1].value_axis, "z");
  EXPECT_EQ(fail.results[1].message, "0.09 (z) > max 0.05");
  EXPECT_FALSE(fail.ok());
  EXPECT_STREQ(fail.status(), "fail");
  EXPECT_EQ(fail.failed, 1u);
}

TEST(Evaluate, OneAxisAMinimumTheWholeRunAndScalars) {
  const Json m = metrics_with(Json::array({0.01, 0.04, 0.09}));
  const auto c = criteria(
      "  - {metric: q_err_v.max, axis: x, max: 0.05}\n"
      "  - {metric: q_err_v.max, over: run, max: 0.65, name: whole}\n"
      "  - {metric: samples_after_settle, min: 60}\n"
      "  - {metric: q_err_v.norm_max, min: 0.01, max: 0.05}\n");
  const Verdict v = evaluate(c, offline(m));
  EXPECT_EQ(v.results[1].outcome, Outcome::pass);  // x alone: 0.01
  EXPECT_EQ(v.results[1].value, 0.01);
  EXPECT_EQ(v.results[2].outcome, Outcome::fail);  // whole_run: 0.7 on z
  EXPECT_EQ(v.results[2].value, 0.7);
  EXPECT_EQ(v.results[3].outcome, Outcome::fail);  // 50 < 60
  EXPECT_EQ(v.results[3].message, "50 < min 60");
  EXPECT_EQ(v.results[4].outcome, Outcome::pass);
  EXPECT_EQ(v.results[4].value_axis, "");
}

TEST(Evaluate, NanAndMissingValuesFailNeverPass) {
  const auto c = criteria("  - {metric: q_err_v.max, max: 1}\n  - {metric: xi_max_Nm, max: 1}\n");
  // metrics_json writes NaN as null.
  const Verdict v = evaluate(c, offline(metrics_with(Json::array({0.01, nullptr, 0.02}))));
  EXPECT_EQ(v.results[1].outcome, Outcome::fail);
  EXPECT_THAT(v.results[1].message, HasSubstr("NaN (y)"));
  EXPECT_EQ(v.results[2].outcome, Outcome::fail);  // no xi_max_Nm at all
  EXPECT_THAT(v.results[2].message, HasSubstr("no 'xi_max_Nm'"));
  EXPECT_FALSE(v.ok());
}

TEST(Evaluate, BusMetricsAreNotApplicableOfflineAndRequiredOnTheBus) {
  const auto c = criteria("  - {metric: failsafes, max: 0}\n  - {metric: response_p99_s, max: 1e-3}\n");
  const Verdict off = evaluate(c, offline(metrics_with(Json::array({0, 0, 0}))));
  EXPECT_EQ(off.results[1].outcome, Outcome::not_applicable);
  EXPECT_EQ(off.results[2].outcome, Outcome::not_applicable);
  EXPECT_EQ(off.not_applicable, 2u);
  EXPECT_TRUE(off.ok());  // neither passes nor fails the run

  RunFacts bus = offline(metrics_with(Json::array({0, 0, 0})));
  bus.kind = RunKind::bus;
  const Verdict none = evaluate(c, bus);  // a bus run that recorded nothing
  EXPECT_EQ(none.results[1].outcome, Outcome::fail);
  EXPECT_THAT(none.results[1].message, HasSubstr("not recorded"));
  bus.bus = Json{{"failsafes", 0}, {"response_p99_s", 2e-3}};
  const Verdict some = evaluate(c, bus);
  EXPECT_EQ(some.results[1].outcome, Outcome::pass);
  EXPECT_EQ(some.results[2].outcome, Outcome::fail);
  EXPECT_EQ(some.results[2].message, "0.002 > max 0.001");
}

TEST(Evaluate, AnIncompleteRunNeverPassesWhateverTheCriteriaSay) {
  const auto c = criteria("  - {metric: q_err_v.max, max: 1}\n");
  RunFacts f = offline(metrics_with(Json::array({0, 0, 0})));
  f.steps_done = 99;
  const Verdict short_run = evaluate(c, f);
  EXPECT_EQ(short_run.results[0].outcome, Outcome::fail);
  EXPECT_EQ(short_run.results[0].message, "99 of 100 steps");
  EXPECT_EQ(short_run.results[1].outcome, Outcome::pass);
  EXPECT_FALSE(short_run.ok());
  EXPECT_STREQ(short_run.status(), "incomplete");
  f.steps_done = 100;
  f.incomplete_reason = "hil-plant exited with status 3";
  EXPECT_FALSE(evaluate(c, f).ok());
  EXPECT_THAT(evaluate(c, f).results[0].message, HasSubstr("hil-plant exited with status 3"));
}

TEST(Evaluate, VerdictJsonAndTableCarryEveryResult) {
  const auto c = criteria("  - {metric: q_err_v.max, max: 0.05, claim: paper}\n"
                          "  - {metric: overruns, max: 0}\n");
  const Verdict v = evaluate(c, offline(metrics_with(Json::array({0.06, 0.0, 0.0}))));
  const Json j = verdict_json(v);
  EXPECT_EQ(j["status"], "fail");
  EXPECT_EQ(j["failed"], 1);
  EXPECT_EQ(j["not_applicable"], 1);
  ASSERT_EQ(j["criteria"].size(), 3u);
  EXPECT_EQ(j["criteria"][1]["value"], 0.06);
  EXPECT_EQ(j["criteria"][1]["value_axis"], "x");
  EXPECT_EQ(j["criteria"][1]["outcome"], "fail");
  EXPECT_EQ(j["criteria"][1]["claim"], "paper");
  EXPECT_EQ(j["criteria"][2]["outcome"], "n/a");
  const std::string table = verdict_table(v);
  EXPECT_THAT(table, HasSubstr("0.06 (x)"));
  EXPECT_THAT(table, HasSubstr("<= 0.05"));
  EXPECT_THAT(table, HasSubstr("FAIL"));
  EXPECT_THAT(table, HasSubstr("verdict: fail (1 passed, 1 failed, 1 not applicable)"));
}

TEST(BusMetrics, TakenFromBothSummariesAndNullWhereNotMeasured) {
  const Json c = Json::parse(R"({"failsafe": {"failsafes": 1}, "imu": {"lost": 4},
      "bus": {"rejected_frames": 2}, "allocations": {"counted": true, "count": 0},
      "timing": {"overruns": 3, "response": {"p99_ns": 250000, "max_ns": 900000},
                 "wake_latency": {"p99_ns": 120000}}, "node": {"records_dropped": 0}})");
  const Json p = Json::parse(R"({"bus": {"rejected_frames": 5}, "allocations": {"counted": false,
      "count": 0}, "timing": {"overruns": 7}, "node": {"records_dropped": 1}})");
  const Json m = bus_metrics(c, p);
  EXPECT_EQ(m["failsafes"], 1.0);
  EXPECT_EQ(m["lost_samples"], 4.0);
  EXPECT_EQ(m["rejected_frames"], 7.0);
  EXPECT_TRUE(m["rt_allocations"].is_null());  // the plant did not count: not measured
  EXPECT_EQ(m["overruns"], 10.0);
  EXPECT_EQ(m["records_dropped"], 1.0);
  EXPECT_DOUBLE_EQ(m["response_p99_s"].get<double>(), 250e-6);
  EXPECT_DOUBLE_EQ(m["response_max_s"].get<double>(), 900e-6);
  EXPECT_DOUBLE_EQ(m["wake_p99_s"].get<double>(), 120e-6);
  // A counter nobody wrote is null, which fails a criterion on a bus run.
  EXPECT_TRUE(bus_metrics(Json::object(), Json::object())["failsafes"].is_null());
}

TEST(BusFacts, CompleteOnlyWhenBothProgramsEndedWellAndThePlantRanEveryStep) {
  const sim::ScenarioConfig s = sim::parse_scenario(kHead, "x.yaml");  // 1 s at 1 kHz
  const Json done = Json::parse(R"({"status": "finished", "node": {"steps": 1000,
      "plant_time_s": 1.0}})");
  const Json ok_doc = Json::parse(R"({"metrics": {}, "hil": {"plant_exit": 0,
      "controller_exit": 0}})");
  const RunFacts ok = bus_facts(ok_doc, Json::object(), done, s);
  EXPECT_EQ(ok.kind, RunKind::bus);
  EXPECT_EQ(ok.steps_done, 1000u);
  EXPECT_EQ(ok.incomplete_reason, "");
  const Json bad_doc = Json::parse(R"({"metrics": {}, "hil": {"plant_exit": 3,
      "controller_exit": 0}})");
  const Json timeout = Json::parse(R"({"status": "lockstep_timeout", "node": {"steps": 400,
      "plant_time_s": 0.4}})");
  const RunFacts bad = bus_facts(bad_doc, Json::object(), timeout, s);
  EXPECT_EQ(bad.steps_done, 400u);
  EXPECT_THAT(bad.incomplete_reason, HasSubstr("hil-plant exited with status 3"));
  EXPECT_THAT(bad.incomplete_reason, HasSubstr("lockstep_timeout"));
  EXPECT_FALSE(evaluate({}, bad).ok());
}

TEST(Junit, OneSuiteOneCasePerCriterionFailuresWithValueAndThreshold) {
  const auto c = criteria("  - {metric: q_err_v.max, max: 0.05, name: 'a <b> & \"c\"'}\n"
                          "  - {metric: failsafes, max: 0}\n");
  const Verdict v = evaluate(c, offline(metrics_with(Json::array({0.06, 0.0, 0.0}))));
  SuiteInfo s;
  s.name = "hil-sim t";
  s.scenario = "t";
  s.time_s = 1.25;
  s.properties = {{"seed", "1"}};
  const std::string xml = junit_xml(v, s);
  EXPECT_THAT(xml, HasSubstr("<testsuites name=\"adrc-hil\" tests=\"3\" failures=\"1\" "
                             "errors=\"0\" skipped=\"1\" time=\"1.250\">"));
  EXPECT_THAT(xml, HasSubstr("<testsuite name=\"hil-sim t\" tests=\"3\""));
  EXPECT_THAT(xml, HasSubstr("<testcase name=\"run completed\" classname=\"t.offline\" "
                             "time=\"0\"/>"));
  EXPECT_THAT(xml, HasSubstr("name=\"a &lt;b&gt; &amp; &quot;c&quot;\""));
  EXPECT_THAT(xml, HasSubstr("<failure message=\"q_err_v.max = 0.06 (x) &gt; max 0.05\" "
                             "type=\"threshold\">"));
  EXPECT_THAT(xml, HasSubstr("<skipped message=\"not applicable: an offline run has no bus"));
  EXPECT_THAT(xml, HasSubstr("<property name=\"seed\" value=\"1\"/>"));
  const std::string error = junit_error_xml(s, "bad\x01 thing");
  EXPECT_THAT(error, HasSubstr("errors=\"1\""));
  EXPECT_THAT(error, HasSubstr("<error message=\"bad thing\" type=\"error\"/>"));
  EXPECT_THAT(error, Not(HasSubstr("failures=\"1\"")));
}

TEST(RunDir, AFolderOnDiskIsJudgedByItsOwnScenarioOfflineOrOnTheBus) {
  // Given an offline run folder (as hil-sim writes it) of a short run with its own criteria
  const sim::test::ScratchDir dir("run-dir");
  const std::string yaml =
      "name: short\nduration_s: 0.5\nexpect:\n  - {metric: q_err_v.max, max: 0.5}\n"
      "  - {metric: failsafes, max: 0}\n  - {metric: rt_allocations, max: 0}\n";
  const sim::ScenarioConfig s = sim::parse_scenario(yaml, "short.yaml");
  const sim::RunResult r = sim::run(s);
  const Json doc = sim::run_json(s, r.metrics);
  sim::test::write_file(dir / "scenario.yaml", s.effective_yaml);
  const RunFacts facts = offline_facts(doc, s.num_steps());
  write_verdict_files(dir.path().string(), doc, facts, evaluate(s.expect, facts),
                      suite_info("hil-sim", s, RunKind::offline, 0.1));
  // When it is judged from disk, then it is the offline verdict: the bus criteria n/a
  const JudgedRun off = judge_run_dir(dir.path().string());
  EXPECT_EQ(off.facts.kind, RunKind::offline);
  EXPECT_TRUE(off.verdict.ok());
  EXPECT_EQ(off.verdict.not_applicable, 2u);
  EXPECT_FALSE(off.document.contains("verdict"));  // the old verdict is not part of the facts
  // Given the same folder as a bus run: a "hil" part and the two programs' summaries
  Json bus_doc = doc;
  bus_doc["hil"] = Json{{"plant_exit", 0}, {"controller_exit", 0}};
  sim::test::write_file(dir / "metrics.json", bus_doc.dump(2));
  sim::test::write_file(dir / "controller-summary.json",
                        R"({"failsafe": {"failsafes": 2}, "allocations": {"counted": true, "count": 0}})");
  sim::test::write_file(dir / "plant-summary.json",
                        R"({"status": "finished", "node": {"steps": 500, "plant_time_s": 0.5},
                            "allocations": {"counted": true, "count": 0}})");
  const JudgedRun bus = judge_run_dir(dir.path().string());
  EXPECT_EQ(bus.facts.kind, RunKind::bus);
  EXPECT_TRUE(bus.verdict.completed);
  EXPECT_EQ(bus.verdict.results[2].outcome, Outcome::fail);  // 2 failsafes
  EXPECT_EQ(bus.verdict.results[3].outcome, Outcome::pass);  // 0 allocations, both counted
  write_verdict_files(dir.path().string(), bus.document, bus.facts, bus.verdict,
                      suite_info("hil-run", bus.scenario, RunKind::bus, 0.0));
  const Json written = Json::parse(sim::test::read_file(dir / "metrics.json"));
  EXPECT_EQ(written["bus_metrics"]["failsafes"], 2.0);
  EXPECT_EQ(written["verdict"]["status"], "fail");
  EXPECT_THAT(sim::test::read_file(dir / "junit.xml"), HasSubstr("classname=\"short.bus\""));
  // Side by side: one line per criterion, one column pair per run
  const std::string table = side_by_side_table({{"offline", &off.verdict}, {"bus", &bus.verdict}});
  EXPECT_THAT(table, HasSubstr("offline"));
  EXPECT_THAT(table, HasSubstr("failsafes <= 0"));
  EXPECT_THAT(table, ::testing::ContainsRegex("failsafes <= 0 +<= 0 +- +n/a +2 +FAIL"));
  EXPECT_THAT(table, ::testing::ContainsRegex("verdict +pass +fail"));
  // A folder without metrics.json cannot be judged
  std::filesystem::remove(dir / "metrics.json");
  EXPECT_THROW(judge_run_dir(dir.path().string()), std::runtime_error);
}

}  // namespace
}  // namespace adrc::verdict
