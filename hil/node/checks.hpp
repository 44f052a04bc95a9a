// Configuration checks shared by hil/'s config structs. Construction time only (not RT-safe):
// they throw std::invalid_argument naming the owner, the field, the value and the allowed range:
//   "FailsafeConfig: max_invalid_in_row = 0 is outside [1, 1000000]"
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace adrc::hil {

// lo <= value <= hi for integers.
inline void require_range(const char* owner, const char* field, std::int64_t value, std::int64_t lo,
                          std::int64_t hi) {
  if (value >= lo && value <= hi) return;
  throw std::invalid_argument(std::string(owner) + ": " + field + " = " + std::to_string(value) +
                              " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                              "]");
}

// lo <= value <= hi and finite, for doubles; `unit` is appended to the numbers ("s", "Hz").
inline void require_range(const char* owner, const char* field, double value, double lo, double hi,
                          const char* unit) {
  if (std::isfinite(value) && value >= lo && value <= hi) return;
  const auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  throw std::invalid_argument(std::string(owner) + ": " + field + " = " + num(value) + " " + unit +
                              " is outside [" + num(lo) + ", " + num(hi) + "] " + unit);
}

}  // namespace adrc::hil
