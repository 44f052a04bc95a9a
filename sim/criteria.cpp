#include "sim/criteria.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace adrc::sim {

namespace {

using enum MetricShape;
using enum MetricSource;
using enum MetricWindows;

// The one list of bounded quantities. Offline keys are those of sim::metrics_json.
constexpr std::array kCatalogue{
    MetricInfo{"gamma_over_bar_max", per_axis, offline, run_only, "",
               "max |Gamma_i| / Gamma_bar_i over the whole run (eq 11)"},
    MetricInfo{"gamma_over_bar_max_settled", per_axis, offline, settled_only, "",
               "max |Gamma_i| / Gamma_bar_i after the settling time"},
    MetricInfo{"q_err_v.max", per_axis, offline, settled_and_run, "", "max |q~_v,i| (eq 3)"},
    MetricInfo{"q_err_v.rms", per_axis, offline, settled_and_run, "", "RMS |q~_v,i| (eq 3)"},
    MetricInfo{"q_err_v.norm_max", scalar, offline, settled_and_run, "", "max |q~_v| (norm)"},
    MetricInfo{"q_err_v.norm_rms", scalar, offline, settled_and_run, "", "RMS |q~_v| (norm)"},
    MetricInfo{"w_e_rad_s.max", per_axis, offline, settled_and_run, "rad/s", "max |w_e,i| (eq 5)"},
    MetricInfo{"w_e_rad_s.rms", per_axis, offline, settled_and_run, "rad/s", "RMS |w_e,i| (eq 5)"},
    MetricInfo{"w_e_rad_s.norm_max", scalar, offline, settled_and_run, "rad/s", "max |w_e| (norm)"},
    MetricInfo{"w_e_rad_s.norm_rms", scalar, offline, settled_and_run, "rad/s", "RMS |w_e| (norm)"},
    MetricInfo{"xi_err_Nm.max", per_axis, offline, settled_and_run, "N m",
               "max |xi_hat_i - xi_i| (eqs 7, 8)"},
    MetricInfo{"xi_err_Nm.rms", per_axis, offline, settled_and_run, "N m",
               "RMS |xi_hat_i - xi_i| (eqs 7, 8)"},
    MetricInfo{"xi_err_Nm.norm_max", scalar, offline, settled_and_run, "N m",
               "max |xi_hat - xi| (norm)"},
    MetricInfo{"xi_err_Nm.norm_rms", scalar, offline, settled_and_run, "N m",
               "RMS |xi_hat - xi| (norm)"},
    MetricInfo{"xi_max_Nm", per_axis, offline, settled_and_run, "N m", "max |xi_i| (eq 7)"},
    MetricInfo{"xi_err_max_over_xi_max", per_axis, offline, settled_and_run, "",
               "max |xi_hat_i - xi_i| / max |xi_i|"},
    MetricInfo{"samples", scalar, offline, run_only, "", "samples in the metrics"},
    MetricInfo{"samples_after_settle", scalar, offline, settled_only, "",
               "samples after the settling time"},
    MetricInfo{"failsafes", scalar, bus, run_only, "", "controller failsafes"},
    MetricInfo{"lost_samples", scalar, bus, run_only, "", "IMU samples lost on the bus"},
    MetricInfo{"rejected_frames", scalar, bus, run_only, "",
               "frames rejected by the decoders (both nodes)"},
    MetricInfo{"rt_allocations", scalar, bus, run_only, "",
               "heap allocations in the RT loops after the warm-up (both nodes)"},
    MetricInfo{"overruns", scalar, bus, run_only, "", "RT loop overruns (both nodes)"},
    MetricInfo{"records_dropped", scalar, bus, run_only, "", "log records dropped (both nodes)"},
    MetricInfo{"response_p99_s", scalar, bus, run_only, "s",
               "controller IMU-in to command-out, 99th percentile"},
    MetricInfo{"response_max_s", scalar, bus, run_only, "s",
               "controller IMU-in to command-out, worst"},
    MetricInfo{"wake_p99_s", scalar, bus, run_only, "s", "controller wake-up latency, p99"},
};

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string catalogue_names() {
  std::string out;
  for (const MetricInfo& m : kCatalogue) out += (out.empty() ? "" : ", ") + std::string(m.name);
  return out;
}

Criterion read_criterion(YamlSource& src, const YAML::Node& node, const std::string& path) {
  MapReader m(src, node, path);
  Criterion c;
  const YAML::Mark mark = node.Mark();
  c.where = src.name() + (mark.is_null() ? "" : ":" + std::to_string(mark.line + 1));
  m.require({"metric"});
  m.get("metric", c.metric);
  const MetricInfo* info = find_metric(c.metric);
  if (info == nullptr) {
    src.fail(m.at("metric"), m.path_of("metric"),
             "unknown metric '" + c.metric + "' (allowed: " + catalogue_names() + ")");
  }
  if (m.has("axis")) {
    if (info->shape == MetricShape::scalar) {
      src.fail(m.at("axis"), m.path_of("axis"),
               "metric '" + c.metric + "' is one number, it has no axis (leave 'axis' out)");
    }
    m.get_enum("axis", c.axis,
               {{"x", CriterionAxis::x},
                {"y", CriterionAxis::y},
                {"z", CriterionAxis::z},
                {"all", CriterionAxis::all}});
  }
  if (m.has("over")) {
    m.get_enum("over", c.over,
               {{"settled", CriterionWindow::settled}, {"run", CriterionWindow::run}});
    const bool ok = info->windows == MetricWindows::settled_and_run ||
                    (info->windows == MetricWindows::settled_only &&
                     c.over == CriterionWindow::settled) ||
                    (info->windows == MetricWindows::run_only && c.over == CriterionWindow::run);
    if (!ok) {
      src.fail(m.at("over"), m.path_of("over"),
               "metric '" + c.metric + "' is only " +
                   (info->windows == MetricWindows::run_only ? "over the whole run (over: run)"
                                                             : "after the settling time "
                                                               "(over: settled)"));
    }
  } else if (info->windows == MetricWindows::run_only) {
    c.over = CriterionWindow::run;
  }
  const auto read_bound = [&](const char* key, std::optional<double>& out) {
    m.get(key, out);
    if (out && !std::isfinite(*out)) {
      src.fail(m.at(key), m.path_of(key),
               number_text(*out) + " is not allowed (allowed: a finite number)");
    }
  };
  read_bound("max", c.max);
  read_bound("min", c.min);
  if (!c.max && !c.min) {
    src.fail(node, path, "a criterion needs a threshold: 'max', 'min' or both");
  }
  if (c.max && c.min && *c.min > *c.max) {
    src.fail(m.at("min"), m.path_of("min"),
             "min " + number_text(*c.min) + " is above max " + number_text(*c.max));
  }
  m.get("claim", c.claim);
  m.get("name", c.name);
  if (m.has("name") && c.name.empty()) src.fail(m.at("name"), m.path_of("name"), "empty name");
  if (c.name.empty()) c.name = describe(c);
  m.finish();
  return c;
}

}  // namespace

