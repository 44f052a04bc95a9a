#include "verdict/run_dir.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "verdict/bus_metrics.hpp"

namespace adrc::verdict {

namespace fs = std::filesystem;

namespace {

Json read_json(const std::string& path) {
  try {
    return Json::parse(read_text_file(path));
  } catch (const Json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot rename " + tmp + ": " + ec.message());
}

RunFacts offline_facts(const Json& doc, std::uint64_t expected_steps) {
  RunFacts f;
  f.kind = RunKind::offline;
  f.metrics = doc.value("metrics", Json::object());
  f.steps_expected = expected_steps;
  f.steps_done = f.metrics.value("samples", std::uint64_t{0});
  return f;
}

RunFacts bus_facts(const Json& doc, const Json& controller, const Json& plant,
                   const sim::ScenarioConfig& scenario) {
  RunFacts f;
  f.kind = RunKind::bus;
  f.metrics = doc.value("metrics", Json::object());
  f.bus = bus_metrics(controller, plant);
  f.steps_expected = scenario.num_steps();
  const Json node = plant.value("node", Json::object());
  const double plant_time_s = node.value("plant_time_s", 0.0);
  f.steps_done = static_cast<std::uint64_t>(
      std::llround(plant_time_s * scenario.rates.control_rate_hz));
  if (f.steps_done > f.steps_expected && node.value("steps", std::uint64_t{0}) > 0) {
    f.steps_done = f.steps_expected;  // realtime: the last period may overshoot the duration
  }
  std::string why;
  const Json hil = doc.value("hil", Json::object());
  const auto exit_of = [&](const char* key, const char* who) {
    if (!hil.contains(key)) return;
    const int code = hil[key].get<int>();
    if (code != 0) {
      why += std::string(why.empty() ? "" : "; ") + who + " exited with status " +
             std::to_string(code);
    }
  };
  exit_of("plant_exit", "hil-plant");
  exit_of("controller_exit", "hil-controller");
  const std::string status = plant.value("status", std::string("(no plant summary)"));
  if (status != "finished") {
    why += std::string(why.empty() ? "" : "; ") + "the plant's loop ended: " + status;
  }
  f.incomplete_reason = why;
  return f;
}

JudgedRun judge_run_dir(const std::string& dir) {
  JudgedRun j;
  const std::string scenario_path = (fs::path(dir) / "scenario.yaml").string();
  j.scenario = sim::load_scenario(scenario_path);
  j.document = read_json((fs::path(dir) / "metrics.json").string());
  j.document.erase("verdict");
  j.document.erase("bus_metrics");
  if (j.document.contains("hil")) {
    const fs::path c = fs::path(dir) / "controller-summary.json";
    const fs::path p = fs::path(dir) / "plant-summary.json";
    const Json cs = fs::exists(c) ? read_json(c.string()) : Json::object();
    const Json ps = fs::exists(p) ? read_json(p.string()) : Json::object();
    j.facts = bus_facts(j.document, cs, ps, j.scenario);
  } else {
    j.facts = offline_facts(j.document, j.scenario.num_steps());
  }
  j.verdict = evaluate(j.scenario.expect, j.facts);
  return j;
}

void write_verdict_files(const std::string& dir, Json document, const RunFacts& facts,
                         const Verdict& verdict, const SuiteInfo& suite) {
  document.erase("verdict");
  if (facts.kind == RunKind::bus) document["bus_metrics"] = facts.bus;
  document["verdict"] = verdict_json(verdict);
  write_text_file_atomic((fs::path(dir) / "metrics.json").string(), document.dump(2) + "\n");
  write_text_file_atomic((fs::path(dir) / "junit.xml").string(), junit_xml(verdict, suite));
}

void remove_result_files(const std::string& dir) {
  for (const char* name : {"metrics.json", "junit.xml", "report.html"}) {
    std::error_code ignored;
    fs::remove(fs::path(dir) / name, ignored);
  }
}

SuiteInfo suite_info(const std::string& program, const sim::ScenarioConfig& s, RunKind kind,
                     double time_s, const std::vector<std::string>& overrides) {
  SuiteInfo info;
  info.name = program + " " + s.name;
  info.scenario = s.name;
  info.kind = kind;
  info.time_s = time_s;
  info.properties.emplace_back("seed", std::to_string(s.seed));
  info.properties.emplace_back("source", fs::path(s.source).filename().string());
  for (const std::string& o : overrides) info.properties.emplace_back("set", o);
  return info;
}

}  // namespace adrc::verdict
