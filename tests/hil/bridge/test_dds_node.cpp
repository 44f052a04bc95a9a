// The DDS threads of a HIL process in one test process (labels dds, threads: also under TSan):
// this test thread plays the RT loop (tap.offer / tap.status), real DDS readers and writers play
// the tools. Given a DdsNode,
//   - every record offered arrives as Telemetry, in order, with the sample counter +1, and with
//     decimation N every N-th record; the source time stamp is the RT push;
//   - a reference written before the node started is taken (transient-local);
//   - a valid reference reaches the RT thread's mailbox once (repeats do not restart it); NaN,
//     non-unit, out-of-limit and wrong-vehicle references are rejected, counted, and BenchStatus
//     shows the counts and the last reason, while the mailbox keeps the valid one;
//   - BenchStatus comes at about 10 Hz and carries the loop's counters;
//   - with the writer thread stalled on purpose, offer() never waits, the drops are counted
//     and BenchStatus shows them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "dds/clock.hpp"
#include "dds/reference_builders.hpp"
#include "dds_test_support.hpp"
#include "hil/bridge/dds_bridge.hpp"
#include "rt/clock.hpp"
#include "stall_hook.hpp"

namespace adrc::hil {
namespace {

using namespace std::chrono_literals;

ControllerRecord record(std::uint64_t k) {
  ControllerRecord r;
  r.seq = k;
  r.step_index = k;
  r.t_s = 0.001 * static_cast<double>(k);
  r.q_WB = {1, 0, 0, 0};
  r.w_WB_B = {0.001 * static_cast<double>(k), 0, 0};
  r.rx_ns = static_cast<std::int64_t>(k) * 1'000'000;
  return r;
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

class DdsNodeTest : public ::testing::Test {
 protected:
  DdsNode<ControllerRecord>::Config config(const std::string& tag) {
    DdsNode<ControllerRecord>::Config c;
    const dds::BusConfig bus = test::test_bus(tag);
    c.options.domain = bus.domain_id;
    c.options.topic_prefix = bus.topic_prefix;
    c.options.vehicle_id = 7;
    c.period_ns = 1'000'000;
    return c;
  }
  // Takes every Telemetry sample available into `out`.
  template <class T>
  static void take_all(dds::Reader<T>& reader, std::vector<T>& out,
                       std::vector<dds_time_t>* stamps = nullptr) {
    dds::SampleBuffer<T, 64> buf;
    for (;;) {
      const dds::TakeResult r = reader.take(buf);
      if (r.count == 0) return;
      for (std::size_t i = 0; i < r.count; ++i) {
        if (!buf.valid(i)) continue;
        out.push_back(buf[i]);
        if (stamps) stamps->push_back(buf.info(i).source_timestamp);
      }
    }
  }
};

TEST_F(DdsNodeTest, EveryNthRecordArrivesInOrderStampedAtThePush) {
  for (std::uint32_t n : {1u, 3u}) {
    auto cfg = config("tel" + std::to_string(n));
    cfg.options.telemetry_decimation = n;
    ReferenceMailbox mailbox;
    DdsNode<ControllerRecord> node(cfg, &mailbox, ReferenceCommand{});
    dds::Bus bus(cfg.options.bus());
    auto reader = bus.reader<dds::Telemetry>();
    ASSERT_TRUE(wait_until([&] { return reader.matched_writers().count > 0; }, 10s));
    TelemetryTap<ControllerRecord> tap = node.tap();
    const std::int64_t offset = dds::wall_ns() - rt::monotonic_now_ns();
    constexpr std::uint64_t kRecords = 600;
    std::vector<std::int64_t> sent(kRecords);
    for (std::uint64_t k = 0; k < kRecords; ++k) {
      ControllerRecord r = record(k);
      r.sent_ns = sent[k] = rt::monotonic_now_ns();
      tap.offer(r);
      if (k % 20 == 0) std::this_thread::sleep_for(1ms);
    }
    const std::uint64_t expected = (kRecords + n - 1) / n;
    std::vector<dds::Telemetry> got;
    std::vector<dds_time_t> stamps;
    EXPECT_TRUE(wait_until(
        [&] {
          take_all(reader, got, &stamps);
          return got.size() >= expected;
        },
        10s));
    node.stop();
    ASSERT_EQ(got.size(), expected) << n;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].sample_seq, i) << n;
      EXPECT_EQ(got[i].step_index, i * n) << n;
      EXPECT_EQ(got[i].vehicle_id, 7);
    }
    // The source stamp is the push (sent_ns, shifted to the wall clock): within a few ms of it.
    ASSERT_EQ(stamps.size(), got.size());
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      EXPECT_LT(std::abs(stamps[i] - (sent[i * n] + offset)), 1'000'000) << i;
    }
    EXPECT_EQ(node.counters().written.load(), expected);
    EXPECT_EQ(node.telemetry_dropped(), 0u);
  }
}

