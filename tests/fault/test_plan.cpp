// Fault plans: every field out of range is refused with its path, its value and the allowed
// range; the matches select the frames they say.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "fault/plan.hpp"
#include "fault_test_support.hpp"

namespace fault = adrc::fault;
using adrc::test::frame_with;

namespace {

struct BadCase {
  const char* what;
  std::function<void(fault::Rule&)> change;
  const char* field;     // PlanError::field()
  const char* message;   // a part of what()
};

fault::Rule valid_drop_rule() {
  fault::Rule r;
  r.drop = fault::Drop{0.1};
  return r;
}

}  // namespace

TEST(FaultPlan, AValidPlanOfEveryFaultPasses) {
  fault::FaultPlan p;
  fault::Rule r;
  r.match = fault::Match::exact(0x080, false);
  r.start_s = 1.0;
  r.end_s = 2.0;
  r.stuck = fault::Stuck{};
  r.drop = fault::Drop{0.1, 0.01, 0.2, 1.0};
  r.corrupt = fault::Corrupt{0.5, fault::CorruptTarget::payload, 3, 0, 7};
  r.delay = fault::Delay{1.0, 2e-3, 1e-3, true};
  r.duplicate = fault::Duplicate{0.1, 2, 1e-4};
  r.reorder = fault::Reorder{0.1, 2, 0.05};
  p.rules.push_back(r);
  fault::Rule b;
  b.babble = fault::Babble{};
  b.babble->frame = frame_with(0x000, 0);
  b.babble->load = 0.3;
  p.rules.push_back(b);
  EXPECT_NO_THROW(p.validate());
  EXPECT_NO_THROW(fault::FaultPlan{}.validate());  // no rule: a plain forwarder
}

TEST(FaultPlan, EveryBadFieldIsRefusedWithItsPathValueAndRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadCase> cases = {
      {"probability above 1", [](auto& r) { r.drop->probability = 1.5; }, "rules[0].drop.probability",
       "= 1.5 is not allowed (allowed: [0, 1])"},
      {"negative probability", [](auto& r) { r.drop->probability = -0.1; },
       "rules[0].drop.probability", "-0.1"},
      {"NaN probability", [=](auto& r) { r.drop->probability = nan; }, "rules[0].drop.probability",
       "nan"},
      {"burst exit 0", [](auto& r) { r.drop->p_exit_burst = 0.0; }, "rules[0].drop.burst.p_exit",
       "(0, 1]"},
      {"burst loss 2", [](auto& r) { r.drop->burst_loss = 2.0; }, "rules[0].drop.burst.loss", "2"},
      {"start after end", [](auto& r) { r.start_s = 3; r.end_s = 2; }, "rules[0].end_s",
       "> start_s = 3"},
      {"negative start", [](auto& r) { r.start_s = -1; }, "rules[0].start_s", "-1"},
      {"infinite start", [](auto& r) { r.start_s = fault::kForever; r.end_s = fault::kForever; },
       "rules[0].start_s", "inf"},
      {"id outside its mask", [](auto& r) { r.match = {0x081, 0x7F0}; }, "rules[0].match.id",
       "0x81 has bits outside the mask 0x7F0"},
      {"standard mask too wide",
       [](auto& r) { r.match = {0, 0xFFFF, fault::Match::Format::standard}; },
       "rules[0].match.mask", "11-bit"},
      {"mask beyond 29 bits", [](auto& r) { r.match = {0, 0x3FFFFFFF}; }, "rules[0].match.mask",
       "29-bit"},
      {"no fault", [](auto& r) { r.drop.reset(); }, "rules[0]", "no fault"},
      {"delay too long", [](auto& r) { r.delay = fault::Delay{1, 11.0}; }, "rules[0].delay.delay_s",
       "[0, 10] s"},
      {"jitter above delay", [](auto& r) { r.delay = fault::Delay{1, 1e-3, 2e-3}; },
       "rules[0].delay.jitter_s", "at most delay_s"},
      {"no copies", [](auto& r) { r.duplicate = fault::Duplicate{0.5, 0}; },
       "rules[0].duplicate.copies", "[1, 16]"},
      {"17 copies", [](auto& r) { r.duplicate = fault::Duplicate{0.5, 17}; },
       "rules[0].duplicate.copies", "17"},
      {"gap 2 s", [](auto& r) { r.duplicate = fault::Duplicate{0.5, 1, 2.0}; },
       "rules[0].duplicate.gap_s", "2"},
      {"reorder distance 0", [](auto& r) { r.reorder = fault::Reorder{0.5, 0}; },
       "rules[0].reorder.distance", "[1, 64]"},
      {"reorder hold 0", [](auto& r) { r.reorder = fault::Reorder{0.5, 1, 0.0}; },
       "rules[0].reorder.max_hold_s", "(0, 10]"},
      {"9 bits of a tail byte",
       [](auto& r) { r.corrupt = fault::Corrupt{1, fault::CorruptTarget::tail_byte, 9}; },
       "rules[0].corrupt.bits", "[1, 8]"},
      {"17 bits of a CRC", [](auto& r) { r.corrupt = fault::Corrupt{1, fault::CorruptTarget::crc, 17}; },
       "rules[0].corrupt.bits", "[1, 16]"},
      {"2 toggle bits", [](auto& r) { r.corrupt = fault::Corrupt{1, fault::CorruptTarget::toggle, 2}; },
       "rules[0].corrupt.bits", "[1, 1]"},
      {"bytes backwards",
       [](auto& r) { r.corrupt = fault::Corrupt{1, fault::CorruptTarget::payload, 1, 5, 4}; },
       "rules[0].corrupt.last_byte", "[5, 63]"},
      {"byte range on the tail",
       [](auto& r) { r.corrupt = fault::Corrupt{1, fault::CorruptTarget::tail_byte, 1, 2, 3}; },
       "rules[0].corrupt.first_byte", "payload only"},
      {"repeat without period",
       [](auto& r) { r.stuck = fault::Stuck{fault::Stuck::Mode::repeat, 0.0}; },
       "rules[0].stuck.period_s", "[1e-05, 10] s"},
      {"freeze with a period",
       [](auto& r) { r.stuck = fault::Stuck{fault::Stuck::Mode::freeze, 1e-3}; },
       "rules[0].stuck.period_s", "only with mode: repeat"},
  };
  for (const BadCase& c : cases) {
    fault::FaultPlan p;
    p.rules.push_back(valid_drop_rule());
    c.change(p.rules[0]);
    try {
      p.validate();
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const fault::PlanError& e) {
      EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.what << ": '" << e.what() << "' lacks '" << c.message << "'";
      EXPECT_EQ(std::string(e.what()).rfind(c.field, 0), 0u) << e.what();
    }
  }
}

