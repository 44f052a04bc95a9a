// The injector, one fault at a time and all together, on simulated time: what leaves, when, in
// which order, and what the counters say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "fault/injector.hpp"
#include "fault_test_support.hpp"
#include "alloc_counter.hpp"

namespace fault = adrc::fault;
namespace can = adrc::can;
using namespace adrc::test;

namespace {

fault::DirectionInjector to_plant(const fault::FaultPlan& p) {
  return fault::DirectionInjector(p, fault::Direction::to_plant);
}

std::vector<std::uint32_t> counters(const std::vector<Departure>& out) {
  std::vector<std::uint32_t> c;
  for (const auto& d : out) c.push_back(counter_of(d.frame));
  return c;
}

// Every fault at once, for the determinism, conservation and allocation tests.
fault::FaultPlan everything(std::uint64_t seed) {
  fault::FaultPlan p;
  p.seed = seed;
  fault::Rule a;
  a.name = "lossy, late, noisy IMU";
  a.match = {0x080, 0x7F0, fault::Match::Format::standard};
  a.drop = fault::Drop{0.05, 0.01, 0.3, 1.0};
  a.corrupt = fault::Corrupt{0.05, fault::CorruptTarget::payload, 2};
  a.delay = fault::Delay{0.5, 2e-3, 1e-3, false};
  a.duplicate = fault::Duplicate{0.05, 2, 1e-4};
  a.reorder = fault::Reorder{0.05, 2, 0.01};
  p.rules.push_back(a);
  fault::Rule s;
  s.match = fault::Match::exact(0x0C0, false);
  s.start_s = 0.2;
  s.end_s = 0.4;
  s.stuck = fault::Stuck{fault::Stuck::Mode::repeat, 2e-3};
  p.rules.push_back(s);
  fault::Rule b;
  b.start_s = 0.1;
  b.end_s = 0.3;
  b.babble = fault::Babble{};
  b.babble->frame = frame_with(0x000, 0);
  b.babble->pattern = fault::Babble::Pattern::random;
  b.babble->rate_hz = 2000;
  p.rules.push_back(b);
  return p;
}

std::vector<Arrival> bench_traffic(std::uint32_t n) {
  std::vector<Arrival> in;
  for (std::uint32_t k = 0; k < n; ++k) {
    in.push_back({k * kMs, frame_with(0x080, k)});
    in.push_back({k * kMs + 10 * kUs, frame_with(0x081, k)});
    in.push_back({k * kMs + 300 * kUs, frame_with(0x0C0, k)});
  }
  return in;
}

}  // namespace

TEST(Injector, WithoutRulesEveryFrameLeavesAtOnceUnchangedAndInOrder) {
  fault::FaultPlan p;
  auto d = to_plant(p);
  const auto in = bench_traffic(200);
  const auto out = run(d, in, 1'000 * kMs);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].t_ns, in[i].t_ns);
    EXPECT_EQ(out[i].frame.id, in[i].frame.id);
    EXPECT_EQ(counter_of(out[i].frame), counter_of(in[i].frame));
    EXPECT_EQ(out[i].origin, fault::Origin::original);
  }
  EXPECT_EQ(d.counters().seen, in.size());
  EXPECT_EQ(d.counters().forwarded, in.size());
  EXPECT_EQ(d.next_due_ns(), fault::kNever);
  expect_conservation(d);
}

TEST(Injector, RulesOfOneDirectionLeaveTheOtherAlone) {
  fault::Rule r = rule_to_plant();
  r.drop = fault::Drop{1.0};
  const fault::FaultPlan p = plan_of(r);
  fault::Injector inj(p);
  const auto in = periodic(0x080, kMs, 100);
  EXPECT_TRUE(run(inj.direction(fault::Direction::to_plant), in, 200 * kMs).empty());
  EXPECT_EQ(run(inj.direction(fault::Direction::to_controller), in, 200 * kMs).size(), 100u);
  EXPECT_EQ(inj.direction(fault::Direction::to_plant).rule_counters()[0].dropped, 100u);
  EXPECT_EQ(inj.direction(fault::Direction::to_controller).rule_counters()[0].seen, 0u);
}

