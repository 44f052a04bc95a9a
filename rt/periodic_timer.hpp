// Periodic wake-ups with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) for a timer-driven loop
// (the plant emulator).
//
// Period boundaries are start + k * period (absolute, so they do not drift with the loop's work).
// Overrun policy, explicit: when wait() is called after the boundary it was meant to sleep to has
// already passed (the loop's work, or a late wake-up, took longer than a period), it does not run
// the missed periods back to back; it skips to the first boundary strictly after now and reports
// the number of boundaries skipped (Wakeup::skipped_periods, and the totals below).
#pragma once

#include <cstdint>

#include "rt/wakeup.hpp"

namespace adrc::rt {

// One step of the overrun policy: the boundary to sleep to and how many were skipped.
struct ScheduleStep {
  std::int64_t deadline_ns = 0;
  std::uint64_t skipped_periods = 0;
};

// The overrun policy as a pure function: deadline_ns itself if now_ns <= deadline_ns, otherwise
// the first boundary deadline_ns + k * period_ns > now_ns, with k boundaries skipped. period_ns >
// 0. RT-safe.
constexpr ScheduleStep skip_to_next_boundary(std::int64_t deadline_ns, std::int64_t now_ns,
                                             std::int64_t period_ns) noexcept {
  if (now_ns <= deadline_ns) return {deadline_ns, 0};
  const std::int64_t k = (now_ns - deadline_ns) / period_ns + 1;
  return {deadline_ns + k * period_ns, static_cast<std::uint64_t>(k)};
}

class PeriodicTimer {
 public:
  static constexpr std::int64_t kMinPeriodNs = 1'000;           // 1 us
  static constexpr std::int64_t kMaxPeriodNs = 10'000'000'000;  // 10 s

  // period_ns [ns] in [kMinPeriodNs, kMaxPeriodNs]; throws std::invalid_argument otherwise.
  // Not RT-safe (may throw).
  explicit PeriodicTimer(std::int64_t period_ns);

  // Anchors the schedule: the first boundary is start_ns + period. Without a call, the first
  // wait() anchors it at the time of that call. RT-safe.
  void start(std::int64_t start_ns) noexcept;

  // Sleeps until the next boundary (applying the overrun policy first) and returns the wake-up.
  // RT-safe: no allocation, no lock; one clock_gettime before and one after the sleep.
  Wakeup wait() noexcept;
  // The same with the caller's latest clock reading as "now" (e.g. the previous wake-up's
  // woke_ns): one clock read (after the sleep) instead of two. A boundary that passed since
  // now_ns is not skipped at once: the late wake-up shows it, and the next wait skips. RT-safe.
  Wakeup wait_from(std::int64_t now_ns) noexcept;

  // The boundary the next wait() will sleep to, before the overrun policy. RT-safe.
  std::int64_t next_deadline_ns() const noexcept { return next_ns_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }
  // Wake-ups so far; overruns (wake-ups with skipped periods) and the periods skipped. RT-safe.
  std::uint64_t wakeups() const noexcept { return wakeups_; }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t skipped_periods() const noexcept { return skipped_periods_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_ = 0;
  bool started_ = false;
  std::uint64_t wakeups_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_periods_ = 0;
};

}  // namespace adrc::rt
