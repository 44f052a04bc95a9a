// can_rtt: stimulus and measurement for the bus response time of a responder (bench/hil/can_echo,
// or hil-controller). It sends IMU sample pairs (bench.ImuRate 0x080 + bench.ImuAttitude 0x081)
// at a fixed rate from a send-only socket, and a second, measuring socket sees both the
// ImuAttitude half and the responder's answer: the difference of their kernel receive
// timestamps is the responder's in-to-out time plus the bus's loopback. Answers:
//   --answer torque  bench.TorqueCommand 0x0C0, paired by its imu_counter
//   --answer raw     uavcan.equipment.esc.RawCommand (any source node), paired in order
// (bench/hil/response_matcher.hpp). Percentiles from rt::LatencyHistogram.
//
// Only wiring: the loop runs on an rt::RtThread (SCHED_FIFO when -p > 0, with the usual fallback
// and report), sends on rt boundaries start + k * period (missed boundaries skipped and counted),
// and waits on the measuring socket until the next boundary.
//
// Exit status: 0 when at least one answer was measured, 3 when none was, 1 on errors, 2 on bad
// usage (CLI11).
#include <CLI/CLI.hpp>
#include <atomic>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "bench/hil/response_matcher.hpp"
#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/transport.hpp"
#include "can/socketcan.hpp"
#include "common/errno_text.hpp"
#include "rt/clock.hpp"
#include "rt/deadline.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/periodic_timer.hpp"
#include "rt/rt_thread.hpp"
#include "rt/stop_signals.hpp"

namespace {

namespace bench = adrc::can::bench;
namespace dc = adrc::can::dronecan;
namespace rt = adrc::rt;

struct Options {
  std::string iface;
  double rate_hz = 1000.0;
  double duration_s = 5.0;
  std::uint64_t count = 0;
  std::string answer = "torque";
  double timeout_ms = 100.0;
  std::uint64_t warmup = 0;
  int priority = 0;
  double settle_s = 0.2;
  bool json = false;
  std::string samples_path;
};

struct Result {
  adrc::bench::MatchCounters match;
  std::uint64_t forgotten = 0;
  std::uint64_t sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t skipped_periods = 0;
  std::uint64_t kernel_drops = 0;
  std::uint64_t other_frames = 0;
  std::uint64_t recorded = 0;
  int rx_errno = 0;  // the measuring socket failed (the run ended early)
  rt::LatencyHistogram response;
  double elapsed_s = 0.0;
};

// RawCommand from any node at any priority: data type bits 23..8, message (bit 7 clear).
constexpr std::uint32_t kRawCommandTypeMask = 0xFFFFu << 8 | 0x80u;
constexpr std::uint32_t kRawCommandTypeBits = std::uint32_t{dc::RawCommand::kDataTypeId} << 8;

// The first frame of a RawCommand transfer (tail byte: start of transfer), so that a command
// for more than 4 ESCs, which takes several frames, counts once.
bool is_raw_command(const adrc::can::Frame& f) noexcept {
  return f.extended && !f.fd && f.len > 0 && (f.data[f.len - 1] & 0x80u) != 0 &&
         (f.id & kRawCommandTypeMask) == kRawCommandTypeBits;
}

adrc::can::Options measuring_options() {
  adrc::can::Options o;
  o.filters = {
      adrc::can::Filter::exact(bench::kImuAttitudeId, false),
      adrc::can::Filter::exact(bench::kTorqueCommandId, false),
      {kRawCommandTypeBits, kRawCommandTypeMask, adrc::can::Filter::Format::extended, false}};
  o.rcvbuf_bytes = 1 << 20;
  return o;
}

// Frames taken off the measuring socket before the next send is considered: 2 arrive per sample.
constexpr int kMaxFramesPerPass = 64;

// Kernel receive timestamps are CLOCK_REALTIME: the end of the run is judged on the same clock.
std::int64_t realtime_now_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return rt::to_ns(ts);
}

