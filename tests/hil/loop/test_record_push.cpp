// push_record (hil/loop/record_push.hpp): in realtime a full log queue drops the record and
// counts it; in lockstep the loop waits for the log writer, so that nothing is lost.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "hil/loop/record_push.hpp"

namespace adrc::hil {
namespace {

TEST(RecordPush, RealtimeDropsAndCountsWhenTheQueueIsFull) {
  rt::SpscQueue<int> q(4);
  for (int i = 0; i < 10; ++i) push_record(q, i, RunMode::realtime);
  EXPECT_GT(q.dropped(), 0u);
  EXPECT_EQ(q.dropped() + q.size_approx(), 10u);
}

TEST(RecordPush, LockstepWaitsForASlowWriterAndLosesNothing) {
  rt::SpscQueue<int> q(4);
  constexpr int kRecords = 200;
  std::atomic<bool> done{false};
  std::vector<int> got;
  std::thread writer([&] {
    // A writer slower than the loop: one record per millisecond.
    while (!done.load() || q.size_approx() > 0) {
      int v = 0;
      if (q.try_pop(v)) got.push_back(v);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  for (int i = 0; i < kRecords; ++i) push_record(q, i, RunMode::lockstep);
  done.store(true);
  writer.join();
  EXPECT_EQ(q.dropped(), 0u);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kRecords));
  for (int i = 0; i < kRecords; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

}  // namespace
}  // namespace adrc::hil
