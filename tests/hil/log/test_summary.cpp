// The summaries' rejection counts by kind (issue 12.8): frames that the reassembler and the bench
// decoder reject show under their own kind, next to the totals.
#include <gtest/gtest.h>

#include "hil/log/summary.hpp"
#include "hil/node/frame_io.hpp"

namespace adrc::hil {
namespace {

can::Frame frame(std::uint32_t id, bool extended, std::initializer_list<std::uint8_t> bytes) {
  can::Frame f;
  f.id = id;
  f.extended = extended;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

TEST(Summary, RejectionsAreGivenByKind) {
  RxDispatcher rx;
  // Given three NodeStatus frames from node 50 without a start of transfer (tail 0x41),
  for (int i = 0; i < 3; ++i) rx.dispatch(frame(0x18015532u, true, {0, 0, 0, 0, 0, 0, 0, 0x41}), 0);
  // and a bench frame of an unknown ID,
  rx.dispatch(frame(0x7F0, false, {1, 2}), 0);
  // then each is counted under its kind.
  const Json d = dronecan_rejections_json(rx.dronecan_counters());
  EXPECT_EQ(d["missed_start"], 3u);
  EXPECT_EQ(d["bad_crc"], 0u);
  std::uint64_t sum = 0;
  for (const auto& [k, v] : d.items())
    if (k != "incomplete" && k != "timeout") sum += v.get<std::uint64_t>();
  EXPECT_EQ(sum, rx.dronecan_counters().rejected_frames());
  const Json b = bench_rejections_json(rx.bench_counters());
  std::uint64_t bench_sum = 0;
  for (const auto& [k, v] : b.items()) bench_sum += v.get<std::uint64_t>();
  EXPECT_EQ(bench_sum, rx.bench_counters().rejected());
  EXPECT_EQ(bench_sum, 1u);
}

}  // namespace
}  // namespace adrc::hil