std::span<const MetricInfo> metric_catalogue() noexcept {
  return kCatalogue;
}

const MetricInfo* find_metric(const std::string& name) noexcept {
  for (const MetricInfo& m : kCatalogue) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

const char* to_string(CriterionAxis a) noexcept {
  switch (a) {
    case CriterionAxis::x:
      return "x";
    case CriterionAxis::y:
      return "y";
    case CriterionAxis::z:
      return "z";
    case CriterionAxis::all:
      break;
  }
  return "all";
}

const char* to_string(CriterionWindow w) noexcept {
  return w == CriterionWindow::run ? "run" : "settled";
}

std::string describe(const Criterion& c) {
  const MetricInfo* info = find_metric(c.metric);
  std::string s = c.metric;
  if (info != nullptr && info->shape == MetricShape::per_axis) {
    s += std::string("[") + to_string(c.axis) + "]";
  }
  if (info != nullptr && info->windows == MetricWindows::settled_and_run) {
    s += c.over == CriterionWindow::run ? " (whole run)" : " (after settle)";
  }
  if (c.min) s += " >= " + number_text(*c.min);
  if (c.min && c.max) s += " and";
  if (c.max) s += " <= " + number_text(*c.max);
  return s;
}

std::vector<Criterion> read_criteria(MapReader& document) {
  std::vector<Criterion> out;
  const std::vector<YAML::Node> entries = document.sequence("expect");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string path = "expect[" + std::to_string(i) + "]";
    Criterion c = read_criterion(document.source(), entries[i], path);
    for (const Criterion& other : out) {
      if (other.name == c.name) {
        document.source().fail(entries[i], path,
                               "a second criterion named '" + c.name +
                                   "' (give each a different 'name')");
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace adrc::sim
