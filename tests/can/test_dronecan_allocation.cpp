// Dynamic node-ID allocation without I/O: the allocator and the allocatee against each other on
// an in-memory bus (real frames through the real transport), their rules one by one, and the
// allocation table in a file (restart with the table kept, corrupt files refused).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "can/allocation_file.hpp"
#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan/node_id_allocator.hpp"
#include "can/dronecan/reassembler.hpp"

namespace dc = adrc::can::dronecan;
using adrc::can::Frame;

namespace {

constexpr std::uint8_t kServerId = 1;
constexpr std::uint64_t kMs = 1000;

dc::UniqueId uid_of(std::uint32_t n) {
  dc::UniqueId u{};
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = static_cast<std::uint8_t>((n * 2654435761u) >> (i % 4 * 8));
  u[0] = static_cast<std::uint8_t>(n);
  u[1] = 0x5A;  // never all zeros (a zero unique ID matches nothing)
  u[15] = static_cast<std::uint8_t>(n >> 8);
  return u;
}

dc::Allocation request(std::uint8_t preferred, bool first, const dc::UniqueId& uid,
                       std::size_t offset, std::size_t n) {
  dc::Allocation a;
  a.node_id = preferred;
  a.first_part_of_unique_id = first;
  a.unique_id.assign(std::span<const std::uint8_t>(uid.data() + offset, n));
  return a;
}

// The three requests of a complete exchange, fed at `t`, `t + gap`, `t + 2 gap`.
dc::AllocatorAction exchange(dc::NodeIdAllocator& a, const dc::UniqueId& uid, std::uint8_t preferred,
                             std::uint64_t t, std::uint64_t gap = 100 * kMs) {
  EXPECT_EQ(a.on_allocation(request(preferred, true, uid, 0, 6), true, 0, t).kind,
            dc::AllocatorAction::Kind::followup);
  EXPECT_EQ(a.on_allocation(request(preferred, false, uid, 6, 6), true, 0, t + gap).kind,
            dc::AllocatorAction::Kind::followup);
  return a.on_allocation(request(preferred, false, uid, 12, 4), true, 0, t + 2 * gap);
}

// An in-memory bus: an allocator node and allocatees, each with its own reassembler, exchanging
// real frames; time advances in 1 ms steps.
class Bus {
 public:
  explicit Bus(dc::NodeIdAllocator* allocator) : allocator_(allocator) {}

  void add(const dc::AllocateeConfig& c, std::uint64_t start_us) {
    auto a = std::make_unique<Member>(c);
    a->allocatee.start(start_us);
    members_.push_back(std::move(a));
  }

  // Runs until every allocatee has an ID or `limit_us`; returns the time it took.
  std::optional<std::uint64_t> run(std::uint64_t limit_us) {
    for (; now_ <= limit_us; now_ += kMs) {
      for (auto& m : members_) {
        if (auto f = m->allocatee.poll(now_)) broadcast(*f, m.get());
      }
      if (std::all_of(members_.begin(), members_.end(),
                      [](const auto& m) { return m->allocatee.allocated(); })) {
        return now_;
      }
    }
    return std::nullopt;
  }

  const dc::NodeIdAllocatee& allocatee(std::size_t i) const { return members_[i]->allocatee; }
  std::size_t size() const { return members_.size(); }
  std::uint64_t allocator_frames() const { return allocator_frames_; }

 private:
  struct Member {
    explicit Member(const dc::AllocateeConfig& c)
        : allocatee(c), rx(dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, 0}) {}
    dc::NodeIdAllocatee allocatee;
    dc::Reassembler rx;
  };

  static std::optional<dc::Allocation> receive(dc::Reassembler& rx, const Frame& f,
                                               std::uint64_t now, bool& anonymous) {
    dc::RxTransfer t;
    if (rx.accept(f, now, t) != dc::RxStatus::complete) return std::nullopt;
    if (t.data_type_id != dc::Allocation::kDataTypeId) return std::nullopt;
    dc::Allocation msg;
    if (dc::decode(t.payload, msg) != dc::DecodeStatus::ok) return std::nullopt;
    anonymous = t.anonymous;
    return msg;
  }