TEST(FaultPlan, BabbleRulesAreCheckedAsSources) {
  const auto refused = [](const std::function<void(fault::Rule&)>& change, const char* field) {
    fault::FaultPlan p;
    fault::Rule r;
    r.babble = fault::Babble{};
    r.babble->frame = frame_with(0x000, 0);
    r.babble->load = 0.5;
    change(r);
    p.rules.push_back(r);
    try {
      p.validate();
      return std::string("accepted");
    } catch (const fault::PlanError& e) {
      return e.field() == field ? std::string() : e.field() + ": " + e.what();
    }
  };
  EXPECT_EQ(refused([](auto& r) { r.babble->load = 0; }, "rules[0].babble"), "");
  EXPECT_EQ(refused([](auto& r) { r.babble->rate_hz = 100; }, "rules[0].babble"), "");
  EXPECT_EQ(refused([](auto& r) { r.babble->load = 1.5; }, "rules[0].babble.load"), "");
  EXPECT_EQ(refused([](auto& r) { r.babble->load = 0; r.babble->rate_hz = 2e5; },
                    "rules[0].babble.rate_hz"), "");
  EXPECT_EQ(refused([](auto& r) { r.babble->bitrate_bps = 100; }, "rules[0].babble.bitrate_bps"), "");
  EXPECT_EQ(refused([](auto& r) { r.babble->frame.len = 9; }, "rules[0].babble"), "");
  EXPECT_EQ(refused([](auto& r) { r.drop = fault::Drop{0.5}; }, "rules[0].babble"), "");
  EXPECT_EQ(refused([](auto& r) { r.match = fault::Match::exact(1, false); }, "rules[0].match"), "");
  // A 0-byte frame at 10 Mbit/s and full load would be 2e5 frames/s: more than the injector sends.
  EXPECT_EQ(refused([](auto& r) { r.babble->frame.len = 0; r.babble->load = 1; r.babble->bitrate_bps = 1e7; },
                    "rules[0].babble.load"), "");
}

