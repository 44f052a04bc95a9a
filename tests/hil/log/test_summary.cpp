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

TEST(Summary, AnAnonymousServiceFrameIsGivenUnderItsKindAndInTheTotal) {
  RxDispatcher rx;
  // Given a GetNodeInfo request to node 10 from source 0 (service frames are never anonymous),
  rx.dispatch(frame(0x18018A80u, true, {0xC0}), 0);
  // then the summary names its kind, and the kinds add up to the total.
  const Json d = dronecan_rejections_json(rx.dronecan_counters());
  ASSERT_TRUE(d.contains("anonymous_service")) << d.dump();
  EXPECT_EQ(d["anonymous_service"], 1u);
  EXPECT_EQ(rx.dronecan_counters().rejected_frames(), 1u);
}

// Counts the fields a visitor lists: for structs of std::uint64_t counters only, a visitor that
// lists them all gives sizeof / 8. A counter added to the struct without its line in the visitor
// (and so missing from every summary) fails here.
template <class T, class Visit>
std::size_t visited(const T& t, Visit visit) {
  std::size_t n = 0;
  visit(t, [&n](const char*, const std::uint64_t&) { ++n; });
  return n;
}
template <class T>
std::size_t visited_counters() {
  return visited(T{}, [](const T& c, auto&& v) { visit_counters(c, v); });
}

TEST(Summary, EveryCounterOfTheNodesAndThePlantIsInItsVisitor) {
  EXPECT_EQ(visited_counters<ControllerNodeCounters>(), sizeof(ControllerNodeCounters) / 8);
  EXPECT_EQ(visited_counters<ImuCheckCounters>(), sizeof(ImuCheckCounters) / 8);
  EXPECT_EQ(visited_counters<FailsafeCounters>(), sizeof(FailsafeCounters) / 8);
  EXPECT_EQ(visited_counters<PlantNodeCounters>(), sizeof(PlantNodeCounters) / 8);
  EXPECT_EQ(visited_counters<plant::PlantCounters>(), sizeof(plant::PlantCounters) / 8);
  // The decoders' rejection kinds: every counter but the bench's `decoded`, and the
  // reassembler's frames, transfers (3), discarded, incomplete and timeout.
  EXPECT_EQ(visited(can::bench::BenchCounters{},
                    [](const auto& c, auto&& v) { can::bench::visit_rejections(c, v); }),
            sizeof(can::bench::BenchCounters) / 8 - 1);
  EXPECT_EQ(visited(can::dronecan::RxCounters{},
                    [](const auto& c, auto&& v) { can::dronecan::visit_rejections(c, v); }),
            sizeof(can::dronecan::RxCounters) / 8 - 7);
}

TEST(Summary, CountersJsonGivesEveryCounterUnderItsNameInOrder) {
  ControllerNodeCounters c;
  c.held = 3;
  c.references_rejected = 2;
  const Json j = counters_json(c);
  EXPECT_EQ(j.size(), sizeof(ControllerNodeCounters) / 8);
  EXPECT_EQ(j["held_commands"], 3u);
  EXPECT_EQ(j["references_rejected"], 2u);
  EXPECT_EQ(j.begin().key(), "samples");
}

}  // namespace
}  // namespace adrc::hil
