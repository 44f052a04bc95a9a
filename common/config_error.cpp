#include "common/config_error.hpp"

#include <cstdio>
#include <utility>

namespace adrc {

namespace {

std::string with_unit(const std::string& text, const std::string& unit) {
  return unit.empty() ? text : text + " " + unit;
}

}  // namespace

std::string field_path(const ConfigIssue& issue) {
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  std::string path = issue.field;
  if (issue.axis >= 0 && issue.axis < 3) path += std::string(".") + kAxis[issue.axis];
  return path;
}

std::string format(const ConfigIssue& issue) {
  std::string s = issue.owner;
  const auto part = [&s](const std::string& sep, const std::string& text) {
    s += (s.empty() ? "" : sep) + text;
  };
  const std::string path = field_path(issue);
  if (!path.empty()) part(": ", path);
  if (!issue.value.empty()) {
    part(" = ", with_unit(issue.value, issue.unit) + " " + issue.problem);
  } else if (!issue.problem.empty()) {
    part(": ", issue.problem);
  }
  if (!issue.allowed.empty()) part("; allowed: ", with_unit(issue.allowed, issue.unit));
  return s;
}

ConfigError::ConfigError(ConfigIssue issue)
    : std::invalid_argument(format(issue)), issue_(std::move(issue)) {}

std::string value_text(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", value);
  return buf;
}

std::string value_text(std::int64_t value) {
  return std::to_string(value);
}

void require_range(const std::string& owner, const std::string& field, std::int64_t value,
                   std::int64_t lo, std::int64_t hi) {
  if (value >= lo && value <= hi) return;
  throw ConfigError({owner, field, -1, value_text(value),
                     "[" + value_text(lo) + ", " + value_text(hi) + "]", ""});
}

void require_range(const std::string& owner, const std::string& field, double value, double lo,
                   double hi, const std::string& unit) {
  if (value >= lo && value <= hi) return;  // false for NaN
  throw ConfigError({owner, field, -1, value_text(value),
                     "[" + value_text(lo) + ", " + value_text(hi) + "]", unit});
}

}  // namespace adrc
