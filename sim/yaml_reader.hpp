// Strict reading of a YAML document into typed values, for the scenario loader (internal to sim/).
//
// Every value is read through a MapReader that knows its YAML path ("controller.law.m1_Nm[0]")
// and the file it came from, so that every error names file, line, path, the value and what was
// expected:
//   scenarios/x.yaml:12: controller.law.m1_Nm[0]: expected a number, got 'abc'
// A MapReader remembers the keys it was asked about; finish() rejects any other key (a typo, or a
// key that does not belong to the chosen kind) and duplicate keys. Quoted scalars are strings, so
// "5e-3" is not accepted where a number is expected. Not real-time: allocates, throws.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/config_error.hpp"

namespace adrc::sim {

// A scenario that cannot be used: the project's configuration error (common/config_error.hpp)
// with "file:line" as its owner and the YAML path as its field.
class ScenarioError : public ConfigError {
 public:
  using ConfigError::ConfigError;
  // "where: problem" for what is not about one value (a file that cannot be read, bad YAML).
  ScenarioError(const std::string& where, const std::string& problem)
      : ConfigError({where, "", -1, "", "", "", problem}) {}
};

// The document being read: its name for messages and the line of every path that was read.
class YamlSource {
 public:
  explicit YamlSource(std::string name) : name_(std::move(name)) {}
  const std::string& name() const noexcept { return name_; }

  // "name:line: path: problem" (line from `at`, 1-based; left out if unknown).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& problem) const;
  // The issue at the line of `at`; its field is the YAML path.
  [[noreturn]] void fail(const YAML::Node& at, ConfigIssue issue) const;
  // The issue at the line of the longest recorded prefix of its field (a YAML path), if any.
  [[noreturn]] void fail_at_path(ConfigIssue issue) const;
  void record(const std::string& path, const YAML::Node& node);

 private:
  std::string name_;
  std::map<std::string, YAML::Mark> marks_;
};

// Parses YAML text: a syntax error, or nesting deeper than the parser allows, becomes a
// ScenarioError "source_name:line: not valid YAML: ...".
YAML::Node load_yaml(const std::string& text, const std::string& source_name);

// The text of a regular file of at most max_bytes (a directory, a device or a bigger file is
// refused without reading it all); ScenarioError "path: cannot read the <what>: why".
std::string read_yaml_file(const std::string& path, std::uintmax_t max_bytes,
                           const std::string& what);

// "map", "sequence", "scalar 'text'", "null": what a node is, for messages.
std::string describe_node(const YAML::Node& node);

class MapReader {
 public:
  // `node` must be a map (a null node reads as an empty map). `path` is "" for the document.
  MapReader(YamlSource& source, const YAML::Node& node, std::string path);

  bool has(const char* key);  // present and not null; the key becomes known
  // The value node of `key` (undefined if absent); never adds the key.
  YAML::Node at(const char* key) const {
    const YAML::Node& n = node_;
    return n[key];
  }
  std::string path_of(const char* key) const;
  const std::string& path() const noexcept { return path_; }
  YamlSource& source() noexcept { return *source_; }
  const YAML::Node& node() const noexcept { return node_; }

  // Optional values: left unchanged when the key is absent (or null).
  void get(const char* key, double& out);
  void get(const char* key, Eigen::Vector3d& out);
  void get(const char* key, Eigen::Vector4d& out);
  // Three numbers (a diagonal) or three rows of three numbers.
  void get(const char* key, Eigen::Matrix3d& out);
  void get(const char* key, std::uint64_t& out);
  void get(const char* key, std::string& out);
  void get(const char* key, std::array<double, 4>& out);
  void get(const char* key, std::array<int, 4>& out);
  void get(const char* key, std::optional<double>& out);
  template <class T, std::size_t N>
  void get(const char* key, std::optional<std::array<T, N>>& out) {
    if (!has(key)) return;
    std::array<T, N> value{};
    get(key, value);
    out = value;
  }
  // A plain string out of a fixed set of names.
  template <class E>
  void get_enum(const char* key, E& out, std::initializer_list<std::pair<const char*, E>> names) {
    if (!has(key)) return;
    const std::string text = scalar_text(at(key), path_of(key));
    for (const auto& [name, value] : names) {
      if (text == name) {
        out = value;
        return;
      }
    }
    std::string allowed;
    for (const auto& n : names) allowed += std::string(allowed.empty() ? "" : ", ") + n.first;
    source_->fail(at(key), path_of(key), "'" + text + "' is not one of: " + allowed);
  }

  // Fails with "missing required key" unless every key is present.
  void require(std::initializer_list<const char*> keys);
  // A sub-map; an absent key gives an empty map.
  MapReader map(const char* key);
  // A sequence (absent: empty), one element node per entry.
  std::vector<YAML::Node> sequence(const char* key);

  // Rejects keys that were never asked about, and duplicate keys.
  void finish();

 private:
  std::string scalar_text(const YAML::Node& n, const std::string& path) const;
  double number(const YAML::Node& n, const std::string& path) const;
  std::int64_t integer(const YAML::Node& n, const std::string& path) const;
  template <int N>
  Eigen::Matrix<double, N, 1> numbers(const YAML::Node& n, const std::string& path) const;
  void know(const char* key);

  YamlSource* source_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::string> known_;
};

}  // namespace adrc::sim
