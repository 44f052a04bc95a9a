// The controller's real-time loop body: driven by IMU frames, as a flight controller is driven by
// its gyro. It waits on the socket with a deadline (rt::EventTimer at the IMU period, half a
// period of slack, in realtime; never longer than `max_wait_ns`, so a stop request is seen, nor
// past the next housekeeping frame), hands every frame
// to the ControllerNode, sends what the node appended in the same cycle (the command first, then
// any due ArmingStatus / NodeStatus), stamps the record with the send time and pushes it into the
// SPSC queue (and, with DDS, every N-th into the DDS writer's own queue:
// hil/loop/telemetry_tap.hpp). On a stop request it sends the node's stop frames (zero command,
// ArmingStatus 0, NodeStatus OFFLINE) and returns.
//
// After `warmup_samples` samples it counts the thread's heap allocations (rt::AllocationCounter,
// needs the rt_alloc_counter library linked into the program) until it returns: result().
// The constructor is not RT-safe (timer validation); run() is noexcept and RT-safe: no
// allocation, lock, logging or DDS.
#pragma once

#include <cstdint>

#include "hil/loop/can_bus.hpp"
#include "hil/loop/telemetry_tap.hpp"
#include "hil/node/controller_node.hpp"
#include "hil/node/records.hpp"
#include "hil/node/run_mode.hpp"
#include "rt/event_timer.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/loop_stats.hpp"
#include "rt/rt_thread.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

struct ControllerLoopConfig {
  std::int64_t period_ns = 1'000'000;  // the IMU period
  std::uint64_t warmup_samples = 100;  // then allocations are counted
  std::int64_t max_wait_ns = 50'000'000;
  // Lockstep: samples come as fast as the plant steps, not at the period: no period deadline
  // (no timeouts counted), only housekeeping and max_wait_ns end a wait.
  RunMode mode = RunMode::realtime;
};

struct ControllerLoopResult {
  rt::LoopStats wake;             // per sample: receive stamp -> thread running; timeouts
  rt::LatencyHistogram response;  // per sample: receive stamp -> command sent
  std::uint64_t wakeups = 0;
  std::uint64_t samples = 0;
  std::uint64_t records = 0;
  std::uint64_t overruns = 0;  // samples answered more than a period after their stamp
  std::uint64_t receive_errors = 0;
  bool allocations_counted = false;   // the warm-up ended and counting was supported
  std::uint64_t allocations = 0;      // after the warm-up
  std::uint64_t counted_samples = 0;  // samples processed while counting
};

class ControllerLoop {
 public:
  ControllerLoop(ControllerNode& node, CanBus& bus, rt::SpscQueue<ControllerRecord>& records,
                 const ControllerLoopConfig& config);

  // The DDS hand-off (hil/loop/telemetry_tap.hpp): each record also goes to the tap, and the loop's
  // counters to its status mailbox, every cycle. Off by default. Not RT-safe (before run()).
  void set_telemetry_tap(const TelemetryTap<ControllerRecord>& tap) noexcept { tap_ = tap; }

  // The RT thread's body. RT-safe.
  void run(const rt::StopFlag& stop) noexcept;

  // Valid once run() has returned.
  const ControllerLoopResult& result() const noexcept { return result_; }

 private:
  void send_and_push(bool have_record) noexcept;
  LoopStatus loop_status() const noexcept;

  ControllerNode& node_;
  CanBus& bus_;
  rt::SpscQueue<ControllerRecord>& records_;
  TelemetryTap<ControllerRecord> tap_;
  ControllerLoopConfig config_;
  rt::EventTimer timer_;
  TxBatch tx_;
  can::Frame frame_;
  RxTime time_;
  ControllerRecord rec_;
  std::int64_t exec_max_ns_ = 0;
  ControllerLoopResult result_;
};

}  // namespace adrc::hil