TEST(Injector, AWindowIsHalfOpenAndCountsFromTimeZero) {
  fault::Rule r;
  r.start_s = 0.010;
  r.end_s = 0.020;
  r.drop = fault::Drop{1.0};
  auto d = to_plant(plan_of(r));
  const auto out = run(d, periodic(0x080, kMs, 30), 100 * kMs);
  std::vector<std::uint32_t> expected;
  for (std::uint32_t k = 0; k < 30; ++k) {
    if (k < 10 || k >= 20) expected.push_back(k);  // t = 10 ms dropped, t = 20 ms not
  }
  EXPECT_EQ(counters(out), expected);
  const auto& rc = d.rule_counters()[0];
  EXPECT_EQ(rc.seen, 30u);
  EXPECT_EQ(rc.active, 10u);
  EXPECT_EQ(rc.dropped, 10u);
  EXPECT_EQ(d.counters().dropped, 10u);
  expect_conservation(d);
}

TEST(Injector, OnlyMatchingFramesAreTouched) {
  fault::Rule r;
  r.match = fault::Match::exact(0x081, false);
  r.drop = fault::Drop{1.0};
  auto d = to_plant(plan_of(r));
  const auto out = run(d, bench_traffic(50), 100 * kMs);
  EXPECT_EQ(out.size(), 100u);
  for (const auto& o : out) EXPECT_NE(o.frame.id, 0x081u);
  EXPECT_EQ(d.rule_counters()[0].seen, 50u);
}

TEST(Injector, AFixedDelayShiftsEveryFrameByExactlyThatMuch) {
  fault::Rule r;
  r.delay = fault::Delay{1.0, 5e-3};
  auto d = to_plant(plan_of(r));
  d.receive(frame_with(0x080, 1), 100 * kMs);
  EXPECT_EQ(d.next_due_ns(), 105 * kMs);
  can::Frame f;
  EXPECT_FALSE(d.pop_due(105 * kMs - 1, f));
  EXPECT_TRUE(d.pop_due(105 * kMs, f));
  EXPECT_EQ(counter_of(f), 1u);
  const auto in = periodic(0x080, 300 * kUs, 100, 200 * kMs);  // times never go back
  const auto out = run(d, in, 1000 * kMs);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) EXPECT_EQ(out[i].t_ns, in[i].t_ns + 5 * kMs);
  EXPECT_EQ(d.counters().delayed, 101u);
  EXPECT_EQ(d.rule_counters()[0].delayed, 101u);
}

TEST(Injector, JitterKeepsOrderUnlessAskedNotTo) {
  for (bool keep : {true, false}) {
    fault::Rule r;
    r.delay = fault::Delay{1.0, 3e-3, 3e-3, keep};
    auto d = to_plant(plan_of(r, 9));
    const auto in = periodic(0x080, 500 * kUs, 2000);
    const auto out = run(d, in, 10'000 * kMs);
    ASSERT_EQ(out.size(), in.size());
    std::size_t inversions = 0;
    std::int64_t last = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::uint32_t k = counter_of(out[i].frame);
      const std::int64_t arrived = in[k].t_ns;
      EXPECT_GE(out[i].t_ns, arrived) << "never early";
      if (!keep) {
        EXPECT_LE(out[i].t_ns, arrived + 6 * kMs);  // delay + jitter
      }
      if (i > 0 && k < counter_of(out[i - 1].frame)) ++inversions;
      EXPECT_GE(out[i].t_ns, last);
      last = out[i].t_ns;
    }
    if (keep) {
      EXPECT_EQ(inversions, 0u);
    } else {
      EXPECT_GT(inversions, 100u) << "jitter of 3 ms over frames 0.5 ms apart reorders";
    }
    std::vector<std::uint32_t> sorted = counters(out);
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  }
}

