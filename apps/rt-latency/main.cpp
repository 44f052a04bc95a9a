// rt-latency: runs a periodic real-time thread (rt::RtThread + rt::PeriodicTimer) at a given
// interval and priority and prints its wake-up latency like `cyclictest -q`, plus p50/p99/p99.9
// and the overrun count:
//
//   T: 0 (12345) P:80 I:1000 C:  10000 Min:      3 Act:    5 Avg:    4 Max:     52 P50: ...
//
// Only wiring: the RT thread records into rt::LoopStats and publishes snapshots through an
// rt::Mailbox; per-wake-up samples (--samples) go through an rt::SpscQueue to this thread.
#include <sys/syscall.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "rt/clock.hpp"
#include "rt/deadline.hpp"
#include "rt/loop_stats.hpp"
#include "rt/mailbox.hpp"
#include "rt/periodic_timer.hpp"
#include "rt/rt_thread.hpp"
#include "rt/spsc_queue.hpp"
#include "rt/stop_signals.hpp"

namespace {

struct Options {
  std::int64_t interval_us = 1000;
  int priority = 80;
  std::optional<int> cpu;
  double duration_s = 10.0;
  std::uint64_t loops = 0;
  bool no_mlock = false;
  bool no_dma = false;
  bool quiet = false;
  bool require_rt = false;
  std::string samples_path;
};

struct Snapshot {
  adrc::rt::LoopStats stats;
  long tid = 0;
  bool done = false;
};

// The cyclictest -q line, then our additions. Values in whole microseconds, truncated, as
// cyclictest prints them. P: is the priority the thread really ran with (0 after a refusal).
void print_line(const Options& o, int priority, const Snapshot& s) {
  const adrc::rt::LatencySummary l = s.stats.latency.summary();
  std::printf("T: 0 (%5ld) P:%2d I:%" PRId64 " C:%7" PRIu64 " Min:%7" PRId64 " Act:%5" PRId64
              " Avg:%5" PRId64 " Max:%8" PRId64 " P50:%7" PRId64 " P99:%7" PRId64 " P99.9:%7" PRId64
              " Overruns:%6" PRIu64 " Skipped:%6" PRIu64 "\n",
              s.tid, priority, o.interval_us, l.count, l.min_ns / 1000,
              s.stats.last_latency_ns / 1000, l.mean_ns / 1000, l.max_ns / 1000, l.p50_ns / 1000,
              l.p99_ns / 1000, l.p999_ns / 1000, s.stats.overruns, s.stats.skipped_periods);
  std::fflush(stdout);
}

int run(const Options& o, adrc::rt::StopSignals& stop_signals) {
  namespace rt = adrc::rt;
  rt::RtThreadConfig cfg;
  cfg.name = "rt-latency";
  cfg.priority = o.priority;
  cfg.cpu = o.cpu;
  cfg.lock_memory = !o.no_mlock;
  cfg.dma_latency_zero = !o.no_dma;

  // Configure: everything the loop touches is sized here.
  rt::PeriodicTimer timer(o.interval_us * rt::kNsPerUs);
  auto snapshots = std::make_unique<rt::Mailbox<Snapshot>>();
  auto samples = std::make_unique<rt::SpscQueue<std::int64_t>>(std::size_t{1} << 16);
  const bool keep_samples = !o.samples_path.empty();
  std::ofstream samples_out;
  if (keep_samples) {
    samples_out.open(o.samples_path);
    if (!samples_out)
      throw std::runtime_error("cannot write --samples file '" + o.samples_path + "'");
    samples_out << "# wake-up latency [ns], one per cycle\n";
  }
  const std::uint64_t publish_every =
      static_cast<std::uint64_t>(100'000 / o.interval_us > 0 ? 100'000 / o.interval_us : 1);

  rt::RtThread thread(cfg, [&](const rt::StopFlag& stop) {
    const long tid = static_cast<long>(syscall(SYS_gettid));
    rt::LoopStats stats;
    // Snapshots are filled in place in the mailbox's write slot and published every ~100 ms.
    auto publish = [&](bool done) {
      Snapshot& s = snapshots->write_buffer();
      s.stats = stats;
      s.tid = tid;
      s.done = done;
      snapshots->publish();
    };
    timer.start(rt::monotonic_now_ns());
    while (!stop.stop_requested() && (o.loops == 0 || stats.latency.count() < o.loops)) {
      const rt::Wakeup w = timer.wait();
      stats.record(w);
      if (keep_samples) samples->try_push(w.latency_ns());
      if (stats.latency.count() % publish_every == 0) publish(false);
    }
    publish(true);
  });
  if (o.require_rt && thread.report().degraded()) {
    thread.request_stop();
    thread.join();
    std::fprintf(stderr, "rt-latency: --require-rt: real-time setup incomplete (see above)\n");
    return 2;
  }

  const std::int64_t end_ns =
      o.loops > 0 ? INT64_MAX
                  : rt::monotonic_now_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
  std::int64_t next_print_ns = rt::monotonic_now_ns() + rt::kNsPerSec;
  std::int64_t sample = 0;
  while (!stop_signals.requested() && !thread.finished() && rt::monotonic_now_ns() < end_ns) {
    rt::Deadline::after(10 * rt::kNsPerMs).sleep_until();
    while (samples->try_pop(sample)) samples_out << sample << '\n';
    if (!o.quiet && rt::monotonic_now_ns() >= next_print_ns) {
      next_print_ns += rt::kNsPerSec;
      print_line(o, thread.report().priority, snapshots->read_ref());
    }
  }
  thread.request_stop();
  thread.join();
  while (samples->try_pop(sample)) samples_out << sample << '\n';
  if (samples->dropped() > 0) {
    std::fprintf(stderr, "rt-latency: %" PRIu64 " samples dropped (queue full)\n",
                 samples->dropped());
  }
  print_line(o, thread.report().priority, snapshots->read_ref());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "Wake-up latency of a periodic real-time thread (rt::RtThread + rt::PeriodicTimer), "
      "printed like `cyclictest -q` plus P50/P99/P99.9 [us] and overruns.\n"
      "Compare: cyclictest -q -m -t1 -p 80 -i 1000 -D 10  vs  rt-latency -q -p 80 -i 1000 -D 10"};
  app.add_option("-i,--interval", o.interval_us, "period [us]")->check(CLI::Range(1, 10'000'000));
  app.add_option("-p,--priority", o.priority, "SCHED_FIFO priority, 0 = SCHED_OTHER")
      ->check(CLI::Range(0, 99));
  app.add_option("-a,--affinity", o.cpu, "pin the thread to this CPU");
  app.add_option("-D,--duration", o.duration_s, "run time [s] (ignored with --loops)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("-l,--loops", o.loops, "stop after this many cycles (0 = use --duration)");
  app.add_flag("--no-mlock", o.no_mlock, "do not mlockall");
  app.add_flag("--no-dma-latency", o.no_dma, "do not hold /dev/cpu_dma_latency at 0");
  app.add_flag("-q,--quiet", o.quiet, "print only the final line (like cyclictest -q)");
  app.add_flag("--require-rt", o.require_rt,
               "exit with status 2 if any real-time setting was refused");
  app.add_option("--samples", o.samples_path, "write every wake-up latency [ns] to this file");
  CLI11_PARSE(app, argc, argv);

  adrc::rt::StopSignals stop_signals;  // before any thread: SIGINT/SIGTERM/SIGHUP only through it
  try {
    return run(o, stop_signals);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt-latency: error: %s\n", e.what());
    return 1;
  }
}
