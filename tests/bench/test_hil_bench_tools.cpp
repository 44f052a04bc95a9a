// can_echo and can_rtt (bench/hil) as real processes on a vcan bus: the baseline responder answers
// what it should and nothing else, and can_rtt measures answers, losses and pairing modes. Short
// runs (a fraction of a second each), so that CI proves the tools work; timing is not asserted
// beyond ordering (figures: scripts/bench-hil, docs/benchmarks.md).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "can/socketcan.hpp"
#include "child_process.hpp"
#include "vcan_env.hpp"

#ifndef ADRC_CAN_ECHO_PATH
#error "ADRC_CAN_ECHO_PATH and ADRC_CAN_RTT_PATH must name the tools"
#endif

namespace {

namespace bench = adrc::can::bench;
namespace dc = adrc::can::dronecan;
using adrc::can::Frame;
using adrc::can::RecvStatus;
using adrc::can::Socket;
using adrc::test::ChildProcess;
using namespace std::chrono_literals;

const std::string kEcho = ADRC_CAN_ECHO_PATH;
const std::string kRtt = ADRC_CAN_RTT_PATH;

// Starts can_echo and waits for its "ready" line.
std::unique_ptr<ChildProcess> start_echo(const std::string& iface,
                                         std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{kEcho, "-i", iface};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto p = std::make_unique<ChildProcess>(argv);
  const std::optional<std::string> line = p->read_line(10s);
  EXPECT_EQ(line.value_or("(nothing)"), "can_echo: ready on " + iface);
  return p;
}

struct RttRun {
  int status = -1;
  nlohmann::json result;
};

// Runs can_rtt --json with the given arguments and parses its one line.
RttRun run_rtt(const std::string& iface, const std::vector<std::string>& args) {
  std::vector<std::string> argv{kRtt, "-i", iface, "--json"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess p(argv);
  RttRun r;
  const std::optional<std::string> line = p.read_line(60s);
  r.status = p.wait(30s).value_or(-1);
  if (line) r.result = nlohmann::json::parse(*line, nullptr, false);
  return r;
}

void expect_ordered_percentiles(const nlohmann::json& j) {
  ASSERT_TRUE(j.is_object()) << j.dump();
  const auto v = [&](const char* k) { return j.at(k).get<std::int64_t>(); };
  EXPECT_GT(v("min_ns"), 0) << j.dump();
  EXPECT_LE(v("min_ns"), v("p50_ns")) << j.dump();
  EXPECT_LE(v("p50_ns"), v("p99_ns")) << j.dump();
  EXPECT_LE(v("p99_ns"), v("p999_ns")) << j.dump();
  EXPECT_LE(v("p999_ns"), v("max_ns")) << j.dump();
  EXPECT_LE(v("min_ns"), v("mean_ns")) << j.dump();
  EXPECT_LE(v("mean_ns"), v("max_ns")) << j.dump();
  EXPECT_EQ(j.at("negative").get<int>(), 0);
}

// A responder inside the test: answers each ImuAttitude with a TorqueCommand (leaving out the
// counters that `skip` selects) or a RawCommand.
class TestResponder {
 public:
  enum class Answer { torque, raw };
  TestResponder(const std::string& iface, Answer answer, int skip_every)
      : socket_(Socket::open(iface, options())), answer_(answer), skip_every_(skip_every) {
    thread_ = std::thread([this] { loop(); });
  }
  ~TestResponder() {
    stop_.store(true);
    thread_.join();
  }
  TestResponder(const TestResponder&) = delete;
  TestResponder& operator=(const TestResponder&) = delete;
  std::uint64_t skipped() const { return skipped_.load(); }

 private:
  static adrc::can::Options options() {
    adrc::can::Options o;
    o.filters = {adrc::can::Filter::exact(bench::kImuAttitudeId, false)};
    return o;
  }
  void loop() {
    Frame in;
    dc::TransferIdTable tids;
    dc::TxFrames tx;
    std::uint64_t seen = 0;
    while (!stop_.load()) {
      if (socket_.receive(in, 10'000'000).status != RecvStatus::frame) continue;
      bench::ImuAttitude a;
      if (bench::decode(in, a) != bench::BenchStatus::ok) continue;
      if (skip_every_ > 0 && seen++ % static_cast<std::uint64_t>(skip_every_) == 0) {
        ++skipped_;
        continue;
      }
      if (answer_ == Answer::torque) {
        Frame out;
        bench::encode(bench::TorqueCommand{{}, a.sample_counter, false, false}, out);
        socket_.send(out);
      } else {
        dc::RawCommand cmd;
        cmd.count = 4;
        dc::encode_message(cmd, bench::kRawCommandPriority, bench::kControllerNodeId, tids, tx);
        for (const Frame& f : tx.view()) socket_.send(f);
      }
    }
  }
  Socket socket_;
  Answer answer_;
  int skip_every_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> skipped_{0};
  std::thread thread_;
};

class HilBenchTools : public adrc::test::VcanTest {};

// Given can_echo on the bus, when ImuAttitude frames with a grid of counters arrive,
// then each gets one TorqueCommand with that counter, zero torque, not armed.
TEST_F(HilBenchTools, CanEchoAnswersEachImuAttitudeWithItsCounter) {
  std::vector<std::uint8_t> counters;
  for (int c = 0; c < 256; c += 17) counters.push_back(static_cast<std::uint8_t>(c));
  counters.push_back(255);
  auto echo = start_echo(iface_, {"-n", std::to_string(counters.size())});
  adrc::can::Options o;
  o.filters = {adrc::can::Filter::exact(bench::kTorqueCommandId, false)};
  Socket s = Socket::open(iface_, o);
  for (const std::uint8_t c : counters) {
    Frame f;
    ASSERT_EQ(bench::encode(bench::ImuAttitude{{1.0, 0.0, 0.0, 0.0}, c, true}, f),
              bench::BenchStatus::ok);
    ASSERT_EQ(s.send(f), adrc::can::SendStatus::ok);
    Frame answer;
    ASSERT_EQ(s.receive(answer, 5'000'000'000).status, RecvStatus::frame) << int{c};
    bench::TorqueCommand cmd;
    ASSERT_EQ(bench::decode(answer, cmd), bench::BenchStatus::ok);
    EXPECT_EQ(cmd.imu_counter, c);
    EXPECT_FALSE(cmd.armed);
    EXPECT_EQ(cmd.torque_B_Nm, (bench::Vec3{0.0, 0.0, 0.0}));
  }
  EXPECT_EQ(echo->wait(5s).value_or(-1), 0);  // -n reached
}

// Given can_echo, when frames that are not an ImuAttitude arrive (ImuRate, 0x081 extended,
// remote, too short), then it sends nothing.
TEST_F(HilBenchTools, CanEchoIgnoresEverythingElse) {
  auto echo = start_echo(iface_);
  adrc::can::Options o;
  o.filters = {adrc::can::Filter::exact(bench::kTorqueCommandId, false)};
  Socket s = Socket::open(iface_, o);
  Frame rate;
  ASSERT_EQ(bench::encode(bench::ImuRate{{0.1, 0.2, 0.3}, 5, true, false}, rate),
            bench::BenchStatus::ok);
  Frame ext = adrc::test::make_frame(bench::kImuAttitudeId, true, false, false, false, 8);
  Frame rtr = adrc::test::make_frame(bench::kImuAttitudeId, false, false, false, true, 8);
  Frame shorty = adrc::test::make_frame(bench::kImuAttitudeId, false, false, false, false, 7);
  for (const Frame& f : {rate, ext, rtr, shorty}) ASSERT_EQ(s.send(f), adrc::can::SendStatus::ok);
  Frame answer;
  EXPECT_EQ(s.receive(answer, 300'000'000).status, RecvStatus::timeout)
      << adrc::test::describe(answer);
  echo->signal(SIGTERM);
  EXPECT_EQ(echo->wait(5s).value_or(-1), 0);
}

// Given can_echo, when can_rtt sends 300 samples, then every one is answered and timed, with
// ordered percentiles.
TEST_F(HilBenchTools, CanRttMeasuresCanEcho) {
  auto echo = start_echo(iface_);
  const RttRun r = run_rtt(iface_, {"-r", "500", "-n", "300", "--timeout-ms", "2000"});
  ASSERT_EQ(r.status, 0) << r.result.dump();
  EXPECT_EQ(r.result.at("sent").get<int>(), 300);
  EXPECT_EQ(r.result.at("seen").get<int>(), 300);
  EXPECT_EQ(r.result.at("answered").get<int>(), 300);
  EXPECT_EQ(r.result.at("lost").get<int>(), 0);
  EXPECT_EQ(r.result.at("unmatched").get<int>(), 0);
  EXPECT_EQ(r.result.at("count").get<int>(), 300);
  EXPECT_EQ(r.result.at("match").get<std::string>(), "counter");
  expect_ordered_percentiles(r.result);
  echo->signal(SIGTERM);
  EXPECT_EQ(echo->wait(5s).value_or(-1), 0);
}

// Given a responder that leaves out every 5th sample, then can_rtt counts exactly those as lost.
TEST_F(HilBenchTools, CanRttCountsMissingAnswersAsLost) {
  TestResponder responder(iface_, TestResponder::Answer::torque, 5);
  const RttRun r = run_rtt(iface_, {"-r", "500", "-n", "300", "--timeout-ms", "1000", "--settle",
                                    "1.2", "--warmup", "10"});
  // (settle > timeout: the last skipped samples are old enough to be lost, not "not yet").
  ASSERT_EQ(r.status, 0) << r.result.dump();
  EXPECT_EQ(r.result.at("lost").get<int>(), 60) << r.result.dump();
  EXPECT_EQ(r.result.at("answered").get<int>(), 240);
  EXPECT_EQ(r.result.at("unmatched").get<int>(), 0);
  EXPECT_EQ(r.result.at("count").get<int>(), 230);  // the warm-up is left out
  EXPECT_EQ(responder.skipped(), 60u);
  expect_ordered_percentiles(r.result);
}

// RawCommand answers pair in order; with --answer raw the TorqueCommands of can_echo are not
// answers at all (and the other way round), so the run measures nothing and says so (status 3).
TEST_F(HilBenchTools, CanRttPairsRawCommandsInOrderAndOnlyTheChosenKind) {
  {
    TestResponder responder(iface_, TestResponder::Answer::raw, 0);
    const RttRun r =
        run_rtt(iface_, {"--answer", "raw", "-r", "500", "-n", "200", "--timeout-ms", "2000"});
    ASSERT_EQ(r.status, 0) << r.result.dump();
    EXPECT_EQ(r.result.at("match").get<std::string>(), "order");
    EXPECT_EQ(r.result.at("answered").get<int>(), 200);
    EXPECT_EQ(r.result.at("lost").get<int>(), 0);
    expect_ordered_percentiles(r.result);

    const RttRun wrong =
        run_rtt(iface_, {"-r", "500", "-n", "50", "--timeout-ms", "100", "--settle", "0.3"});
    EXPECT_EQ(wrong.status, 3);
    EXPECT_EQ(wrong.result.at("answered").get<int>(), 0);
    EXPECT_EQ(wrong.result.at("other_frames").get<int>(), 50);
  }
  auto echo = start_echo(iface_);
  const RttRun wrong = run_rtt(iface_, {"--answer", "raw", "-r", "500", "-n", "50", "--timeout-ms",
                                        "100", "--settle", "0.3"});
  EXPECT_EQ(wrong.status, 3);
  EXPECT_EQ(wrong.result.at("answered").get<int>(), 0);
  EXPECT_EQ(wrong.result.at("lost").get<int>(), 50);
  EXPECT_EQ(wrong.result.at("other_frames").get<int>(), 50);
  echo->signal(SIGTERM);
}

// With nobody answering, every sample is lost and the exit status says nothing was measured.
TEST_F(HilBenchTools, CanRttWithoutResponderLosesEverySample) {
  const RttRun r =
      run_rtt(iface_, {"-r", "500", "-n", "100", "--timeout-ms", "100", "--settle", "0.3"});
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(r.result.at("sent").get<int>(), 100);
  EXPECT_EQ(r.result.at("seen").get<int>(), 100);
  EXPECT_EQ(r.result.at("answered").get<int>(), 0);
  EXPECT_EQ(r.result.at("lost").get<int>(), 100);
  EXPECT_EQ(r.result.at("count").get<int>(), 0);
}

}  // namespace