TEST(Injector, DuplicatesFollowTheOriginalAtTheGap) {
  fault::Rule r;
  r.duplicate = fault::Duplicate{1.0, 2, 1e-4};
  auto d = to_plant(plan_of(r));
  const auto out = run(d, periodic(0x080, kMs, 10), 100 * kMs);
  ASSERT_EQ(out.size(), 30u);
  for (std::uint32_t k = 0; k < 10; ++k) {
    for (std::uint32_t c = 0; c < 3; ++c) {
      const auto& o = out[3 * k + c];
      EXPECT_EQ(counter_of(o.frame), k);
      EXPECT_EQ(o.t_ns, k * kMs + c * 100 * kUs);
      EXPECT_EQ(o.origin, c == 0 ? fault::Origin::original : fault::Origin::duplicate);
    }
  }
  EXPECT_EQ(d.counters().duplicates_sent, 20u);
  EXPECT_EQ(d.rule_counters()[0].duplicated, 20u);
  expect_conservation(d);
}

TEST(Injector, ReorderHoldsAFrameBehindTheNextOnesAndKeepsTheMultiset) {
  for (std::uint32_t distance : {1u, 2u, 5u}) {
    fault::Rule r;
    r.reorder = fault::Reorder{0.1, distance, 1.0};
    auto d = to_plant(plan_of(r, 4));
    const auto in = periodic(0x080, kMs, 3000);
    const auto out = run(d, in, 10'000 * kMs);
    ASSERT_EQ(out.size(), in.size());
    std::multiset<std::uint32_t> a, b;
    for (const auto& i : in) a.insert(counter_of(i.frame));
    for (const auto& o : out) b.insert(counter_of(o.frame));
    EXPECT_EQ(a, b) << "nothing lost, nothing added";
    // A held frame leaves after at least `distance` frames that came after it.
    std::size_t moved = 0;
    for (std::size_t pos = 0; pos < out.size(); ++pos) {
      const std::uint32_t k = counter_of(out[pos].frame);
      std::size_t later_before = 0;
      for (std::size_t j = 0; j < pos; ++j) later_before += counter_of(out[j].frame) > k;
      if (later_before > 0) {
        ++moved;
        EXPECT_GE(later_before, distance) << "frame " << k;
      }
    }
    EXPECT_EQ(moved, d.counters().reordered);
    EXPECT_NEAR(static_cast<double>(moved), 0.1 * 3000, 5 * std::sqrt(3000 * 0.1 * 0.9));
    expect_conservation(d);
  }
}

TEST(Injector, AHeldFrameOnAQuietBusLeavesAfterMaxHold) {
  fault::Rule r;
  r.reorder = fault::Reorder{1.0, 3, 0.02};
  auto d = to_plant(plan_of(r));
  d.receive(frame_with(0x080, 7), 5 * kMs);
  EXPECT_EQ(d.pending(), 1u);
  EXPECT_EQ(d.next_due_ns(), 25 * kMs);
  can::Frame f;
  EXPECT_FALSE(d.pop_due(25 * kMs - 1, f));
  EXPECT_TRUE(d.pop_due(25 * kMs, f));
  EXPECT_EQ(counter_of(f), 7u);
  EXPECT_EQ(d.pending(), 0u);
}

TEST(Injector, StuckFreezeKeepsTheFirstContentOfEachIdInTheWindow) {
  fault::Rule r;
  r.match = {0x080, 0x7FE, fault::Match::Format::standard};  // 0x080 and 0x081
  r.start_s = 0.010;
  r.end_s = 0.020;
  r.stuck = fault::Stuck{};
  auto d = to_plant(plan_of(r));
  const auto out = run(d, bench_traffic(30), 100 * kMs);
  ASSERT_EQ(out.size(), 90u);
  for (const auto& o : out) {
    const std::int64_t t = o.t_ns;
    const std::uint32_t k = counter_of(o.frame);
    const bool in_window = t >= 10 * kMs && t < 20 * kMs;
    if (o.frame.id == 0x0C0 || !in_window) {
      EXPECT_EQ(static_cast<std::int64_t>(k) * kMs, t - (t % kMs)) << "fresh outside";
    } else {
      EXPECT_EQ(k, 10u) << "id " << o.frame.id << " at " << t;
    }
  }
  EXPECT_EQ(d.counters().stuck, 18u);  // 9 frames of each of the two IDs after the first
  EXPECT_EQ(d.rule_counters()[0].stuck, 18u);
  expect_conservation(d);
}

TEST(Injector, StuckRepeatReplacesAnIdByItsFirstFrameAtThePeriod) {
  fault::Rule r;
  r.match = fault::Match::exact(0x0C0, false);
  r.start_s = 0.010;
  r.end_s = 0.030;
  r.stuck = fault::Stuck{fault::Stuck::Mode::repeat, 2e-3};
  auto d = to_plant(plan_of(r));
  const auto out = run(d, periodic(0x0C0, kMs, 50), 100 * kMs);
  std::vector<Departure> stuck;
  for (const auto& o : out) {
    if (o.t_ns >= 10 * kMs && o.t_ns < 30 * kMs) stuck.push_back(o);
  }
  // The first frame in the window (t = 10 ms) goes, then repeats at 12, 14, ..., 28 ms.
  ASSERT_EQ(stuck.size(), 10u);
  for (std::size_t i = 0; i < stuck.size(); ++i) {
    EXPECT_EQ(stuck[i].t_ns, static_cast<std::int64_t>(10 + 2 * i) * kMs);
    EXPECT_EQ(counter_of(stuck[i].frame), 10u);
    EXPECT_EQ(stuck[i].origin, i == 0 ? fault::Origin::original : fault::Origin::injected);
  }
  EXPECT_EQ(d.counters().absorbed, 19u);
  EXPECT_EQ(d.counters().injected_sent, 9u);
  EXPECT_EQ(out.size(), 50u - 19u + 9u);
  expect_conservation(d);
}

TEST(Injector, BabbleSendsAtItsRateInItsWindowWithItsPattern) {
  fault::Rule r;
  r.start_s = 0.1;
  r.end_s = 0.6;
  r.babble = fault::Babble{};
  r.babble->frame = frame_with(0x001, 0, false, 2);
  r.babble->pattern = fault::Babble::Pattern::counter;
  r.babble->rate_hz = 1000;
  auto d = to_plant(plan_of(r));
  const auto out = run(d, {}, 1000 * kMs);
  ASSERT_EQ(out.size(), 500u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].t_ns, 100 * kMs + static_cast<std::int64_t>(i) * kMs);
    EXPECT_EQ(out[i].frame.id, 0x001u);
    EXPECT_EQ(out[i].frame.data[0], static_cast<std::uint8_t>(i));
    EXPECT_EQ(out[i].origin, fault::Origin::injected);
  }
  EXPECT_EQ(d.next_due_ns(), fault::kNever);
  EXPECT_EQ(d.rule_counters()[0].injected, 500u);
}

