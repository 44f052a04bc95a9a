#include "campaign/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/criteria.hpp"
#include "verdict/evaluate.hpp"

namespace adrc::campaign {

namespace {

namespace fs = std::filesystem;

constexpr int kFixedLeading = 1;  // index
constexpr const char* kAxes[] = {"x", "y", "z"};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": write failed");
  }
  fs::rename(tmp, path);
}

double parse_number(const std::string& s) {
  if (s.empty() || s == "nan") return std::nan("");
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    return used == s.size() ? v : std::nan("");
  } catch (const std::exception&) {
    return std::nan("");
  }
}

std::vector<std::string> parameter_names(const Table& t) {
  std::vector<std::string> out;
  for (const auto& p : t.manifest.value("parameters", Json::array())) out.push_back(p.get<std::string>());
  return out;
}

Json parameters_of(const Table& t, const Row& row) {
  Json j = Json::object();
  const std::vector<std::string> names = parameter_names(t);
  for (std::size_t k = 0; k < names.size(); ++k) {
    j[names[k]] = row[static_cast<std::size_t>(kFixedLeading) + k];
  }
  return j;
}

std::string parameters_text(const Json& params) {
  std::string s;
  for (const auto& [k, v] : params.items()) {
    s += (s.empty() ? "" : " ") + k + "=" + v.get<std::string>();
  }
  return s;
}

std::string cell(const Table& t, const Row& row, const char* name) {
  const int c = column_of(t.header, name);
  return c < 0 ? std::string() : row[static_cast<std::size_t>(c)];
}

}  // namespace

int column_of(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

std::vector<std::string> metric_columns() {
  std::vector<std::string> out;
  for (const sim::MetricInfo& m : sim::metric_catalogue()) {
    if (m.source != sim::MetricSource::offline) continue;
    if (m.shape == sim::MetricShape::scalar) {
      out.emplace_back(m.name);
    } else {
      for (const char* a : kAxes) out.push_back(std::string(m.name) + "." + a);
    }
  }
  return out;
}

std::vector<std::string> table_header(const CampaignSpec& spec) {
  std::vector<std::string> h{"index"};
  for (const Parameter& p : spec.parameters) h.push_back(p.name);
  h.emplace_back("verdict");
  h.emplace_back("failed_criteria");
  for (const std::string& m : metric_columns()) h.push_back(m);
  h.emplace_back("error");
  return h;
}

Json manifest(const CampaignSpec& spec, const Shard& shard) {
  Json j;
  j["campaign"] = spec.name;
  j["description"] = spec.description;
  j["file"] = fs::path(spec.file).filename().string();
  j["scenario"] = fs::path(spec.scenario_file).filename().string();
  j["fingerprint"] = spec.fingerprint;
  j["points"] = spec.num_points();
  j["shard"] = shard.text();
  Json params = Json::array();
  for (const Parameter& p : spec.parameters) params.push_back(p.name);
  j["parameters"] = params;
  j["plot"] = Json{{"x", spec.plot.x}, {"y", spec.plot.y}, {"metric", spec.plot.metric}};
  return j;
}

Row make_row(const Point& point, const std::string& verdict, const std::string& failed,
             const Json& metrics, const std::string& error) {
  Row r{std::to_string(point.index)};
  for (const std::string& v : point.values) r.push_back(v);
  r.push_back(verdict);
  r.push_back(failed);
  for (const sim::MetricInfo& m : sim::metric_catalogue()) {
    if (m.source != sim::MetricSource::offline) continue;
    const Json* node = metrics.is_object() ? verdict::json_at_path(metrics, m.name) : nullptr;
    // A number as is, NaN (null in metrics.json) as "nan"; "" when the point did not run.
    const auto text = [](const Json* n) {
      return n->is_number() ? number_text(n->get<double>()) : std::string("nan");
    };
    if (m.shape == sim::MetricShape::scalar) {
      r.push_back(node == nullptr ? "" : text(node));
    } else {
      for (std::size_t i = 0; i < 3; ++i) {
        const bool ok = node != nullptr && node->is_array() && node->size() == 3;
        r.push_back(ok ? text(&(*node)[i]) : "");
      }
    }
  }
  r.push_back(error);
  return r;
}

double worst_of_metric(const Table& t, const Row& row, const std::string& metric) {
  double worst = -INFINITY;
  bool any = false;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    const bool match = h == metric || (h.size() == metric.size() + 2 &&
                                       h.compare(0, metric.size() + 1, metric + ".") == 0);
    if (!match || row[c].empty()) continue;
    any = true;
    const double v = parse_number(row[c]);
    if (std::isnan(v)) return v;
    worst = std::max(worst, v);
  }
  return any ? worst : std::nan("");
}

