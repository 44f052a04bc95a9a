#include "hil/loop/plant_loop.hpp"

#include <algorithm>

#include "common/config_error.hpp"
#include "hil/loop/record_push.hpp"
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
    case PlantLoopStatus::esc_silent:
      return "esc_silent";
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
               node.config().fd ? 32 : 8) {
  if (config.mode == RunMode::lockstep && node.external_escs()) {
    throw ConfigError({"PlantLoop", "mode", -1, "lockstep",
                       "realtime with external ESCs (real ESCs run on the wall clock)", ""});
  }
}

bool PlantLoop::done() const noexcept {
  if (config_.steps != 0 && result_.steps >= config_.steps) return true;
  return config_.duration_ns != 0 &&
         node_.plant_time_ns() + config_.period_ns / 2 >= config_.duration_ns;
}

void PlantLoop::run(const rt::StopFlag& stop) noexcept {
  if (config_.wait_for_controller && !wait_for_controller(stop)) return;
  result_.started_ns = rt::monotonic_now_ns();
  if (config_.mode == RunMode::lockstep) {
    node_.restart_esc_status_schedule();  // from the wall clock (waiting) to plant time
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
    node_.housekeeping(now, tx_);  // NodeStatus, the ESCs' allocation and esc.Status meanwhile
    if (!tx_.empty()) bus_.send(tx_);
    const std::int64_t wait_ns =
        node_.allocating() ? PlantNode::kAllocationPollNs : config_.max_wait_ns;
    if (bus_.receive(frame_, std::min(give_up - now, wait_ns), time_) ==
        can::RecvStatus::frame) {
      ++result_.frames_received;
      node_.on_frame(frame_, node_.plant_time_ns());
    }
  }
  return true;
}

void PlantLoop::drain(std::int64_t timeout_ns) noexcept {
  // One read for all that is queued (hil/loop/can_bus.hpp), then only what it brought.
  do {
    if (bus_.receive(frame_, timeout_ns, time_) != can::RecvStatus::frame) return;
    ++result_.frames_received;
    node_.on_frame(frame_, node_.plant_time_ns());
    timeout_ns = 0;
  } while (bus_.maybe_pending());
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
  push_record(records_, rec_, config_.mode);  // hil/loop/record_push.hpp
  tap_.offer(rec_);         // the DDS writer's queue, idem
  ++result_.records;
  ++result_.steps;
  tap_.status(loop_status());
  count_allocations_after_warmup();
}

void PlantLoop::run_realtime(const rt::StopFlag& stop) noexcept {
  // Per cycle: one clock_nanosleep, one clock read (the wake-up), one sendmmsg (the due
  // esc.Status / NodeStatus of the previous step, then the IMU sample), one recvmmsg.
  std::int64_t now_ns = rt::monotonic_now_ns();
  timer_.start(now_ns);
  tx_.clear();
  while (!stop.stop_requested() && !done()) {
    const rt::Wakeup w = timer_.wait_from(now_ns);
    now_ns = w.woke_ns;
    result_.wake.record(w);
    node_.poll_imu(tx_, static_cast<std::uint64_t>(w.woke_ns / 1000));
    rec_.imu_sent_ns = w.woke_ns;
    if (!tx_.empty()) bus_.send(tx_);
    tx_.clear();
    drain(0);
    rec_.wake_latency_ns = w.latency_ns();
    rec_.skipped_periods = w.skipped_periods;
    finish_step(period_s_ * static_cast<double>(1 + w.skipped_periods), w.woke_ns);
    node_.housekeeping(w.woke_ns, tx_);  // goes out with the next IMU sample
    if (const std::optional<EscSilence> silent = node_.esc_silence()) {
      result_.esc_silence = *silent;
      result_.status = PlantLoopStatus::esc_silent;
      if (!tx_.empty()) bus_.send(tx_);
      return;
    }
  }
  if (!tx_.empty()) bus_.send(tx_);
  result_.status = done() ? PlantLoopStatus::finished : PlantLoopStatus::stopped;
}

void PlantLoop::run_lockstep(const rt::StopFlag& stop) noexcept {
  // Per cycle: one sendmmsg (the due housekeeping frames of the previous step, then the IMU
  // sample), one clock read, one ppoll and one recvmmsg for the answer. The answer's kernel
  // receive stamp is the step's time; the clock is read again only when a wait times out.
  rec_.wake_latency_ns = 0;
  rec_.skipped_periods = 0;
  std::int64_t now_ns = rt::monotonic_now_ns();
  tx_.clear();
  while (!done()) {
    if (!node_.poll_imu(tx_, static_cast<std::uint64_t>(node_.plant_time_ns() / 1000))) {
      // No sample due at this step (an IMU slower than the step): nothing to wait for.
      finish_step(period_s_, now_ns);
      continue;
    }
    matcher_.expect(node_.last_imu_index());
    now_ns = rt::monotonic_now_ns();
    rec_.imu_sent_ns = now_ns;
    bus_.send(tx_);
    tx_.clear();
    std::int64_t deadline = now_ns + config_.lockstep_timeout_ns;
    std::uint32_t resends = 0;
    bool answered = false;
    while (!answered) {
      if (stop.stop_requested()) {
        result_.status = PlantLoopStatus::stopped;
        return;
      }
      if (now_ns >= deadline) {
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
        tx_.clear();
        now_ns = rt::monotonic_now_ns();
        deadline = now_ns + config_.lockstep_timeout_ns;
        continue;
      }
      time_.woke_ns = now_ns;
      const can::RecvStatus st =
          bus_.receive(frame_, std::min(deadline - now_ns, config_.max_wait_ns), time_);
      if (st == can::RecvStatus::frame) {
        now_ns = std::max(now_ns, time_.rx_ns);  // the kernel's stamp: no clock read
        ++result_.frames_received;
        answered = matcher_.on_rx(node_.on_frame(frame_, node_.plant_time_ns()));
      } else {
        now_ns = rt::monotonic_now_ns();  // a timeout: the time is needed
      }
    }
    finish_step(period_s_, now_ns);
    // Goes out with the next IMU sample: esc.Status at its rate of plant time (the ESCs are part
    // of the simulated vehicle), NodeStatus on the wall clock (the bus's liveness, 1 Hz).
    node_.housekeeping(node_.plant_time_ns(), now_ns, tx_);
  }
  if (!tx_.empty()) bus_.send(tx_);
  result_.status = PlantLoopStatus::finished;
}

}  // namespace adrc::hil