TEST(Injector, BabbleAtALoadOfTheBus) {
  fault::Rule r;
  r.babble = fault::Babble{};
  r.babble->frame = frame_with(0x000, 0);  // 135 bits worst case
  r.babble->load = 0.25;
  r.babble->bitrate_bps = 500'000;
  r.end_s = 1.0;
  auto d = to_plant(plan_of(r));
  const auto out = run(d, {}, 2000 * kMs);
  const double expected = 0.25 * 500'000 / 135.0;  // 925.9 frames in 1 s
  EXPECT_NEAR(static_cast<double>(out.size()), expected, 1.0);
}

TEST(Injector, ALateCallerGetsNoBurstOfBabble) {
  fault::Rule r;
  r.babble = fault::Babble{};
  r.babble->frame = frame_with(0x000, 0);
  r.babble->rate_hz = 10'000;
  auto d = to_plant(plan_of(r));
  can::Frame f;
  std::size_t n = 0;
  while (d.pop_due(500 * kMs, f)) ++n;  // first call half a second late
  EXPECT_LE(n, 2u);
  EXPECT_GE(d.rule_counters()[0].skipped, 4990u);
  EXPECT_GT(d.next_due_ns(), 500 * kMs - 200 * kUs);
}

TEST(Injector, AFullQueueLosesFramesCountedNeverSilently) {
  fault::FaultPlan p;
  p.queue_frames = 16;
  fault::Rule r;
  r.delay = fault::Delay{1.0, 1.0};
  r.duplicate = fault::Duplicate{1.0, 2};
  p.rules.push_back(r);
  auto d = to_plant(p);
  for (std::uint32_t k = 0; k < 100; ++k) d.receive(frame_with(0x080, k), k * kUs);
  EXPECT_EQ(d.counters().queue_full + d.pending_originals(), 100u);
  EXPECT_EQ(d.pending(), 16u);
  EXPECT_GT(d.counters().queue_full, 80u);
  EXPECT_GT(d.counters().queue_full_extra, 0u);
  expect_conservation(d);
}