  // Delivers a frame to everyone but its sender; the allocator answers at once.
  void broadcast(const Frame& f, const Member* sender) {
    for (auto& m : members_) {
      if (m.get() == sender) continue;
      bool anon = false;
      if (auto msg = receive(m->rx, f, now_, anon)) m->allocatee.on_allocation(*msg, anon, now_);
    }
    if (sender == nullptr) return;
    bool anon = false;
    const auto msg = receive(server_rx_, f, now_, anon);
    if (!msg) return;
    const dc::AllocatorAction act = allocator_->on_allocation(*msg, anon, 0, now_);
    if (act.kind == dc::AllocatorAction::Kind::none) return;
    dc::TxFrames tx;
    EXPECT_EQ(dc::encode_message(act.response, 30, kServerId, tids_, tx), dc::TxStatus::ok);
    for (const Frame& r : tx.view()) {
      ++allocator_frames_;
      broadcast(r, nullptr);
    }
  }

  dc::NodeIdAllocator* allocator_;
  std::vector<std::unique_ptr<Member>> members_;
  dc::Reassembler server_rx_{dc::ReassemblerConfig{dc::accept_node_types, 2'000'000, kServerId}};
  dc::TransferIdTable tids_;
  std::uint64_t now_ = 0;
  std::uint64_t allocator_frames_ = 0;
};

dc::NodeIdAllocator make_allocator(const dc::AllocationTable& table = {},
                                   dc::AllocationStore* store = nullptr) {
  return dc::NodeIdAllocator(dc::AllocatorConfig{kServerId}, table, store);
}

class MemoryStore : public dc::AllocationStore {
 public:
  bool save(const dc::AllocationTable& t) noexcept override {
    ++saves;
    if (fail) return false;
    saved = t;
    return true;
  }
  std::string_view error() const noexcept override { return "disk full (test)"; }
  dc::AllocationTable saved;
  int saves = 0;
  bool fail = false;
};

}  // namespace

// ---- the allocator's rules ------------------------------------------------------------------

TEST(NodeIdAllocator, ThreeStagesGiveTheHighestFreeIdWithoutPreference) {
  auto a = make_allocator();
  const dc::UniqueId uid = uid_of(1);
  // Stage 1 answered with the 6 bytes received, stage 2 with 12, stage 3 with all 16 and the ID.
  auto s1 = a.on_allocation(request(0, true, uid, 0, 6), true, 0, 0);
  ASSERT_EQ(s1.kind, dc::AllocatorAction::Kind::followup);
  EXPECT_EQ(s1.response.node_id, 0);
  EXPECT_EQ(s1.response.unique_id.len, 6);
  auto s2 = a.on_allocation(request(0, false, uid, 6, 6), true, 0, 300 * kMs);
  ASSERT_EQ(s2.kind, dc::AllocatorAction::Kind::followup);
  EXPECT_EQ(s2.response.unique_id.len, 12);
  auto s3 = a.on_allocation(request(0, false, uid, 12, 4), true, 0, 600 * kMs);
  ASSERT_EQ(s3.kind, dc::AllocatorAction::Kind::allocated);
  EXPECT_EQ(s3.response.node_id, 125);
  EXPECT_TRUE(std::equal(uid.begin(), uid.end(), s3.response.unique_id.data.begin()));
  EXPECT_TRUE(s3.new_entry);
  EXPECT_EQ(a.table().find(uid), 125);
  // The next one without preference gets 124.
  EXPECT_EQ(exchange(a, uid_of(2), 0, kMs * 2000).response.node_id, 124);
  // The same unique ID again: the same node ID, whatever it prefers now.
  const auto again = exchange(a, uid, 10, kMs * 4000);
  EXPECT_EQ(again.response.node_id, 125);
  EXPECT_FALSE(again.new_entry);
  EXPECT_EQ(a.counters().allocations, 3u);
  EXPECT_EQ(a.counters().new_entries, 2u);
}

TEST(NodeIdAllocator, PreferredIdHonouredWhenFreeElseUpwardThenDownward) {
  auto a = make_allocator();
  EXPECT_EQ(exchange(a, uid_of(1), 42, 0).response.node_id, 42);
  EXPECT_EQ(exchange(a, uid_of(2), 42, 1000 * kMs).response.node_id, 43);  // taken: upward
  EXPECT_EQ(exchange(a, uid_of(3), 125, 2000 * kMs).response.node_id, 125);
  EXPECT_EQ(exchange(a, uid_of(4), 125, 3000 * kMs).response.node_id, 124);  // top: downward
  // 126 and 127 are the maintenance tools': a preference for them counts as none.
  EXPECT_EQ(exchange(a, uid_of(5), 127, 4000 * kMs).response.node_id, 123);
  EXPECT_EQ(exchange(a, uid_of(6), 126, 5000 * kMs).response.node_id, 122);
  // The allocator's own ID is never handed out.
  EXPECT_EQ(exchange(a, uid_of(7), kServerId, 6000 * kMs).response.node_id, 2);
}

