// The random faults, measured over many frames: rates within statistical bounds of what was
// asked (binomial: 5 standard deviations, so a correct injector fails about once in 3 million
// runs, and the seeds are fixed anyway), bursts as long as the Gilbert-Elliott model says.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fault/injector.hpp"
#include "fault_test_support.hpp"

namespace fault = adrc::fault;
using namespace adrc::test;

namespace {

constexpr std::uint32_t kFrames = 40'000;

// The counters of the frames that arrived, lost ones marked.
std::vector<bool> lost_pattern(const fault::FaultPlan& plan) {
  fault::DirectionInjector d(plan, fault::Direction::to_plant);
  const auto out = run(d, periodic(0x080, kMs, kFrames), (kFrames + 10) * kMs);
  std::vector<bool> lost(kFrames, true);
  for (const auto& o : out) lost[counter_of(o.frame)] = false;
  return lost;
}

double share(const std::vector<bool>& v) {
  double n = 0;
  for (bool b : v) n += b;
  return n / static_cast<double>(v.size());
}

double mean_run_length(const std::vector<bool>& lost) {
  std::size_t runs = 0, in_runs = 0;
  for (std::size_t i = 0; i < lost.size(); ++i) {
    if (!lost[i]) continue;
    ++in_runs;
    if (i == 0 || !lost[i - 1]) ++runs;
  }
  return runs == 0 ? 0.0 : static_cast<double>(in_runs) / static_cast<double>(runs);
}

void expect_binomial(double observed_share, double p, std::uint32_t n, const std::string& what) {
  const double sigma = std::sqrt(p * (1 - p) / n);
  EXPECT_NEAR(observed_share, p, 5 * sigma + 1e-12) << what;
}

}  // namespace

TEST(InjectorStatistics, IndependentDropRateWithinBinomialBounds) {
  for (double p : {0.0, 0.001, 0.01, 0.1, 0.5, 0.9, 1.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      fault::Rule r;
      r.drop = fault::Drop{p};
      const auto lost = lost_pattern(plan_of(r, seed));
      expect_binomial(share(lost), p, kFrames, "p " + std::to_string(p));
      // Independent losses: runs as long as a geometric law says, 1 / (1 - p).
      if (p > 0 && p < 1) {
        EXPECT_NEAR(mean_run_length(lost), 1 / (1 - p), 0.15 / (1 - p)) << p;
      }
    }
  }
}

TEST(InjectorStatistics, GilbertElliottBurstsHaveTheirMeanLengthAndLossRate) {
  struct Case {
    double p_enter, p_exit, burst_loss;
  };
  for (const Case c : {Case{0.01, 0.25, 1.0}, Case{0.002, 0.05, 1.0}, Case{0.05, 0.5, 1.0}}) {
    fault::Rule r;
    r.drop = fault::Drop{0.0, c.p_enter, c.p_exit, c.burst_loss};
    const auto lost = lost_pattern(plan_of(r, 17));
    const double expected_loss = r.drop->mean_loss();
    // Bursts make the count far more variable than a binomial: allow 25 % of the mean.
    EXPECT_NEAR(share(lost), expected_loss, 0.25 * expected_loss) << c.p_enter << " " << c.p_exit;
    EXPECT_NEAR(mean_run_length(lost), 1 / c.p_exit, 0.15 / c.p_exit) << c.p_exit;
  }
  // The same mean loss without bursts has runs of about one frame: the model is what makes runs.
  fault::Rule iid;
  iid.drop = fault::Drop{0.01 / 0.26};
  EXPECT_LT(mean_run_length(lost_pattern(plan_of(iid, 17))), 1.2);
}

TEST(InjectorStatistics, LossInsideAndOutsideBursts) {
  fault::Rule r;
  r.drop = fault::Drop{0.02, 0.01, 0.1, 0.5};
  const auto lost = lost_pattern(plan_of(r, 5));
  EXPECT_NEAR(share(lost), r.drop->mean_loss(), 0.25 * r.drop->mean_loss());
}

TEST(InjectorStatistics, DuplicateCorruptDelayAndReorderRates) {
  const double p = 0.2;
  fault::Rule r;
  r.duplicate = fault::Duplicate{p, 1};
  r.corrupt = fault::Corrupt{p, fault::CorruptTarget::payload, 1};
  r.delay = fault::Delay{p, 1e-4, 0.0, false};
  r.reorder = fault::Reorder{p, 1, 1.0};
  fault::DirectionInjector d(plan_of(r, 8), fault::Direction::to_plant);
  (void)run(d, periodic(0x080, kMs, kFrames), (kFrames + 10) * kMs);
  const auto& c = d.counters();
  expect_binomial(static_cast<double>(c.duplicates_sent) / kFrames, p, kFrames, "duplicate");
  expect_binomial(static_cast<double>(c.corrupted) / kFrames, p, kFrames, "corrupt");
  expect_binomial(static_cast<double>(c.delayed) / kFrames, p, kFrames, "delay");
  expect_binomial(static_cast<double>(c.reordered) / kFrames, p, kFrames, "reorder");
  EXPECT_EQ(c.forwarded, kFrames);
}

TEST(InjectorStatistics, JitterIsUniformOverItsRange) {
  fault::Rule r;
  r.delay = fault::Delay{1.0, 2e-3, 1e-3, false};
  fault::DirectionInjector d(plan_of(r, 21), fault::Direction::to_plant);
  const auto in = periodic(0x080, kMs, kFrames);
  const auto out = run(d, in, (kFrames + 10) * kMs);
  ASSERT_EQ(out.size(), in.size());
  std::vector<int> bins(10, 0);
  double sum = 0;
  for (const auto& o : out) {
    const double delay = static_cast<double>(o.t_ns - in[counter_of(o.frame)].t_ns) * 1e-9;
    ASSERT_GE(delay, 1e-3 - 1e-9);
    ASSERT_LE(delay, 3e-3 + 1e-9);
    sum += delay;
    bins[std::min(9, static_cast<int>((delay - 1e-3) / 2e-4))]++;
  }
  EXPECT_NEAR(sum / kFrames, 2e-3, 5 * (2e-3 / std::sqrt(12.0)) / std::sqrt(kFrames));
  for (int b : bins) expect_binomial(static_cast<double>(b) / kFrames, 0.1, kFrames, "bin");
}
