// Checks shared by the parameter structs of control/. Construction-time only.
//
// A check returns the first violation it finds (noexcept, no allocation, so that a run-time setter
// can reject a bad value without throwing); throw_violation() turns one into the project's
// configuration error (common/config_error.hpp) of a constructor, naming owner, field, axis,
// value and allowed range:
//   "EsoGains: l0_1_s3.z = -1 is out of range; allowed: > 0 and finite"
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "common/config_error.hpp"

namespace adrc::control {

struct Violation {
  const char* field = "";    // field name, as in the struct
  int axis = -1;             // 0, 1, 2 for x, y, z of a vector field; -1 for a scalar
  double value = 0.0;        // the offending value
  const char* allowed = "";  // allowed range, in words
  double bound = std::numeric_limits<double>::quiet_NaN();  // printed after `allowed` if not NaN
};

// The violation as a configuration issue of `owner` (the struct's name). Allocates; not RT-safe.
ConfigIssue to_issue(const char* owner, const Violation& v);

// Throws ConfigError(to_issue(owner, v)). Not RT-safe.
[[noreturn]] void throw_violation(const char* owner, const Violation& v);

// Throws if v holds a violation. Not RT-safe.
inline void throw_if(const char* owner, const std::optional<Violation>& v) {
  if (v) throw_violation(owner, *v);
}

// Finite and > 0. RT-safe.
inline std::optional<Violation> check_positive(const char* field, double v) noexcept {
  if (std::isfinite(v) && v > 0.0) return std::nullopt;
  return Violation{field, -1, v, "> 0 and finite"};
}

// Every component finite and > 0. RT-safe.
inline std::optional<Violation> check_positive(const char* field,
                                               const Eigen::Vector3d& v) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(v(i)) && v(i) > 0.0)) return Violation{field, i, v(i), "> 0 and finite"};
  }
  return std::nullopt;
}

// Finite and >= 0. RT-safe.
inline std::optional<Violation> check_non_negative(const char* field, double v) noexcept {
  if (std::isfinite(v) && v >= 0.0) return std::nullopt;
  return Violation{field, -1, v, ">= 0 and finite"};
}

// Every component finite and >= 0. RT-safe.
inline std::optional<Violation> check_non_negative(const char* field,
                                                   const Eigen::Vector3d& v) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(v(i)) && v(i) >= 0.0)) return Violation{field, i, v(i), ">= 0 and finite"};
  }
  return std::nullopt;
}

// Every component finite. RT-safe.
template <int N>
std::optional<Violation> check_finite(const char* field,
                                      const Eigen::Matrix<double, N, 1>& v) noexcept {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v(i))) return Violation{field, i, v(i), "finite"};
  }
  return std::nullopt;
}

// lo <= v <= hi (so also finite). RT-safe.
inline std::optional<Violation> check_in_range(const char* field, double v, double lo, double hi,
                                               const char* allowed) noexcept {
  if (v >= lo && v <= hi) return std::nullopt;
  return Violation{field, -1, v, allowed};
}

// Finite, with a norm within kQuatNormTolerance of 1 (it is then normalised by its user). RT-safe.
inline constexpr double kQuatNormTolerance = 0.1;
inline std::optional<Violation> check_unit_quaternion(const char* field,
                                                      const Eigen::Vector4d& q) noexcept {
  if (auto v = check_finite<4>(field, q)) return v;
  const double n = q.norm();
  if (std::abs(n - 1.0) <= kQuatNormTolerance) return std::nullopt;
  return Violation{field, -1, n, "a norm within 0.1 of 1; norm given"};
}

}  // namespace adrc::control