TEST(NodeIdAllocator, StaticNodesSeenInNodeStatusAreOccupied) {
  auto a = make_allocator();
  a.on_node_status(42);
  a.on_node_status(125);
  EXPECT_TRUE(a.occupied(42));
  EXPECT_EQ(exchange(a, uid_of(1), 42, 0).response.node_id, 43);
  EXPECT_EQ(exchange(a, uid_of(2), 0, 1000 * kMs).response.node_id, 124);
  // NodeStatus from the allocator's own ID: someone else uses it.
  a.on_node_status(kServerId);
  EXPECT_EQ(a.counters().own_id_seen, 1u);
}

TEST(NodeIdAllocator, NodesSeenWithoutAnEntryAreIdentifiedOrRecordedAsMock) {
  MemoryStore store;
  dc::NodeIdAllocator a(dc::AllocatorConfig{kServerId}, {}, &store);
  a.on_node_status(30);
  a.on_node_status(31);
  a.on_node_status(32);
  EXPECT_EQ(a.next_node_to_identify(), 30);
  EXPECT_EQ(a.next_node_to_identify(), 31);
  EXPECT_EQ(a.next_node_to_identify(), 32);
  EXPECT_EQ(a.next_node_to_identify(), std::nullopt);  // all three are being identified
  a.on_node_info(30, uid_of(30));
  a.on_node_info_failed(31);
  a.on_node_info(32, dc::UniqueId{});  // answered, but no unique ID: nothing to match it by
  ASSERT_EQ(store.saved.size(), 3u);
  EXPECT_EQ(store.saved.entry_for_node(30)->origin, dc::AllocationEntry::Origin::identified);
  EXPECT_EQ(store.saved.entry_for_node(31)->origin, dc::AllocationEntry::Origin::mock);
  EXPECT_EQ(store.saved.entry_for_node(32)->origin, dc::AllocationEntry::Origin::mock);
  EXPECT_EQ(a.counters().identified, 1u);
  EXPECT_EQ(a.counters().mock_entries, 2u);
  // The identified node asking for an ID (it restarted as a dynamic node) gets its own back.
  EXPECT_EQ(exchange(a, uid_of(30), 0, 0).response.node_id, 30);
  // A zero unique ID never matches a mock entry.
  EXPECT_EQ(exchange(a, dc::UniqueId{}, 31, 1000 * kMs).response.node_id, 33);
  // Already in the table: nothing to identify.
  a.on_node_status(30);
  EXPECT_EQ(a.next_node_to_identify(), std::nullopt);
}

TEST(NodeIdAllocator, AFollowUpLaterThan500MsResetsTheExchange) {
  auto a = make_allocator();
  const dc::UniqueId uid = uid_of(9);
  ASSERT_EQ(a.on_allocation(request(0, true, uid, 0, 6), true, 0, 0).kind,
            dc::AllocatorAction::Kind::followup);
  ASSERT_EQ(a.on_allocation(request(0, false, uid, 6, 6), true, 0, 499 * kMs).kind,
            dc::AllocatorAction::Kind::followup);
  EXPECT_EQ(a.exchange_bytes(), 12u);
  // Stage 3 arrives 501 ms after stage 2: the exchange was reset, stage 3 is unexpected.
  EXPECT_EQ(a.on_allocation(request(0, false, uid, 12, 4), true, 0, 1000 * kMs).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().exchange_timeouts, 1u);
  EXPECT_EQ(a.counters().unexpected_stage, 1u);
  EXPECT_EQ(a.exchange_bytes(), 0u);
  EXPECT_EQ(a.table().size(), 0u);
  // A whole new exchange works.
  EXPECT_EQ(exchange(a, uid, 0, 2000 * kMs).kind, dc::AllocatorAction::Kind::allocated);
}

