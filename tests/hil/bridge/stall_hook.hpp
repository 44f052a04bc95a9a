// A test seam for the DDS writer thread (DdsNode::Config::writer_hook, ProgramHooks::dds_writer):
// the writer sleeps `stall` once, `after` its first write, so that a test shows the RT side never
// waits for it and that its queue's drops are counted. Thread-safe: stalls() may be read anywhere.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

namespace adrc::test {

class WriterStall {
 public:
  WriterStall(std::chrono::milliseconds stall, std::chrono::milliseconds after)
      : state_(std::make_shared<State>(stall, after)) {}

  // The hook to install; it shares the counter with this object.
  std::function<void(std::int64_t)> hook() const {
    return [s = state_](std::int64_t since_first_write_ns) {
      if (s->done.load() || since_first_write_ns < std::chrono::nanoseconds(s->after).count())
        return;
      s->done.store(true);
      std::this_thread::sleep_for(s->stall);
      s->stalls.fetch_add(1);
    };
  }
  std::uint64_t stalls() const noexcept { return state_->stalls.load(); }

 private:
  struct State {
    State(std::chrono::milliseconds s, std::chrono::milliseconds a) : stall(s), after(a) {}
    std::chrono::milliseconds stall;
    std::chrono::milliseconds after;
    std::atomic<bool> done{false};
    std::atomic<std::uint64_t> stalls{0};
  };
  std::shared_ptr<State> state_;
};

}  // namespace adrc::test
