#include "hil/loop/controller_loop.hpp"

#include <algorithm>
#include <optional>

#include "rt/alloc_counter.hpp"
#include "rt/clock.hpp"
#include "rt/deadline.hpp"

namespace adrc::hil {

ControllerLoop::ControllerLoop(ControllerNode& node, CanBus& bus,
                               rt::SpscQueue<ControllerRecord>& records,
                               const ControllerLoopConfig& config)
    : node_(node),
      bus_(bus),
      records_(records),
      config_(config),
      timer_(config.period_ns, config.period_ns / 2) {}

LoopStatus ControllerLoop::loop_status() const noexcept {
  LoopStatus s;
  s.running = node_.counters().samples > 0;
  s.armed = node_.failsafe().armed();
  s.failsafe = static_cast<std::uint8_t>(node_.failsafe().reason());
  s.health = static_cast<std::uint8_t>(node_.failsafe().health());
  s.steps = node_.counters().steps;
  s.overruns = result_.overruns;
  s.can_rx_dropped = bus_.kernel_drops();
  const ImuCheckCounters& imu = node_.checker().counters();
  s.can_rejected_frames = node_.dispatcher().counters().rejected +
                          node_.dispatcher().counters().decode_errors + imu.not_valid +
                          imu.non_finite + imu.not_unit;
  return s;
}

void ControllerLoop::send_and_push(bool have_record) noexcept {
  if (!tx_.empty()) bus_.send(tx_);
  if (!have_record) {
    tap_.status(loop_status());
    return;
  }
  rec_.sent_ns = rt::monotonic_now_ns();
  rec_.exec_ns = rec_.sent_ns - rec_.woke_ns;
  exec_max_ns_ = std::max(exec_max_ns_, rec_.exec_ns);
  rec_.exec_max_ns = exec_max_ns_;
  if (static_cast<ControllerEvent>(rec_.event) == ControllerEvent::sample) {
    const std::int64_t response = rec_.sent_ns - rec_.rx_ns;
    result_.response.record(response);
    if (response > config_.period_ns) ++result_.overruns;
  }
  rec_.overruns = result_.overruns;
  records_.try_push(rec_);  // full: dropped and counted by the queue
  tap_.offer(rec_);         // the DDS writer's queue, idem
  tap_.status(loop_status());
  ++result_.records;
}

void ControllerLoop::run(const rt::StopFlag& stop) noexcept {
  std::optional<rt::AllocationCounter> allocations;
  timer_.start(rt::monotonic_now_ns());
  while (!stop.stop_requested()) {
    const std::int64_t now = rt::monotonic_now_ns();
    std::int64_t until = std::min(node_.next_housekeeping_ns(), now + config_.max_wait_ns);
    if (config_.mode == RunMode::realtime) until = std::min(until, timer_.deadline().time_ns());
    tx_.clear();
    ++result_.wakeups;
    const can::RecvStatus st = bus_.receive(frame_, until - now, time_);
    bool have_record = false;
    if (st == can::RecvStatus::frame) {
      const FrameOutcome o = node_.on_frame(frame_, time_, tx_, rec_);
      if (o == FrameOutcome::sample) {
        result_.wake.record(timer_.on_event(time_.rx_ns, time_.woke_ns));
        ++result_.samples;
        if (allocations) ++result_.counted_samples;
      }
      have_record = o != FrameOutcome::none;
    } else {
      if (st == can::RecvStatus::error) {
        ++result_.receive_errors;
        rt::Deadline(until).sleep_until();  // a failing socket must not spin the loop
        time_.woke_ns = rt::monotonic_now_ns();
      }
      if (config_.mode == RunMode::realtime && time_.woke_ns >= timer_.deadline().time_ns()) {
        timer_.on_timeout();
        result_.wake.record_timeout();
      }
      have_record = node_.on_idle(time_.woke_ns, tx_, rec_);
    }
    node_.housekeeping(time_.woke_ns, tx_);
    send_and_push(have_record);
    if (!allocations && result_.samples >= config_.warmup_samples) allocations.emplace();
  }
  tx_.clear();
  node_.stop(rt::monotonic_now_ns(), tx_, rec_);
  send_and_push(true);
  if (allocations) {
    result_.allocations_counted = rt::AllocationCounter::supported();
    result_.allocations = allocations->count();
  }
}

}  // namespace adrc::hil
