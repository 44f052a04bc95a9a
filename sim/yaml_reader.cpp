#include "sim/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace adrc::sim {

namespace {

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
bool valid_utf8(std::string_view s) noexcept {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
      cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return false;
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// Levenshtein distance, for "did you mean" (keys are short).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// A name close enough to `key` to be its typo: at most 2 edits, and fewer than half its length.
bool looks_like_typo(const std::string& key, const std::string& name) {
  const std::size_t d = edit_distance(key, name);
  return d > 0 && d <= 2 && 2 * d < std::max(key.size(), name.size());
}

std::string location(const std::string& name, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return name;
  return name + ":" + std::to_string(mark.line + 1);
}

}  // namespace

void YamlSource::fail(const YAML::Node& at, const std::string& path,
                      const std::string& problem) const {
  fail(at, ConfigIssue{"", path, -1, "", "", "", problem});
}

void YamlSource::fail(const YAML::Node& at, ConfigIssue issue) const {
  issue.owner = location(name_, at.IsDefined() ? at.Mark() : YAML::Mark::null_mark());
  throw ScenarioError(std::move(issue));
}

void YamlSource::fail_at_path(ConfigIssue issue) const {
  // The longest recorded prefix that ends at a path boundary ('.' or '[').
  YAML::Mark mark = YAML::Mark::null_mark();
  for (std::string p = issue.field; !p.empty();) {
    if (const auto it = marks_.find(p); it != marks_.end()) {
      mark = it->second;
      break;
    }
    const std::size_t cut = p.find_last_of(".[");
    p = cut == std::string::npos ? std::string() : p.substr(0, cut);
  }
  issue.owner = location(name_, mark);
  throw ScenarioError(std::move(issue));
}

void YamlSource::record(const std::string& path, const YAML::Node& node) {
  if (node.IsDefined()) marks_.emplace(path, node.Mark());
}

std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

MapReader::MapReader(YamlSource& source, const YAML::Node& node, std::string path)
    // An absent key (an invalid node in yaml-cpp, which no call may touch) or a null reads as {}.
    : source_(&source),
      node_(node.IsDefined() && !node.IsNull() ? node : YAML::Node(YAML::NodeType::Map)),
      path_(std::move(path)) {
  if (!node_.IsMap()) {
    source_->fail(node, path_, "expected a map of keys, got " + describe_node(node));
  }
  if (!path_.empty()) source_->record(path_, node);
}

std::string MapReader::path_of(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

void MapReader::know(const char* key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
}

bool MapReader::has(const char* key) {
  know(key);
  const YAML::Node n = at(key);
  if (!n.IsDefined() || n.IsNull()) return false;
  // The line of the key (a block map or sequence value starts on the next line).
  for (const auto& kv : node_) {
    if (kv.first.IsScalar() && kv.first.Scalar() == key) {
      source_->record(path_of(key), kv.first);
      break;
    }
  }
  return true;
}

std::string MapReader::scalar_text(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) source_->fail(n, path, "expected a single value, got " + describe_node(n));
  // Names and texts end up in JSON summaries, which take UTF-8 only.
  if (!valid_utf8(n.Scalar())) source_->fail(n, path, "expected UTF-8 text, got other bytes");
  return n.Scalar();
}

double MapReader::number(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) source_->fail(n, path, "expected a number, got " + describe_node(n));
  if (n.Tag() == "!") {
    source_->fail(n, path, "expected a number, got the quoted string '" + n.Scalar() + "'");
  }
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    source_->fail(n, path, "expected a number, got '" + n.Scalar() + "'");
  }
}

std::int64_t MapReader::integer(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar() || n.Tag() == "!") {
    source_->fail(n, path, "expected an integer, got " + describe_node(n));
  }
  const std::string& s = n.Scalar();
  std::int64_t value = 0;
  const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size()) {
    source_->fail(n, path, "expected an integer, got '" + s + "'");
  }
  return value;
}

template <int N>
Eigen::Matrix<double, N, 1> MapReader::numbers(const YAML::Node& n, const std::string& path) const {
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
    source_->fail(n, path,
                  "expected a sequence of " + std::to_string(N) + " numbers, got " +
                      (n.IsSequence() ? std::to_string(n.size()) + " entries" : describe_node(n)));
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    v(i) = number(n[static_cast<std::size_t>(i)], index_path(path, static_cast<std::size_t>(i)));
  }
  return v;
}

void MapReader::get(const char* key, double& out) {
  if (has(key)) out = number(at(key), path_of(key));
}

void MapReader::get(const char* key, std::optional<double>& out) {
  if (has(key)) out = number(at(key), path_of(key));
}

void MapReader::get(const char* key, Eigen::Vector3d& out) {
  if (has(key)) out = numbers<3>(at(key), path_of(key));
}

void MapReader::get(const char* key, Eigen::Vector4d& out) {
  if (has(key)) out = numbers<4>(at(key), path_of(key));
}

