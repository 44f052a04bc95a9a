#include "hil/node/plant_node.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "can/bench_frames.hpp"
#include "common/config_error.hpp"
#include "control/mixer.hpp"
#include "hil/node/lumped.hpp"

namespace adrc::hil {

namespace bench = can::bench;
namespace dc = can::dronecan;

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

control::ReferenceGeneratorParams reference_params(const PlantNodeConfig& c) {
  control::ReferenceGeneratorParams p;
  p.period_s = c.step_period_s;
  p.q_WD_initial = c.controller.q_WD_initial;
  p.profile = c.controller.reference;
  return p;
}

template <class A, class V>
void copy_to(A& out, const V& v) noexcept {
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = v(static_cast<Eigen::Index>(i));
}

}  // namespace

void PlantNodeConfig::validate() const {
  constexpr const char* kOwner = "PlantNodeConfig";
  require_range(kOwner, "step_period_s", step_period_s, 1e-6, 1.0, "s");
  require_range(kOwner, "imu_rate_hz", imu_rate_hz, 1.0, 1e5, "Hz");
  require_range(kOwner, "node_id", node_id, 1, dc::kMaxNodeId);
  require_range(kOwner, "esc_node_id_base", esc_node_id_base, 1,
                dc::kMaxNodeId - static_cast<std::int64_t>(esc.count) + 1);
  require_range(kOwner, "controller_node_id", controller_node_id, 1, dc::kMaxNodeId);
  require_range(kOwner, "torque_command_timeout_ns", torque_command_timeout_ns, 1'000'000,
                10'000'000'000);
  require_range(kOwner, "esc_status_rate_hz", esc_status_rate_hz, 1.0, 1000.0, "Hz");
  require_range(kOwner, "node_status_rate_hz", node_status_rate_hz, 1.0, 1000.0, "Hz");
  require_range(kOwner, "battery_voltage_V", battery_voltage_V, 0.1, 100.0, "V");
  require_range(kOwner, "esc_status_late_ns", esc_status_late_ns, 1'000'000, 10'000'000'000);
  require_range(kOwner, "esc_silence_timeout_ns", esc_silence_timeout_ns, 1'000'000,
                60'000'000'000);
  esc.validate();
}

PlantNode::PlantNode(const PlantNodeConfig& config)
    : config_((config.validate(), config)),
      plant_(config_.plant),
      reference_(reference_params(config_)),
      J_nominal_(config_.controller.inertia_kg_m2.asDiagonal()),
      escs_(config_.esc),
      dronecan_(config_.node_id),
      esc_mode_(config_.plant.actuation.mode == plant::ActuationMode::esc),
      external_escs_(esc_mode_ && config_.plant.actuation.escs == plant::EscSource::external),
      status_period_ns_(std::llround(1e9 / config_.esc_status_rate_hz)),
      node_status_period_ns_(std::llround(1e9 / config_.node_status_rate_hz)) {
  if (!emulated_escs()) return;
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    const auto preferred = static_cast<std::uint8_t>(config_.esc_node_id_base + i);
    if (config_.esc_static_node_ids) {
      esc_nodes_[i].node_id = preferred;
      continue;
    }
    // As hil-esc's (hil/esc/esc_node.hpp): the unique ID counts up from the base, and each ESC
    // has its own request timing.
    dc::UniqueId uid = config_.esc_unique_id_base;
    uid.back() = static_cast<std::uint8_t>(uid.back() + i);
    allocatees_[i].emplace(dc::AllocateeConfig{uid, preferred, 30, 0x706c616e74ULL + i});
  }
}

bool PlantNode::esc_nodes_ready() const noexcept {
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    if (esc_nodes_[i].node_id == 0) return false;
  }
  return true;
}

void PlantNode::on_allocation(const dc::Allocation& msg, bool anonymous, std::size_t except,
                              std::uint64_t now_us) noexcept {
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    std::optional<dc::NodeIdAllocatee>& a = allocatees_[i];
    if (i == except || !a || a->allocated()) continue;
    a->on_allocation(msg, anonymous, now_us);
    if (a->allocated()) {
      esc_nodes_[i].node_id = a->node_id();
      esc_nodes_[i].allocated = true;
    }
  }
}

