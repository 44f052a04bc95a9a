// SpscQueue, single-threaded: construction errors, FIFO order, drops when full, wrap-around,
// no heap. The two-thread stress tests are in test_handoff_stress.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::rt {
namespace {

TEST(SpscQueue, RejectsCapacitiesThatAreNotPowersOfTwoInRange) {
  for (std::size_t bad : {std::size_t{0}, std::size_t{3}, std::size_t{100}, std::size_t{1000},
                          SpscQueue<int>::kMaxCapacity + 1, SpscQueue<int>::kMaxCapacity * 2}) {
    try {
      SpscQueue<int> q(bad);
      ADD_FAILURE() << "capacity " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("capacity = " + std::to_string(bad)), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("power of two"), std::string::npos) << e.what();
    }
  }
  for (std::size_t good : {std::size_t{1}, std::size_t{2}, std::size_t{64}, std::size_t{4096}}) {
    EXPECT_EQ(SpscQueue<int>(good).capacity(), good);
  }
}

TEST(SpscQueue, EmptyQueuePopsNothingAndLeavesOutAlone) {
  SpscQueue<int> q(4);
  int out = 42;
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(out, 42);
  EXPECT_EQ(q.size_approx(), 0u);
}

TEST(SpscQueue, FillsToCapacityThenDropsAndCountsEachRefusal) {
  for (std::size_t cap : {1u, 2u, 8u, 256u}) {
    SpscQueue<std::uint32_t> q(cap);
    for (std::uint32_t i = 0; i < cap; ++i) ASSERT_TRUE(q.try_push(i)) << "cap " << cap;
    EXPECT_EQ(q.size_approx(), cap);
    for (int extra = 1; extra <= 5; ++extra) {
      EXPECT_FALSE(q.try_push(999));
      EXPECT_EQ(q.dropped(), static_cast<std::uint64_t>(extra));
    }
    EXPECT_EQ(q.pushed(), cap);
    // Then the queued items come out in order, and the refused ones never appear.
    std::uint32_t v = 0;
    for (std::uint32_t i = 0; i < cap; ++i) {
      ASSERT_TRUE(q.try_pop(v));
      EXPECT_EQ(v, i);
    }
    EXPECT_FALSE(q.try_pop(v));
    // And room is back.
    EXPECT_TRUE(q.try_push(7));
  }
}

TEST(SpscQueue, KeepsOrderAcrossManyWrapArounds) {
  SpscQueue<std::uint64_t> q(8);
  std::uint64_t next_in = 0, next_out = 0, v = 0;
  // Pushes and pops in uneven bursts so that head and tail cross the slot array many times.
  for (int round = 0; round < 5000; ++round) {
    const int pushes = 1 + round % 7;
    for (int i = 0; i < pushes; ++i) {
      if (q.try_push(next_in)) ++next_in;
    }
    const int pops = 1 + (round * 5) % 6;
    for (int i = 0; i < pops && q.try_pop(v); ++i) ASSERT_EQ(v, next_out++);
  }
  while (q.try_pop(v)) ASSERT_EQ(v, next_out++);
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(q.pushed(), next_in);
  EXPECT_GT(next_in, 8u * 1000);  // over a thousand trips round the slots
}

struct Telemetry {
  std::uint64_t seq;
  double q_WB[4];
  double torque_B_Nm[3];
};

TEST(SpscQueue, PushAndPopDoNotAllocate) {
  SpscQueue<Telemetry> q(16);
  Telemetry t{}, out{};
  std::uint64_t sum = 0;
  adrc::test::AllocationCounter counter;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    t.seq = i;
    q.try_push(t);
    q.try_push(t);
    if (q.try_pop(out)) sum += out.seq;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(q.dropped(), 0u);  // the full path was exercised too
  EXPECT_GT(sum, 0u);
}

}  // namespace
}  // namespace adrc::rt
