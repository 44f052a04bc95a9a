// The DDS side's wall clock. Every stamp_ns of a sample is CLOCK_MONOTONIC: rt::monotonic_now_ns()
// (rt/clock.hpp), the project's one monotonic clock. RT-safe.
#pragma once

#include <dds/dds.h>

#include <cstdint>

namespace adrc::dds {

// Wall clock in DDS's unit [ns since the epoch], the clock of DDS source timestamps.
inline std::int64_t wall_ns() noexcept {
  return dds_time();
}

}  // namespace adrc::dds