TEST_F(DdsNodeTest, InvalidReferencesAreCountedAndTheValidOneStays) {
  auto cfg = config("ref");
  ReferenceCommand base;
  base.gain_1_s = 15.0;
  ReferenceMailbox mailbox(base);
  DdsNode<ControllerRecord> node(cfg, &mailbox, base);
  dds::Bus bus(cfg.options.bus());
  auto refs = bus.writer<dds::AttitudeReference>();
  auto status = bus.reader<dds::BenchStatus>();
  ASSERT_TRUE(refs.wait_for_readers(1, 10s));
  LoopStatus ls;
  ls.running = true;
  ls.steps = 123;
  node.tap().status(ls);

  // A valid 20 degree roll target.
  const double h = 0.5 * 20.0 * M_PI / 180.0;
  dds::AttitudeReference valid = dds::make_attitude_reference(7, {std::cos(h), std::sin(h), 0, 0});
  valid.seq = 1;
  ASSERT_TRUE(refs.write(valid).ok());
  ASSERT_TRUE(wait_until([&] { return node.counters().references_forwarded.load() == 1; }, 5s));
  ReferenceCommand got;
  ASSERT_TRUE(mailbox.read(got));
  EXPECT_EQ(got.seq, 1u);
  EXPECT_EQ(got.kind, static_cast<std::uint8_t>(control::ReferenceKind::attitude_target));
  EXPECT_DOUBLE_EQ(got.q_WT[1], std::sin(h));
  EXPECT_EQ(got.gain_1_s, 15.0);
  // The same request again (new seq): accepted, not forwarded (no restart).
  valid.seq = 2;
  ASSERT_TRUE(refs.write(valid).ok());
  ASSERT_TRUE(wait_until([&] { return node.counters().references_accepted.load() == 2; }, 5s));

  // The invalid ones, in turn; the last reason is that of the last one.
  struct Bad {
    dds::AttitudeReference ref;
    adrc_msg_RejectReason reason;
  };
  std::vector<Bad> bad;
  {
    dds::AttitudeReference r = valid;
    r.q_WD_target[2] = std::nan("");
    bad.push_back({r, adrc_msg_REJECT_NOT_FINITE});
    r = valid;
    r.q_WD_target[0] *= 1.1;
    bad.push_back({r, adrc_msg_REJECT_NOT_UNIT_QUATERNION});
    const double t = 0.5 * 80.0 * M_PI / 180.0;
    r = dds::make_attitude_reference(7, {std::cos(t), std::sin(t), 0, 0});
    bad.push_back({r, adrc_msg_REJECT_TILT_LIMIT});
    r = dds::make_constant_rate_reference(7, {0, 0, 10.0});
    bad.push_back({r, adrc_msg_REJECT_RATE_LIMIT});
    r = valid;
    r.vehicle_id = 8;
    bad.push_back({r, adrc_msg_REJECT_WRONG_VEHICLE});
  }
  for (std::size_t i = 0; i < bad.size(); ++i) {
    bad[i].ref.seq = static_cast<std::uint32_t>(10 + i);
    ASSERT_TRUE(refs.write(bad[i].ref).ok());
    ASSERT_TRUE(wait_until([&] { return node.counters().references_rejected.load() == i + 1; }, 5s))
        << i;
    EXPECT_EQ(node.counters().last_reject_reason.load(), static_cast<std::uint8_t>(bad[i].reason));
    // BenchStatus tells at once: the count and this reason.
    std::vector<dds::BenchStatus> st;
    EXPECT_TRUE(wait_until(
        [&] {
          take_all(status, st);
          return !st.empty() && st.back().references_rejected == i + 1;
        },
        5s))
        << i;
    ASSERT_FALSE(st.empty());
    EXPECT_EQ(st.back().last_reject_reason, bad[i].reason) << st.back().last_reject_text;
    EXPECT_GT(std::string(st.back().last_reject_text).size(), 5u);
    EXPECT_EQ(st.back().references_accepted, 2u);
    EXPECT_EQ(st.back().steps, 123u);
    EXPECT_EQ(st.back().health, adrc_msg_HEALTH_DEGRADED);  // rejections are counted
  }
  // The RT side still has the valid request: nothing new in the mailbox.
  EXPECT_FALSE(mailbox.read(got));
  EXPECT_EQ(got.seq, 1u);
  EXPECT_EQ(node.counters().references_forwarded.load(), 1u);
  node.stop();
  EXPECT_EQ(node.gate().rejected(), 5u);  // after stop(): the gate itself
  EXPECT_EQ(node.gate().last_rejection()->reason, dds::RejectReason::kWrongVehicle);
  const Json j = node.summary();
  EXPECT_EQ(j["references"]["rejected"], 5);
  EXPECT_EQ(j["references"]["forwarded"], 1);
}

