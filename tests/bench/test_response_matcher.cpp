// ResponseMatcher (bench/hil/response_matcher.hpp): pairing answers with samples by counter and
// by order, losses, unmatched answers, wrap-around, the end of a run, no allocation.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "alloc_counter.hpp"
#include "bench/hil/response_matcher.hpp"

namespace {

using adrc::bench::MatchMode;
using adrc::bench::ResponseMatcher;

constexpr std::int64_t kPeriod = 1'000'000;   // 1 kHz [ns]
constexpr std::int64_t kTimeout = 5'000'000;  // 5 periods

TEST(ResponseMatcher, RejectsATimeoutThatIsNotPositive) {
  for (const std::int64_t t :
       {std::int64_t{0}, std::int64_t{-1}, std::numeric_limits<std::int64_t>::min()}) {
    for (const MatchMode m : {MatchMode::by_counter, MatchMode::by_order}) {
      try {
        ResponseMatcher bad(m, t);
        ADD_FAILURE() << "accepted timeout " << t;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(std::to_string(t)), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("> 0"), std::string::npos) << e.what();
      }
    }
  }
}

// Given samples every period and answers after a random delay below the period,
// when each answer follows its sample, then both modes pair every sample with its own delay.
TEST(ResponseMatcher, PairsEveryAnswerWithItsSampleInBothModes) {
  for (const MatchMode mode : {MatchMode::by_counter, MatchMode::by_order}) {
    for (const std::size_t n : {1u, 255u, 256u, 257u, 5000u}) {
      std::mt19937_64 rng(42 + n);
      std::uniform_int_distribution<std::int64_t> delay(1'000, kPeriod - 1);
      ResponseMatcher m(mode, kTimeout);
      for (std::size_t k = 0; k < n; ++k) {
        const std::int64_t t = static_cast<std::int64_t>(k) * kPeriod;
        const std::int64_t d = delay(rng);
        m.on_sample(static_cast<std::uint8_t>(k), t);
        const auto got = m.on_answer(static_cast<std::uint8_t>(k), t + d);
        ASSERT_TRUE(got.has_value()) << to_string(mode) << " sample " << k;
        EXPECT_EQ(*got, d);
      }
      m.finish(static_cast<std::int64_t>(n) * kPeriod);
      EXPECT_EQ(m.counters().samples, n);
      EXPECT_EQ(m.counters().answered, n);
      EXPECT_EQ(m.counters().lost, 0u);
      EXPECT_EQ(m.counters().unmatched, 0u);
      EXPECT_EQ(m.forgotten(), 0u);
    }
  }
}

// Given answers that come up to 3 periods late (several samples in flight),
// then pairing by counter and by order still finds the right sample.
TEST(ResponseMatcher, PairsLateAnswersWithSeveralSamplesInFlight) {
  for (const MatchMode mode : {MatchMode::by_counter, MatchMode::by_order}) {
    for (const std::int64_t late : {kPeriod / 2, kPeriod, 3 * kPeriod - 1}) {
      ResponseMatcher m(mode, kTimeout);
      const int n = 1000;
      int answered = 0;
      // Events in time order: sample k at k * period, its answer at k * period + late.
      int next_answer = 0;
      for (int k = 0; k < n; ++k) {
        const std::int64_t t = k * kPeriod;
        while (next_answer < k && next_answer * kPeriod + late < t) {
          const auto got =
              m.on_answer(static_cast<std::uint8_t>(next_answer), next_answer * kPeriod + late);
          ASSERT_TRUE(got.has_value()) << to_string(mode) << " late " << late;
          EXPECT_EQ(*got, late);
          ++answered;
          ++next_answer;
        }
        m.on_sample(static_cast<std::uint8_t>(k), t);
      }
      m.finish(n * kPeriod);
      EXPECT_EQ(m.counters().lost, 0u);
      EXPECT_EQ(m.counters().unmatched, 0u);
      EXPECT_EQ(m.counters().answered, static_cast<std::uint64_t>(answered));
      // The last answers had not come yet: forgotten, not lost (younger than the timeout).
      EXPECT_EQ(m.forgotten(), static_cast<std::uint64_t>(n - answered));
    }
  }
}

// Given a responder that never answers every k-th sample,
// then by counter each of those is lost exactly once and every other answer is exact.
TEST(ResponseMatcher, ByCounterCountsEachMissingAnswerOnce) {
  for (const int skip_every : {2, 7, 10, 256}) {
    ResponseMatcher m(MatchMode::by_counter, kTimeout);
    const int n = 3000;
    std::uint64_t skipped = 0;
    for (int k = 0; k < n; ++k) {
      const std::int64_t t = k * kPeriod;
      m.on_sample(static_cast<std::uint8_t>(k), t);
      if (k % skip_every == 0) {
        ++skipped;
        continue;
      }
      const auto got = m.on_answer(static_cast<std::uint8_t>(k), t + 100'000);
      ASSERT_TRUE(got.has_value());
      EXPECT_EQ(*got, 100'000);
    }
    m.finish(n * kPeriod + 2 * kTimeout);
    EXPECT_EQ(m.counters().lost, skipped) << "every " << skip_every;
    EXPECT_EQ(m.counters().answered, n - skipped);
    EXPECT_EQ(m.counters().unmatched, 0u);
    EXPECT_EQ(m.counters().lost + m.counters().answered + m.forgotten(), m.counters().samples);
  }
}

TEST(ResponseMatcher, ByCounterAnswersForNoPendingSampleAreUnmatched) {
  ResponseMatcher m(MatchMode::by_counter, kTimeout);
  EXPECT_FALSE(m.on_answer(3, 10).has_value());  // nothing sent yet
  m.on_sample(3, 100);
  EXPECT_EQ(m.on_answer(3, 150).value(), 50);
  EXPECT_FALSE(m.on_answer(3, 160).has_value());  // a duplicate
  EXPECT_FALSE(m.on_answer(4, 170).has_value());  // a counter never sent
  EXPECT_EQ(m.counters().unmatched, 3u);
  EXPECT_EQ(m.counters().answered, 1u);
}

// An answer later than the timeout is not a response time: the sample is lost and the answer
// unmatched, in both modes.
TEST(ResponseMatcher, AnswersBeyondTheTimeoutCountAsLoss) {
  for (const MatchMode mode : {MatchMode::by_counter, MatchMode::by_order}) {
    ResponseMatcher m(mode, kTimeout);
    m.on_sample(9, 0);
    EXPECT_FALSE(m.on_answer(9, kTimeout + 1).has_value()) << to_string(mode);
    EXPECT_EQ(m.counters().lost, 1u);
    EXPECT_EQ(m.counters().unmatched, 1u);
    // Exactly at the timeout still counts.
    m.on_sample(10, 10 * kPeriod);
    EXPECT_EQ(m.on_answer(10, 10 * kPeriod + kTimeout).value(), kTimeout);
  }
}

// The counter wraps after 256 samples: a sample still pending when its counter comes round
// again is lost, and the answer then pairs with the new sample.
TEST(ResponseMatcher, ByCounterWrapAroundLosesTheOldSample) {
  ResponseMatcher m(MatchMode::by_counter, 1'000 * kPeriod);
  for (int k = 0; k < 256; ++k) m.on_sample(static_cast<std::uint8_t>(k), k * kPeriod);
  EXPECT_EQ(m.pending(), 256u);
  m.on_sample(0, 256 * kPeriod);
  EXPECT_EQ(m.counters().lost, 1u);
  EXPECT_EQ(m.pending(), 256u);
  EXPECT_EQ(m.on_answer(0, 256 * kPeriod + 7).value(), 7);
}

// By order: samples older than the timeout are lost when the next sample or answer comes; a
// table of 256 pending samples loses its oldest.
TEST(ResponseMatcher, ByOrderExpiresOldSamplesAndBoundsTheTable) {
  ResponseMatcher m(MatchMode::by_order, kTimeout);
  m.on_sample(0, 0);
  m.on_sample(1, kPeriod);
  m.on_sample(2, kTimeout + kPeriod / 2);  // sample 0 is now older than the timeout
  EXPECT_EQ(m.counters().lost, 1u);
  EXPECT_EQ(m.on_answer(0, kTimeout + kPeriod).value(), kTimeout);  // pairs with sample 1
  EXPECT_EQ(m.pending(), 1u);

  ResponseMatcher full(MatchMode::by_order, 1'000 * kPeriod);
  for (int k = 0; k < 300; ++k) full.on_sample(0, k * kPeriod);
  EXPECT_EQ(full.pending(), 256u);
  EXPECT_EQ(full.counters().lost, 44u);
  EXPECT_EQ(full.on_answer(0, 300 * kPeriod).value(), (300 - 44) * kPeriod);
  EXPECT_FALSE(ResponseMatcher(MatchMode::by_order, kTimeout).on_answer(0, 5).has_value());
}

// finish(): pending samples older than the timeout are lost, younger ones forgotten.
TEST(ResponseMatcher, FinishSeparatesLostFromNotYetAnswered) {
  for (const MatchMode mode : {MatchMode::by_counter, MatchMode::by_order}) {
    ResponseMatcher m(mode, kTimeout);
    for (int k = 0; k < 10; ++k) m.on_sample(static_cast<std::uint8_t>(k), k * kPeriod);
    m.finish(9 * kPeriod);  // samples 0..3 older than the timeout, 4..9 within it
    EXPECT_EQ(m.counters().lost, 4u) << to_string(mode);
    EXPECT_EQ(m.forgotten(), 6u);
    EXPECT_EQ(m.pending(), 0u);
  }
}

TEST(ResponseMatcher, DoesNotAllocate) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  for (const MatchMode mode : {MatchMode::by_counter, MatchMode::by_order}) {
    ResponseMatcher m(mode, kTimeout);
    adrc::test::AllocationCounter c;
    for (int k = 0; k < 2000; ++k) {
      m.on_sample(static_cast<std::uint8_t>(k), k * kPeriod);
      if (k % 3 != 0) (void)m.on_answer(static_cast<std::uint8_t>(k), k * kPeriod + 10);
    }
    m.finish(2000 * kPeriod);
    EXPECT_EQ(c.count(), 0u);
    EXPECT_GT(m.counters().answered, 0u);
  }
}

}  // namespace
