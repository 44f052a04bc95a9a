#include "verdict/evaluate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace adrc::verdict {

const Json* json_at_path(const Json& root, const std::string& path) {
  const Json* node = &root;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t end = std::min(path.find('.', begin), path.size());
    const std::string key = path.substr(begin, end - begin);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    begin = end + 1;
  }
  return node;
}

namespace {

bool within(double v, const std::optional<double>& min, const std::optional<double>& max) {
  return (!min || v >= *min) && (!max || v <= *max);  // NaN: false
}

// How far outside the bounds, relative to the bound's size (0 when within; +inf for NaN).
double excess(double v, const std::optional<double>& min, const std::optional<double>& max) {
  if (std::isnan(v)) return INFINITY;
  const auto rel = [](double d, double bound) { return d / std::max(std::abs(bound), 1e-300); };
  double e = 0.0;
  if (max && v > *max) e = std::max(e, rel(v - *max, *max));
  if (min && v < *min) e = std::max(e, rel(*min - v, *min));
  return e;
}

std::string threshold_text(const CriterionResult& r) {
  std::string s;
  if (r.min) s += ">= " + number_text(*r.min);
  if (r.min && r.max) s += ", ";
  if (r.max) s += "<= " + number_text(*r.max);
  return s;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A value that is not a number in the JSON: null is how metrics_json writes NaN.
std::optional<double> number_of(const Json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_null()) return std::nan("");
  return std::nullopt;
}

void judge_value(CriterionResult& r, const Json& node, sim::MetricShape shape,
                 sim::CriterionAxis axis) {
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  struct Candidate {
    double value;
    std::string axis;
  };
  std::vector<Candidate> values;
  if (shape == sim::MetricShape::scalar) {
    const auto v = number_of(node);
    if (!v) {
      r.message = "not a number in the run's metrics";
      return;
    }
    values.push_back({*v, ""});
  } else {
    if (!node.is_array() || node.size() != 3) {
      r.message = "not three numbers in the run's metrics";
      return;
    }
    for (int i = 0; i < 3; ++i) {
      if (axis != sim::CriterionAxis::all && static_cast<int>(axis) != i) continue;
      const auto v = number_of(node[static_cast<std::size_t>(i)]);
      if (!v) {
        r.message = std::string("axis ") + kAxes[i] + " is not a number in the run's metrics";
        return;
      }
      values.push_back({*v, kAxes[i]});
    }
  }
  // The deciding value: the worst violation, else the one closest to its bound.
  const Candidate* pick = &values.front();
  for (const Candidate& c : values) {
    const double e = excess(c.value, r.min, r.max), best = excess(pick->value, r.min, r.max);
    if (e > best) {
      pick = &c;
    } else if (e == best && e == 0.0) {
      const bool closer = r.max ? c.value > pick->value : c.value < pick->value;
      if (closer) pick = &c;
    }
  }
  r.value = pick->value;
  r.value_axis = pick->axis;
  const std::string where = pick->axis.empty() ? "" : " (" + pick->axis + ")";
  if (std::isnan(pick->value)) {
    r.outcome = Outcome::fail;
    r.message = "NaN" + where + ": the run diverged or the metric is undefined";
    return;
  }
  const bool ok = within(pick->value, r.min, r.max);
  r.outcome = ok ? Outcome::pass : Outcome::fail;
  std::string bound;
  if (ok) {
    bound = threshold_text(r);
  } else if (r.max && pick->value > *r.max) {
    bound = "> max " + number_text(*r.max);
  } else {
    bound = "< min " + number_text(*r.min);
  }
  r.message = short_number(pick->value) + where + " " + bound;
}

CriterionResult judge(const sim::Criterion& c, const RunFacts& facts) {
  CriterionResult r;
  r.name = c.name;
  r.statement = sim::describe(c);
  r.metric = c.metric;
  r.over = sim::to_string(c.over);
  r.min = c.min;
  r.max = c.max;
  r.claim = c.claim;
  const sim::MetricInfo* info = sim::find_metric(c.metric);
  if (info == nullptr) {  // the loader rejects these; a hand-made Criterion may not
    r.message = "unknown metric '" + c.metric + "'";
    return r;
  }
  r.unit = info->unit;
  r.axis = info->shape == sim::MetricShape::per_axis ? sim::to_string(c.axis) : "";
  const Json* node = nullptr;
  if (info->source == sim::MetricSource::bus) {
    if (facts.kind == RunKind::offline) {
      r.outcome = Outcome::not_applicable;
      r.message = "not applicable: an offline run has no bus (measured by hil-run)";
      return r;
    }
    node = facts.bus.is_object() ? json_at_path(facts.bus, c.metric) : nullptr;
    if (node == nullptr) {
      r.message = "not recorded by this bus run";
      return r;
    }
  } else {
    const bool whole = c.over == sim::CriterionWindow::run &&
                       info->windows == sim::MetricWindows::settled_and_run;
    const Json* base = whole ? json_at_path(facts.metrics, "whole_run") : &facts.metrics;
    node = base != nullptr ? json_at_path(*base, c.metric) : nullptr;
    if (node == nullptr) {
      r.message = std::string("no '") + (whole ? "whole_run." : "") + c.metric +
                  "' in the run's metrics";
      return r;
    }
  }
  judge_value(r, *node, info->shape, c.axis);
  return r;
}

CriterionResult completion(const RunFacts& f) {
  CriterionResult r;
  r.name = "run completed";
  r.statement = "every step of the scenario ran";
  r.metric = "steps";
  r.over = "run";
  r.min = static_cast<double>(f.steps_expected);
  r.value = static_cast<double>(f.steps_done);
  const bool ok = f.steps_done == f.steps_expected && f.incomplete_reason.empty();
  r.outcome = ok ? Outcome::pass : Outcome::fail;
  r.message = std::to_string(f.steps_done) + " of " + std::to_string(f.steps_expected) + " steps";
  if (!f.incomplete_reason.empty()) r.message += "; " + f.incomplete_reason;
  return r;
}

}  // namespace

