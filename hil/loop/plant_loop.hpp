// The plant's loops around a PlantNode, in one of two modes:
//
// realtime  an RT thread on rt::PeriodicTimer at the plant's step period, on the wall clock. Each
//           wake-up: send the IMU sample of the current state (if due), take every frame queued
//           since the last wake-up (commands are zero-order held: the latest applies), step the
//           plant by the elapsed periods (one, or more after an overrun, so plant time keeps to
//           the wall clock), push the truth record, send the due esc.Status / NodeStatus.
//           A command answering sample k thus applies from the wake-up after it arrives: one
//           period of transport delay, as on a real bench.
// lockstep  send IMU sample k, wait for the command that answers it (hil/node/lockstep.hpp), apply
// it,
//           step one period, repeat: the run does not depend on timing at all. No answer within
//           `lockstep_timeout_ns`: sample k is sent again, up to `lockstep_retries` times; then
//           the run ends with status lockstep_timeout (an error, with the step in the result).
//
// Both first wait for the controller (any frame from its node ID, or a bench command) unless
// `wait_for_controller` is off, up to `start_timeout_ns`: the plant's t = 0 is when the
// controller is there, so the run starts at rest whatever the start order.
//
// After `warmup_steps` steps the thread's heap allocations are counted (rt::AllocationCounter)
// until run() returns. The constructor is not RT-safe; run() is noexcept and RT-safe.
#pragma once

#include <cstdint>
#include <optional>

#include "hil/loop/can_bus.hpp"
#include "hil/loop/telemetry_tap.hpp"
#include "hil/node/lockstep.hpp"
#include "hil/node/plant_node.hpp"
#include "hil/node/records.hpp"
#include "hil/node/run_mode.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/loop_stats.hpp"
#include "rt/periodic_timer.hpp"
#include "rt/rt_thread.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

struct PlantLoopConfig {
  RunMode mode = RunMode::realtime;
  std::int64_t period_ns = 1'000'000;  // the plant's step
  std::uint64_t steps = 0;             // lockstep: steps to run, 0 = until stopped
  std::int64_t duration_ns = 0;        // realtime: plant time to run [ns], 0 = until stopped
  bool wait_for_controller = true;
  std::int64_t start_timeout_ns = 30'000'000'000;
  std::int64_t lockstep_timeout_ns = 500'000'000;
  std::uint32_t lockstep_retries = 5;
  std::uint64_t warmup_steps = 100;
  std::int64_t max_wait_ns = 50'000'000;  // longest single wait (a stop request is seen)
};

enum class PlantLoopStatus : std::uint8_t {
  finished,          // all steps done
  stopped,           // stop requested
  no_controller,     // the controller never appeared within start_timeout_ns
  lockstep_timeout,  // a sample stayed unanswered after every retry
};
const char* to_string(PlantLoopStatus s) noexcept;

struct PlantLoopResult {
  PlantLoopStatus status = PlantLoopStatus::stopped;
  rt::LoopStats wake;  // realtime: timer wake-up latency, overruns
  std::uint64_t steps = 0;
  std::uint64_t records = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t lockstep_resends = 0;
  std::uint64_t failed_step = 0;  // lockstep_timeout: the sample left unanswered
  std::int64_t started_ns = 0;    // CLOCK_MONOTONIC when the controller was seen
  LockstepCounters lockstep;
  bool allocations_counted = false;
  std::uint64_t allocations = 0;
  std::uint64_t counted_steps = 0;
};

class PlantLoop {
 public:
  PlantLoop(PlantNode& node, CanBus& bus, rt::SpscQueue<PlantRecord>& records,
            const PlantLoopConfig& config);

  // The DDS hand-off (hil/loop/telemetry_tap.hpp): each truth record also goes to the tap, and the
  // loop's counters to its status mailbox, every step. Off by default. Not RT-safe.
  void set_telemetry_tap(const TelemetryTap<PlantRecord>& tap) noexcept { tap_ = tap; }

  void run(const rt::StopFlag& stop) noexcept;  // the RT thread's body. RT-safe.
  const PlantLoopResult& result() const noexcept { return result_; }  // once run() returned

 private:
  bool wait_for_controller(const rt::StopFlag& stop) noexcept;
  void run_realtime(const rt::StopFlag& stop) noexcept;
  void run_lockstep(const rt::StopFlag& stop) noexcept;
  void drain(std::int64_t timeout_ns) noexcept;
  void finish_step(double dt_s, std::int64_t tick_ns) noexcept;
  bool done() const noexcept;
  LoopStatus loop_status() const noexcept;
  void count_allocations_after_warmup() noexcept;

  PlantNode& node_;
  CanBus& bus_;
  rt::SpscQueue<PlantRecord>& records_;
  TelemetryTap<PlantRecord> tap_;
  PlantLoopConfig config_;
  double period_s_;
  rt::PeriodicTimer timer_;
  LockstepMatcher matcher_;
  TxBatch tx_;
  can::Frame frame_;
  RxTime time_;
  PlantRecord rec_;
  std::optional<rt::AllocationCounter> allocations_;  // lives on the RT thread inside run()
  PlantLoopResult result_;
};

}  // namespace adrc::hil