TEST(NodeIdAllocator, AFirstStageAlwaysStartsANewExchange) {
  auto a = make_allocator();
  const dc::UniqueId x = uid_of(1), y = uid_of(2);
  a.on_allocation(request(0, true, x, 0, 6), true, 0, 0);
  a.on_allocation(request(0, false, x, 6, 6), true, 0, 100 * kMs);
  // Y's first stage interrupts X's exchange half way.
  const auto s = a.on_allocation(request(0, true, y, 0, 6), true, 0, 150 * kMs);
  ASSERT_EQ(s.kind, dc::AllocatorAction::Kind::followup);
  EXPECT_TRUE(std::equal(y.begin(), y.begin() + 6, s.response.unique_id.data.begin()));
  EXPECT_EQ(a.counters().exchange_restarts, 1u);
  // X's third stage no longer fits (the allocator expects Y's second).
  EXPECT_EQ(a.on_allocation(request(0, false, x, 12, 4), true, 0, 200 * kMs).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().unexpected_stage, 1u);
  a.on_allocation(request(0, false, y, 6, 6), true, 0, 250 * kMs);
  const auto done = a.on_allocation(request(0, false, y, 12, 4), true, 0, 300 * kMs);
  ASSERT_EQ(done.kind, dc::AllocatorAction::Kind::allocated);
  EXPECT_EQ(a.table().find(y), done.response.node_id);
  EXPECT_FALSE(a.table().find(x));
}

TEST(NodeIdAllocator, MalformedRequestsAndOtherAllocatorsAreCountedAndIgnored) {
  auto a = make_allocator();
  const dc::UniqueId uid = uid_of(3);
  // Unique-ID lengths that fit no stage: 5 in a first stage, 3 or 16 in a follow-up.
  EXPECT_EQ(a.on_allocation(request(0, true, uid, 0, 5), true, 0, 0).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.on_allocation(request(0, false, uid, 0, 3), true, 0, 0).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.on_allocation(request(0, false, uid, 0, 16), true, 0, 0).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().malformed_requests, 3u);
  // A second stage without a first.
  EXPECT_EQ(a.on_allocation(request(0, false, uid, 6, 6), true, 0, 0).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().unexpected_stage, 1u);
  // Another allocator's (non-anonymous) messages: counted, never answered.
  EXPECT_EQ(a.on_allocation(request(0, false, uid, 0, 6), false, 5, 0).kind,
            dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().other_allocator, 1u);
  // A malformed request in the middle of an exchange does not reset it.
  a.on_allocation(request(0, true, uid, 0, 6), true, 0, 0);
  a.on_allocation(request(0, false, uid, 0, 2), true, 0, 10 * kMs);
  EXPECT_EQ(a.exchange_bytes(), 6u);
  // A single-stage request with the whole unique ID (CAN FD) is served at once.
  EXPECT_EQ(a.on_allocation(request(0, true, uid_of(4), 0, 16), true, 0, 20 * kMs).kind,
            dc::AllocatorAction::Kind::allocated);
}

TEST(NodeIdAllocator, NoFreeIdAndFailedSavesAnswerNothing) {
  dc::AllocationTable full;
  for (std::uint8_t id = 2; id <= 125; ++id) ASSERT_EQ(full.add({uid_of(id), id}), dc::AllocationTable::AddStatus::ok);
  auto a = make_allocator(full);
  EXPECT_EQ(exchange(a, uid_of(500), 0, 0).kind, dc::AllocatorAction::Kind::none);
  EXPECT_EQ(a.counters().no_free_node_id, 1u);
  // A known unique ID still gets its ID in a full table.
  EXPECT_EQ(exchange(a, uid_of(77), 0, 1000 * kMs).response.node_id, 77);

  MemoryStore store;
  store.fail = true;
  dc::NodeIdAllocator b(dc::AllocatorConfig{kServerId}, {}, &store);
  EXPECT_EQ(exchange(b, uid_of(1), 0, 0).kind, dc::AllocatorAction::Kind::none);
  EXPECT_EQ(b.counters().save_failures, 1u);
  EXPECT_EQ(b.table().size(), 0u);  // rolled back: the allocatee will ask again
  EXPECT_EQ(b.last_save_error(), "disk full (test)");
  store.fail = false;
  EXPECT_EQ(exchange(b, uid_of(1), 0, 1000 * kMs).response.node_id, 125);
  EXPECT_EQ(store.saved.size(), 1u);
}

TEST(NodeIdAllocator, AnExchangeAllocatesNothing) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  auto a = make_allocator();
  adrc::test::AllocationCounter counter;
  for (std::uint32_t i = 0; i < 100; ++i) (void)exchange(a, uid_of(i), 0, i * 1000 * kMs);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(a.table().size(), 100u);
}

// ---- the allocatee's rules ------------------------------------------------------------------