TEST_F(DdsNodeTest, TheConfiguredLimitsAreTheOnesApplied) {
  auto cfg = config("limits");
  cfg.options.reference_limits.max_tilt_rad = 15.0 * M_PI / 180.0;
  ReferenceMailbox mailbox;
  DdsNode<ControllerRecord> node(cfg, &mailbox, ReferenceCommand{});
  dds::Bus bus(cfg.options.bus());
  auto refs = bus.writer<dds::AttitudeReference>();
  ASSERT_TRUE(refs.wait_for_readers(1, 10s));
  // Given a 15 degree tilt limit: a 20 degree target is rejected, a 10 degree one accepted (one
  // after the other: the reader keeps the last sample of the vehicle only).
  const auto target = [](double deg) {
    const double h = 0.5 * deg * M_PI / 180.0;
    return dds::make_attitude_reference(7, {std::cos(h), std::sin(h), 0, 0});
  };
  ASSERT_TRUE(refs.write(target(20.0)).ok());
  ASSERT_TRUE(wait_until([&] { return node.counters().references_rejected.load() == 1; }, 5s));
  EXPECT_EQ(node.counters().last_reject_reason.load(),
            static_cast<std::uint8_t>(dds::RejectReason::kTiltLimit));
  ASSERT_TRUE(refs.write(target(10.0)).ok());
  ASSERT_TRUE(wait_until([&] { return node.counters().references_forwarded.load() == 1; }, 5s));
  EXPECT_EQ(node.counters().references_rejected.load(), 1u);
  ReferenceCommand got;
  ASSERT_TRUE(mailbox.read(got));
  EXPECT_NEAR(got.q_WT[1], std::sin(0.5 * 10.0 * M_PI / 180.0), 1e-15);
}

TEST_F(DdsNodeTest, AReferenceSentBeforeTheControllerStartedIsTaken) {
  auto cfg = config("late");
  dds::Bus bus(cfg.options.bus());
  auto refs = bus.writer<dds::AttitudeReference>();
  // Given a reference written while no controller exists (transient-local keeps it),
  dds::AttitudeReference r = dds::make_constant_rate_reference(7, {0.1, 0, 0});
  r.seq = 9;
  ASSERT_TRUE(refs.write(r).ok());
  // when the controller's DDS side starts afterwards,
  ReferenceMailbox mailbox;
  DdsNode<ControllerRecord> node(cfg, &mailbox, ReferenceCommand{});
  // then it takes that reference.
  ASSERT_TRUE(wait_until([&] { return node.counters().references_forwarded.load() == 1; }, 10s));
  ReferenceCommand got;
  ASSERT_TRUE(mailbox.read(got));
  EXPECT_EQ(got.seq, 9u);
  EXPECT_EQ(got.kind, static_cast<std::uint8_t>(control::ReferenceKind::sinusoid));
  EXPECT_EQ(got.offset_rad_s[0], 0.1);
}

