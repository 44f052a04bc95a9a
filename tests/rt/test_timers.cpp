// Pure timer logic, no sleeping: clock conversions, Deadline, the overrun policy, EventTimer.
#include <gtest/gtest.h>

#include <climits>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "rt/clock.hpp"
#include "rt/deadline.hpp"
#include "rt/event_timer.hpp"
#include "rt/periodic_timer.hpp"

namespace adrc::rt {
namespace {

TEST(Clock, TimespecRoundTripsIncludingNegativeTimes) {
  for (std::int64_t t : {0LL, 1LL, 999'999'999LL, 1'000'000'000LL, 123'456'789'012LL, -1LL,
                         -999'999'999LL, -1'000'000'001LL}) {
    const timespec ts = to_timespec(t);
    EXPECT_GE(ts.tv_nsec, 0) << t;
    EXPECT_LT(ts.tv_nsec, 1'000'000'000) << t;
    EXPECT_EQ(to_ns(ts), t);
  }
}

TEST(Clock, MonotonicNowDoesNotGoBack) {
  std::int64_t last = monotonic_now_ns();
  for (int i = 0; i < 10'000; ++i) {
    const std::int64_t now = monotonic_now_ns();
    ASSERT_GE(now, last);
    last = now;
  }
  EXPECT_GT(last, 0);
}

TEST(Deadline, RemainingTimeAndExpiry) {
  const Deadline d(10'000'000);
  EXPECT_EQ(d.time_ns(), 10'000'000);
  EXPECT_EQ(d.remaining_ns(4'000'000), 6'000'000);
  EXPECT_FALSE(d.expired(9'999'999));
  EXPECT_TRUE(d.expired(10'000'000));
  EXPECT_EQ(d.remaining_ns(12'000'000), 0);
  const timespec ts = d.remaining_timespec(8'500'000);
  EXPECT_EQ(ts.tv_sec, 0);
  EXPECT_EQ(ts.tv_nsec, 1'500'000);
}

TEST(Deadline, PollTimeoutRoundsUpSoTheWaitCannotEndEarly) {
  const Deadline d(100 * kNsPerMs);
  // Given "now" on a grid of sub-millisecond offsets before the deadline.
  for (std::int64_t before_ns = 0; before_ns <= 5 * kNsPerMs; before_ns += 250'000) {
    const int ms = d.poll_timeout_ms(d.time_ns() - before_ns);
    EXPECT_GE(static_cast<std::int64_t>(ms) * kNsPerMs, before_ns) << before_ns;
    EXPECT_LT(static_cast<std::int64_t>(ms) * kNsPerMs, before_ns + kNsPerMs) << before_ns;
  }
  EXPECT_EQ(d.poll_timeout_ms(d.time_ns() + 1), 0);
  EXPECT_EQ(Deadline(INT64_MAX).poll_timeout_ms(0), INT_MAX);
}

TEST(Deadline, AfterIsRelativeToNow) {
  const std::int64_t before = monotonic_now_ns();
  const Deadline d = Deadline::after(5 * kNsPerMs);
  const std::int64_t after = monotonic_now_ns();
  EXPECT_GE(d.time_ns(), before + 5 * kNsPerMs);
  EXPECT_LE(d.time_ns(), after + 5 * kNsPerMs);
}

TEST(OverrunPolicy, NoSkipWhileTheBoundaryIsAhead) {
  for (std::int64_t now : {0LL, 500LL, 999LL, 1000LL}) {
    const ScheduleStep s = skip_to_next_boundary(1000, now, 100);
    EXPECT_EQ(s.deadline_ns, 1000) << now;
    EXPECT_EQ(s.skipped_periods, 0u) << now;
  }
}

TEST(OverrunPolicy, SkipsToTheFirstBoundaryAfterNowAndCountsTheSkipped) {
  // Given a grid of "now" past the deadline, for several periods.
  for (std::int64_t period : {1LL, 7LL, 100LL, 1'000'000LL}) {
    const std::int64_t deadline = 50 * period;
    for (std::int64_t late = 1; late <= 12 * period; late += (period > 10 ? period / 10 : 1)) {
      const std::int64_t now = deadline + late;
      const ScheduleStep s = skip_to_next_boundary(deadline, now, period);
      // Then the new deadline is a boundary, strictly after now, less than a period after it,
      // and the count says how many boundaries were jumped over.
      ASSERT_EQ((s.deadline_ns - deadline) % period, 0) << period << " " << late;
      ASSERT_GT(s.deadline_ns, now);
      ASSERT_LE(s.deadline_ns - now, period);
      ASSERT_EQ(s.skipped_periods, static_cast<std::uint64_t>((s.deadline_ns - deadline) / period));
      ASSERT_GE(s.skipped_periods, 1u);
    }
  }
}

TEST(PeriodicTimer, RejectsPeriodsOutsideRange) {
  for (std::int64_t bad : {-1'000'000LL, 0LL, 999LL, 10'000'000'001LL}) {
    try {
      PeriodicTimer t(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("period_ns = " + std::to_string(bad)), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(PeriodicTimer(1'000).period_ns(), 1'000);
  EXPECT_EQ(PeriodicTimer(10'000'000'000).period_ns(), 10'000'000'000);
}

TEST(PeriodicTimer, StartAnchorsTheFirstBoundaryOnePeriodLater) {
  PeriodicTimer t(2'000'000);
  t.start(5'000'000);
  EXPECT_EQ(t.next_deadline_ns(), 7'000'000);
  EXPECT_EQ(t.wakeups(), 0u);
  EXPECT_EQ(t.overruns(), 0u);
}

TEST(EventTimer, RejectsBadPeriodsAndTimeouts) {
  EXPECT_THROW(EventTimer(0, 0), std::invalid_argument);
  EXPECT_THROW(EventTimer(500, 0), std::invalid_argument);
  EXPECT_THROW(EventTimer(1'000'000, -1), std::invalid_argument);
  try {
    EventTimer t(1'000'000, 100'000'001);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("timeout_ns = 100000001"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(EventTimer(1'000'000, 100'000'000));
}

TEST(EventTimer, RegularEventsWithJitterBelowAQuarterPeriodLoseNothing) {
  const std::int64_t period = 1'000'000;
  EventTimer t(period, 300'000);
  t.start(0);
  EXPECT_EQ(t.deadline().time_ns(), period + 300'000);
  // Jitter up to +-24.9 % of a period around the nominal times: gaps from 0.502 to 1.498 periods.
  const std::int64_t jitter[] = {0, 249'000, -249'000, 200'000, -100'000, 248'999, -240'000};
  for (int i = 1; i <= 700; ++i) {
    const std::int64_t event = i * period + jitter[i % 7];
    const Wakeup w = t.on_event(event, event + 25'000 + i);
    ASSERT_EQ(w.skipped_periods, 0u) << i;
    ASSERT_EQ(w.latency_ns(), 25'000 + i);
    ASSERT_EQ(t.deadline().time_ns(), event + period + 300'000);
  }
  EXPECT_EQ(t.events(), 700u);
  EXPECT_EQ(t.missed_events(), 0u);
}

TEST(EventTimer, GapsCountTheEventsThatNeverCame) {
  const std::int64_t period = 2'500'000;
  for (std::int64_t gap_periods = 1; gap_periods <= 10; ++gap_periods) {
    EventTimer t(period, 0);
    t.start(0);
    t.on_event(period, period);
    const std::int64_t event = period + gap_periods * period + period / 3;  // a bit late, too
    const Wakeup w = t.on_event(event, event);
    EXPECT_EQ(w.skipped_periods, static_cast<std::uint64_t>(gap_periods - 1)) << gap_periods;
    EXPECT_EQ(w.overrun(), gap_periods > 1);
    EXPECT_EQ(t.missed_events(), static_cast<std::uint64_t>(gap_periods - 1));
  }
}

TEST(EventTimer, TimeoutsMoveTheDeadlineOnePeriodEach) {
  EventTimer t(1'000'000, 200'000);
  t.start(10'000'000);
  const std::int64_t first = t.deadline().time_ns();
  for (std::uint64_t k = 1; k <= 5; ++k) {
    EXPECT_EQ(t.on_timeout(), k);
    EXPECT_EQ(t.deadline().time_ns(), first + static_cast<std::int64_t>(k) * 1'000'000);
  }
  // An event after the timeouts re-anchors the deadline on the event.
  t.on_event(16'100'000, 16'150'000);
  EXPECT_EQ(t.deadline().time_ns(), 16'100'000 + 1'000'000 + 200'000);
  EXPECT_EQ(t.timeouts(), 5u);
}

TEST(EventTimer, AGapOfOneAndAHalfPeriodsCountsOneLoss) {
  EventTimer t(1'000'000, 0);
  t.on_event(1'000'000, 1'000'000);
  EXPECT_EQ(t.on_event(2'499'999, 2'499'999).skipped_periods, 0u);
  EXPECT_EQ(t.on_event(3'999'999, 3'999'999).skipped_periods, 1u);
}

TEST(EventTimer, AnOutOfOrderStampIsNotCountedAsALoss) {
  EventTimer t(1'000'000, 0);
  t.on_event(5'000'000, 5'000'000);
  const Wakeup w = t.on_event(4'000'000, 5'100'000);
  EXPECT_EQ(w.skipped_periods, 0u);
  EXPECT_EQ(w.latency_ns(), 1'100'000);
}

}  // namespace
}  // namespace adrc::rt
