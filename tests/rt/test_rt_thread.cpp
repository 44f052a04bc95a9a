// RtThread: configuration errors, the report agrees with what the thread really runs with,
// one report per start, stop/join/move, exceptions. Label `threads` (also run under TSan).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rt/memory_lock.hpp"
#include "rt/rt_thread.hpp"

namespace adrc::rt {
namespace {

// A config that reports into a vector instead of stderr.
RtThreadConfig quiet_config(std::vector<std::string>* lines, const std::string& name = "rt-test") {
  RtThreadConfig c;
  c.name = name;
  c.stack_bytes = 256 * 1024;
  c.on_report = [lines](const RtSetupReport& r) {
    if (lines) lines->push_back(r.to_string());
  };
  return c;
}

// Whether this process may use SCHED_FIFO at this priority, probed on a throw-away thread.
bool fifo_allowed(int priority) {
  bool ok = false;
  std::thread t([&] {
    sched_param sp{};
    sp.sched_priority = priority;
    ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  });
  t.join();
  return ok;
}

struct Observed {
  int policy = -1;
  int priority = -1;
  cpu_set_t cpus{};
  std::size_t stack_size = 0;
};

Observed observe_self() {
  Observed o;
  sched_param sp{};
  pthread_getschedparam(pthread_self(), &o.policy, &sp);
  o.priority = sp.sched_priority;
  CPU_ZERO(&o.cpus);
  pthread_getaffinity_np(pthread_self(), sizeof(o.cpus), &o.cpus);
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    pthread_attr_getstacksize(&attr, &o.stack_size);
    pthread_attr_destroy(&attr);
  }
  return o;
}

void expect_invalid(const RtThreadConfig& c, const std::string& fragment) {
  try {
    validate(c);
    ADD_FAILURE() << "accepted; expected an error mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(RtThreadConfig, RejectsOutOfRangeFieldsNamingValueAndRange) {
  RtThreadConfig c;
  EXPECT_NO_THROW(validate(c));
  for (int p : {-1, 100, 1000}) {
    RtThreadConfig b = c;
    b.priority = p;
    expect_invalid(b, "priority = " + std::to_string(p) + " is out of range; allowed: [0, 99]");
  }
  for (int cpu : {-1, CPU_SETSIZE, 5000}) {
    RtThreadConfig b = c;
    b.cpu = cpu;
    expect_invalid(b, "cpu = " + std::to_string(cpu) + " is out of range; allowed: [0, 1023]");
  }
  for (std::size_t s :
       {std::size_t{0}, std::size_t{16384}, std::size_t{65535}, std::size_t{512} * 1024 * 1024}) {
    RtThreadConfig b = c;
    b.stack_bytes = s;
    expect_invalid(
        b, "stack_bytes = " + std::to_string(s) + " is out of range; allowed: [65536, 268435456]");
  }
  for (const char* name : {"", "a-name-of-16-chr"}) {
    RtThreadConfig b = c;
    b.name = name;
    expect_invalid(b, "allowed: 1..15 characters");
  }
}

TEST(RtThread, ConstructorThrowsOnBadConfigOrEmptyBody) {
  RtThreadConfig c = quiet_config(nullptr);
  c.priority = 120;
  EXPECT_THROW(RtThread(c, [](const StopFlag&) {}), std::invalid_argument);
  EXPECT_THROW(RtThread(quiet_config(nullptr), RtThread::Body{}), std::invalid_argument);
}

TEST(RtThread, ReportsOnceBeforeTheBodyRunsAndAgreesWithReality) {
  const bool fifo = fifo_allowed(10);
  std::vector<std::string> lines;
  RtThreadConfig c = quiet_config(&lines, "rt-fifo");
  c.priority = 10;
  c.cpu = 0;
  std::atomic<std::size_t> lines_when_body_started{99};
  Observed seen;
  {
    RtThread t(c, [&](const StopFlag&) {
      lines_when_body_started = lines.size();
      seen = observe_self();
    });
    t.join();
    const RtSetupReport& r = t.report();
    EXPECT_EQ(r.thread_name, "rt-fifo");
    // Then the report says what the thread really ran with.
    if (fifo) {
      EXPECT_EQ(r[RtFeature::kSchedFifo].outcome, RtOutcome::kGranted) << r.to_string();
      EXPECT_EQ(seen.policy, SCHED_FIFO);
      EXPECT_EQ(seen.priority, 10);
    } else {
      EXPECT_EQ(r[RtFeature::kSchedFifo].outcome, RtOutcome::kRefused) << r.to_string();
      EXPECT_EQ(r[RtFeature::kSchedFifo].error, EPERM);
      EXPECT_EQ(seen.policy, SCHED_OTHER);
    }
    EXPECT_EQ(r.policy, seen.policy);
    EXPECT_EQ(r.priority, seen.priority);
    EXPECT_EQ(r[RtFeature::kCpuAffinity].outcome, RtOutcome::kGranted) << r.to_string();
    EXPECT_EQ(CPU_COUNT(&seen.cpus), 1);
    EXPECT_TRUE(CPU_ISSET(0, &seen.cpus));
    EXPECT_GE(seen.stack_size, c.stack_bytes);
    EXPECT_EQ(r[RtFeature::kPrefaultStack].outcome, RtOutcome::kGranted);
    EXPECT_EQ(r[RtFeature::kPrefaultStack].what, "stack prefault 192 KiB");
  }
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines_when_body_started.load(), 1u);
  EXPECT_NE(lines[0].find("rt thread 'rt-fifo'"), std::string::npos) << lines[0];
}

TEST(RtThread, PriorityZeroIsPlainSchedOtherAndNotADegradation) {
  RtThreadConfig c = quiet_config(nullptr);
  c.priority = 0;
  c.lock_memory = false;
  c.dma_latency_zero = false;
  Observed seen;
  RtThread t(c, [&](const StopFlag&) { seen = observe_self(); });
  t.join();
  EXPECT_EQ(seen.policy, SCHED_OTHER);
  EXPECT_EQ(t.report()[RtFeature::kSchedFifo].outcome, RtOutcome::kNotRequested);
  EXPECT_EQ(t.report()[RtFeature::kLockMemory].outcome, RtOutcome::kNotRequested);
  EXPECT_FALSE(t.report().degraded()) << t.report().to_string();
  EXPECT_NE(t.report().to_string().find("running SCHED_OTHER"), std::string::npos);
}

TEST(RtThread, StartsAsSchedOtherEvenFromASchedFifoCreator) {
  if (!fifo_allowed(5)) GTEST_SKIP() << "SCHED_FIFO not permitted here";
  // Given a creator thread running SCHED_FIFO 5, when it starts a priority-0 RtThread...
  Observed seen;
  std::thread creator([&] {
    sched_param sp{};
    sp.sched_priority = 5;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    RtThreadConfig c = quiet_config(nullptr);
    c.priority = 0;
    RtThread t(c, [&](const StopFlag&) { seen = observe_self(); });
  });
  creator.join();
  // ...then the new thread does not inherit SCHED_FIFO.
  EXPECT_EQ(seen.policy, SCHED_OTHER);
}

TEST(RtThread, ANonexistentCpuIsRefusedAndTheThreadRunsAnyway) {
  const long online = sysconf(_SC_NPROCESSORS_CONF);
  ASSERT_LT(online, 1000);
  std::vector<std::string> lines;
  RtThreadConfig c = quiet_config(&lines);
  c.cpu = 1000;
  c.priority = 0;  // only the affinity can be refused, whatever this process may do
  c.lock_memory = false;
  c.dma_latency_zero = false;
  std::atomic<bool> ran{false};
  RtThread t(c, [&](const StopFlag&) { ran = true; });
  t.join();
  EXPECT_TRUE(ran.load());
  const RtFeatureStatus& f = t.report()[RtFeature::kCpuAffinity];
  EXPECT_EQ(f.outcome, RtOutcome::kRefused);
  EXPECT_EQ(f.error, EINVAL);
  EXPECT_TRUE(t.report().degraded());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("refused: CPU 1000 (pthread_setaffinity_np: Invalid argument)"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[0].find("WARNING"), std::string::npos);
}

TEST(RtThread, MemoryIsLockedAtMostOncePerProcess) {
  std::vector<RtOutcome> outcomes;
  for (int i = 0; i < 3; ++i) {
    RtThreadConfig c = quiet_config(nullptr);
    c.priority = 0;
    RtThread t(c, [](const StopFlag&) {});
    t.join();
    outcomes.push_back(t.report()[RtFeature::kLockMemory].outcome);
  }
  EXPECT_EQ(memory_lock_attempts(), sanitizer_build() ? 0u : 1u);
  // Every thread reports the one process-wide result.
  EXPECT_EQ(outcomes[0], outcomes[1]);
  EXPECT_EQ(outcomes[1], outcomes[2]);
  EXPECT_EQ(outcomes[0], lock_process_memory_once().outcome);
  if (sanitizer_build()) {
    EXPECT_EQ(outcomes[0], RtOutcome::kUnavailable);
  }
}

// Reads the kernel's current aggregate cpu_dma_latency request [us].
std::int32_t read_dma_latency() {
  const int fd = open("/dev/cpu_dma_latency", O_RDONLY | O_CLOEXEC);
  std::int32_t value = -1;
  if (fd >= 0) {
    if (read(fd, &value, sizeof(value)) != static_cast<ssize_t>(sizeof(value))) value = -1;
    close(fd);
  }
  return value;
}

TEST(RtThread, HoldsCpuDmaLatencyAtZeroOnlyWhileRunning) {
  RtThreadConfig c = quiet_config(nullptr);
  c.priority = 0;
  std::atomic<bool> in_body{false};
  RtThread t(c, [&](const StopFlag& stop) {
    in_body = true;
    while (!stop.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!in_body) std::this_thread::yield();
  const RtFeatureStatus& f = t.report()[RtFeature::kDmaLatency];
  if (access("/dev/cpu_dma_latency", F_OK) != 0) {
    EXPECT_EQ(f.outcome, RtOutcome::kUnavailable);
    EXPECT_EQ(f.error, ENOENT);
    return;
  }
  if (f.outcome != RtOutcome::kGranted) {
    EXPECT_EQ(f.outcome, RtOutcome::kRefused);
    EXPECT_EQ(f.error, EACCES) << f.reason;
    EXPECT_FALSE(t.dma_latency_held());
    return;
  }
  EXPECT_TRUE(t.dma_latency_held());
  EXPECT_EQ(read_dma_latency(), 0);
  t.request_stop();
  t.join();
  EXPECT_FALSE(t.dma_latency_held());
}

TEST(RtThread, StopFlagEndsTheBodyAndTheDestructorJoins) {
  std::atomic<std::uint64_t> iterations{0};
  std::atomic<bool> returned{false};
  {
    RtThread t(quiet_config(nullptr), [&](const StopFlag& stop) {
      while (!stop.stop_requested()) {
        ++iterations;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      returned = true;
    });
    while (iterations < 5) std::this_thread::yield();
    EXPECT_FALSE(t.finished());
  }  // destructor: request_stop + join
  EXPECT_TRUE(returned.load());
  EXPECT_GE(iterations.load(), 5u);
}

TEST(RtThread, MovesKeepTheThreadAndLeaveAnEmptySource) {
  std::atomic<int> runs{0};
  RtThread a(quiet_config(nullptr, "rt-a"), [&](const StopFlag& stop) {
    ++runs;
    while (!stop.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  RtThread b = std::move(a);
  EXPECT_FALSE(a.joinable());  // NOLINT(bugprone-use-after-move): checking the moved-from state
  EXPECT_TRUE(a.finished());
  EXPECT_NO_THROW(a.join());
  ASSERT_TRUE(b.joinable());
  EXPECT_EQ(b.report().thread_name, "rt-a");
  // Assigning over a running thread stops and joins it first.
  RtThread c(quiet_config(nullptr, "rt-c"), [&](const StopFlag&) { ++runs; });
  b = std::move(c);
  EXPECT_EQ(b.report().thread_name, "rt-c");
  b.join();
  EXPECT_EQ(runs.load(), 2);
}

TEST(RtThread, JoinRethrowsWhatTheBodyThrewOnce) {
  RtThread t(quiet_config(nullptr),
             [](const StopFlag&) { throw std::runtime_error("sensor lost"); });
  try {
    t.join();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "sensor lost");
  }
  EXPECT_FALSE(t.joinable());
  EXPECT_NO_THROW(t.join());
}

TEST(RtThread, AThrowingReportCallbackCancelsTheBody) {
  std::atomic<bool> ran{false};
  RtThreadConfig c = quiet_config(nullptr);
  c.on_report = [](const RtSetupReport&) { throw std::runtime_error("refuse to run degraded"); };
  EXPECT_THROW(RtThread(c, [&](const StopFlag&) { ran = true; }), std::runtime_error);
  EXPECT_FALSE(ran.load());
}

}  // namespace
}  // namespace adrc::rt
