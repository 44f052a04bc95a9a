// The controller's IMU sample check (hil/node/imu_check.hpp): counter unwrapping over wrap-around,
// gaps, duplicates and discontinuities for 8- and 32-bit counters; validity, finiteness, norm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "hil/node/imu_check.hpp"

namespace adrc::hil {
namespace {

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
    ImuSampleChecker c(bits);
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
      const CheckedSample r = c.check(sample(wire));
      ASSERT_EQ(r.verdict, SampleVerdict::ok) << bits << " " << i;
      ASSERT_EQ(r.index, truth - first) << bits << " " << i;
      ASSERT_EQ(r.lost, i == 0 ? 0 : step - 1);
    }
    EXPECT_EQ(c.counters().lost, lost);
    EXPECT_EQ(c.counters().ok, 5000u);
  }
}

TEST(ImuCheck, ADuplicateIsFlaggedAndDoesNotAdvance) {
  ImuSampleChecker c(8);
  EXPECT_EQ(c.check(sample(255)).index, 0u);
  const CheckedSample d = c.check(sample(255));
  EXPECT_EQ(d.verdict, SampleVerdict::duplicate);
  EXPECT_EQ(d.index, 0u);
  EXPECT_EQ(c.check(sample(0)).index, 1u);  // wraps
  EXPECT_EQ(c.counters().duplicates, 1u);
}

TEST(ImuCheck, FdCounterJumpBeyondMaxGapIsADiscontinuity) {
  ImuSampleChecker c(32, 1000);
  c.check(sample(5000));
  EXPECT_EQ(c.check(sample(6000)).verdict, SampleVerdict::ok);  // gap of exactly 1000
  const CheckedSample back = c.check(sample(3));                // the plant restarted
  EXPECT_EQ(back.verdict, SampleVerdict::discontinuity);
  EXPECT_FALSE(back.usable());
  EXPECT_EQ(back.index, 1001u);
  const CheckedSample next = c.check(sample(4));
  EXPECT_EQ(next.verdict, SampleVerdict::ok);
  EXPECT_EQ(next.index, 1002u);
  EXPECT_EQ(c.counters().discontinuities, 1u);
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
  ImuSampleChecker c(8);
  for (const Case& k : cases) {
    can::bench::ImuSample s = sample(counter++);
    k.set(s);
    const CheckedSample r = c.check(s);
    EXPECT_EQ(r.verdict, k.verdict) << to_string(k.verdict);
    EXPECT_FALSE(r.usable());
  }
  // Within the tolerance (1e-3) a quaternion is accepted.
  EXPECT_TRUE(c.check([&] {
                 auto s = sample(counter++);
                 s.q_WB = {1.0009, 0, 0, 0};
                 return s;
               }())
                  .usable());
  EXPECT_EQ(c.counters().not_valid, 1u);
  EXPECT_EQ(c.counters().non_finite, 3u);
  EXPECT_EQ(c.counters().not_unit, 2u);
}

}  // namespace
}  // namespace adrc::hil
