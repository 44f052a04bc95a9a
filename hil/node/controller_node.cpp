#include "hil/node/controller_node.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "common/config_error.hpp"

namespace adrc::hil {

namespace bench = can::bench;
namespace dc = can::dronecan;

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::int64_t period_ns_of(double rate_hz) noexcept {
  return static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
}

template <class A, class V>
void copy_to(A& out, const V& v) noexcept {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v(static_cast<Eigen::Index>(i));
}

ImuCheckConfig imu_check_config(const ControllerNodeConfig& c) noexcept {
  ImuCheckConfig k;
  k.counter_bits = c.fd ? 32 : 8;
  k.max_gap = c.max_counter_gap;
  k.period_ns = period_ns_of(1.0 / c.controller.period_s);
  k.slack_ns = c.counter_slack_ns;
  k.lockstep = c.mode == RunMode::lockstep;
  return k;
}

}  // namespace

void ControllerNodeConfig::validate() const {
  controller.validate();
  failsafe.validate();
  require_range("ControllerNodeConfig", "node_id", node_id, 1, dc::kMaxNodeId);
  require_range("ControllerNodeConfig", "esc_count", static_cast<std::int64_t>(esc_count), 1, 4);
  require_range("ControllerNodeConfig", "max_throttle", max_throttle, 1e-3, 1.0, "");
  require_range("ControllerNodeConfig", "arming_status_rate_hz", arming_status_rate_hz, 1e-3,
                1000.0, "Hz");
  require_range("ControllerNodeConfig", "node_status_rate_hz", node_status_rate_hz, 1.0, 1000.0,
                "Hz");
  require_range("ControllerNodeConfig", "max_counter_gap", max_counter_gap, 1, 1'000'000);
  require_range("ControllerNodeConfig", "counter_slack_ns", counter_slack_ns, 1'000,
                10'000'000'000);
}

ControllerNode::ControllerNode(const ControllerNodeConfig& config, std::int64_t start_ns)
    : config_((config.validate(), config)),
      controller_(config_.controller),
      failsafe_(config_.failsafe, start_ns),
      checker_(imu_check_config(config_)),
      dronecan_(config_.node_id),
      start_ns_(start_ns),
      arming_period_ns_(period_ns_of(config_.arming_status_rate_hz)),
      node_status_period_ns_(period_ns_of(config_.node_status_rate_hz)),
      next_arming_ns_(start_ns),
      next_node_status_ns_(start_ns),
      out_(controller_.last_output()),
      max_raw_(static_cast<std::int32_t>(std::lround(config_.max_throttle * 8191.0))) {}

FrameOutcome ControllerNode::on_frame(const can::Frame& frame, const RxTime& time, TxBatch& tx,
                                      ControllerRecord& rec) noexcept {
  const RxEvent ev = rx_.dispatch(frame, static_cast<std::uint64_t>(time.rx_ns / 1000));
  if (ev.kind == RxEvent::Kind::dronecan) {
    if (std::holds_alternative<dc::EscStatus>(ev.dronecan)) ++counters_.esc_status;
    if (std::holds_alternative<dc::NodeStatus>(ev.dronecan)) ++counters_.node_status;
    if (ev.source_node == config_.node_id) {
      ++counters_.id_conflicts;
      note_conflict();
    } else if (std::holds_alternative<dc::RawCommand>(ev.dronecan) ||
               std::holds_alternative<dc::ArmingStatus>(ev.dronecan)) {
      ++counters_.foreign_commands;
      note_conflict();
    }
    return FrameOutcome::none;
  }
  if (ev.kind != RxEvent::Kind::bench) return FrameOutcome::none;
  if (std::holds_alternative<bench::TorqueCommand>(ev.bench) ||
      std::holds_alternative<bench::TorqueCommandFd>(ev.bench)) {
    ++counters_.foreign_commands;
    note_conflict();
    return FrameOutcome::none;
  }
  std::optional<bench::ImuSample> sample;
  if (const auto* fd = std::get_if<bench::ImuFd>(&ev.bench)) {
    if (!config_.fd) {
      ++counters_.unexpected_format;
      return FrameOutcome::none;
    }
    sample =
        bench::ImuSample{fd->sample_counter, fd->w_WB_B_rad_s, fd->q_WB, fd->valid, fd->clipped};
  } else if (const auto* r = std::get_if<bench::ImuRate>(&ev.bench)) {
    if (config_.fd) {
      ++counters_.unexpected_format;
      return FrameOutcome::none;
    }
    sample = pairer_.add(*r);
  } else if (const auto* a = std::get_if<bench::ImuAttitude>(&ev.bench)) {
    if (config_.fd) {
      ++counters_.unexpected_format;
      return FrameOutcome::none;
    }
    sample = pairer_.add(*a);
  }
  if (!sample) return FrameOutcome::none;
  return on_sample(*sample, time, tx, rec);
}

FrameOutcome ControllerNode::on_sample(const bench::ImuSample& s, const RxTime& time, TxBatch& tx,
                                       ControllerRecord& rec) noexcept {
  ++counters_.samples;
  sample_ = s;
  time_ = time;
  checked_ = checker_.check(s, time.rx_ns);
  const std::int64_t now = time.rx_ns;
  if (checked_.verdict == SampleVerdict::duplicate) {
    tx.append(last_command_.view());
    ++counters_.duplicates_answered;
    fill_record(ControllerEvent::duplicate, rec);
    return FrameOutcome::duplicate;
  }
  if (esc_link_ != nullptr) {
    failsafe_.set_esc_fault(esc_link_->esc_fault.load(std::memory_order_relaxed), now);
  }
  const SampleDecision d = failsafe_.on_sample(checked_.usable() && !conflict_before_arming_, now);
  const bool armed = failsafe_.armed();
  ever_armed_ = ever_armed_ || armed;
  if (esc_link_ != nullptr) {
    esc_link_->last_sample_ns.store(now, std::memory_order_relaxed);
    esc_link_->armed.store(armed, std::memory_order_relaxed);
  }
  if (armed != armed_sent_) append_arming(now, tx);  // a change: ArmingStatus before the command
  if (d.run_controller) {
    if (d.reset_controller) {
      controller_.reset();
      if (reference_override_) controller_.set_reference_profile(reference_);
      arm_index_ = checked_.index;
    }
    read_reference_input();
    const control::Quat q(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]);
    const control::Vec3 w(s.w_WB_B_rad_s[0], s.w_WB_B_rad_s[1], s.w_WB_B_rad_s[2]);
    out_ = controller_.step(checked_.index - arm_index_, q, w);
    scale_ = d.command_scale;
    ++counters_.steps;
    append_command(s.sample_counter, now, tx);
  } else if (armed) {
    // Invalid but not (yet) a failsafe: hold the last command, answering this sample.
    ++counters_.held;
    append_command(s.sample_counter, now, tx);
  } else {
    append_zero_command(s.sample_counter, now, tx);
  }
  fill_record(ControllerEvent::sample, rec);
  last_rx_ns_ = time.rx_ns;
  return FrameOutcome::sample;
}

