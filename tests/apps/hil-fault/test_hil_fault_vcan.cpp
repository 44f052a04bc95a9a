// hil-fault between two real (virtual) buses: the program runs as a process between the
// controller's bus and the plant's (ADRC_CAN_IFACES, default "vcan0 vcan1"), this test sends on
// one side with real sockets and receives on the other, and checks each fault class end to end
// against what arrived and against the summary the program writes. Bounds are tolerant: in the
// sandbox (User-Mode Linux, one CPU) every system call is slow.
// Label vcan: it fails, saying how to get two buses, where there are none.
#include <gtest/gtest.h>
#include <signal.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "can/socketcan.hpp"
#include "child_process.hpp"
#include "rt/clock.hpp"
#include "vcan_env.hpp"

namespace {

namespace can = adrc::can;
using adrc::test::ChildProcess;
using Json = nlohmann::json;
using namespace std::chrono_literals;

constexpr std::int64_t kMs = 1'000'000;

// The two buses: $ADRC_CAN_IFACES (as scripts/vcan-sandbox exports it), else vcan0 and vcan1.
std::pair<std::string, std::string> bus_pair() {
  const char* env = std::getenv("ADRC_CAN_IFACES");
  std::istringstream in(env != nullptr ? env : "");
  std::vector<std::string> names;
  for (std::string n; in >> n;) names.push_back(n);
  if (names.size() < 2) return {names.empty() ? "vcan0" : names[0], "vcan1"};
  return {names[0], names[1]};
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

can::Frame numbered(std::uint32_t id, std::uint32_t k, bool extended = false, std::uint8_t len = 8) {
  can::Frame f;
  f.id = id;
  f.extended = extended;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(k >> (8 * (i % 4)));
  return f;
}

std::uint32_t number_of(const can::Frame& f) {
  return std::uint32_t{f.data[0]} | std::uint32_t{f.data[1]} << 8 | std::uint32_t{f.data[2]} << 16 |
         std::uint32_t{f.data[3]} << 24;
}

struct Received {
  can::Frame frame;
  std::int64_t t_ns = 0;  // kernel receive time
};

can::Socket open_bus(const std::string& iface) {
  can::Options o;
  o.fd = true;
  o.rcvbuf_bytes = 1 << 20;
  return can::Socket::open(iface, o);
}

// Reads `rx` into `out` for `for_ns` (or until `quiet_ns` pass without a frame, if > 0).
void collect(can::Socket& rx, std::vector<Received>& out, std::int64_t for_ns,
             std::int64_t quiet_ns = 0) {
  const std::int64_t end = adrc::rt::monotonic_now_ns() + for_ns;
  std::int64_t last = adrc::rt::monotonic_now_ns();
  can::Frame f;
  for (;;) {
    const std::int64_t now = adrc::rt::monotonic_now_ns();
    if (now >= end || (quiet_ns > 0 && now - last >= quiet_ns)) return;
    const auto r = rx.receive(f, std::min<std::int64_t>(end - now, 20 * kMs));
    if (r.status == can::RecvStatus::frame) {
      out.push_back({f, r.timestamp_ns});
      last = adrc::rt::monotonic_now_ns();
    }
  }
}

// Sends `frames` on tx one every gap_ns, reading rx meanwhile, then until rx is quiet.
std::vector<Received> exchange(can::Socket& tx, can::Socket& rx, const std::vector<can::Frame>& frames,
                               std::int64_t gap_ns = kMs / 2, std::int64_t quiet_ns = 700 * kMs) {
  std::vector<Received> out;
  for (const auto& f : frames) {
    EXPECT_EQ(tx.send(f), can::SendStatus::ok);
    collect(rx, out, gap_ns);
  }
  collect(rx, out, 10'000 * kMs, quiet_ns);
  EXPECT_EQ(rx.kernel_drops(), 0u) << "the test's own socket overflowed: the test is wrong";
  return out;
}

// hil-fault as a process, started and waited for; stop() signals it and reads its summary.
class FaultProcess {
 public:
  FaultProcess(const std::string& controller, const std::string& plant, const std::string& args)
      : summary_(testing::TempDir() + "/hil-fault-summary-" + std::to_string(::getpid()) + ".json") {
    std::filesystem::remove(summary_);
    const std::string cmd = "exec " + std::string(HIL_FAULT_EXE) + " " + controller + " " + plant +
                            " --summary " + summary_ + " " + args + " 2>&1";
    child_ = std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/sh", "-c", cmd});
    for (;;) {
      const auto line = child_->read_line(30s);
      if (!line) {
        ADD_FAILURE() << "hil-fault did not start: " << output_;
        return;
      }
      output_ += *line + "\n";
      if (line->find("hil-fault: forwarding") != std::string::npos) break;
    }
    ready_ = true;
  }

  bool ready() const { return ready_; }

  // Signals, waits for the exit (expected status), returns the summary.
  Json stop(int signo = SIGTERM, int expected_status = 0) {
    if (signo != 0) child_->signal(signo);
    return finish(expected_status);
  }

  // Waits for the program to end by itself.
  Json finish(int expected_status) {
    const auto status = child_->wait(30s);
    while (const auto line = child_->read_line(100ms)) output_ += *line + "\n";
    EXPECT_EQ(status, expected_status) << output_;
    std::ifstream in(summary_);
    if (!in) {
      ADD_FAILURE() << "no summary at " << summary_ << "\n" << output_;
      return Json::object();
    }
    Json j = Json::parse(in);
    EXPECT_EQ(j["loop"]["allocations"], 0) << "the forwarding loop allocated";
    return j;
  }

  const std::string& output() const { return output_; }

 private:
  std::string summary_;
  std::unique_ptr<ChildProcess> child_;
  std::string output_;
  bool ready_ = false;
};

class HilFaultVcan : public ::testing::Test {
 protected:
  void SetUp() override {
    std::tie(controller_, plant_) = bus_pair();
    for (const auto& iface : {controller_, plant_}) {
      const std::string problem = adrc::test::vcan_problem(iface);
      if (!problem.empty()) {
        GTEST_FAIL() << "hil-fault's tests need two buses (" << controller_ << ", " << plant_
                     << "): " << problem
                     << " Two: scripts/vcan-sandbox --iface vcan0 --iface vcan1 -- ctest ...";
      }
    }
  }

  std::unique_ptr<FaultProcess> start(const std::string& args) {
    auto p = std::make_unique<FaultProcess>(controller_, plant_, args);
    EXPECT_TRUE(p->ready());
    return p;
  }

  std::string controller_, plant_;
};

std::vector<can::Frame> numbered_frames(std::uint32_t id, std::uint32_t n, std::uint32_t first = 0) {
  std::vector<can::Frame> v;
  for (std::uint32_t k = first; k < first + n; ++k) v.push_back(numbered(id, k));
  return v;
}

std::multiset<std::uint32_t> numbers(const std::vector<Received>& r, std::uint32_t id) {
  std::multiset<std::uint32_t> s;
  for (const auto& x : r) {
    if (x.frame.id == id) s.insert(number_of(x.frame));
  }
  return s;
}

}  // namespace

TEST_F(HilFaultVcan, WithoutFaultsEveryKindOfFramePassesBothWaysUnchangedAndInOrder) {
  auto p = start("");
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  const auto grid = adrc::test::frame_grid(true, 12);
  const auto at_plant = exchange(ctrl, plant, grid, kMs / 5, 300 * kMs);
  const auto at_controller = exchange(plant, ctrl, grid, kMs / 5, 300 * kMs);
  ASSERT_EQ(at_plant.size(), grid.size());
  ASSERT_EQ(at_controller.size(), grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_TRUE(adrc::test::same_frame(grid[i], at_plant[i].frame)) << i;
    EXPECT_TRUE(adrc::test::same_frame(grid[i], at_controller[i].frame)) << i;
  }
  const Json s = p->stop(SIGINT);
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["ended_by"], "SIGINT");
  EXPECT_EQ(s["fd"], true);
  for (const char* d : {"to_plant", "to_controller"}) {
    EXPECT_EQ(s[d]["seen"], grid.size()) << d;
    EXPECT_EQ(s[d]["forwarded"], grid.size()) << d;
    EXPECT_EQ(s[d]["sent"], grid.size()) << d;
    EXPECT_EQ(s[d]["kernel_drops"], 0) << d;
    EXPECT_EQ(s[d]["send_dropped"], 0) << d;
  }
}

TEST_F(HilFaultVcan, DropsAtItsRateOnlyInItsDirectionAndForItsId) {
  auto p = start("--seed 5 --rule " +
                 quoted("{direction: to_plant, match: {id: 0x100}, drop: {probability: 0.3}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  std::vector<can::Frame> to_plant;
  for (std::uint32_t k = 0; k < 400; ++k) {
    to_plant.push_back(numbered(0x100, k));
    if (k % 4 == 0) to_plant.push_back(numbered(0x200, k));
  }
  const auto at_plant = exchange(ctrl, plant, to_plant, kMs / 5);
  const auto at_controller = exchange(plant, ctrl, numbered_frames(0x100, 100), kMs / 5);
  const std::size_t kept = numbers(at_plant, 0x100).size();
  EXPECT_NEAR(static_cast<double>(kept), 280.0, 5 * std::sqrt(400 * 0.3 * 0.7));
  EXPECT_EQ(numbers(at_plant, 0x200).size(), 100u) << "another ID is not touched";
  EXPECT_EQ(at_controller.size(), 100u) << "the other direction is not touched";
  const Json s = p->stop();
  EXPECT_EQ(s["to_plant"]["dropped"], 400 - kept);
  EXPECT_EQ(s["to_plant"]["rules"][0]["seen"], 400);
  EXPECT_EQ(s["to_plant"]["rules"][0]["dropped"], 400 - kept);
  EXPECT_EQ(s["to_controller"]["dropped"], 0);
  EXPECT_EQ(s["to_controller"]["forwarded"], 100);
}

TEST_F(HilFaultVcan, BurstsAreAsTheSeedSaysSameSeedSameLosses) {
  // Gilbert-Elliott bursts; the same seed and the same frames lose the same frames, run twice.
  const std::string rule =
      "{direction: to_controller, drop: {burst: {p_enter: 0.05, p_exit: 0.2}}}";
  std::vector<std::multiset<std::uint32_t>> kept;
  for (int run = 0; run < 2; ++run) {
    auto p = start("--seed 11 --rule " + quoted(rule));
    auto ctrl = open_bus(controller_);
    auto plant = open_bus(plant_);
    kept.push_back(numbers(exchange(plant, ctrl, numbered_frames(0x080, 400), kMs / 5), 0x080));
    const Json s = p->stop();
    EXPECT_EQ(s["to_controller"]["dropped"], 400 - kept.back().size());
  }
  EXPECT_EQ(kept[0], kept[1]);
  // Losses in runs: mean burst 1 / p_exit = 5 frames; the long-run loss 0.05 / 0.25 = 20 %.
  std::size_t runs = 0, lost = 0;
  bool in_run = false;
  for (std::uint32_t k = 0; k < 400; ++k) {
    const bool gone = kept[0].count(k) == 0;
    lost += gone;
    runs += gone && !in_run;
    in_run = gone;
  }
  ASSERT_GT(runs, 0u);
  EXPECT_GT(static_cast<double>(lost) / static_cast<double>(runs), 2.5) << "losses come in bursts";
  EXPECT_GT(lost, 20u);
  EXPECT_LT(lost, 200u);
}

TEST_F(HilFaultVcan, DelaysEveryFrameByItsDelayWithinItsJitterAndKeepsOrder) {
  auto p = start("--rule " + quoted("{direction: to_controller, delay: {delay_s: 0.02, "
                                    "jitter_s: 0.005}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  auto tap = open_bus(plant_);  // sees the originals on the plant's bus, with their stamps
  const auto frames = numbered_frames(0x081, 100);
  const auto at_controller = exchange(plant, ctrl, frames, 2 * kMs);
  std::vector<Received> originals;
  collect(tap, originals, 100 * kMs, 50 * kMs);
  ASSERT_EQ(at_controller.size(), 100u);
  ASSERT_EQ(originals.size(), 100u);
  std::vector<double> delays_ms;
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(number_of(at_controller[i].frame), i) << "order kept";
    delays_ms.push_back(static_cast<double>(at_controller[i].t_ns - originals[i].t_ns) / 1e6);
  }
  std::sort(delays_ms.begin(), delays_ms.end());
  EXPECT_GE(delays_ms.front(), 15.0) << "never earlier than delay - jitter";
  EXPECT_LT(delays_ms[50], 40.0) << "median: 20 ms plus the sandbox's own latency";
  const Json s = p->stop();
  EXPECT_EQ(s["to_controller"]["delayed"], 100);
  EXPECT_EQ(s["to_plant"]["delayed"], 0);
}

TEST_F(HilFaultVcan, DuplicatesEveryFrameTwice) {
  auto p = start("--rule " + quoted("{direction: to_plant, duplicate: {probability: 1, copies: 2, "
                                    "gap_s: 0.0001}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  const auto at_plant = exchange(ctrl, plant, numbered_frames(0x0C0, 100), kMs);
  ASSERT_EQ(at_plant.size(), 300u);
  for (std::uint32_t k = 0; k < 100; ++k) EXPECT_EQ(numbers(at_plant, 0x0C0).count(k), 3u) << k;
  const Json s = p->stop();
  EXPECT_EQ(s["to_plant"]["duplicates_sent"], 200);
  EXPECT_EQ(s["to_plant"]["forwarded"], 100);
}

TEST_F(HilFaultVcan, ReordersFramesButLosesNoneAndAddsNone) {
  auto p = start("--seed 3 --rule " +
                 quoted("{direction: to_plant, match: {id: 0x0C0}, reorder: {probability: 0.2, "
                        "distance: 2, max_hold_s: 1}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  // 300 frames that may be held back, then 5 of another ID that are not: every held frame has
  // two later ones to wait for.
  std::vector<can::Frame> sent = numbered_frames(0x0C0, 300);
  for (const auto& f : numbered_frames(0x0C1, 5, 300)) sent.push_back(f);
  const auto at_plant = exchange(ctrl, plant, sent, kMs / 2);
  ASSERT_EQ(at_plant.size(), 305u);
  std::multiset<std::uint32_t> all;
  for (std::uint32_t k = 0; k < 300; ++k) all.insert(k);
  EXPECT_EQ(numbers(at_plant, 0x0C0), all);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < at_plant.size(); ++i) {
    const std::uint32_t k = number_of(at_plant[i].frame);
    std::size_t later_first = 0;
    for (std::size_t j = 0; j < i; ++j) later_first += number_of(at_plant[j].frame) > k;
    if (later_first > 0) {
      ++moved;
      EXPECT_GE(later_first, 2u) << k;
    }
  }
  EXPECT_GT(moved, 20u);
  const Json s = p->stop();
  EXPECT_EQ(s["to_plant"]["reordered"], moved);
}

TEST_F(HilFaultVcan, CorruptsTheDroneCanToggleBitAndPayloadBits) {
  auto p = start("--rule " +
                 quoted("{direction: to_controller, match: {format: extended, id: 0, mask: 0}, "
                        "corrupt: {probability: 1, target: toggle}}") +
                 " --rule " +
                 quoted("{direction: to_controller, match: {id: 0x300, format: standard}, "
                        "corrupt: {probability: 1, target: payload, bits: 3}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  std::vector<can::Frame> sent;
  for (std::uint32_t k = 0; k < 50; ++k) {
    can::Frame ext = numbered(0x10040A14, k, true);  // ESC Status from node 20
    ext.data[7] = static_cast<std::uint8_t>(0x80 | (k & 0x3F));
    sent.push_back(ext);
    sent.push_back(numbered(0x300, k));
  }
  const auto got = exchange(plant, ctrl, sent, kMs);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const can::Frame& a = sent[i];
    const can::Frame& b = got[i].frame;
    ASSERT_EQ(a.id, b.id);
    int flipped = 0;
    for (int byte = 0; byte < 8; ++byte) flipped += std::popcount(static_cast<unsigned>(a.data[byte] ^ b.data[byte]));
    if (a.extended) {
      EXPECT_EQ(b.data[7], a.data[7] ^ 0x20) << "the toggle bit and nothing else";
      EXPECT_EQ(flipped, 1);
    } else {
      EXPECT_EQ(flipped, 3);
    }
  }
  const Json s = p->stop();
  EXPECT_EQ(s["to_controller"]["corrupted"], 100);
  EXPECT_EQ(s["to_controller"]["rules"][0]["corrupted"], 50);
  EXPECT_EQ(s["to_controller"]["rules"][1]["corrupted"], 50);
}

TEST_F(HilFaultVcan, ABabblingNodeLoadsTheBusForItsWindow) {
  // 10 % of a 250 kbit/s bus with 8-byte standard frames (135 bits worst case): 185 frames/s,
  // for one second from 0.3 s on (by then this test listens).
  auto p = start("--rule " + quoted("{direction: to_plant, start_s: 0.3, end_s: 1.3, babble: {id: "
                                    "0x7FF, len: 8, pattern: counter, load: 0.1, bitrate_bps: "
                                    "250000}}"));
  auto plant = open_bus(plant_);
  std::vector<Received> got;
  collect(plant, got, 1'800 * kMs);
  const Json s = p->stop();
  const std::size_t babble = numbers(got, 0x7FF).size();
  EXPECT_EQ(s["to_plant"]["injected_sent"], babble);
  EXPECT_GE(babble, 120u);
  EXPECT_LE(babble, 186u);
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].frame.data[0], static_cast<std::uint8_t>(got[i - 1].frame.data[0] + 1))
        << "the counter pattern, nothing lost between";
  }
  EXPECT_EQ(s["to_plant"]["rules"][0]["injected"], s["to_plant"]["injected_sent"]);
}

TEST_F(HilFaultVcan, AStuckSenderRepeatsItsFirstFrameAtThePeriodUntilTheWindowEnds) {
  auto p = start("--time-zero first-frame --rule " +
                 quoted("{direction: to_controller, match: {id: 0x081}, end_s: 0.5, "
                        "stuck: {mode: repeat, period_s: 0.01}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  // 0x081 every 5 ms for 0.6 s: stuck for the first 0.5 s, then fresh again.
  const auto got = exchange(plant, ctrl, numbered_frames(0x081, 120), 5 * kMs, 300 * kMs);
  const Json s = p->stop();
  std::size_t stale = 0;
  for (const auto& r : got) stale += number_of(r.frame) == 0;
  EXPECT_GE(stale, 25u) << "about 0.5 s / 10 ms repeats of frame 0";
  EXPECT_LE(stale, 51u);
  EXPECT_EQ(s["to_controller"]["injected_sent"], stale - 1);
  EXPECT_EQ(s["to_controller"]["absorbed"].get<std::size_t>() + s["to_controller"]["forwarded"].get<std::size_t>(), 120u);
  EXPECT_GT(s["to_controller"]["forwarded"], 1) << "fresh frames after the window";
  EXPECT_EQ(got.back().frame.id, 0x081u);
  EXPECT_EQ(number_of(got.back().frame), 119u);
}

TEST_F(HilFaultVcan, AWindowCountsFromTheFirstFrame) {
  auto p = start("--time-zero first-frame --rule " +
                 quoted("{direction: to_plant, start_s: 0.3, end_s: 0.6, drop: {probability: 1}}"));
  auto ctrl = open_bus(controller_);
  auto plant = open_bus(plant_);
  const auto got = numbers(exchange(ctrl, plant, numbered_frames(0x100, 100), 10 * kMs), 0x100);
  const Json s = p->stop();
  // One gap of about 30 frames (0.3 s at 10 ms), starting at about frame 30.
  std::vector<std::uint32_t> gone;
  for (std::uint32_t k = 0; k < 100; ++k) {
    if (got.count(k) == 0) gone.push_back(k);
  }
  ASSERT_FALSE(gone.empty());
  EXPECT_EQ(gone.back() - gone.front() + 1, gone.size()) << "one contiguous gap";
  EXPECT_GE(gone.size(), 15u);
  EXPECT_LE(gone.size(), 31u);
  EXPECT_GE(gone.front(), 15u);
  EXPECT_LE(gone.front(), 31u);
  EXPECT_EQ(s["to_plant"]["dropped"], gone.size());
  EXPECT_EQ(s["time_zero"], "first_frame");
}

TEST_F(HilFaultVcan, ABusThatGoesDownEndsTheRunWithAnErrorInTheSummary) {
  const std::string no_admin = adrc::test::net_admin_problem();
  if (!no_admin.empty()) GTEST_FAIL() << no_admin;
  auto p = start("");
  adrc::test::ScopedNetConfig net;
  ASSERT_EQ(net.apply({"ip", "link", "set", plant_, "down"}, {"ip", "link", "set", plant_, "up"}), 0);
  const Json s = p->finish(1);
  EXPECT_EQ(s["status"], "error");
  EXPECT_EQ(s["ended_by"], "error");
  EXPECT_NE(s["error"].get<std::string>().find(plant_), std::string::npos) << s["error"];
  EXPECT_NE(p->output().find("ERROR"), std::string::npos) << p->output();
}