namespace {

dc::Allocation decode_request(const Frame& f) {
  EXPECT_TRUE(f.extended);
  const dc::CanId id = dc::parse_can_id(f.id);
  EXPECT_TRUE(id.anonymous);
  EXPECT_EQ(id.data_type_id, dc::Allocation::kDataTypeId);
  const std::span<const std::uint8_t> payload(f.data.data(), f.len - 1u);
  EXPECT_EQ(id.discriminator, dc::anonymous_discriminator(payload));
  dc::Allocation a;
  EXPECT_EQ(dc::decode(payload, a), dc::DecodeStatus::ok);
  return a;
}

// Polls every millisecond from `from` until a frame comes (or `to`); returns the time and frame.
std::optional<std::pair<std::uint64_t, Frame>> next_frame(dc::NodeIdAllocatee& a,
                                                          std::uint64_t from, std::uint64_t to) {
  for (std::uint64_t t = from; t <= to; t += kMs) {
    if (auto f = a.poll(t)) return std::make_pair(t, *f);
  }
  return std::nullopt;
}

dc::Allocation allocator_says(const dc::UniqueId& uid, std::size_t bytes, std::uint8_t node_id = 0) {
  dc::Allocation a;
  a.node_id = node_id;
  a.unique_id.assign(std::span<const std::uint8_t>(uid.data(), bytes));
  return a;
}

}  // namespace

TEST(NodeIdAllocatee, FirstStageRequestsEvery600To1000MsUntilAnswered) {
  const dc::UniqueId uid = uid_of(5);
  dc::NodeIdAllocatee a(dc::AllocateeConfig{uid, 42, 30, 7});
  EXPECT_FALSE(a.poll(0));  // not started
  a.start(0);
  std::uint64_t last = 0;
  std::uint8_t expected_tid = 0;
  for (int i = 0; i < 20; ++i) {
    auto got = next_frame(a, last + kMs, last + 1001 * kMs);
    ASSERT_TRUE(got) << "request " << i;
    const std::uint64_t period = got->first - last;
    EXPECT_GE(period, 600 * kMs);
    EXPECT_LE(period, 1000 * kMs + kMs);
    const dc::Allocation r = decode_request(got->second);
    EXPECT_TRUE(r.first_part_of_unique_id);
    EXPECT_EQ(r.node_id, 42);
    EXPECT_TRUE(std::equal(uid.begin(), uid.begin() + 6, r.unique_id.data.begin()));
    EXPECT_EQ(r.unique_id.len, 6);
    EXPECT_EQ(dc::parse_tail(got->second.data[got->second.len - 1]).transfer_id, expected_tid++);
    EXPECT_EQ(dc::parse_can_id(got->second.id).priority, 30);
    last = got->first;
  }
  EXPECT_EQ(a.counters().first_stage_requests, 20u);
}

TEST(NodeIdAllocatee, AnyAllocationMessageRestartsTheRequestTimer) {
  dc::NodeIdAllocatee a(dc::AllocateeConfig{uid_of(5), 0, 30, 11});
  a.start(0);
  // Other traffic every 500 ms keeps it quiet for 5 s.
  for (std::uint64_t t = 0; t < 5000 * kMs; t += kMs) {
    if (t % (500 * kMs) == 0) a.on_allocation(allocator_says(uid_of(99), 6), false, t);
    ASSERT_FALSE(a.poll(t)) << "at " << t / kMs << " ms";
  }
  EXPECT_TRUE(next_frame(a, 5000 * kMs, 6000 * kMs));
}

TEST(NodeIdAllocatee, FollowsUpWithTheNextBytesAfter0To400MsAndTakesItsId) {
  const dc::UniqueId uid = uid_of(8);
  dc::NodeIdAllocatee a(dc::AllocateeConfig{uid, 0, 30, 3});
  a.start(0);
  auto first = next_frame(a, 0, 1000 * kMs);
  ASSERT_TRUE(first);
  std::uint64_t t = first->first;
  a.on_allocation(allocator_says(uid, 6), false, t);
  auto second = next_frame(a, t, t + 401 * kMs);
  ASSERT_TRUE(second);
  EXPECT_LE(second->first - t, 400 * kMs);
  dc::Allocation r = decode_request(second->second);
  EXPECT_FALSE(r.first_part_of_unique_id);
  EXPECT_TRUE(std::equal(uid.begin() + 6, uid.begin() + 12, r.unique_id.data.begin()));
  t = second->first;
  a.on_allocation(allocator_says(uid, 12), false, t);
  auto third = next_frame(a, t, t + 401 * kMs);
  ASSERT_TRUE(third);
  r = decode_request(third->second);
  EXPECT_EQ(r.unique_id.len, 4);
  EXPECT_TRUE(std::equal(uid.begin() + 12, uid.end(), r.unique_id.data.begin()));
  // Rule E: the whole unique ID with node ID 0 is not an allocation; with 77 it is.
  a.on_allocation(allocator_says(uid, 16, 0), false, third->first);
  EXPECT_FALSE(a.allocated());
  a.on_allocation(allocator_says(uid, 16, 77), false, third->first + kMs);
  EXPECT_TRUE(a.allocated());
  EXPECT_EQ(a.node_id(), 77);
  EXPECT_FALSE(next_frame(a, third->first, third->first + 5000 * kMs));  // it stopped asking
  EXPECT_EQ(a.counters().followups, 2u);
}