// The loop: runs on the RT thread. Everything it fills is sized before.
void measure(const Options& o, adrc::can::Socket& tx, adrc::can::Socket& rx,
             adrc::bench::ResponseMatcher& matcher, std::vector<std::int64_t>& samples,
             const rt::StopFlag& stop, Result& res) {
  const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::uint64_t total =
      o.count > 0 ? o.count : static_cast<std::uint64_t>(o.duration_s * o.rate_hz);
  const auto settle_ns = static_cast<std::int64_t>(o.settle_s * 1e9);
  const bool by_counter = matcher.mode() == adrc::bench::MatchMode::by_counter;

  bench::ImuSample sample;
  sample.valid = true;
  adrc::can::Frame frame;
  const std::int64_t start_ns = rt::monotonic_now_ns();
  std::int64_t next_ns = start_ns;
  std::int64_t end_ns = INT64_MAX;  // set once everything is sent: settle time for answers
  // One frame off the measuring socket: a sample seen, an answer, or something else.
  auto handle_frame = [&](const adrc::can::Frame& f, std::int64_t t_ns) noexcept {
    if (!f.extended && f.id == bench::kImuAttitudeId) {
      bench::ImuAttitude a;
      if (bench::decode(f, a) == bench::BenchStatus::ok) matcher.on_sample(a.sample_counter, t_ns);
      return;
    }
    std::optional<std::int64_t> dt;
    bench::TorqueCommand cmd;
    if (by_counter && !f.extended && f.id == bench::kTorqueCommandId &&
        bench::decode(f, cmd) == bench::BenchStatus::ok) {
      dt = matcher.on_answer(cmd.imu_counter, t_ns);
    } else if (!by_counter && is_raw_command(f)) {
      dt = matcher.on_answer(0, t_ns);
    } else {
      ++res.other_frames;
      return;
    }
    if (dt && matcher.counters().answered > o.warmup) {
      res.response.record(*dt);
      ++res.recorded;
      if (samples.size() < samples.capacity()) samples.push_back(*dt);
    }
  };
  while (!stop.stop_requested()) {
    const std::int64_t now = rt::monotonic_now_ns();
    if (res.sent < total && now >= next_ns) {
      sample.sample_counter = static_cast<std::uint32_t>(res.sent);
      const bench::ImuFrames f = bench::encode_imu_sample(sample, false, 0);
      for (std::size_t i = 0; i < f.count; ++i) {
        if (tx.send(f.frames[i]) != adrc::can::SendStatus::ok) ++res.send_failures;
      }
      ++res.sent;
      const rt::ScheduleStep s = rt::skip_to_next_boundary(next_ns + period_ns, now, period_ns);
      next_ns = s.deadline_ns;
      res.skipped_periods += s.skipped_periods;
      if (res.sent == total) end_ns = now + settle_ns;
    }
    if (now >= end_ns) break;
    // Wait for a frame until the next boundary, then take everything queued before sending
    // again: when the thread runs late, every pass is due to send, and one frame read per pass
    // would let the measuring socket's queue grow by a frame per sample until the kernel drops.
    const std::int64_t wait_until = res.sent < total ? next_ns : end_ns;
    adrc::can::RecvResult r = rx.receive(frame, wait_until - now);
    for (int n = 0; r.status == adrc::can::RecvStatus::frame; ++n) {
      handle_frame(frame, r.timestamp_ns);
      if (n == kMaxFramesPerPass) break;  // bounded: a flood of frames cannot stop the sending
      r = rx.receive(frame, 0);
    }
    if (r.status == adrc::can::RecvStatus::error) {
      res.rx_errno = r.errno_value;
      break;
    }
  }
  matcher.finish(realtime_now_ns());
  res.elapsed_s = static_cast<double>(rt::monotonic_now_ns() - start_ns) * 1e-9;
}

void print_text(const Options& o, const Result& r) {
  const rt::LatencySummary s = r.response.summary();
  std::printf("can_rtt: %s, %.0f Hz, sent %" PRIu64 " samples (send failures %" PRIu64
              ", skipped periods %" PRIu64 ") in %.2f s\n",
              o.iface.c_str(), o.rate_hz, r.sent, r.send_failures, r.skipped_periods, r.elapsed_s);
  std::printf("can_rtt: seen %" PRIu64 ", answered %" PRIu64 ", lost %" PRIu64
              ", unmatched %" PRIu64 ", not yet answered at the end %" PRIu64
              ", kernel drops %" PRIu64 " (answers %s, paired by %s)\n",
              r.match.samples, r.match.answered, r.match.lost, r.match.unmatched, r.forgotten,
              r.kernel_drops, o.answer.c_str(), o.answer == "torque" ? "counter" : "order");
  std::printf("can_rtt: response [us] over %" PRIu64
              ": min %.1f mean %.1f p50 %.1f p99 %.1f "
              "p99.9 %.1f max %.1f\n",
              s.count, s.min_ns * 1e-3, s.mean_ns * 1e-3, s.p50_ns * 1e-3, s.p99_ns * 1e-3,
              s.p999_ns * 1e-3, s.max_ns * 1e-3);
}

void print_json(const Options& o, const Result& r) {
  const rt::LatencySummary s = r.response.summary();
  std::printf(
      "{\"tool\":\"can_rtt\",\"iface\":\"%s\",\"rate_hz\":%.3f,\"answer\":\"%s\","
      "\"match\":\"%s\",\"sent\":%" PRIu64 ",\"send_failures\":%" PRIu64
      ",\"skipped_periods\":%" PRIu64 ",\"seen\":%" PRIu64 ",\"answered\":%" PRIu64
      ",\"lost\":%" PRIu64 ",\"unmatched\":%" PRIu64 ",\"not_yet_answered\":%" PRIu64
      ",\"kernel_drops\":%" PRIu64 ",\"other_frames\":%" PRIu64 ",\"warmup\":%" PRIu64
      ",\"elapsed_s\":%.3f,\"count\":%" PRIu64 ",\"negative\":%" PRIu64 ",\"min_ns\":%" PRId64
      ",\"mean_ns\":%" PRId64 ",\"p50_ns\":%" PRId64 ",\"p99_ns\":%" PRId64 ",\"p999_ns\":%" PRId64
      ",\"max_ns\":%" PRId64 "}\n",
      o.iface.c_str(), o.rate_hz, o.answer.c_str(), o.answer == "torque" ? "counter" : "order",
      r.sent, r.send_failures, r.skipped_periods, r.match.samples, r.match.answered, r.match.lost,
      r.match.unmatched, r.forgotten, r.kernel_drops, r.other_frames, o.warmup, r.elapsed_s,
      s.count, s.negative_count, s.min_ns, s.mean_ns, s.p50_ns, s.p99_ns, s.p999_ns, s.max_ns);
}

