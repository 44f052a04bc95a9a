// The one CLOCK_MONOTONIC reading of the project: every layer (can/, rt/, dds/, hil/) takes "now"
// from here, so that all times of one process are on one clock. rt/clock.hpp gives it as
// rt::monotonic_now_ns with the rt/ conversions.
#pragma once

#include <cstdint>

namespace adrc {

// Now on CLOCK_MONOTONIC [ns] (it does not jump with NTP or settimeofday). RT-safe: one
// clock_gettime (through the vDSO where there is one, a system call where not).
std::int64_t monotonic_now_ns() noexcept;

}  // namespace adrc
