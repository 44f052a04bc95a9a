// The one error type for configuration that cannot be used: a constructor's parameter, a scenario
// value, a program's option. It keeps what was wrong as fields (owner, field, axis, value, what is
// allowed, unit), so that a caller that knows more re-frames it without parsing a message (the
// scenario loader puts file, line and YAML path in front), and it is formatted in one place:
//
//   "EsoGains: l0_1_s3.z = -1 is out of range; allowed: > 0"
//   "FailsafeConfig: max_invalid_in_row = 0 is out of range; allowed: [1, 1000000]"
//   "scenarios/x.yaml:7: duration_s = 0 s is out of range; allowed: (0, 86400] s"
//
// Construction and start-up only: everything here allocates and throws (not RT-safe). A check
// that must run on a real-time path returns a status instead (control/param_checks.hpp).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace adrc {

struct ConfigIssue {
  std::string owner;    // who checked: a type ("EsoGains"), a program option, "file:line"
  std::string field;    // the field as its owner names it ("l0_1_s3", "imu.gyro.rate_hz")
  int axis = -1;        // x, y, z (0, 1, 2) of a vector field; -1 for a scalar
  std::string value;    // the value given, as text ("" when there is none, e.g. a missing key)
  std::string allowed;  // what is allowed, in words or as a range ("> 0", "[1, 127]")
  std::string unit;     // of the value and the range, "" for none ("s", "Hz")
  std::string problem = "is out of range";  // what is wrong with the value
};

// "owner: field[.axis] = value [unit] problem; allowed: allowed [unit]" (parts left out when
// empty).
std::string format(const ConfigIssue& issue);
// "field[.axis]": the field as a path below its owner.
std::string field_path(const ConfigIssue& issue);

class ConfigError : public std::invalid_argument {
 public:
  explicit ConfigError(ConfigIssue issue);
  const ConfigIssue& issue() const noexcept { return issue_; }

 private:
  ConfigIssue issue_;
};

// Numbers as the messages print them: integers exactly, doubles with up to 6 significant digits
// (%g; "nan", "inf").
std::string value_text(double value);
std::string value_text(std::int64_t value);

// lo <= value <= hi, or throws ConfigError naming owner, field and "[lo, hi]".
void require_range(const std::string& owner, const std::string& field, std::int64_t value,
                   std::int64_t lo, std::int64_t hi);
// finite and lo <= value <= hi, or throws ConfigError with "[lo, hi] unit".
void require_range(const std::string& owner, const std::string& field, double value, double lo,
                   double hi, const std::string& unit);

}  // namespace adrc
