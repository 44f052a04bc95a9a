// The controller's IMU sample check (hil/node/imu_check.hpp): counter unwrapping over wrap-around,
// gaps, duplicates and discontinuities for 8- and 32-bit counters; validity, finiteness, norm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hil/node/imu_check.hpp"

namespace adrc::hil {
namespace {

constexpr std::int64_t kPeriod = 4'000'000;  // 250 Hz

can::bench::ImuSample sample(std::uint32_t counter) {
  can::bench::ImuSample s;
  s.sample_counter = counter;
  s.valid = true;
  s.q_WB = {1.0, 0.0, 0.0, 0.0};
  return s;
}

TEST(ImuCheck, UnwrapsEightBitCountersWithRandomGaps) {
  for (unsigned bits : {8u, 32u}) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> gap(1, 255);
    std::bernoulli_distribution jump(0.1);
    ImuSampleChecker c({.counter_bits = bits, .period_ns = kPeriod});
    std::uint64_t truth = 1'000'000'000ull;  // absolute sample index on the plant
    std::uint64_t first = truth;
    std::uint64_t lost = 0;
    for (int i = 0; i < 5000; ++i) {
      const std::uint64_t step =
          i == 0 ? 0 : (jump(rng) ? static_cast<std::uint64_t>(gap(rng)) : 1);
      truth += step;
      if (i > 0) lost += step - 1;
      const std::uint32_t wire =
          bits == 8 ? static_cast<std::uint8_t>(truth) : static_cast<std::uint32_t>(truth);
      const CheckedSample r =
          c.check(sample(wire), static_cast<std::int64_t>(truth - first) * kPeriod);
      ASSERT_EQ(r.verdict, SampleVerdict::ok) << bits << " " << i;
      ASSERT_EQ(r.index, truth - first) << bits << " " << i;
      ASSERT_EQ(r.lost, i == 0 ? 0 : step - 1);
    }
    EXPECT_EQ(c.counters().lost, lost);
    EXPECT_EQ(c.counters().ok, 5000u);
  }
}

TEST(ImuCheck, ADuplicateIsFlaggedAndDoesNotAdvance) {
  ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod});
  EXPECT_EQ(c.check(sample(255), 0).index, 0u);
  const CheckedSample d = c.check(sample(255), kPeriod / 2);
  EXPECT_EQ(d.verdict, SampleVerdict::duplicate);
  EXPECT_EQ(d.index, 0u);
  EXPECT_EQ(c.check(sample(0), kPeriod).index, 1u);  // wraps
  EXPECT_EQ(c.counters().duplicates, 1u);
}

TEST(ImuCheck, FdCounterJumpBeyondMaxGapIsADiscontinuity) {
  ImuSampleChecker c({.counter_bits = 32, .max_gap = 1000});  // no time: the gap alone
  c.check(sample(5000), 0);
  EXPECT_EQ(c.check(sample(6000), 0).verdict, SampleVerdict::ok);  // gap of exactly 1000
  const CheckedSample back = c.check(sample(3), 0);                // the plant restarted
  EXPECT_EQ(back.verdict, SampleVerdict::discontinuity);
  EXPECT_FALSE(back.usable());
  EXPECT_EQ(back.index, 1000u);                      // a discontinuity does not move the index
  const CheckedSample next = c.check(sample(4), 0);  // the stream goes on from it: followed
  EXPECT_EQ(next.verdict, SampleVerdict::ok);
  EXPECT_EQ(next.index, 1001u);
  EXPECT_EQ(c.counters().discontinuities, 1u);
  EXPECT_EQ(c.counters().resyncs, 1u);
}

