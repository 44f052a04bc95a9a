#include "control/param_checks.hpp"

#include <cmath>

namespace adrc::control {

ConfigIssue to_issue(const char* owner, const Violation& v) {
  std::string allowed = v.allowed;
  if (!std::isnan(v.bound)) allowed += " " + value_text(v.bound);
  return ConfigIssue{owner, v.field, v.axis, value_text(v.value), allowed, ""};
}

void throw_violation(const char* owner, const Violation& v) {
  throw ConfigError(to_issue(owner, v));
}

}  // namespace adrc::control