void PlantNode::poll_allocatees(std::int64_t node_clock_ns, TxBatch& tx) noexcept {
  const auto now_us = static_cast<std::uint64_t>(std::max<std::int64_t>(0, node_clock_ns) / 1000);
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    std::optional<dc::NodeIdAllocatee>& a = allocatees_[i];
    if (!a || a->allocated()) continue;
    if (!a->next_event_us()) a->start(now_us);  // rule A, at the first housekeeping
    const std::optional<can::Frame> f = a->poll(now_us);
    if (!f) continue;
    tx.push(*f);
    ++counters_.allocation_requests;
    // The other ESCs hear it, as on the bus (one socket does not hear its own frames).
    dc::Allocation msg;
    const std::size_t tail = f->len > 0 ? f->len - 1u : 0u;  // the tail byte
    if (dc::decode(std::span<const std::uint8_t>(f->data.data(), tail), msg) ==
        dc::DecodeStatus::ok) {
      on_allocation(msg, /*anonymous=*/true, i, now_us);
    }
  }
}

std::int64_t PlantNode::plant_time_ns() const noexcept {
  return static_cast<std::int64_t>(std::llround(plant_.state().t_s * 1e9));
}

PlantRx PlantNode::on_frame(const can::Frame& frame, std::int64_t now_ns) noexcept {
  PlantRx rx;
  const RxEvent ev =
      rx_.dispatch(frame, static_cast<std::uint64_t>(std::max<std::int64_t>(0, now_ns) / 1000));
  if (ev.kind == RxEvent::Kind::bench) {
    bench::Vec3 torque{};
    bool armed = false;
    if (const auto* c = std::get_if<bench::TorqueCommand>(&ev.bench)) {
      torque = c->torque_B_Nm;
      armed = c->armed;
      rx.counter = c->imu_counter;
    } else if (const auto* f = std::get_if<bench::TorqueCommandFd>(&ev.bench)) {
      torque = f->torque_B_Nm;
      armed = f->armed;
      rx.counter = f->imu_counter;
    } else {
      return rx;
    }
    rx.kind = PlantRx::Kind::torque_command;
    rx.from_controller = true;
    ++counters_.controller_frames;
    ++counters_.torque_commands;
    ++commands_;
    torque_rx_ = torque;
    torque_armed_ = armed;
    torque_timed_out_ = false;
    torque_counter_ = rx.counter;
    torque_rx_ns_ = now_ns;
    return rx;
  }
  if (ev.kind == RxEvent::Kind::allocation) {
    // Not the controller's run traffic (its allocation server speaks under its node ID).
    ++counters_.allocation_messages;
    if (allocating()) {
      on_allocation(ev.allocation, ev.anonymous, kMaxEscs,
                    static_cast<std::uint64_t>(std::max<std::int64_t>(0, node_clock_ns_) / 1000));
    }
    return rx;
  }
  if (ev.kind != RxEvent::Kind::dronecan) return rx;
  rx.source_node = ev.source_node;
  rx.transfer_id = ev.transfer_id;
  rx.from_controller = ev.source_node == config_.controller_node_id;
  if (rx.from_controller) ++counters_.controller_frames;
  if (const auto* cmd = std::get_if<dc::RawCommand>(&ev.dronecan)) {
    rx.kind = PlantRx::Kind::raw_command;
    ++counters_.raw_commands;
    ++commands_;
    if (!external_escs_) escs_.on_raw_command(*cmd, now_ns);  // real ESCs take it themselves
  } else if (const auto* st = std::get_if<dc::EscStatus>(&ev.dronecan)) {
    if (external_escs_) on_external_status(*st, ev.source_node, now_ns);
  } else if (const auto* a = std::get_if<dc::ArmingStatus>(&ev.dronecan)) {
    rx.kind = PlantRx::Kind::arming_status;
    ++counters_.arming_status;
    escs_.on_arming_status(a->status, now_ns);
  }
  return rx;
}

