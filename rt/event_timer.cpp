#include "rt/event_timer.hpp"

#include <stdexcept>
#include <string>

#include "common/config_error.hpp"
#include "rt/periodic_timer.hpp"

namespace adrc::rt {

EventTimer::EventTimer(std::int64_t period_ns, std::int64_t timeout_ns)
    : period_ns_(period_ns), timeout_ns_(timeout_ns) {
  require_range("EventTimer", "period_ns", period_ns, PeriodicTimer::kMinPeriodNs,
                PeriodicTimer::kMaxPeriodNs);
  require_range("EventTimer", "timeout_ns", timeout_ns, 0, period_ns * 100);
}

void EventTimer::start(std::int64_t start_ns) noexcept {
  due_ns_ = start_ns + period_ns_;
}

Wakeup EventTimer::on_event(std::int64_t event_ns, std::int64_t woke_ns) noexcept {
  Wakeup w;
  w.planned_ns = event_ns;
  w.woke_ns = woke_ns;
  if (events_ > 0 && event_ns > last_event_ns_) {
    // Whole periods in the gap, rounded to nearest: one is the normal spacing.
    const std::int64_t periods = (event_ns - last_event_ns_ + period_ns_ / 2) / period_ns_;
    if (periods > 1) w.skipped_periods = static_cast<std::uint64_t>(periods - 1);
  }
  missed_events_ += w.skipped_periods;
  ++events_;
  last_event_ns_ = event_ns;
  due_ns_ = event_ns + period_ns_;
  return w;
}

std::uint64_t EventTimer::on_timeout() noexcept {
  due_ns_ += period_ns_;
  return ++timeouts_;
}

}  // namespace adrc::rt