TEST(NodeIdAllocatee, AbandonsItsFollowUpWhenAnotherAllocationIsHeard) {
  const dc::UniqueId uid = uid_of(8);
  dc::NodeIdAllocatee a(dc::AllocateeConfig{uid, 0, 30, 3});
  a.start(0);
  auto first = next_frame(a, 0, 1000 * kMs);
  ASSERT_TRUE(first);
  const std::uint64_t t = first->first;
  a.on_allocation(allocator_says(uid, 6), false, t);
  // Another allocatee's first stage at once: the follow-up is off, back to the request timer.
  a.on_allocation(dc::Allocation{}, true, t);
  auto next = next_frame(a, t + kMs, t + 1001 * kMs);
  ASSERT_TRUE(next);
  EXPECT_GE(next->first - t, 600 * kMs);
  EXPECT_TRUE(decode_request(next->second).first_part_of_unique_id);
  EXPECT_EQ(a.counters().followups_abandoned, 1u);
  // A response for another unique ID: no follow-up either.
  a.on_allocation(allocator_says(uid_of(9), 6), false, next->first);
  auto after = next_frame(a, next->first + kMs, next->first + 1001 * kMs);
  ASSERT_TRUE(after);
  EXPECT_TRUE(decode_request(after->second).first_part_of_unique_id);
  EXPECT_EQ(a.counters().mismatches, 1u);
}

TEST(NodeIdAllocatee, TheSameSeedReplaysTheSameTiming) {
  auto times = [](std::uint64_t seed) {
    dc::NodeIdAllocatee a(dc::AllocateeConfig{uid_of(1), 0, 30, seed});
    a.start(0);
    std::vector<std::uint64_t> ts;
    for (std::uint64_t t = 0; t < 10'000 * kMs; t += kMs) {
      if (a.poll(t)) ts.push_back(t);
    }
    return ts;
  };
  EXPECT_EQ(times(5), times(5));
  EXPECT_NE(times(5), times(6));
}

TEST(NodeIdAllocatee, RefusesAPreferenceAbove127) {
  EXPECT_THROW(dc::NodeIdAllocatee(dc::AllocateeConfig{uid_of(1), 128}), std::invalid_argument);
}

// ---- allocator and allocatees together -------------------------------------------------------

