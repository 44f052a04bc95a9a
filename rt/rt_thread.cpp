#include "rt/rt_thread.hpp"

#include <alloca.h>
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "common/config_error.hpp"
#include "common/errno_text.hpp"
#include "rt/memory_lock.hpp"

namespace adrc::rt {
namespace {

constexpr std::size_t kMinStackBytes = 64 * 1024;
constexpr std::size_t kMaxStackBytes = 256 * 1024 * 1024;
constexpr std::size_t kMaxNameLength = 15;  // the kernel's TASK_COMM_LEN - 1
constexpr const char* kDmaLatencyPath = "/dev/cpu_dma_latency";

void set_refused(RtFeatureStatus& f, const char* call, int error) {
  f.outcome = RtOutcome::kRefused;
  f.error = error;
  f.reason = errno_text(call, error);
}

// Leaves room below the prefaulted part for the thread's TLS, its control block and the frames
// of the body itself; a quarter of the stack, at most 64 KiB.
std::size_t prefault_bytes(std::size_t stack_bytes) {
  const std::size_t reserve = stack_bytes / 4 < 64 * 1024 ? stack_bytes / 4 : 64 * 1024;
  return stack_bytes - reserve;
}

// Touches `bytes` of this thread's stack, one write per page, so that the loop never faults on
// it. noinline: the alloca'd block must be released before the body runs.
[[gnu::noinline]] void touch_stack(std::size_t bytes) {
  auto* p = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  for (std::size_t i = 0; i < bytes; i += page) p[i] = 0;
  p[bytes - 1] = 0;
}

std::size_t round_up_to_page(std::size_t bytes) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return (bytes + page - 1) / page * page;
}

}  // namespace

void validate(const RtThreadConfig& c) {
  if (c.name.empty() || c.name.size() > kMaxNameLength) {
    throw ConfigError({"RtThreadConfig", "name", -1, "'" + c.name + "'",
                       "1.." + std::to_string(kMaxNameLength) + " characters", ""});
  }
  const std::string owner = "RtThreadConfig '" + c.name + "'";
  require_range(owner, "priority", c.priority, 0, sched_get_priority_max(SCHED_FIFO));
  if (c.cpu) require_range(owner, "cpu", *c.cpu, 0, CPU_SETSIZE - 1);
  require_range(owner, "stack_bytes", static_cast<std::int64_t>(c.stack_bytes),
                static_cast<std::int64_t>(kMinStackBytes),
                static_cast<std::int64_t>(kMaxStackBytes));
}

struct RtThread::State {
  RtThreadConfig config;
  Body body;
  std::atomic<bool> stop{false};
  std::atomic<bool> finished{false};
  std::atomic<bool> dma_held{false};
  RtSetupReport report;
  std::exception_ptr error;  // what the body threw; read after join

  std::mutex m;  // start-up handshake only, never while the body runs
  std::condition_variable cv;
  bool setup_done = false;
  bool go = false;
  bool cancelled = false;

  pthread_t tid{};
  bool joined = false;
};

namespace {

// Each of these applies one setting to the calling thread (the new one) and reports it in `f`.
void pin_to_cpu(int cpu, RtFeatureStatus& f) {
  f.what = "CPU " + std::to_string(cpu);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (rc == 0) {
    f.outcome = RtOutcome::kGranted;
  } else {
    set_refused(f, "pthread_setaffinity_np", rc);
  }
}

void set_fifo_priority(int priority, RtFeatureStatus& f) {
  f.what = "SCHED_FIFO priority " + std::to_string(priority);
  sched_param sp{};
  sp.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc == 0) {
    f.outcome = RtOutcome::kGranted;
  } else {
    set_refused(f, "pthread_setschedparam", rc);  // the thread stays SCHED_OTHER
  }
}

void lock_memory(RtFeatureStatus& f) {
  f.what = "mlockall(MCL_CURRENT|MCL_FUTURE)";
  const MemoryLockResult m = lock_process_memory_once();
  f.outcome = m.outcome;
  f.error = m.error;
  if (m.outcome == RtOutcome::kRefused) {
    f.reason = errno_text("mlockall", m.error) + ", attempted once per process";
  } else if (m.outcome == RtOutcome::kUnavailable) {
    f.reason = "not attempted in a sanitizer build";
  }
}

void prefault_stack(std::size_t stack_bytes, RtFeatureStatus& f) {
  const std::size_t bytes = prefault_bytes(round_up_to_page(stack_bytes));
  f.what = "stack prefault " + std::to_string(bytes / 1024) + " KiB";
  touch_stack(bytes);
  f.outcome = RtOutcome::kGranted;
}

// Returns the /dev/cpu_dma_latency descriptor to hold while running, or -1.
int hold_dma_latency_zero(RtFeatureStatus& f) {
  f.what = std::string(kDmaLatencyPath) + " = 0";
  const int fd = open(kDmaLatencyPath, O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    if (err == ENOENT) {
      f.outcome = RtOutcome::kUnavailable;
      f.error = err;
      f.reason = errno_text("open", err);
    } else {
      set_refused(f, "open", err);
    }
    return -1;
  }
  const std::int32_t zero = 0;  // the kernel holds the request while the file is open
  if (write(fd, &zero, sizeof(zero)) != static_cast<ssize_t>(sizeof(zero))) {
    set_refused(f, "write", errno);
    close(fd);
    return -1;
  }
  f.outcome = RtOutcome::kGranted;
  return fd;
}