bool ControllerNode::on_idle(std::int64_t now_ns, TxBatch& tx, ControllerRecord& rec) noexcept {
  if (!failsafe_.on_idle(now_ns)) return false;
  checker_.restart_stream();
  if (esc_link_ != nullptr) esc_link_->armed.store(false, std::memory_order_relaxed);
  append_zero_command(sample_.sample_counter, now_ns, tx);
  append_arming(now_ns, tx);
  time_ = RxTime{0, now_ns, now_ns};
  checked_ = CheckedSample{};
  fill_record(ControllerEvent::timeout, rec);
  return true;
}

void ControllerNode::housekeeping(std::int64_t now_ns, TxBatch& tx) noexcept {
  if (now_ns >= next_arming_ns_) {
    // Not armed and nothing to answer: zeros, so that an ESC that just came up sees them.
    if (config_.mode != RunMode::lockstep && !failsafe_.armed() &&
        now_ns - failsafe_.last_sample_ns() > config_.failsafe.imu_timeout_ns) {
      append_zero_command(sample_.sample_counter, now_ns, tx);
    }
    append_arming(now_ns, tx);
  }
  if (now_ns >= next_node_status_ns_) {
    append_node_status(now_ns, failsafe_.node_mode(), tx);
  }
}

std::int64_t ControllerNode::next_housekeeping_ns() const noexcept {
  return std::min(next_arming_ns_, next_node_status_ns_);
}