TEST(AllocationOnABus, OneAllocateeGetsItsPreferredIdInUnderTwoSeconds) {
  auto server = make_allocator();
  Bus bus(&server);
  bus.add(dc::AllocateeConfig{uid_of(1), 73, 30, 1}, 0);
  const auto t = bus.run(10'000 * kMs);
  ASSERT_TRUE(t);
  EXPECT_EQ(bus.allocatee(0).node_id(), 73);
  // 600..1000 ms to the first request, two follow-ups of at most 400 ms each.
  EXPECT_LE(*t, 1800 * kMs);
  EXPECT_EQ(bus.allocator_frames(), 1u + 3u + 3u);  // 7, 13 and 17 bytes: 1, 3 and 3 frames
}

TEST(AllocationOnABus, SeveralAllocateesAtOnceAllGetDistinctIds) {
  // Fixed seeds; several allocatees started together, some with the same preference, some with
  // the same first six bytes of unique ID (told apart only by the later stages).
  std::uint64_t worst = 0;
  for (std::uint64_t trial = 0; trial < 40; ++trial) {
    auto server = make_allocator();
    Bus bus(&server);
    const std::size_t n = 2 + trial % 7;  // 2..8
    for (std::size_t i = 0; i < n; ++i) {
      dc::UniqueId uid = uid_of(static_cast<std::uint32_t>(100 + i));
      if (i % 3 == 1) std::copy_n(uid_of(100).begin(), 6, uid.begin());  // shared prefix
      const std::uint8_t preferred = i % 2 == 0 ? 20 : 0;
      bus.add(dc::AllocateeConfig{uid, preferred, 30, trial * 100 + i + 1}, 0);
    }
    const auto t = bus.run(60'000 * kMs);
    ASSERT_TRUE(t) << "trial " << trial << ": not everyone was allocated within 60 s";
    std::set<std::uint8_t> ids;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t id = bus.allocatee(i).node_id();
      EXPECT_GE(id, 1);
      EXPECT_LE(id, 125);
      EXPECT_NE(id, kServerId);
      ids.insert(id);
    }
    EXPECT_EQ(ids.size(), n) << "trial " << trial << ": two allocatees share a node ID";
    EXPECT_TRUE(ids.count(20)) << "the preferred ID went to one of those who asked for it";
    EXPECT_EQ(server.table().size(), n);
    if (n == 4) worst = std::max(worst, *t);
  }
  // Four allocatees take about one 600..1000 ms request period plus two follow-up delays each,
  // one after another, plus collisions: well under 10 s.
  EXPECT_LT(worst, 10'000 * kMs) << "worst time for 4 allocatees: " << worst / kMs << " ms";
  std::printf("4 allocatees at once (simulated bus, 7 seeds): worst %.2f s\n", worst / 1e6);
}

TEST(AllocationOnABus, AnAllocatorRestartedWithItsTableGivesTheSameIds) {
  MemoryStore store;
  std::map<std::size_t, std::uint8_t> first;
  {
    dc::NodeIdAllocator server(dc::AllocatorConfig{kServerId}, {}, &store);
    Bus bus(&server);
    for (std::size_t i = 0; i < 3; ++i) bus.add(dc::AllocateeConfig{uid_of(static_cast<std::uint32_t>(i)), 0, 30, i + 1}, 0);
    ASSERT_TRUE(bus.run(30'000 * kMs));
    for (std::size_t i = 0; i < 3; ++i) first[i] = bus.allocatee(i).node_id();
  }
  // Power cycle: a new allocator from the saved table; the nodes now prefer other IDs.
  dc::NodeIdAllocator server(dc::AllocatorConfig{kServerId}, store.saved, &store);
  Bus bus(&server);
  for (std::size_t i = 0; i < 3; ++i) bus.add(dc::AllocateeConfig{uid_of(static_cast<std::uint32_t>(i)), 10, 30, i + 50}, 0);
  ASSERT_TRUE(bus.run(30'000 * kMs));
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(bus.allocatee(i).node_id(), first[i]);
}

// ---- the table in a file ---------------------------------------------------------------------

namespace {

class TableFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("adrc-dna-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "dna.table").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& text) { std::ofstream(path_) << text; }
  std::string load_error() {
    try {
      adrc::can::FileAllocationStore(path_).load();
    } catch (const adrc::can::AllocationFileError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
  std::string path_;
};

}  // namespace

TEST_F(TableFile, AMissingFileIsAnEmptyTableAndSavedTablesLoadBack) {
  adrc::can::FileAllocationStore store(path_);
  EXPECT_EQ(store.load().size(), 0u);
  dc::AllocationTable t;
  ASSERT_EQ(t.add({uid_of(1), 125, dc::AllocationEntry::Origin::allocated}), dc::AllocationTable::AddStatus::ok);
  ASSERT_EQ(t.add({uid_of(2), 20, dc::AllocationEntry::Origin::identified}), dc::AllocationTable::AddStatus::ok);
  ASSERT_EQ(t.add({dc::UniqueId{}, 21, dc::AllocationEntry::Origin::mock}), dc::AllocationTable::AddStatus::ok);
  ASSERT_TRUE(store.save(t)) << store.error();
  EXPECT_FALSE(std::filesystem::exists(path_ + ".tmp"));
  const dc::AllocationTable back = store.load();
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.find(uid_of(1)), 125);
  EXPECT_EQ(back.find(uid_of(2)), 20);
  EXPECT_EQ(back.entry_for_node(21)->origin, dc::AllocationEntry::Origin::mock);
  std::ifstream in(path_);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("125 "), std::string::npos);
  EXPECT_NE(text.find("end 3"), std::string::npos);
}

TEST_F(TableFile, AllocationsThroughTheFileStoreSurviveARestart) {
  std::uint8_t id = 0;
  {
    adrc::can::FileAllocationStore store(path_);
    dc::NodeIdAllocator a(dc::AllocatorConfig{kServerId}, store.load(), &store);
    id = exchange(a, uid_of(3), 50, 0).response.node_id;
    EXPECT_EQ(id, 50);
  }
  adrc::can::FileAllocationStore store(path_);
  dc::NodeIdAllocator a(dc::AllocatorConfig{kServerId}, store.load(), &store);
  EXPECT_EQ(exchange(a, uid_of(3), 0, 0).response.node_id, id);
}

TEST_F(TableFile, CorruptFilesAreClearErrorsNamingTheLine) {
  const std::string head = "adrc-hil-dna-table 1\n";
  const std::string uid = " 44c08b635e05f4bc1096df11a8ba5447 allocated\n";
  struct Case {
    std::string text, needle;
  };
  const std::vector<Case> cases = {
      {"", "no header"},
      {"garbage\n", ":1: expected the header"},
      {"adrc-hil-dna-table 2\nend 0\n", "unsupported table version 2"},
      {head + "125" + uid, "no 'end N' line"},
      {head + "125" + uid + "end 2\n", ":3: 'end 2' but 1 entries"},
      {head + "125" + uid + "124" + uid + "end 2\n", ":3: unique ID already in the table"},
      {head + "125" + uid + "125 00000000000000000000000000000001 mock\nend 2\n",
       ":3: node ID already in the table"},
      {head + "0" + uid + "end 1\n", ":2: node ID '0' outside 1..127"},
      {head + "128" + uid + "end 1\n", "outside 1..127"},
      {head + "x" + uid + "end 1\n", "node ID 'x'"},
      {head + "12 44c08b635e05f4bc1096df11a8ba54 allocated\nend 1\n", "not 32 hex digits"},
      {head + "12 44c08b635e05f4bc1096df11a8ba54zz allocated\nend 1\n", "not 32 hex digits"},
      {head + "12 44c08b635e05f4bc1096df11a8ba5447 stolen\nend 1\n", "origin 'stolen'"},
      {head + "12 44c08b635e05f4bc1096df11a8ba5447\nend 1\n", "expected 'NODE_ID UNIQUE_ID ORIGIN'"},
      {head + "end 0\n12" + uid, ":3: text after the 'end' line"},
  };
  for (const Case& c : cases) {
    write(c.text);
    const std::string err = load_error();
    EXPECT_NE(err.find(c.needle), std::string::npos) << "text:\n" << c.text << "error: " << err;
    EXPECT_NE(err.find(path_), std::string::npos) << err;
    EXPECT_NE(err.find("corrupt"), std::string::npos) << err;
  }
  // Comments, blank lines and CRLF are fine.
  write("# table\n\r\n" + head + "# entry\n125" + uid + "end 1\r\n");
  EXPECT_EQ(load_error(), "");
}

TEST_F(TableFile, OneTableServesOneServerAtATime) {
  adrc::can::FileAllocationStore first(path_);
  first.lock();
  adrc::can::FileAllocationStore second(path_);
  try {
    second.lock();
    ADD_FAILURE() << "a second store locked the same table";
  } catch (const adrc::can::AllocationFileError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another allocation server"), std::string::npos)
        << e.what();
  }
  first.lock();  // again: a no-op
  {
    adrc::can::FileAllocationStore third(path_ + ".other");
    third.lock();  // another table: fine
  }
}

TEST_F(TableFile, ASaveThatCannotWriteFailsWithTheReasonAndKeepsTheOldFile) {
  adrc::can::FileAllocationStore store(path_);
  dc::AllocationTable t;
  t.add({uid_of(1), 100});
  ASSERT_TRUE(store.save(t));
  // The temporary file's place is taken by a directory: creating it fails.
  std::filesystem::create_directory(path_ + ".tmp");
  t.add({uid_of(2), 101});
  EXPECT_FALSE(store.save(t));
  EXPECT_NE(store.error().find("cannot create"), std::string_view::npos) << store.error();
  EXPECT_EQ(store.load().size(), 1u);  // the old table is intact
  // A store in a directory that does not exist.
  adrc::can::FileAllocationStore nowhere((dir_ / "no" / "such" / "dir" / "t").string());
  EXPECT_FALSE(nowhere.save(t));
  EXPECT_NE(nowhere.error().find("No such file"), std::string_view::npos) << nowhere.error();
}