bool PlantNode::poll_imu(TxBatch& tx, std::uint64_t timestamp_us) noexcept {
  const std::optional<plant::ImuSample> s = plant_.poll_imu();
  if (!s) return false;
  bench::ImuSample b;
  last_imu_index_ = static_cast<std::uint64_t>(std::llround(s->t_s * config_.imu_rate_hz));
  b.sample_counter = static_cast<std::uint32_t>(last_imu_index_);
  copy_to(b.w_WB_B_rad_s, s->w_WB_B_rad_s);
  copy_to(b.q_WB, s->q_WB);
  b.valid = true;
  if (!s->w_WB_B_rad_s.allFinite() || !s->q_WB.allFinite()) {
    // A NaN from the sensor (an imu_nan fault): the wire has no NaN (int16 fields), so the IMU
    // flags the sample not valid, with its values zeroed, as a sensor driver would.
    b.valid = false;
    b.w_WB_B_rad_s = {};
    b.q_WB = {1.0, 0.0, 0.0, 0.0};
    ++counters_.imu_not_valid_sent;
  }
  for (double w : b.w_WB_B_rad_s) b.clipped = b.clipped || std::abs(w) > bench::kRateMax_rad_s;
  const bench::ImuFrames frames = bench::encode_imu_sample(b, config_.fd, timestamp_us);
  if (frames.count == 0) {
    ++counters_.imu_encode_errors;
    return false;
  }
  last_imu_.clear();
  last_imu_.append(std::span<const can::Frame>(frames.frames.data(), frames.count));
  tx.append(last_imu_.view());
  ++counters_.imu_samples;
  imu_sent_ = true;
  return true;
}

void PlantNode::on_external_status(const dc::EscStatus& st, std::uint8_t source,
                                   std::int64_t now_ns) noexcept {
  ++counters_.esc_status_received;
  if (st.esc_index >= config_.esc.count) {
    ++counters_.esc_status_ignored;
    return;
  }
  ExternalEscState& e = external_[st.esc_index];
  const std::int64_t gap_ns = now_ns - std::max<std::int64_t>(e.last_ns, 0);
  if (gap_ns > config_.esc_status_late_ns) ++e.late;
  e.max_gap_ns = std::max(e.max_gap_ns, gap_ns);
  e.last_ns = now_ns;
  e.last_rpm = st.rpm;
  e.node_id = source;
  ++e.statuses;
  plant_.set_measured_motor_speed(st.esc_index,
                                  static_cast<double>(st.rpm) * (2.0 * std::numbers::pi / 60.0));
}

void PlantNode::count_stale_reports() noexcept {
  const std::int64_t now_ns = plant_time_ns();
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    ExternalEscState& e = external_[i];
    if (now_ns - std::max<std::int64_t>(e.last_ns, 0) > config_.esc_status_late_ns) {
      ++e.stale_steps;
    }
  }
}

std::optional<EscSilence> PlantNode::esc_silence() const noexcept {
  if (!external_escs_) return std::nullopt;
  const std::int64_t now_ns = plant_time_ns();
  for (std::size_t i = 0; i < config_.esc.count; ++i) {
    const ExternalEscState& e = external_[i];
    const std::int64_t silent_ns = now_ns - std::max<std::int64_t>(e.last_ns, 0);
    if (silent_ns > config_.esc_silence_timeout_ns) {
      return EscSilence{i, silent_ns, now_ns, e.last_ns < 0, e.node_id};
    }
  }
  return std::nullopt;
}

void PlantNode::apply_command(std::int64_t now_ns) noexcept {
  if (external_escs_) {
    count_stale_reports();  // the speeds are the ESCs' reports (on_frame); nothing to apply
    return;
  }
  if (esc_mode_) {
    esc_applied_ = {};
    if (plant_.faults().has_motor_faults()) {
      for (std::size_t i = 0; i < config_.esc.count; ++i) {
        escs_.set_powered(i, !plant_.faults().esc_off(i, plant_.state().t_s));
      }
    }
    const std::array<int, kMaxEscs> out = escs_.output(now_ns);
    for (std::size_t i = 0; i < kMaxEscs; ++i) esc_applied_[i] = out[i];
    plant_.set_esc_command(out);
    return;
  }
  if (!torque_timed_out_ && now_ns - torque_rx_ns_ > config_.torque_command_timeout_ns) {
    torque_timed_out_ = true;
    ++counters_.torque_timeouts;
  }
  const bool apply = torque_armed_ && !torque_timed_out_;
  plant_.set_torque_command(apply ? control::Vec3(torque_rx_[0], torque_rx_[1], torque_rx_[2])
                                  : control::Vec3::Zero());
}