void ControllerNode::stop(std::int64_t now_ns, TxBatch& tx, ControllerRecord& rec) noexcept {
  failsafe_.on_stop(now_ns);
  if (esc_link_ != nullptr) esc_link_->armed.store(false, std::memory_order_relaxed);
  append_zero_command(sample_.sample_counter, now_ns, tx);
  append_arming(now_ns, tx);  // always: the bus hears the disarm once more
  append_node_status(now_ns, dc::NodeStatus::kModeOffline, tx);
  time_ = RxTime{0, now_ns, now_ns};
  checked_ = CheckedSample{};
  fill_record(ControllerEvent::stop, rec);
}

void ControllerNode::note_conflict() noexcept {
  if (!ever_armed_) conflict_before_arming_ = true;
}

void ControllerNode::read_reference_input() noexcept {
  if (reference_input_ == nullptr) return;
  bool fresh = false;
  const ReferenceCommand& cmd = reference_input_->read_ref(&fresh);
  if (!fresh) return;
  const control::ReferenceProfile profile = to_profile(cmd);
  if (controller_.set_reference_profile(profile) == control::ProfileStatus::accepted) {
    reference_ = profile;
    reference_override_ = true;
    ++counters_.references_accepted;
  } else {
    ++counters_.references_rejected;
  }
}

void ControllerNode::append_command(std::uint32_t counter, std::int64_t now_ns,
                                    TxBatch& tx) noexcept {
  torque_sent_ = {};
  esc_sent_ = {};
  if (config_.controller.actuation == control::ActuationKind::torque) {
    for (std::size_t i = 0; i < 3; ++i) {
      torque_sent_[i] = scale_ * out_.torque_applied_B_Nm(static_cast<Eigen::Index>(i));
    }
  } else {
    bool capped = false;
    for (std::size_t i = 0; i < config_.esc_count; ++i) {
      esc_sent_[i] = static_cast<std::int32_t>(std::lround(scale_ * out_.esc_raw[i]));
      if (esc_sent_[i] > max_raw_) {
        esc_sent_[i] = max_raw_;
        capped = true;
      }
    }
    if (capped) ++counters_.throttle_capped;
  }
  append_actuation(counter, now_ns, true, tx);
}

void ControllerNode::append_zero_command(std::uint32_t counter, std::int64_t now_ns,
                                         TxBatch& tx) noexcept {
  ++counters_.zero_commands;
  torque_sent_ = {};
  esc_sent_ = {};
  append_actuation(counter, now_ns, false, tx);
}

void ControllerNode::append_actuation(std::uint32_t counter, std::int64_t now_ns, bool armed,
                                      TxBatch& tx) noexcept {
  last_command_.clear();
  if (config_.controller.actuation == control::ActuationKind::torque) {
    can::Frame f;
    const bench::BenchStatus st =
        config_.fd
            ? bench::encode(
                  bench::TorqueCommandFd{counter, static_cast<std::uint64_t>(now_ns / 1000),
                                         torque_sent_, armed, false},
                  f)
            : bench::encode(bench::TorqueCommand{torque_sent_, static_cast<std::uint8_t>(counter),
                                                 armed, false},
                            f);
    if (st == bench::BenchStatus::ok) last_command_.push(f);
  } else {
    dc::RawCommand cmd;
    cmd.count = static_cast<std::uint8_t>(config_.esc_count);
    for (std::size_t i = 0; i < config_.esc_count; ++i) cmd.cmd[i] = esc_sent_[i];
    dronecan_.append(cmd, bench::kRawCommandPriority, last_command_);
  }
  tx.append(last_command_.view());
}

