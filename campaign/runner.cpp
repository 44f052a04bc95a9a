#include "campaign/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "verdict/evaluate.hpp"
#include "verdict/report.hpp"
#include "verdict/run_dir.hpp"

namespace adrc::campaign {

namespace {

namespace fs = std::filesystem;

std::string failed_names(const verdict::Verdict& v) {
  std::string out;
  for (const verdict::CriterionResult& r : v.results) {
    if (r.outcome == verdict::Outcome::fail) out += (out.empty() ? "" : "; ") + r.name;
  }
  return out;
}

}  // namespace

Row run_point(const CampaignSpec& spec, std::uint64_t index) {
  const Point point = make_point(spec, index);
  try {
    const sim::ScenarioConfig s =
        sim::parse_scenario(spec.scenario_text, spec.scenario_file, point.overrides);
    const sim::RunResult r = sim::run(s);
    const verdict::Json doc = sim::run_json(s, r.metrics);
    const verdict::Verdict v =
        verdict::evaluate(s.expect, verdict::offline_facts(doc, s.num_steps()));
    return make_row(point, v.status(), failed_names(v), doc["metrics"], "");
  } catch (const std::exception& e) {
    return make_row(point, "error", "", verdict::Json(), e.what());
  }
}

std::vector<Row> run_points(const CampaignSpec& spec, const std::vector<std::uint64_t>& indices,
                            unsigned jobs,
                            const std::function<void(const CampaignProgress&)>& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  std::vector<Row> rows(indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0}, failed{0}, errors{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < indices.size(); i = next++) {
      rows[i] = run_point(spec, indices[i]);
      const std::string& v = rows[i][1 + spec.parameters.size()];
      if (v == "error") {
        ++errors;
      } else if (v != "pass") {
        ++failed;
      }
      ++done;
    }
  };
  jobs = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(indices.size())));
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);
  const auto report = [&] {
    if (!progress) return;
    CampaignProgress p;
    p.done = done;
    p.total = indices.size();
    p.failed = failed;
    p.errors = errors;
    p.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    progress(p);
  };
  while (done < indices.size()) {
    for (int i = 0; i < 20 && done < indices.size(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (done < indices.size()) report();
  }
  for (std::thread& t : threads) t.join();
  report();
  return rows;
}

HilOutcome run_hil_subset(const CampaignSpec& spec, const Table& table, const std::string& dir,
                          const HilOptions& o) {
  HilOutcome out;
  // The points that matter: the worst by the plot metric (errors have no metric: left out).
  std::vector<const Row*> order;
  const int verdict_col = column_of(table.header, "verdict");
  for (const Row& r : table.rows) {
    if (r[static_cast<std::size_t>(verdict_col)] != "error") order.push_back(&r);
  }
  std::stable_sort(order.begin(), order.end(), [&](const Row* a, const Row* b) {
    const double va = worst_of_metric(table, *a, spec.plot.metric);
    const double vb = worst_of_metric(table, *b, spec.plot.metric);
    return (std::isnan(va) && !std::isnan(vb)) || va > vb;
  });
  if (order.size() > o.count) order.resize(o.count);

  Row header{"index"};
  for (const Parameter& p : spec.parameters) header.push_back(p.name);
  for (const char* h : {"offline_verdict", "bus_verdict"}) header.emplace_back(h);
  header.push_back("offline_" + spec.plot.metric);
  header.push_back("bus_" + spec.plot.metric);
  header.emplace_back("difference");
  header.emplace_back("folder");
  header.emplace_back("error");
  std::string csv = csv_line(header);
  for (const Row* row : order) {
    const std::uint64_t index = std::stoull((*row)[0]);
    const Point point = make_point(spec, index);
    const std::string folder = "hil/point-" + std::to_string(index);
    const std::string run_dir = (fs::path(dir) / folder).string();
    std::vector<std::string> argv{o.hil_run, spec.scenario_file, "--mode", o.mode, "--out",
                                  run_dir,   "--quiet"};
    for (const std::string& ov : point.overrides) {
      argv.push_back("--set");
      argv.push_back(ov);
    }
    argv.insert(argv.end(), o.args.begin(), o.args.end());
    if (!o.quiet) {
      std::fprintf(stderr, "[hil-campaign] point %llu on the bus: %s\n",
                   static_cast<unsigned long long>(index), run_dir.c_str());
    }
    ++out.runs;
    const verdict::CommandResult r = verdict::run_command(argv, true);
    Row line{std::to_string(index)};
    for (const std::string& v : point.values) line.push_back(v);
    const std::string offline = (*row)[static_cast<std::size_t>(verdict_col)];
    line.push_back(offline);
    std::string bus = "error", error = r.error, bus_value;
    try {
      // hil-run's own status says whether its programs ended well; the folder says the rest.
      const verdict::JudgedRun j = verdict::judge_run_dir(run_dir);
      verdict::write_verdict_files(
          run_dir, j.document, j.facts, j.verdict,
          verdict::suite_info("hil-campaign", j.scenario, verdict::RunKind::bus, 0.0,
                              point.overrides));
      bus = j.verdict.status();
      double worst = -INFINITY;
      const verdict::Json* m = verdict::json_at_path(j.document, "metrics." + spec.plot.metric);
      if (m != nullptr && m->is_array()) {
        for (const auto& v : *m) worst = std::max(worst, v.is_number() ? v.get<double>() : NAN);
      } else if (m != nullptr && m->is_number()) {
        worst = m->get<double>();
      }
      bus_value = m == nullptr ? "" : number_text(worst);
    } catch (const std::exception& e) {
      error += (error.empty() ? "" : "; ") + std::string(e.what());
    }
    (bus == "error" ? out.errors : bus == offline ? out.agreed : out.disagreed)++;
    const double offline_value = worst_of_metric(table, *row, spec.plot.metric);
    line.push_back(bus);
    line.push_back(number_text(offline_value));
    line.push_back(bus_value);
    line.push_back(bus_value.empty() ? "" : number_text(std::stod(bus_value) - offline_value));
    line.push_back(folder);
    line.push_back(error);
    csv += csv_line(line);
  }
  verdict::write_text_file_atomic((fs::path(dir) / "hil.csv").string(), csv);
  return out;
}

}  // namespace adrc::campaign
