#include "rt/periodic_timer.hpp"

#include <stdexcept>
#include <string>

#include "common/config_error.hpp"
#include "rt/clock.hpp"
#include "rt/deadline.hpp"

namespace adrc::rt {

PeriodicTimer::PeriodicTimer(std::int64_t period_ns) : period_ns_(period_ns) {
  require_range("PeriodicTimer", "period_ns", period_ns, kMinPeriodNs, kMaxPeriodNs);
}

void PeriodicTimer::start(std::int64_t start_ns) noexcept {
  next_ns_ = start_ns + period_ns_;
  started_ = true;
}

Wakeup PeriodicTimer::wait() noexcept {
  const std::int64_t now_ns = monotonic_now_ns();
  if (!started_) start(now_ns);
  const ScheduleStep step = skip_to_next_boundary(next_ns_, now_ns, period_ns_);
  if (step.skipped_periods > 0) {
    ++overruns_;
    skipped_periods_ += step.skipped_periods;
  }
  Wakeup w;
  w.planned_ns = step.deadline_ns;
  w.skipped_periods = step.skipped_periods;
  w.clock_ok = Deadline(step.deadline_ns).sleep_until();
  w.woke_ns = monotonic_now_ns();
  next_ns_ = step.deadline_ns + period_ns_;
  ++wakeups_;
  return w;
}

}  // namespace adrc::rt