TEST(Injector, RulesChainInOrder) {
  // Rule 0 delays everything by 1 ms, rule 1 drops frame counters 3 and 4 (a window), rule 2
  // delays 0x080 by another 2 ms: the delays add up, a dropped frame goes no further.
  fault::FaultPlan p;
  fault::Rule a;
  a.delay = fault::Delay{1.0, 1e-3};
  fault::Rule b;
  b.start_s = 0.003;
  b.end_s = 0.005;
  b.drop = fault::Drop{1.0};
  fault::Rule c;
  c.match = fault::Match::exact(0x080, false);
  c.delay = fault::Delay{1.0, 2e-3};
  p.rules = {a, b, c};
  auto d = to_plant(p);
  const auto out = run(d, periodic(0x080, kMs, 8), 100 * kMs);
  ASSERT_EQ(counters(out), (std::vector<std::uint32_t>{0, 1, 2, 5, 6, 7}));
  for (const auto& o : out) EXPECT_EQ(o.t_ns, counter_of(o.frame) * kMs + 3 * kMs);
  EXPECT_EQ(d.rule_counters()[0].delayed, 8u);
  EXPECT_EQ(d.rule_counters()[1].dropped, 2u);
  EXPECT_EQ(d.rule_counters()[2].seen, 6u);
}

TEST(Injector, SameSeedSameRunOtherSeedOtherRun) {
  const auto in = bench_traffic(600);
  auto trace = [&](std::uint64_t seed) {
    auto d = to_plant(everything(seed));
    return run(d, in, 2000 * kMs);
  };
  const auto a = trace(42), b = trace(42), c = trace(43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].t_ns, b[i].t_ns) << i;
    ASSERT_TRUE(std::equal(a[i].frame.data.begin(), a[i].frame.data.end(), b[i].frame.data.begin()));
  }
  bool differ = a.size() != c.size();
  for (std::size_t i = 0; !differ && i < a.size(); ++i) {
    differ = a[i].t_ns != c[i].t_ns || a[i].frame.data != c[i].frame.data;
  }
  EXPECT_TRUE(differ);
}

TEST(Injector, EveryFrameIsAccountedForWithEveryFaultAtOnce) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto d = to_plant(everything(seed));
    const auto in = bench_traffic(500);
    std::vector<Departure> out;
    for (const auto& a : in) {
      drain_until(d, a.t_ns, out);
      d.receive(a.frame, a.t_ns);
      expect_conservation(d);
    }
    drain_until(d, 5000 * kMs, out);
    expect_conservation(d);
    EXPECT_EQ(d.pending_originals(), 0u);
    EXPECT_EQ(out.size(), d.counters().sent);
    const auto& c = d.counters();
    EXPECT_GT(c.dropped, 0u);
    EXPECT_GT(c.corrupted, 0u);
    EXPECT_GT(c.delayed, 0u);
    EXPECT_GT(c.duplicates_sent, 0u);
    EXPECT_GT(c.reordered, 0u);
    EXPECT_GT(c.absorbed, 0u);
    EXPECT_GT(c.injected_sent, 0u);
    for (std::size_t i = 1; i < out.size(); ++i) ASSERT_GE(out[i].t_ns, out[i - 1].t_ns);
  }
}

TEST(Injector, ReceiveAndPopAllocateNothing) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  auto d = to_plant(everything(5));
  const auto in = bench_traffic(300);
  std::vector<Departure> out;
  out.reserve(10'000);
  AllocationCounter counter;
  can::Frame f;
  std::size_t sent = 0;
  for (const auto& a : in) {
    while (d.pop_due(a.t_ns, f)) ++sent;
    d.receive(a.frame, a.t_ns);
    (void)d.next_due_ns();
  }
  while (d.pop_due(10'000 * kMs, f)) ++sent;
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(sent, 800u);
}
