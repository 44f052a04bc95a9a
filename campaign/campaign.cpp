#include "campaign/campaign.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/data_files.hpp"
#include "plant/random.hpp"
#include "sim/scenario.hpp"

namespace adrc::campaign {

namespace {

namespace fs = std::filesystem;
using sim::MapReader;
using sim::YamlSource;

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw sim::ScenarioError(path, "cannot open the " + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::optional<double> plain_number(const YAML::Node& n) {
  if (!n.IsScalar() || n.Tag() == "!") return std::nullopt;
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

double number_at(YamlSource& src, const YAML::Node& n, const std::string& path) {
  const auto v = plain_number(n);
  if (!v) src.fail(n, path, "expected a number, got " + sim::describe_node(n));
  if (!std::isfinite(*v)) src.fail(n, path, number_text(*v) + " is not allowed (a finite number)");
  return *v;
}

// [lo, hi]: two finite numbers, lo < hi (uniform) or lo <= hi integers.
void read_range(YamlSource& src, MapReader& m, const char* key, Parameter& p) {
  const YAML::Node n = m.at(key);
  const std::string path = m.path_of(key);
  if (!n.IsSequence() || n.size() != 2) {
    src.fail(n, path, "expected [lo, hi], got " + sim::describe_node(n));
  }
  p.lo = number_at(src, n[0], path + "[0]");
  p.hi = number_at(src, n[1], path + "[1]");
  if (p.kind == DrawKind::integers) {
    if (p.lo != std::floor(p.lo) || p.hi != std::floor(p.hi) || p.lo < 0 || p.hi > 9.0e15) {
      src.fail(n, path, "expected two integers in [0, 9e15]");
    }
    if (p.lo > p.hi) src.fail(n, path, "lo is above hi");
  } else if (!(p.lo < p.hi)) {
    src.fail(n, path, "lo must be below hi");
  }
}

void read_values(YamlSource& src, MapReader& m, const char* key, Parameter& p) {
  const YAML::Node n = m.at(key);
  const std::string path = m.path_of(key);
  if (!n.IsSequence() || n.size() == 0) {
    src.fail(n, path, "expected a non-empty sequence of values, got " + sim::describe_node(n));
  }
  bool all_numbers = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    p.values.push_back(flow_text(n[i]));
    const auto v = plain_number(n[i]);
    if (v && std::isfinite(*v)) {
      p.numbers.push_back(*v);
    } else {
      all_numbers = false;
    }
  }
  if (!all_numbers) p.numbers.clear();
}

Parameter read_parameter(YamlSource& src, const YAML::Node& node, const std::string& path) {
  MapReader m(src, node, path);
  Parameter p;
  m.require({"name", "path"});
  m.get("name", p.name);
  m.get("path", p.path);
  if (p.name.empty() || p.name.find_first_of(",\"\n") != std::string::npos) {
    src.fail(m.at("name"), m.path_of("name"), "a name without commas, quotes or newlines");
  }
  if (p.path.empty() || p.path.find('=') != std::string::npos) {
    src.fail(m.at("path"), m.path_of("path"), "a --set path (keys joined by '.', [i] entries)");
  }
  const std::pair<const char*, DrawKind> kinds[] = {{"grid", DrawKind::grid},
                                                    {"uniform", DrawKind::uniform},
                                                    {"integers", DrawKind::integers},
                                                    {"choice", DrawKind::choice}};
  int given = 0;
  for (const auto& [key, kind] : kinds) {
    if (!m.has(key)) continue;
    ++given;
    p.kind = kind;
    if (kind == DrawKind::grid || kind == DrawKind::choice) {
      read_values(src, m, key, p);
    } else {
      read_range(src, m, key, p);
    }
  }
  if (given != 1) {
    src.fail(node, path, "give exactly one of grid, uniform, integers, choice");
  }
  if (m.has("scale")) {
    const YAML::Node s = m.at("scale");
    if (s.IsSequence() && s.size() == 3) {
      for (std::size_t i = 0; i < 3; ++i) {
        p.scale.push_back(number_at(src, s[i], m.path_of("scale") + "[" + std::to_string(i) + "]"));
      }
    } else if (s.IsScalar()) {
      p.scale.push_back(number_at(src, s, m.path_of("scale")));
    } else {
      src.fail(s, m.path_of("scale"), "expected a number or [x, y, z]");
    }
    const bool numeric = p.kind == DrawKind::uniform || p.kind == DrawKind::integers ||
                         !p.numbers.empty();
    if (!numeric) src.fail(s, m.path_of("scale"), "scale needs numeric values");
  }
  m.finish();
  return p;
}

std::string fingerprint(const std::string& a, const std::string& b) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, 64 bits
  for (const std::string* s : {&a, &b}) {
    for (const char c : *s) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
    h ^= 0xff;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string scaled_text(const Parameter& p, double x) {
  if (p.scale.empty()) return number_text(x);
  if (p.scale.size() == 1) return number_text(p.scale[0] * x);
  return "[" + number_text(p.scale[0] * x) + ", " + number_text(p.scale[1] * x) + ", " +
         number_text(p.scale[2] * x) + "]";
}

}  // namespace

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::uint64_t CampaignSpec::num_points() const noexcept {
  std::uint64_t n = draws;
  for (const Parameter& p : parameters) {
    if (p.kind == DrawKind::grid) n *= p.values.size();
  }
  return n;
}

bool CampaignSpec::has_random() const noexcept {
  for (const Parameter& p : parameters) {
    if (p.kind != DrawKind::grid) return true;
  }
  return false;
}

Point make_point(const CampaignSpec& spec, std::uint64_t index) {
  Point pt;
  pt.index = index;
  pt.overrides = spec.sets;
  std::uint64_t grid_index = index / spec.draws;
  // The first grid parameter varies slowest: peel the last one first.
  std::vector<std::uint64_t> grid_pos(spec.parameters.size(), 0);
  for (std::size_t k = spec.parameters.size(); k-- > 0;) {
    const Parameter& p = spec.parameters[k];
    if (p.kind != DrawKind::grid) continue;
    grid_pos[k] = grid_index % p.values.size();
    grid_index /= p.values.size();
  }
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const Parameter& p = spec.parameters[k];
    const std::uint64_t bits =
        plant::splitmix64_at(plant::derive_seed(spec.seed, 1000 + k), index);
    std::string column, value;
    switch (p.kind) {
      case DrawKind::grid:
      case DrawKind::choice: {
        const std::uint64_t i = p.kind == DrawKind::grid ? grid_pos[k] : bits % p.values.size();
        if (!p.numbers.empty()) {
          column = number_text(p.numbers[i]);
          value = scaled_text(p, p.numbers[i]);
        } else {
          column = value = p.values[i];
        }
        break;
      }
      case DrawKind::uniform: {
        const double x = p.lo + (p.hi - p.lo) * plant::uniform_half_open(bits);
        column = number_text(x);
        value = scaled_text(p, x);
        break;
      }
      case DrawKind::integers: {
        const auto span = static_cast<std::uint64_t>(p.hi - p.lo) + 1;
        const double x = p.lo + static_cast<double>(bits % span);
        column = number_text(x);
        value = scaled_text(p, x);
        break;
      }
    }
    pt.values.push_back(column);
    pt.overrides.push_back(p.path + "=" + value);
  }
  return pt;
}

Shard parse_shard(const std::string& text) {
  Shard s;
  const std::size_t slash = text.find('/');
  const auto number = [&](const std::string& part, std::uint64_t& out) {
    const auto r = std::from_chars(part.data(), part.data() + part.size(), out);
    return r.ec == std::errc() && r.ptr == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string::npos || !number(text.substr(0, slash), s.k) ||
      !number(text.substr(slash + 1), s.n) || s.n == 0 || s.k == 0 || s.k > s.n) {
    throw std::invalid_argument("--shard '" + text + "': expected K/N with 1 <= K <= N");
  }
  return s;
}

CampaignSpec load_campaign(const std::string& given) {
  // "paper-robustness" or "scenarios/campaigns/paper-robustness.yaml" from any folder.
  const std::string path = find_data_file(given, "scenarios/campaigns", ".yaml");
  CampaignSpec spec;
  spec.file = path;
  const std::string text = read_text(path, "campaign file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw sim::ScenarioError(path + ":" + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  YamlSource src(path);
  MapReader doc(src, root, "");
  doc.require({"name", "scenario", "parameters"});
  doc.get("name", spec.name);
  doc.get("description", spec.description);
  std::string scenario;
  doc.get("scenario", scenario);
  const fs::path base = fs::path(path).parent_path();
  spec.scenario_file = fs::path(scenario).is_absolute() ? scenario : (base / scenario).string();
  for (const YAML::Node& n : doc.sequence("set")) {
    if (!n.IsScalar()) src.fail(n, "set", "expected PATH=VALUE text, got " + sim::describe_node(n));
    spec.sets.push_back(n.Scalar());
  }
  doc.get("seed", spec.seed);
  const bool draws_given = doc.has("draws");
  doc.get("draws", spec.draws);
  const std::vector<YAML::Node> params = doc.sequence("parameters");
  if (params.empty()) src.fail(doc.at("parameters"), "parameters", "at least one parameter");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string p_path = "parameters[" + std::to_string(i) + "]";
    Parameter p = read_parameter(src, params[i], p_path);
    for (const Parameter& q : spec.parameters) {
      if (q.name == p.name) src.fail(params[i], p_path, "a second parameter named '" + p.name + "'");
    }
    spec.parameters.push_back(std::move(p));
  }
  if (spec.has_random() && !draws_given) {
    src.fail(root, "", "random parameters need 'draws' (points per grid point)");
  }
  if (spec.draws == 0 || spec.draws > 1'000'000) {
    src.fail(doc.at("draws"), "draws", std::to_string(spec.draws) + " is out of range "
                                                                     "(allowed: [1, 1000000])");
  }
  if (!spec.has_random() && spec.draws != 1) {
    src.fail(doc.at("draws"), "draws", "draws without a random parameter would repeat each point");
  }
  // The campaign's criteria replace the scenario's: checked here with this file's lines.
  if (doc.has("expect")) {
    sim::read_criteria(doc);
    spec.sets.push_back("expect=" + flow_text(doc.at("expect")));
  }
  MapReader plot = doc.map("plot");
  plot.get("x", spec.plot.x);
  plot.get("y", spec.plot.y);
  plot.get("metric", spec.plot.metric);
  plot.finish();
  const auto is_param = [&](const std::string& name) {
    for (const Parameter& p : spec.parameters) {
      if (p.name == name) return true;
    }
    return false;
  };
  if (spec.plot.x.empty()) spec.plot.x = spec.parameters[0].name;
  if (spec.plot.y.empty() && spec.parameters.size() > 1) spec.plot.y = spec.parameters[1].name;
  for (const auto& [key, name] : {std::pair<const char*, const std::string&>{"x", spec.plot.x},
                                   std::pair<const char*, const std::string&>{"y", spec.plot.y}}) {
    if (!name.empty() && !is_param(name)) {
      src.fail(plot.at(key), std::string("plot.") + key, "'" + name + "' is not a parameter");
    }
  }
  if (spec.plot.metric.empty()) spec.plot.metric = "q_err_v.max";
  const sim::MetricInfo* info = sim::find_metric(spec.plot.metric);
  if (info == nullptr || info->source != sim::MetricSource::offline) {
    src.fail(plot.at("metric"), "plot.metric",
             "'" + spec.plot.metric + "' is not an offline metric of the catalogue "
                                      "(docs/scenarios.md, \"expect\")");
  }
  doc.finish();

  spec.scenario_text = read_text(spec.scenario_file, "scenario file (campaign key 'scenario')");
  spec.fingerprint = fingerprint(text, spec.scenario_text);
  if (spec.num_points() > 10'000'000) {
    src.fail(root, "", std::to_string(spec.num_points()) + " points is too many (at most 1e7)");
  }
  // A mistake common to every point (a path that is not there, a bad fixed value) is an error of
  // the campaign, not of its points: point 0 must load.
  try {
    sim::parse_scenario(spec.scenario_text, spec.scenario_file, make_point(spec, 0).overrides);
  } catch (const sim::ScenarioError& e) {
    throw sim::ScenarioError(path, std::string("point 0 does not load: ") + e.what());
  }
  return spec;
}

}  // namespace adrc::campaign