Json summary_json(const Table& t) {
  Json j;
  j["campaign"] = t.manifest.value("campaign", "");
  j["scenario"] = t.manifest.value("scenario", "");
  j["shard"] = t.manifest.value("shard", "1/1");
  std::size_t passed = 0, failed = 0, incomplete = 0, errors = 0;
  Json failures = Json::array();
  for (const Row& row : t.rows) {
    const std::string v = cell(t, row, "verdict");
    if (v == "pass") {
      ++passed;
      continue;
    }
    (v == "fail" ? failed : v == "incomplete" ? incomplete : errors)++;
    failures.push_back(Json{{"index", std::stoull(row[0])},
                            {"parameters", parameters_of(t, row)},
                            {"verdict", v},
                            {"failed_criteria", cell(t, row, "failed_criteria")},
                            {"error", cell(t, row, "error")}});
  }
  j["points"] = t.rows.size();
  j["passed"] = passed;
  j["failed"] = failed;
  j["incomplete"] = incomplete;
  j["errors"] = errors;
  j["pass_rate"] = t.rows.empty() ? 0.0 : static_cast<double>(passed) / t.rows.size();
  Json worst = Json::object();
  for (const std::string& col : metric_columns()) {
    if (col == "samples" || col == "samples_after_settle") continue;
    const int c = column_of(t.header, col);
    if (c < 0) continue;
    const Row* at = nullptr;
    double value = -INFINITY;
    for (const Row& row : t.rows) {
      const std::string& s = row[static_cast<std::size_t>(c)];
      if (s.empty()) continue;  // the point did not run
      const double v = parse_number(s);
      if (at == nullptr || std::isnan(v) || v > value) {
        at = &row;
        value = v;
        if (std::isnan(v)) break;  // NaN (a diverged run) is the worst there is
      }
    }
    if (at == nullptr) continue;
    worst[col] = Json{{"value", std::isnan(value) ? Json() : Json(value)},
                      {"index", std::stoull((*at)[0])},
                      {"parameters", parameters_of(t, *at)}};
  }
  j["worst"] = worst;
  j["failures"] = failures;
  return j;
}

std::string summary_text(const Table& t, const Json& s) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line,
                "campaign %s (scenario %s, shard %s): %zu points, %zu passed, %zu failed, "
                "%zu incomplete, %zu errors: pass rate %.1f %%\n",
                s["campaign"].get<std::string>().c_str(), s["scenario"].get<std::string>().c_str(),
                s["shard"].get<std::string>().c_str(), s["points"].get<std::size_t>(),
                s["passed"].get<std::size_t>(), s["failed"].get<std::size_t>(),
                s["incomplete"].get<std::size_t>(), s["errors"].get<std::size_t>(),
                100.0 * s["pass_rate"].get<double>());
  out += line;
  (void)t;
  out += "worst case of each metric:\n";
  for (const auto& [col, w] : s["worst"].items()) {
    const std::string value = w["value"].is_null() ? "NaN" : [&] {
      char b[32];
      std::snprintf(b, sizeof b, "%.4g", w["value"].get<double>());
      return std::string(b);
    }();
    std::snprintf(line, sizeof line, "  %-30s %10s  at #%llu %s\n", col.c_str(), value.c_str(),
                  static_cast<unsigned long long>(w["index"].get<std::uint64_t>()),
                  parameters_text(w["parameters"]).c_str());
    out += line;
  }
  if (!s["failures"].empty()) out += "points that did not pass:\n";
  for (const auto& f : s["failures"]) {
    const std::string why = f["error"].get<std::string>().empty()
                                ? f["failed_criteria"].get<std::string>()
                                : f["error"].get<std::string>();
    out += "  #" + std::to_string(f["index"].get<std::uint64_t>()) + " " +
           parameters_text(f["parameters"]) + ": " + f["verdict"].get<std::string>() +
           (why.empty() ? "" : ": " + why) + "\n";
  }
  return out;
}

std::string csv_line(const Row& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) out += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      out += c;
      continue;
    }
    out += '"';
    for (const char ch : c) {
      if (ch == '"') out += '"';
      out += ch;
    }
    out += '"';
  }
  out += '\n';
  return out;
}