TEST_F(DdsNodeTest, BenchStatusAtTenHertzWithTheLoopsCounters) {
  auto cfg = config("status");
  DdsNode<ControllerRecord> node(cfg, nullptr, ReferenceCommand{});
  dds::Bus bus(cfg.options.bus());
  auto status = bus.reader<dds::BenchStatus>();
  ASSERT_TRUE(wait_until([&] { return status.matched_writers().count > 0; }, 10s));
  LoopStatus ls;
  ls.running = true;
  ls.armed = true;
  ls.steps = 1000;
  ls.overruns = 2;
  ls.can_rejected_frames = 3;
  node.tap().status(ls);
  std::this_thread::sleep_for(200ms);  // discovery and the first samples settle
  std::vector<dds::BenchStatus> st;
  take_all(status, st);
  st.clear();
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 2s) {  // keep-last 1: take as they come
    std::this_thread::sleep_for(10ms);
    take_all(status, st);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = static_cast<double>(st.size()) / s;
  // 10 Hz nominal; a loaded machine can only make it slower.
  EXPECT_GT(rate, 4.0);
  EXPECT_LT(rate, 13.0);
  ASSERT_FALSE(st.empty());
  for (std::size_t i = 1; i < st.size(); ++i) EXPECT_EQ(st[i].seq, st[i - 1].seq + 1);
  const dds::BenchStatus& last = st.back();
  EXPECT_EQ(last.vehicle_id, 7);
  EXPECT_EQ(last.node, adrc_msg_NODE_CONTROLLER);
  EXPECT_TRUE(last.armed);
  EXPECT_EQ(last.steps, 1000u);
  EXPECT_EQ(last.overruns, 2u);
  EXPECT_EQ(last.can_rejected_frames, 3u);
  EXPECT_EQ(last.health, adrc_msg_HEALTH_OK);
  EXPECT_GT(last.uptime_s, 0.0);
}

TEST_F(DdsNodeTest, AStalledWriterNeverHoldsTheProducerAndItsDropsAreCounted) {
  auto cfg = config("stall");
  const test::WriterStall stall(1500ms, 1s);
  cfg.writer_hook = stall.hook();
  cfg.options.queue_capacity = 256;
  DdsNode<ControllerRecord> node(cfg, nullptr, ReferenceCommand{});
  dds::Bus bus(cfg.options.bus());
  auto status = bus.reader<dds::BenchStatus>();
  ASSERT_TRUE(wait_until([&] { return status.matched_writers().count > 0; }, 10s));
  TelemetryTap<ControllerRecord> tap = node.tap();
  // 4 s of records at 1 kHz from this "RT" thread; the writer stalls 1.5 s after 1 s.
  std::vector<std::int64_t> offer_ns(4000);
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < offer_ns.size(); ++k) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * k));
    const std::int64_t t0 = rt::monotonic_now_ns();
    tap.offer(record(k));
    offer_ns[k] = rt::monotonic_now_ns() - t0;
  }
  // The stall lasted 1500 records; the queue held 256: about 1250 dropped.
  ASSERT_TRUE(wait_until([&] { return stall.stalls() == 1; }, 5s));
  const std::uint64_t dropped = node.telemetry_dropped();
  EXPECT_GT(dropped, 800u);
  EXPECT_LT(dropped, 1500u);
  // offer() is a try_push and at most one eventfd write: it never waits for the writer. An offer
  // that waited would take up to the stall's 1.5 s; a tenth of it leaves room for a loaded
  // machine preempting this thread (no timing figure is asserted here: the drops above prove that
  // the offers went on while the writer slept).
  EXPECT_LT(*std::max_element(offer_ns.begin(), offer_ns.end()), 150'000'000);
  std::vector<dds::BenchStatus> st;
  EXPECT_TRUE(wait_until(
      [&] {
        take_all(status, st);
        return !st.empty() && st.back().telemetry_dropped == dropped;
      },
      5s));
  ASSERT_FALSE(st.empty());
  EXPECT_EQ(st.back().telemetry_dropped, dropped);
  node.stop();
  EXPECT_EQ(node.counters().written.load() + dropped, 4000u);
  EXPECT_EQ(node.summary()["telemetry_dropped"], dropped);
}

TEST_F(DdsNodeTest, BadOptionsThrowBeforeAnyThread) {
  auto cfg = config("bad");
  cfg.options.telemetry_decimation = 0;
  EXPECT_THROW(DdsNode<ControllerRecord>(cfg, nullptr, ReferenceCommand{}), std::invalid_argument);
  cfg = config("bad");
  for (std::size_t bad : {1000u, 8u, 1u << 21}) {  // not a power of two, too small, too large
    cfg.options.queue_capacity = bad;
    EXPECT_THROW(DdsNode<ControllerRecord>(cfg, nullptr, ReferenceCommand{}), std::invalid_argument)
        << bad;
  }
}

}  // namespace
}  // namespace adrc::hil
