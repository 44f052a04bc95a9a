// Bounded lock-free single-producer / single-consumer queue: the RT -> non-RT hand-off (telemetry
// from a real-time loop to a DDS publisher thread), in the spirit of realtime_tools'
// RealtimePublisher::try_publish: the producer never blocks, a full queue drops and counts.
//
// - Capacity: a power of two fixed at construction (the only allocation); T trivially copyable.
// - One producer thread calls try_push, one consumer thread calls try_pop; any thread may read
//   the counters. Order is FIFO; nothing is lost while fewer than capacity() items are queued.
// - Memory order: the producer publishes a slot with a release store of tail, the consumer takes
//   it with an acquire load (and symmetrically for head), so the slot copies are race-free.
//   Each index sits on its own cache line with the other side's cached copy of it.
// - try_push / try_pop are wait-free: O(1), no allocation, no lock, no system call.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "common/config_error.hpp"
#include "rt/cache_line.hpp"

namespace adrc::rt {

template <typename T>
class SpscQueue {
  static_assert(std::is_trivially_copyable_v<T>, "SpscQueue<T> needs a trivially copyable T");
  static_assert(std::is_default_constructible_v<T>, "SpscQueue<T> needs a default constructor");

 public:
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 28;

  // capacity: a power of two in [1, 2^28]; throws std::invalid_argument otherwise, std::bad_alloc
  // if the slots cannot be allocated. Not RT-safe (allocates).
  explicit SpscQueue(std::size_t capacity) : mask_(checked(capacity) - 1) {
    slots_ = std::make_unique<T[]>(capacity);
  }
  SpscQueue(const SpscQueue&) = delete;
  SpscQueue& operator=(const SpscQueue&) = delete;

  // Producer only. Copies value in and returns true, or returns false and counts a drop if the
  // queue is full. RT-safe, wait-free.
  bool try_push(const T& value) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_cache_ > mask_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail - head_cache_ > mask_) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[tail & mask_] = value;
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. Moves the oldest item into out and returns true, or returns false if the queue
  // is empty (out untouched). RT-safe, wait-free.
  bool try_pop(T& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_cache_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head == tail_cache_) return false;
    }
    out = slots_[head & mask_];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Any thread. RT-safe.
  std::size_t capacity() const noexcept { return mask_ + 1; }
  // Items queued at some instant during the call (exact from the producer or the consumer when
  // the other side is idle). Any thread. RT-safe.
  std::size_t size_approx() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return tail > head ? static_cast<std::size_t>(tail - head) : 0;
  }
  // Pushes refused because the queue was full. Any thread. RT-safe.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // Items pushed (accepted) so far. Any thread. RT-safe.
  std::uint64_t pushed() const noexcept { return tail_.load(std::memory_order_relaxed); }

 private:
  static std::size_t checked(std::size_t capacity) {
    if (capacity == 0 || capacity > kMaxCapacity || (capacity & (capacity - 1)) != 0) {
      throw ConfigError({"SpscQueue", "capacity", -1, std::to_string(capacity),
                         "a power of two in [1, " + std::to_string(kMaxCapacity) + "]", ""});
    }
    return capacity;
  }

  // Producer's line: its index, its view of the consumer's, its drop count.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;
  std::atomic<std::uint64_t> dropped_{0};
  // Consumer's line.
  alignas(kCacheLineBytes) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;
  // Read-only after construction.
  alignas(kCacheLineBytes) std::size_t mask_;
  std::unique_ptr<T[]> slots_;
};

}  // namespace adrc::rt