TEST(ImuCheck, RejectsInvalidNonFiniteAndNonUnitSamples) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  struct Case {
    SampleVerdict verdict;
    void (*set)(can::bench::ImuSample&);
  };
  const Case cases[] = {
      {SampleVerdict::not_valid, [](can::bench::ImuSample& s) { s.valid = false; }},
      {SampleVerdict::non_finite, [](can::bench::ImuSample& s) { s.w_WB_B_rad_s[1] = nan; }},
      {SampleVerdict::non_finite, [](can::bench::ImuSample& s) { s.w_WB_B_rad_s[2] = inf; }},
      {SampleVerdict::non_finite, [](can::bench::ImuSample& s) { s.q_WB[3] = nan; }},
      {SampleVerdict::not_unit,
       [](can::bench::ImuSample& s) {
         s.q_WB = {1.01, 0, 0, 0};
       }},
      {SampleVerdict::not_unit,
       [](can::bench::ImuSample& s) {
         s.q_WB = {0, 0, 0, 0};
       }},
  };
  std::uint32_t counter = 0;
  ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod});
  for (const Case& k : cases) {
    can::bench::ImuSample s = sample(counter++);
    k.set(s);
    const CheckedSample r = c.check(s, counter * kPeriod);
    EXPECT_EQ(r.verdict, k.verdict) << to_string(k.verdict);
    EXPECT_FALSE(r.usable());
  }
  // Within the tolerance (1e-3) a quaternion is accepted.
  EXPECT_TRUE(c.check(
                   [&] {
                     auto s = sample(counter++);
                     s.q_WB = {1.0009, 0, 0, 0};
                     return s;
                   }(),
                   counter * kPeriod)
                  .usable());
  EXPECT_EQ(c.counters().not_valid, 1u);
  EXPECT_EQ(c.counters().non_finite, 3u);
  EXPECT_EQ(c.counters().not_unit, 2u);
}

// Issue 12.1: a rejected sample (not valid, NaN, not unit) moves nothing: the next good sample
// is judged against the last good one, whatever counter the rejected one carried.
TEST(ImuCheck, ARejectedSampleMovesNeitherIndexNorCounter) {
  ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod});
  c.check(sample(10), 0);
  for (std::uint32_t junk : {1u, 200u, 11u, 12u}) {
    can::bench::ImuSample s = sample(junk);
    s.valid = false;
    const CheckedSample r = c.check(s, kPeriod / 2);
    EXPECT_EQ(r.verdict, SampleVerdict::not_valid);
    EXPECT_EQ(r.index, 0u);
  }
  const CheckedSample next = c.check(sample(11), kPeriod);
  EXPECT_EQ(next.verdict, SampleVerdict::ok);
  EXPECT_EQ(next.index, 1u);
  EXPECT_EQ(next.lost, 0u);
  EXPECT_EQ(c.counters().lost, 0u);
}

// Issue 12.1: every counter step is judged against the receive stamps: for each step 2..255
// arriving a quarter period after the last sample (no frame missing), a discontinuity unless
// the step is within the slack; the index never moves on one.
TEST(ImuCheck, AStepTheTimeDoesNotAllowIsADiscontinuity) {
  const std::int64_t slack_ns = 10 * kPeriod;
  for (std::uint32_t step = 2; step < 256; ++step) {
    ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod, .slack_ns = slack_ns});
    c.check(sample(100), 0);
    const CheckedSample r = c.check(sample((100 + step) & 0xFF), kPeriod / 4);
    if (step <= 10) {
      EXPECT_EQ(r.verdict, SampleVerdict::ok) << step;
      EXPECT_EQ(r.index, step);
    } else {
      EXPECT_EQ(r.verdict, SampleVerdict::discontinuity) << step;
      EXPECT_EQ(r.index, 0u) << step;
    }
    // The real next sample is still the next one.
    const CheckedSample n = c.check(sample(101), kPeriod);
    if (step > 10) {
      EXPECT_EQ(n.verdict, SampleVerdict::ok) << step;
      EXPECT_EQ(n.index, 1u) << step;
      EXPECT_EQ(c.counters().lost, 0u);
    }
  }
}

// Issue 12.1: after a pause longer than the 8-bit counter's wrap (a stopped plant whose clock
// went on) the step is unwrapped by the time that passed.
TEST(ImuCheck, AfterAPauseTheStepIsUnwrappedByTheElapsedTime) {
  ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod});
  c.check(sample(0), 0);
  const CheckedSample r = c.check(sample(600 & 0xFF), 600 * kPeriod + kPeriod / 3);
  EXPECT_EQ(r.verdict, SampleVerdict::ok);
  EXPECT_EQ(r.index, 600u);
  EXPECT_EQ(r.lost, 599u);
}

// In lockstep samples come as fast as the plant steps: any step but 1 is a discontinuity.
TEST(ImuCheck, InLockstepOnlyTheNextCounterIsTaken) {
  ImuSampleChecker c({.counter_bits = 8, .period_ns = kPeriod, .lockstep = true});
  c.check(sample(0), 0);
  EXPECT_EQ(c.check(sample(1), 5).index, 1u);
  EXPECT_EQ(c.check(sample(3), 6).verdict, SampleVerdict::discontinuity);
  EXPECT_EQ(c.check(sample(2), 7).index, 2u);
  EXPECT_EQ(c.counters().lost, 0u);
}

}  // namespace
}  // namespace adrc::hil