int run(const Options& o, rt::StopSignals& stop_signals) {
  // Configure: sockets, matcher, sample store, then the thread.
  adrc::can::Options tx_opt;
  tx_opt.receive_data = false;
  adrc::can::Socket tx = adrc::can::Socket::open(o.iface, tx_opt);
  adrc::can::Socket rx = adrc::can::Socket::open(o.iface, measuring_options());
  adrc::bench::ResponseMatcher matcher(
      o.answer == "torque" ? adrc::bench::MatchMode::by_counter : adrc::bench::MatchMode::by_order,
      static_cast<std::int64_t>(o.timeout_ms * 1e6));
  std::vector<std::int64_t> samples;
  const std::uint64_t total =
      o.count > 0 ? o.count : static_cast<std::uint64_t>(o.duration_s * o.rate_hz);
  if (!o.samples_path.empty()) samples.reserve(total);
  auto result = std::make_unique<Result>();

  rt::RtThreadConfig cfg;
  cfg.name = "can_rtt";
  cfg.priority = o.priority;
  cfg.lock_memory = o.priority > 0;
  cfg.dma_latency_zero = o.priority > 0;
  rt::RtThread thread(
      cfg, [&](const rt::StopFlag& stop) { measure(o, tx, rx, matcher, samples, stop, *result); });
  while (!thread.finished()) {
    if (stop_signals.requested()) thread.request_stop();
    rt::Deadline::after(20 * rt::kNsPerMs).sleep_until();
  }
  thread.join();

  Result& r = *result;
  if (r.rx_errno != 0) {
    std::fprintf(stderr, "can_rtt: error: receiving on %s: %s (measurement ended early)\n",
                 o.iface.c_str(), adrc::errno_text(r.rx_errno).c_str());
  }
  r.match = matcher.counters();
  r.forgotten = matcher.forgotten();
  r.kernel_drops = rx.kernel_drops();
  if (o.json) {
    print_json(o, r);
  } else {
    print_text(o, r);
  }
  if (!o.samples_path.empty()) {
    std::ofstream out(o.samples_path);
    if (!out) throw std::runtime_error("cannot write --samples file '" + o.samples_path + "'");
    out << "# response time [ns], one per answered sample after the warm-up\n";
    for (const std::int64_t v : samples) out << v << '\n';
  }
  return r.recorded > 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const char* env_iface = std::getenv("ADRC_CAN_IFACE");
  o.iface = env_iface != nullptr && *env_iface != '\0' ? env_iface : "vcan0";
  CLI::App app{
      "Bus response time of a responder: sends IMU sample pairs (0x080 + 0x081) at a rate and "
      "times each answer (TorqueCommand 0x0C0 by counter, or RawCommand in order) from the kernel "
      "receive timestamps of one measuring socket.\n"
      "Baseline: can_echo -p 80 & can_rtt -r 1000 -D 5; then the same against hil-controller."};
  app.add_option("-i,--iface", o.iface, "CAN interface (default $ADRC_CAN_IFACE or vcan0)");
  app.add_option("-r,--rate", o.rate_hz, "samples per second [Hz]")->check(CLI::Range(1.0, 1e5));
  app.add_option("-D,--duration", o.duration_s, "sending time [s] (ignored with --count)")
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("-n,--count", o.count, "samples to send (0 = use --duration)");
  app.add_option("--answer", o.answer, "what the responder answers with")
      ->check(CLI::IsMember({"torque", "raw"}));
  app.add_option("--timeout-ms", o.timeout_ms, "an answer later than this is a loss [ms]")
      ->check(CLI::Range(0.001, 1e5));
  app.add_option("--warmup", o.warmup, "answers left out of the statistics at the start");
  app.add_option("-p,--priority", o.priority, "SCHED_FIFO priority, 0 = SCHED_OTHER")
      ->check(CLI::Range(0, 99));
  app.add_option("--settle", o.settle_s, "wait for late answers after the last sample [s]")
      ->check(CLI::Range(0.0, 60.0));
  app.add_flag("--json", o.json, "print the result as one JSON object");
  app.add_option("--samples", o.samples_path, "write every response time [ns] to this file");
  CLI11_PARSE(app, argc, argv);

  rt::StopSignals stop_signals;  // before any thread: SIGINT/SIGTERM/SIGHUP only through it
  try {
    return run(o, stop_signals);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_rtt: error: %s\n", e.what());
    return 1;
  }
}
