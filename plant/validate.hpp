// Configuration checks shared by the plant's constructors. Not real-time: they throw the project's
// ConfigError (common/config_error.hpp), owner "PlantConfig", naming the field as a path below the
// plant's configuration ("imu.gyro.rate_hz"), the value and the allowed range.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "common/config_error.hpp"

namespace adrc::plant::validate {

[[noreturn]] void fail(std::string_view field, std::string_view value, std::string_view allowed);

// value in [lo, hi] (closed; use +-infinity for a one-sided range).
void in_range(std::string_view field, double value, double lo, double hi);
// value > 0 and finite.
void positive(std::string_view field, double value);
// value >= 0 and finite.
void non_negative(std::string_view field, double value);
// every component finite.
void finite(std::string_view field, const Eigen::Vector3d& v);
// every component >= 0 and finite.
void non_negative(std::string_view field, const Eigen::Vector3d& v);
// symmetric (to 1e-12 relative) and positive definite; positive semi-definite if allow_zero.
void symmetric_positive(std::string_view field, const Eigen::Matrix3d& m, bool allow_zero);

std::string to_string(double value);
std::string to_string(const Eigen::Vector3d& v);

}  // namespace adrc::plant::validate
