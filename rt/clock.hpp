// CLOCK_MONOTONIC helpers. Every time in rt/ is a signed 64-bit count of nanoseconds of
// CLOCK_MONOTONIC (`*_ns`), which does not jump with NTP or settimeofday; it wraps after 292 years.
// All functions are noexcept and RT-safe (clock_gettime goes through the vDSO: no system call).
#pragma once

#include <cstdint>
#include <ctime>

#include "common/monotonic_clock.hpp"

namespace adrc::rt {

inline constexpr std::int64_t kNsPerUs = 1'000;
inline constexpr std::int64_t kNsPerMs = 1'000'000;
inline constexpr std::int64_t kNsPerSec = 1'000'000'000;

// Now on CLOCK_MONOTONIC [ns] (common/monotonic_clock.hpp: one clock for every layer). RT-safe.
using ::adrc::monotonic_now_ns;

// timespec <-> ns. For t_ns < 0 the result has tv_nsec in [0, 1e9) as POSIX requires. RT-safe.
constexpr timespec to_timespec(std::int64_t t_ns) noexcept {
  std::int64_t sec = t_ns / kNsPerSec;
  std::int64_t nsec = t_ns % kNsPerSec;
  if (nsec < 0) {
    nsec += kNsPerSec;
    sec -= 1;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(sec);
  ts.tv_nsec = static_cast<long>(nsec);
  return ts;
}

constexpr std::int64_t to_ns(const timespec& ts) noexcept {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + static_cast<std::int64_t>(ts.tv_nsec);
}

}  // namespace adrc::rt