void PlantNode::step(double dt_s, PlantRecord& rec) noexcept {
  apply_command(plant_time_ns());
  const plant::PlantState& s = plant_.state();
  const plant::TorqueBreakdown& tq = plant_.torques();
  const control::ReferenceSample& ref = reference_.sample();
  rec.step = step_;
  rec.t_s = s.t_s;
  rec.imu_sent = imu_sent_;
  rec.imu_index = last_imu_index_;
  copy_to(rec.q_WB, s.q_WB);
  copy_to(rec.w_WB_B, s.w_WB_B);
  copy_to(rec.dw_WB_B, s.dw_WB_B);
  copy_to(rec.torque_commanded_B, tq.commanded_B_Nm);
  copy_to(rec.torque_actuator_B, tq.actuator_B_Nm);
  copy_to(rec.torque_external_B, tq.external_B_Nm);
  copy_to(rec.xi_B, lumped_disturbance_Nm(s.q_WB, s.w_WB_B, s.dw_WB_B, ref.q_WD, ref.w_d_D,
                                          ref.dw_d_D, J_nominal_, tq.commanded_B_Nm));
  rec.motor_speed_rad_s = s.motor_speed_rad_s;
  rec.esc_applied = esc_applied_;
  rec.torque_rx_B = torque_rx_;
  rec.command_armed = esc_mode_ ? escs_.any_armed() : torque_armed_ && !torque_timed_out_;
  rec.command_counter = torque_counter_;
  rec.commands = commands_;
  imu_sent_ = false;
  plant_.step(dt_s);
  // The reference copy follows the plant's clock, one generator period per step.
  const double periods = dt_s / config_.step_period_s;
  reference_.advance(static_cast<std::uint64_t>(std::max(1.0, std::round(periods))));
  ++step_;
  ++counters_.steps;
}

void PlantNode::housekeeping(std::int64_t esc_clock_ns, std::int64_t node_clock_ns,
                             TxBatch& tx) noexcept {
  if (!housekeeping_started_) {
    housekeeping_started_ = true;
    start_ns_ = node_clock_ns;
    next_node_status_ns_ = node_clock_ns;
  }
  node_clock_ns_ = node_clock_ns;
  if (allocating()) poll_allocatees(node_clock_ns, tx);
  if (emulated_escs()) {
    const auto count = static_cast<std::int64_t>(config_.esc.count);
    const std::int64_t spacing_ns = status_period_ns_ / count;  // the ESCs staggered
    if (!esc_schedule_started_) {
      esc_schedule_started_ = true;
      next_status_ns_ = esc_clock_ns;
    }
    if (next_status_ns_ < esc_clock_ns - status_period_ns_) next_status_ns_ = esc_clock_ns;
    for (std::int64_t n = 0; n < count && esc_clock_ns >= next_status_ns_; ++n) {
      send_esc_status(next_status_esc_, tx);
      next_status_esc_ = (next_status_esc_ + 1) % config_.esc.count;
      next_status_ns_ += spacing_ns;
    }
  }
  if (node_clock_ns >= next_node_status_ns_) {
    dc::NodeStatus n;
    n.uptime_sec = static_cast<std::uint32_t>((node_clock_ns - start_ns_) / kNsPerS);
    n.health = dc::NodeStatus::kHealthOk;
    n.mode = dc::NodeStatus::kModeOperational;
    dronecan_.append(n, bench::kNodeStatusPriority, tx);
    ++counters_.node_status_sent;
    if (emulated_escs()) {
      for (std::size_t i = 0; i < config_.esc.count; ++i) {
        if (esc_nodes_[i].node_id == 0) continue;  // anonymous: allocation requests only
        if (escs_.esc(i).off) continue;            // rebooting: silent
        dronecan_.append_from(n, bench::kNodeStatusPriority, esc_nodes_[i].node_id, tx);
        ++counters_.node_status_sent;
      }
    }
    next_node_status_ns_ = node_clock_ns + node_status_period_ns_;
  }
}

void PlantNode::send_esc_status(std::size_t esc, TxBatch& tx) noexcept {
  if (esc_nodes_[esc].node_id == 0) return;  // anonymous: not yet
  if (escs_.esc(esc).off) return;            // rebooting (an esc_reboot fault): silent
  EscReport r;
  r.speed_rad_s = plant_.state().motor_speed_rad_s[esc];
  r.applied_raw = esc_applied_[esc];
  r.battery_voltage_V = config_.battery_voltage_V;
  r.esc_index = static_cast<std::uint8_t>(esc);
  const dc::EscStatus st = esc_status_report(r, config_.plant.vehicle.motor);
  dronecan_.append_from(st, bench::kEscStatusPriority, esc_nodes_[esc].node_id, tx);
  ++counters_.esc_status_sent;
}

}  // namespace adrc::hil