void ControllerNode::append_arming(std::int64_t now_ns, TxBatch& tx) noexcept {
  dc::ArmingStatus a;
  armed_sent_ = failsafe_.armed();
  a.status = armed_sent_ ? dc::ArmingStatus::kFullyArmed : dc::ArmingStatus::kDisarmed;
  dronecan_.append(a, bench::kArmingStatusPriority, tx);
  ++counters_.arming_status_sent;
  next_arming_ns_ = now_ns + arming_period_ns_;
}

void ControllerNode::append_node_status(std::int64_t now_ns, std::uint8_t mode,
                                        TxBatch& tx) noexcept {
  dc::NodeStatus n;
  n.uptime_sec =
      static_cast<std::uint32_t>(std::max<std::int64_t>(0, now_ns - start_ns_) / kNsPerS);
  n.health = static_cast<std::uint8_t>(failsafe_.health());
  n.mode = mode;
  n.vendor_specific_status_code = static_cast<std::uint16_t>(
      static_cast<unsigned>(failsafe_.state()) | static_cast<unsigned>(failsafe_.reason()) << 8);
  dronecan_.append(n, bench::kNodeStatusPriority, tx);
  ++counters_.node_status_sent;
  next_node_status_ns_ = now_ns + node_status_period_ns_;
}

void ControllerNode::fill_record(ControllerEvent event, ControllerRecord& rec) noexcept {
  ++counters_.records;
  const control::ControllerOutput& o = out_;
  rec.seq = seq_++;
  rec.event = static_cast<std::uint8_t>(event);
  rec.verdict = static_cast<std::uint8_t>(checked_.verdict);
  rec.sample_counter = sample_.sample_counter;
  rec.sample_index = checked_.index;
  rec.step_index = o.step_index;
  rec.t_s = o.t_s;
  rec.rx_kernel_realtime_ns = time_.kernel_realtime_ns;
  rec.rx_ns = time_.rx_ns;
  rec.woke_ns = time_.woke_ns;
  rec.sent_ns = 0;
  rec.q_WB = sample_.q_WB;
  rec.w_WB_B = sample_.w_WB_B_rad_s;
  copy_to(rec.q_WD, o.q_WD);
  copy_to(rec.w_d_D, o.w_d_D);
  copy_to(rec.dw_d_D, o.dw_d_D);
  copy_to(rec.q_DB, o.q_DB);
  copy_to(rec.w_e_B, o.w_e_B);
  copy_to(rec.w_e_hat_B, o.w_e_hat_B);
  copy_to(rec.xi_hat_B, o.xi_hat_Nm);
  copy_to(rec.eta2_B, o.eta2_rad_s3);
  copy_to(rec.torque_cmd_B, o.torque_cmd_B_Nm);
  copy_to(rec.torque_applied_B, o.torque_applied_B_Nm);
  rec.torque_sent_B = torque_sent_;
  rec.thrust_N = o.thrust_applied_N;
  rec.motor_thrust_N = o.motor_thrust_N;
  rec.motor_u = o.motor_u;
  rec.esc_raw_sent = esc_sent_;
  rec.step_status = static_cast<std::uint8_t>(o.status);
  rec.armed = failsafe_.armed();
  rec.arm_state = static_cast<std::uint8_t>(failsafe_.state());
  rec.failsafe =
      static_cast<std::uint8_t>(failsafe_.armed() ? FailsafeReason::none : failsafe_.reason());
  rec.health = static_cast<std::uint8_t>(failsafe_.health());
  rec.command_scale = failsafe_.armed() ? scale_ : 0.0;
  rec.period_ns = static_cast<std::int64_t>(std::llround(config_.controller.period_s * 1e9));
  rec.last_period_ns =
      event == ControllerEvent::sample && last_rx_ns_ != 0 ? time_.rx_ns - last_rx_ns_ : 0;
  rec.wake_latency_ns = time_.woke_ns - time_.rx_ns;
  if (event == ControllerEvent::sample) {
    wake_latency_max_ns_ = std::max(wake_latency_max_ns_, rec.wake_latency_ns);
  }
  rec.wake_latency_max_ns = wake_latency_max_ns_;
  rec.lost_samples = checker_.counters().lost;
}

}  // namespace adrc::hil
