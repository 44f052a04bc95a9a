// The RT side of the DDS hand-off: what a real-time loop gives the DDS threads
// (hil/bridge/dds_bridge.hpp) besides its CSV record, without depending on DDS itself.
//
//   TelemetryTap<R>  every N-th record (decimation) is try-pushed into a second SpscQueue, the
//                    DDS writer's own (one try_push per sink: a stalled DDS thread fills only its
//                    queue, whose drops are counted, never the CSV's), then the Doorbell wakes the
//                    writer thread if it sleeps.
//   LoopStatus       the loop's counters for BenchStatus, written into a Mailbox every cycle
//                    (latest wins), so the status thread never reads the RT thread's plain
//                    counters.
// A default TelemetryTap is off (no DDS): offer() and status() do nothing.
// offer(), status() and Doorbell::ring() are noexcept and RT-safe (no allocation, no lock; ring()
// makes one eventfd write only when the writer thread sleeps). The rest is set-up.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>

#include "rt/mailbox.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

// The loop's counters as BenchStatus reports them.
struct LoopStatus {
  bool running = false;  // the loop has done at least one step
  bool armed = false;
  std::uint8_t failsafe = 0;  // hil::FailsafeReason (the IDL's FailsafeState values)
  std::uint8_t health = 0;    // NodeStatus health: 0 ok, 1 warning, 2 error, 3 critical
  std::uint64_t steps = 0;
  std::uint64_t overruns = 0;
  std::uint64_t can_rx_dropped = 0;       // socket overflow (SO_RXQ_OVFL)
  std::uint64_t can_rejected_frames = 0;  // failed decoding or validation
};
using LoopStatusMailbox = rt::Mailbox<LoopStatus>;

// An eventfd that a consumer thread sleeps on and the producer rings only while it sleeps.
// Move-less, one consumer, one producer. Construction throws std::system_error.
class Doorbell {
 public:
  Doorbell();
  ~Doorbell();
  Doorbell(const Doorbell&) = delete;
  Doorbell& operator=(const Doorbell&) = delete;

  // Producer: wakes the consumer if it is (about to be) asleep. RT-safe.
  void ring() noexcept {
    if (sleeping_.exchange(false, std::memory_order_seq_cst)) signal();
  }
  // Consumer: announce the sleep, then re-check the queue, then wait(). Not RT-safe.
  void prepare() noexcept { sleeping_.store(true, std::memory_order_seq_cst); }
  // Consumer: sleeps until rung or the timeout (a lost ring costs at most the timeout).
  void wait(std::chrono::milliseconds timeout) noexcept;
  // Any thread: wakes the consumer whether it sleeps or not (shutdown). Not RT-safe.
  void signal() noexcept;

 private:
  int fd_ = -1;
  std::atomic<bool> sleeping_{false};
};

template <class R>
class TelemetryTap {
 public:
  TelemetryTap() noexcept = default;  // off
  // The queue, the bell and the mailbox must outlive the tap; decimation >= 1.
  TelemetryTap(rt::SpscQueue<R>* queue, std::uint32_t decimation, Doorbell* bell,
               LoopStatusMailbox* status) noexcept
      : queue_(queue), decimation_(decimation < 1 ? 1 : decimation), bell_(bell), status_(status) {}

  // Every decimation-th record offered goes to the queue (a full queue: dropped and counted by
  // the queue). RT-safe.
  void offer(const R& record) noexcept {
    if (queue_ == nullptr) return;
    if (offered_++ % decimation_ != 0) return;
    if (queue_->try_push(record) && bell_ != nullptr) bell_->ring();
  }
  // Publishes the loop's counters (latest wins). RT-safe.
  void status(const LoopStatus& s) noexcept {
    if (status_ != nullptr) status_->write(s);
  }
  bool enabled() const noexcept { return queue_ != nullptr; }

 private:
  rt::SpscQueue<R>* queue_ = nullptr;
  std::uint64_t decimation_ = 1;
  std::uint64_t offered_ = 0;
  Doorbell* bell_ = nullptr;
  LoopStatusMailbox* status_ = nullptr;
};

}  // namespace adrc::hil