TEST(FaultPlan, QueueSizeIsBounded) {
  fault::FaultPlan p;
  p.queue_frames = 8;
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const fault::PlanError& e) {
    EXPECT_EQ(e.field(), "queue_frames");
  }
}

TEST(FaultPlan, BabbleRateFollowsLoadAndFrameLength) {
  fault::Babble b;
  b.frame = frame_with(0x000, 0);  // 8 bytes, standard: 135 bits worst case
  b.load = 0.5;
  b.bitrate_bps = 1e6;
  EXPECT_NEAR(b.frames_per_second(), 0.5 * 1e6 / 135.0, 1e-9);
  b.frame.extended = true;  // 160 bits
  EXPECT_NEAR(b.frames_per_second(), 0.5 * 1e6 / 160.0, 1e-9);
  b.load = 0;
  b.rate_hz = 250;
  EXPECT_EQ(b.frames_per_second(), 250);
}

TEST(FaultPlan, GilbertElliottMeanLoss) {
  EXPECT_DOUBLE_EQ((fault::Drop{0.2}.mean_loss()), 0.2);
  // pi_bad = 0.01 / (0.01 + 0.24) = 0.04
  EXPECT_NEAR((fault::Drop{0.0, 0.01, 0.24, 1.0}.mean_loss()), 0.04, 1e-12);
  EXPECT_NEAR((fault::Drop{0.1, 0.01, 0.24, 0.5}.mean_loss()), 0.04 * 0.5 + 0.96 * 0.1, 1e-12);
}

TEST(Match, SelectsByIdMaskFormatAndKind) {
  const fault::Match any;
  const fault::Match imu{0x080, 0x7F0, fault::Match::Format::standard};
  const fault::Match exact = fault::Match::exact(0x081, false);
  for (std::uint32_t id : {0x080u, 0x081u, 0x08Fu, 0x090u, 0x7FFu}) {
    for (bool ext : {false, true}) {
      const auto f = frame_with(id, 0, ext);
      EXPECT_TRUE(any.matches(f));
      EXPECT_EQ(imu.matches(f), !ext && (id & 0x7F0) == 0x080) << std::hex << id << ext;
      EXPECT_EQ(exact.matches(f), !ext && id == 0x081) << std::hex << id << ext;
    }
  }
  auto fd = frame_with(0x088, 0, false, 12);
  fd.fd = true;
  EXPECT_TRUE((fault::Match{0, 0, fault::Match::Format::any, fault::Match::Kind::fd}.matches(fd)));
  EXPECT_FALSE((fault::Match{0, 0, fault::Match::Format::any, fault::Match::Kind::classic}.matches(fd)));
}

TEST(Match, DroneCanTypeAndSource) {
  // RawCommand (1030) from node 10 at priority 8: 0x0804060A (docs/protocol.md).
  const auto raw10 = frame_with(0x0804060A, 0, true);
  const auto raw11 = frame_with(0x0804060B, 0, true);
  const auto node_status = frame_with(0x1801550A, 0, true);
  const auto raw_std = frame_with(0x0804060A & 0x7FF, 0, false);
  const fault::Match raw = fault::Match::dronecan(1030, std::nullopt);
  const fault::Match raw_from_10 = fault::Match::dronecan(1030, 10);
  EXPECT_TRUE(raw.matches(raw10));
  EXPECT_TRUE(raw.matches(raw11));
  EXPECT_FALSE(raw.matches(node_status));
  EXPECT_FALSE(raw.matches(raw_std));
  EXPECT_TRUE(raw_from_10.matches(raw10));
  EXPECT_FALSE(raw_from_10.matches(raw11));
  // A service frame (bit 7 set) of the same type number is not the message.
  EXPECT_FALSE(raw.matches(frame_with(0x0804068A, 0, true)));
  fault::FaultPlan p;
  fault::Rule r;
  r.match = raw_from_10;
  r.drop = fault::Drop{1.0};
  p.rules.push_back(r);
  EXPECT_NO_THROW(p.validate());
}