std::vector<Row> parse_csv(const std::string& text) {
  std::vector<Row> rows;
  Row row;
  std::string cell_text;
  bool quoted = false, in_cell = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell_text += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell_text += c;
      }
      continue;
    }
    if (c == '"') {
      quoted = true;
      in_cell = true;
    } else if (c == ',') {
      row.push_back(cell_text);
      cell_text.clear();
      in_cell = true;
    } else if (c == '\n') {
      row.push_back(cell_text);
      rows.push_back(row);
      row.clear();
      cell_text.clear();
      in_cell = false;
    } else {
      cell_text += c;
      in_cell = true;
    }
  }
  if (quoted) throw std::runtime_error("CSV: an unclosed quote");
  if (in_cell || !row.empty()) {
    row.push_back(cell_text);
    rows.push_back(row);
  }
  return rows;
}

void write_table(const std::string& dir, const Table& t) {
  fs::create_directories(dir);
  std::string csv = csv_line(t.header);
  for (const Row& r : t.rows) csv += csv_line(r);
  write_file(fs::path(dir) / "campaign.csv", csv);
  write_file(fs::path(dir) / "campaign.json", t.manifest.dump(2) + "\n");
  const Json s = summary_json(t);
  write_file(fs::path(dir) / "summary.json", s.dump(2) + "\n");
  write_file(fs::path(dir) / "summary.txt", summary_text(t, s));
}

Table read_table(const std::string& dir) {
  Table t;
  const fs::path m = fs::path(dir) / "campaign.json";
  try {
    t.manifest = Json::parse(read_file(m));
  } catch (const Json::exception& e) {
    throw std::runtime_error(m.string() + ": not valid JSON: " + e.what());
  }
  const fs::path csv = fs::path(dir) / "campaign.csv";
  std::vector<Row> rows = parse_csv(read_file(csv));
  if (rows.empty()) throw std::runtime_error(csv.string() + ": empty (no header)");
  t.header = rows.front();
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() != t.header.size()) {
      throw std::runtime_error(csv.string() + ": row " + std::to_string(i) + " has " +
                               std::to_string(rows[i].size()) + " cells, the header " +
                               std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(rows[i]));
  }
  return t;
}

Table merge_tables(const std::vector<Table>& shards, const std::vector<std::string>& names) {
  if (shards.empty()) throw std::runtime_error("merge: no shard folders given");
  const Table& first = shards.front();
  const std::string fp = first.manifest.value("fingerprint", "");
  const Shard s0 = parse_shard(first.manifest.value("shard", "1/1"));
  std::vector<int> seen(s0.n, -1);
  Table out;
  out.manifest = first.manifest;
  out.manifest["shard"] = "1/1";
  out.header = first.header;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const Table& t = shards[i];
    if (t.manifest.value("fingerprint", "") != fp) {
      throw std::runtime_error("merge: " + names[i] + " is of another campaign or scenario "
                               "(fingerprint " + t.manifest.value("fingerprint", "?") + ", " +
                               names[0] + " has " + fp + ")");
    }
    if (t.header != first.header) {
      throw std::runtime_error("merge: " + names[i] + " has other columns than " + names[0]);
    }
    const Shard s = parse_shard(t.manifest.value("shard", "1/1"));
    if (s.n != s0.n) {
      throw std::runtime_error("merge: " + names[i] + " is shard " + s.text() + ", " + names[0] +
                               " of " + std::to_string(s0.n));
    }
    if (seen[s.k - 1] >= 0) {
      throw std::runtime_error("merge: shard " + s.text() + " given twice (" +
                               names[static_cast<std::size_t>(seen[s.k - 1])] + ", " + names[i] +
                               ")");
    }
    seen[s.k - 1] = static_cast<int>(i);
    for (const Row& r : t.rows) {
      if (!s.contains(std::stoull(r[0]))) {
        throw std::runtime_error("merge: " + names[i] + " has point " + r[0] +
                                 ", which is not in shard " + s.text());
      }
      out.rows.push_back(r);
    }
  }
  for (std::uint64_t k = 0; k < s0.n; ++k) {
    if (seen[k] < 0) {
      throw std::runtime_error("merge: shard " + std::to_string(k + 1) + "/" +
                               std::to_string(s0.n) + " is missing");
    }
  }
  std::sort(out.rows.begin(), out.rows.end(), [](const Row& a, const Row& b) {
    return std::stoull(a[0]) < std::stoull(b[0]);
  });
  const std::uint64_t points = out.manifest.value("points", std::uint64_t{0});
  for (std::size_t i = 0; i < out.rows.size(); ++i) {
    if (std::stoull(out.rows[i][0]) != i) {
      throw std::runtime_error("merge: point " + std::to_string(i) +
                               " is missing or twice (a shard did not finish?)");
    }
  }
  if (out.rows.size() != points) {
    throw std::runtime_error("merge: " + std::to_string(out.rows.size()) + " points of " +
                             std::to_string(points) + " (a shard did not finish?)");
  }
  return out;
}

}  // namespace adrc::campaign