void MapReader::get(const char* key, std::array<double, 4>& out) {
  if (!has(key)) return;
  const Eigen::Vector4d v = numbers<4>(at(key), path_of(key));
  for (int i = 0; i < 4; ++i) out[static_cast<std::size_t>(i)] = v(i);
}

void MapReader::get(const char* key, std::array<int, 4>& out) {
  if (!has(key)) return;
  const YAML::Node n = at(key);
  const std::string path = path_of(key);
  if (!n.IsSequence() || n.size() != 4) {
    source_->fail(n, path,
                  "expected a sequence of 4 integers, got " +
                      (n.IsSequence() ? std::to_string(n.size()) + " entries" : describe_node(n)));
  }
  for (std::size_t i = 0; i < 4; ++i) {
    const std::int64_t v = integer(n[i], index_path(path, i));
    if (v < -1'000'000 || v > 1'000'000) {
      source_->fail(n[i], index_path(path, i),
                    std::to_string(v) + " is out of range (allowed: [-1000000, 1000000])");
    }
    out[i] = static_cast<int>(v);
  }
}

void MapReader::get(const char* key, Eigen::Matrix3d& out) {
  if (!has(key)) return;
  const YAML::Node n = at(key);
  const std::string path = path_of(key);
  if (n.IsSequence() && n.size() == 3 && n[0].IsScalar()) {
    out = numbers<3>(n, path).asDiagonal();
    return;
  }
  if (!n.IsSequence() || n.size() != 3) {
    source_->fail(n, path,
                  "expected 3 numbers (a diagonal) or 3 rows of 3 numbers, got " +
                      (n.IsSequence() ? std::to_string(n.size()) + " entries" : describe_node(n)));
  }
  for (std::size_t r = 0; r < 3; ++r) {
    out.row(static_cast<int>(r)) = numbers<3>(n[r], index_path(path, r)).transpose();
  }
}

void MapReader::get(const char* key, std::uint64_t& out) {
  if (!has(key)) return;
  const std::int64_t v = integer(at(key), path_of(key));
  if (v < 0) source_->fail(at(key), {"", path_of(key), -1, std::to_string(v), ">= 0", ""});
  out = static_cast<std::uint64_t>(v);
}

void MapReader::get(const char* key, std::string& out) {
  if (has(key)) out = scalar_text(at(key), path_of(key));
}

void MapReader::require(std::initializer_list<const char*> keys) {
  for (const char* key : keys) {
    if (has(key)) continue;
    std::string what = std::string("missing required key '") + key + "'";
    if (node_.IsMap()) {
      for (const auto& kv : node_) {
        if (kv.first.IsScalar() && looks_like_typo(key, kv.first.Scalar())) {
          what += "; unknown key '" + kv.first.Scalar() + "' (did you mean '" + key + "'?)";
          source_->fail(kv.first, path_, what);
        }
      }
    }
    if (path_.empty()) source_->fail(node_, "", what);
    source_->fail_at_path({"", path_, -1, "", "", "", what});
  }
}

MapReader MapReader::map(const char* key) {
  has(key);
  return MapReader(*source_, at(key), path_of(key));
}

std::vector<YAML::Node> MapReader::sequence(const char* key) {
  std::vector<YAML::Node> out;
  if (!has(key)) return out;
  const YAML::Node n = at(key);
  if (!n.IsSequence()) {
    source_->fail(n, path_of(key),
                  "expected a sequence (a list of entries), got " + describe_node(n));
  }
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i]);
  return out;
}

void MapReader::finish() {
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const YAML::Node& k = kv.first;
    if (!k.IsScalar())
      source_->fail(k, path_, "a key must be a plain name, got " + describe_node(k));
    const std::string key = k.Scalar();
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      source_->fail(k, path_, "duplicate key '" + key + "'");
    }
    seen.push_back(key);
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      std::string allowed;
      std::string guess;
      for (const auto& a : known_) {
        allowed += (allowed.empty() ? "" : ", ") + a;
        if (guess.empty() && looks_like_typo(a, key)) guess = a;
      }
      source_->fail(k, path_,
                    "unknown key '" + key + "'" +
                        (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)") +
                        " (allowed here: " + (allowed.empty() ? std::string("none") : allowed) +
                        ")");
    }
  }
}

YAML::Node load_yaml(const std::string& text, const std::string& source_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(source_name + ":" + std::to_string(e.mark.line + 1),
                        "not valid YAML: nested more than " + std::to_string(e.depth() - 1) +
                            " levels deep");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name + ":" + std::to_string(e.mark.line + 1),
                        "not valid YAML: " + e.msg);
  }
}

std::string read_yaml_file(const std::string& path, std::uintmax_t max_bytes,
                           const std::string& what) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) {
    throw ScenarioError(path, "cannot read the " + what + ": " + why);
  };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail("no such file");
  if (fs::is_directory(st)) fail("it is a directory");
  if (!fs::is_regular_file(st)) fail("not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(ec.message());
  if (size > max_bytes) {
    fail(std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
         " allowed");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open it");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace adrc::sim