// Runs on the new thread: every setting applies to the calling thread. Returns the
// /dev/cpu_dma_latency descriptor to hold while running, or -1.
int apply_setup(const RtThreadConfig& c, RtSetupReport& r) {
  r.thread_name = c.name;
  pthread_setname_np(pthread_self(), c.name.c_str());  // cosmetic: a failure is not reported
  if (c.cpu) pin_to_cpu(*c.cpu, r[RtFeature::kCpuAffinity]);
  if (c.priority > 0) set_fifo_priority(c.priority, r[RtFeature::kSchedFifo]);
  sched_param now{};
  pthread_getschedparam(pthread_self(), &r.policy, &now);
  r.priority = now.sched_priority;
  if (c.lock_memory) lock_memory(r[RtFeature::kLockMemory]);
  if (c.prefault_stack) prefault_stack(c.stack_bytes, r[RtFeature::kPrefaultStack]);
  return c.dma_latency_zero ? hold_dma_latency_zero(r[RtFeature::kDmaLatency]) : -1;
}

void print_to_stderr(const RtSetupReport& r) {
  const std::string line = r.to_string() + "\n";
  std::fputs(line.c_str(), stderr);
}

}  // namespace

void* RtThread::entry(void* arg) noexcept {
  State& s = *static_cast<State*>(arg);
  int dma_fd = -1;
  try {
    dma_fd = apply_setup(s.config, s.report);
  } catch (...) {
    s.error = std::current_exception();  // e.g. bad_alloc building the report: do not run
    s.cancelled = true;
  }
  s.dma_held.store(dma_fd >= 0, std::memory_order_release);
  {
    std::unique_lock lock(s.m);
    s.setup_done = true;
    s.cv.notify_all();
    s.cv.wait(lock, [&] { return s.go; });
  }
  if (!s.cancelled) {
    try {
      s.body(StopFlag(s.stop));
    } catch (...) {
      s.error = std::current_exception();
    }
  }
  if (dma_fd >= 0) close(dma_fd);
  s.dma_held.store(false, std::memory_order_release);
  s.finished.store(true, std::memory_order_release);
  return nullptr;
}

RtThread::RtThread(RtThreadConfig config, Body body) {
  validate(config);
  if (!body) throw std::invalid_argument("RtThread '" + config.name + "': empty body");
  auto state = std::make_unique<State>();
  state->config = std::move(config);
  state->body = std::move(body);
  const RtThreadConfig& c = state->config;

  // Start as SCHED_OTHER whatever the creating thread runs as; the thread raises itself, so that
  // a refusal leaves a running SCHED_OTHER thread instead of a failed pthread_create.
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  int rc = pthread_attr_setstacksize(&attr, round_up_to_page(c.stack_bytes));
  if (rc == 0) rc = pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  if (rc == 0) rc = pthread_attr_setschedpolicy(&attr, SCHED_OTHER);
  sched_param sp{};
  if (rc == 0) rc = pthread_attr_setschedparam(&attr, &sp);
  if (rc == 0) rc = pthread_create(&state->tid, &attr, &RtThread::entry, state.get());
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    throw std::system_error(rc, std::system_category(),
                            "RtThread '" + c.name + "': cannot create the thread");
  }
  state_ = std::move(state);
  State& s = *state_;
  {
    std::unique_lock lock(s.m);
    s.cv.wait(lock, [&] { return s.setup_done; });
  }
  try {
    if (s.config.on_report) {
      s.config.on_report(s.report);
    } else {
      print_to_stderr(s.report);
    }
  } catch (...) {
    {
      std::lock_guard lock(s.m);
      s.cancelled = true;
      s.go = true;
    }
    s.cv.notify_all();
    pthread_join(s.tid, nullptr);
    throw;
  }
  {
    std::lock_guard lock(s.m);
    s.go = true;
  }
  s.cv.notify_all();
}

RtThread::RtThread(RtThread&&) noexcept = default;

RtThread& RtThread::operator=(RtThread&& other) noexcept {
  if (this != &other) {
    stop_and_join_quietly();
    state_ = std::move(other.state_);
  }
  return *this;
}

RtThread::~RtThread() {
  stop_and_join_quietly();
}

void RtThread::request_stop() noexcept {
  if (state_) state_->stop.store(true, std::memory_order_release);
}

bool RtThread::finished() const noexcept {
  return !state_ || state_->finished.load(std::memory_order_acquire);
}

bool RtThread::joinable() const noexcept {
  return state_ && !state_->joined;
}

void RtThread::join() {
  if (!joinable()) return;
  pthread_join(state_->tid, nullptr);
  state_->joined = true;
  if (state_->error) std::rethrow_exception(std::exchange(state_->error, nullptr));
}

void RtThread::stop_and_join_quietly() noexcept {
  if (!joinable()) return;
  request_stop();
  try {
    join();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rt thread '%s': body threw: %s\n", state_->config.name.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "rt thread '%s': body threw a non-standard exception\n",
                 state_->config.name.c_str());
  }
}

const RtSetupReport& RtThread::report() const noexcept {
  return state_->report;
}

bool RtThread::dma_latency_held() const noexcept {
  return state_ && state_->dma_held.load(std::memory_order_acquire);
}

}  // namespace adrc::rt