const char* to_string(RunKind k) noexcept {
  return k == RunKind::bus ? "bus" : "offline";
}

const char* to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::pass:
      return "pass";
    case Outcome::fail:
      return "fail";
    case Outcome::not_applicable:
      break;
  }
  return "n/a";
}

const char* Verdict::status() const noexcept {
  if (!completed) return "incomplete";
  return failed == 0 ? "pass" : "fail";
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Verdict evaluate(const std::vector<sim::Criterion>& criteria, const RunFacts& facts) {
  Verdict v;
  v.kind = facts.kind;
  v.results.push_back(completion(facts));
  v.completed = v.results.front().outcome == Outcome::pass;
  for (const sim::Criterion& c : criteria) v.results.push_back(judge(c, facts));
  for (const CriterionResult& r : v.results) {
    (r.outcome == Outcome::pass ? v.passed
                                : r.outcome == Outcome::fail ? v.failed : v.not_applicable)++;
  }
  return v;
}

Json verdict_json(const Verdict& v) {
  Json j;
  j["status"] = v.status();
  j["run_kind"] = to_string(v.kind);
  j["completed"] = v.completed;
  j["passed"] = v.passed;
  j["failed"] = v.failed;
  j["not_applicable"] = v.not_applicable;
  Json list = Json::array();
  for (const CriterionResult& r : v.results) {
    Json c;
    c["name"] = r.name;
    c["metric"] = r.metric;
    if (!r.axis.empty()) c["axis"] = r.axis;
    c["over"] = r.over;
    if (r.min) c["min"] = *r.min;
    if (r.max) c["max"] = *r.max;
    if (!r.unit.empty()) c["unit"] = r.unit;
    c["outcome"] = to_string(r.outcome);
    c["value"] = r.value ? Json(*r.value) : Json();  // NaN is written as null too
    if (!r.value_axis.empty()) c["value_axis"] = r.value_axis;
    c["message"] = r.message;
    if (!r.claim.empty()) c["claim"] = r.claim;
    list.push_back(std::move(c));
  }
  j["criteria"] = list;
  return j;
}

namespace {

std::string value_text(const CriterionResult& r) {
  if (!r.value) return "-";
  char buf[48];
  const bool integral = std::abs(*r.value) < 1e15 && *r.value == std::floor(*r.value);
  std::snprintf(buf, sizeof buf, integral ? "%.0f" : "%.4g", *r.value);
  std::string value = buf;
  if (!r.value_axis.empty()) value += " (" + r.value_axis + ")";
  if (!r.unit.empty()) value += " " + r.unit;
  return value;
}

const char* result_text(Outcome o) {
  return o == Outcome::pass ? "pass" : o == Outcome::fail ? "FAIL" : "n/a";
}

std::string aligned(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> w;
  for (const auto& r : rows) {
    if (w.size() < r.size()) w.resize(r.size(), 0);
    for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], r[i].size());
  }
  std::string out;
  for (const auto& r : rows) {
    std::string line = " ";
    for (std::size_t i = 0; i < r.size(); ++i) {
      line += " " + r[i] + (i + 1 < r.size() ? std::string(w[i] - r[i].size() + 1, ' ') : "");
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string side_by_side_table(const std::vector<std::pair<std::string, const Verdict*>>& runs) {
  std::vector<std::string> names;
  for (const auto& [label, v] : runs) {
    for (const CriterionResult& r : v->results) {
      if (std::find(names.begin(), names.end(), r.name) == names.end()) names.push_back(r.name);
    }
  }
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head{"criterion", "threshold"};
  for (const auto& [label, v] : runs) {
    head.push_back(label);
    head.emplace_back("");
  }
  rows.push_back(head);
  for (const std::string& name : names) {
    std::vector<std::string> row{name, ""};
    for (const auto& [label, v] : runs) {
      const auto it = std::find_if(v->results.begin(), v->results.end(),
                                   [&](const CriterionResult& r) { return r.name == name; });
      if (it == v->results.end()) {
        row.insert(row.end(), {"-", "-"});
        continue;
      }
      if (row[1].empty()) row[1] = threshold_text(*it);
      row.push_back(value_text(*it));
      row.emplace_back(result_text(it->outcome));
    }
    rows.push_back(row);
  }
  std::vector<std::string> total{"verdict", ""};
  for (const auto& [label, v] : runs) {
    total.emplace_back(v->status());
    total.emplace_back("");
  }
  rows.push_back(total);
  return aligned(rows);
}

std::string verdict_table(const Verdict& v) {
  struct Row {
    std::string name, value, threshold, result;
  };
  std::vector<Row> rows;
  rows.push_back({"criterion", "value", "threshold", "result"});
  for (const CriterionResult& r : v.results) {
    rows.push_back({r.name, value_text(r), threshold_text(r), result_text(r.outcome)});
  }
  std::size_t w[3] = {0, 0, 0};
  for (const Row& r : rows) {
    w[0] = std::max(w[0], r.name.size());
    w[1] = std::max(w[1], r.value.size());
    w[2] = std::max(w[2], r.threshold.size());
  }
  std::string out;
  const auto pad = [](const std::string& s, std::size_t n) {
    return s + std::string(n > s.size() ? n - s.size() : 0, ' ');
  };
  for (const Row& r : rows) {
    out += "  " + pad(r.name, w[0]) + "  " + pad(r.value, w[1]) + "  " + pad(r.threshold, w[2]) +
           "  " + r.result + "\n";
  }
  char total[160];
  std::snprintf(total, sizeof total, "verdict: %s (%zu passed, %zu failed, %zu not applicable)\n",
                v.status(), v.passed, v.failed, v.not_applicable);
  out += total;
  return out;
}

}  // namespace adrc::verdict
