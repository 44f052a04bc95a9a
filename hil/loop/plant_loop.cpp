#include "hil/loop/plant_loop.hpp"

#include <algorithm>

#include "rt/clock.hpp"

namespace adrc::hil {

const char* to_string(PlantLoopStatus s) noexcept {
  switch (s) {
    case PlantLoopStatus::finished:
      return "finished";
    case PlantLoopStatus::stopped:
      return "stopped";
    case PlantLoopStatus::no_controller:
      return "no_controller";
    case PlantLoopStatus::lockstep_timeout:
      return "lockstep_timeout";
  }
  return "?";
}

PlantLoop::PlantLoop(PlantNode& node, CanBus& bus, rt::SpscQueue<PlantRecord>& records,
                     const PlantLoopConfig& config)
    : node_(node),
      bus_(bus),
      records_(records),
      config_(config),
      period_s_(static_cast<double>(config.period_ns) * 1e-9),
      timer_(config.period_ns),
      matcher_(node.config().plant.actuation.mode == plant::ActuationMode::esc,
               node.config().fd ? 32 : 8) {}

bool PlantLoop::done() const noexcept {
  if (config_.steps != 0 && result_.steps >= config_.steps) return true;
  return config_.duration_ns != 0 &&
         node_.plant_time_ns() + config_.period_ns / 2 >= config_.duration_ns;
}

void PlantLoop::run(const rt::StopFlag& stop) noexcept {
  if (config_.wait_for_controller && !wait_for_controller(stop)) return;
  result_.started_ns = rt::monotonic_now_ns();
  if (config_.mode == RunMode::lockstep) {
    run_lockstep(stop);
  } else {
    run_realtime(stop);
  }
  result_.lockstep = matcher_.counters();
  if (allocations_) {
    result_.allocations_counted = rt::AllocationCounter::supported();
    result_.allocations = allocations_->count();
    allocations_.reset();
  }
}

bool PlantLoop::wait_for_controller(const rt::StopFlag& stop) noexcept {
  const std::int64_t give_up = rt::monotonic_now_ns() + config_.start_timeout_ns;
  while (!node_.controller_seen()) {
    if (stop.stop_requested()) {
      result_.status = PlantLoopStatus::stopped;
      return false;
    }
    const std::int64_t now = rt::monotonic_now_ns();
    if (now >= give_up) {
      result_.status = PlantLoopStatus::no_controller;
      return false;
    }
    tx_.clear();
    node_.housekeeping(now, tx_);  // the plant's NodeStatus while it waits
    if (!tx_.empty()) bus_.send(tx_);
    if (bus_.receive(frame_, std::min(give_up - now, config_.max_wait_ns), time_) ==
        can::RecvStatus::frame) {
      ++result_.frames_received;
      node_.on_frame(frame_, node_.plant_time_ns());
    }
  }
  return true;
}

void PlantLoop::drain(std::int64_t timeout_ns) noexcept {
  while (bus_.receive(frame_, timeout_ns, time_) == can::RecvStatus::frame) {
    ++result_.frames_received;
    node_.on_frame(frame_, node_.plant_time_ns());
    timeout_ns = 0;
  }
}

void PlantLoop::count_allocations_after_warmup() noexcept {
  if (allocations_) {
    ++result_.counted_steps;
  } else if (result_.steps >= config_.warmup_steps) {
    allocations_.emplace();
  }
}

LoopStatus PlantLoop::loop_status() const noexcept {
  LoopStatus s;
  s.running = result_.steps > 0;
  s.armed = rec_.command_armed;
  s.steps = result_.steps;
  s.overruns = result_.wake.overruns;
  s.can_rx_dropped = bus_.kernel_drops();
  s.can_rejected_frames =
      node_.dispatcher().counters().rejected + node_.dispatcher().counters().decode_errors;
  return s;
}

void PlantLoop::finish_step(double dt_s, std::int64_t tick_ns) noexcept {
  node_.step(dt_s, rec_);
  rec_.tick_ns = tick_ns;
  records_.try_push(rec_);  // full: dropped and counted by the queue
  tap_.offer(rec_);         // the DDS writer's queue, idem
  ++result_.records;
  ++result_.steps;
  tap_.status(loop_status());
  count_allocations_after_warmup();
}

void PlantLoop::run_realtime(const rt::StopFlag& stop) noexcept {
  timer_.start(rt::monotonic_now_ns());
  while (!stop.stop_requested() && !done()) {
    const rt::Wakeup w = timer_.wait();
    result_.wake.record(w);
    tx_.clear();
    node_.poll_imu(tx_, static_cast<std::uint64_t>(w.woke_ns / 1000));
    rec_.imu_sent_ns = rt::monotonic_now_ns();
    if (!tx_.empty()) bus_.send(tx_);
    drain(0);
    rec_.wake_latency_ns = w.latency_ns();
    rec_.skipped_periods = w.skipped_periods;
    finish_step(period_s_ * static_cast<double>(1 + w.skipped_periods), w.woke_ns);
    tx_.clear();
    node_.housekeeping(w.woke_ns, tx_);
    if (!tx_.empty()) bus_.send(tx_);
  }
  result_.status = done() ? PlantLoopStatus::finished : PlantLoopStatus::stopped;
}

void PlantLoop::run_lockstep(const rt::StopFlag& stop) noexcept {
  rec_.wake_latency_ns = 0;
  rec_.skipped_periods = 0;
  while (!done()) {
    tx_.clear();
    if (!node_.poll_imu(tx_, static_cast<std::uint64_t>(node_.plant_time_ns() / 1000))) {
      // No sample due at this step (an IMU slower than the step): nothing to wait for.
      finish_step(period_s_, rt::monotonic_now_ns());
      continue;
    }
    matcher_.expect(node_.last_imu_index());
    rec_.imu_sent_ns = rt::monotonic_now_ns();
    bus_.send(tx_);
    std::int64_t deadline = rt::monotonic_now_ns() + config_.lockstep_timeout_ns;
    std::uint32_t resends = 0;
    bool answered = false;
    while (!answered) {
      if (stop.stop_requested()) {
        result_.status = PlantLoopStatus::stopped;
        return;
      }
      const std::int64_t now = rt::monotonic_now_ns();
      if (now >= deadline) {
        if (resends >= config_.lockstep_retries) {
          result_.status = PlantLoopStatus::lockstep_timeout;
          result_.failed_step = node_.last_imu_index();
          return;
        }
        ++resends;
        ++result_.lockstep_resends;
        tx_.clear();
        node_.repeat_imu(tx_);
        bus_.send(tx_);
        deadline = rt::monotonic_now_ns() + config_.lockstep_timeout_ns;
        continue;
      }
      if (bus_.receive(frame_, std::min(deadline - now, config_.max_wait_ns), time_) ==
          can::RecvStatus::frame) {
        ++result_.frames_received;
        answered = matcher_.on_rx(node_.on_frame(frame_, node_.plant_time_ns()));
      }
    }
    finish_step(period_s_, time_.woke_ns);
    tx_.clear();
    node_.housekeeping(rt::monotonic_now_ns(), tx_);
    if (!tx_.empty()) bus_.send(tx_);
  }
  result_.status = PlantLoopStatus::finished;
}

}  // namespace adrc::hil
