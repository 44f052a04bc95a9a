#include "hil/node/plant_node.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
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
constexpr double kTemperature_K = 300.0;
constexpr double kMotorEfficiency = 0.5;  // shaft power / electrical power, for esc.Status current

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
      status_period_ns_(std::llround(1e9 / config_.esc_status_rate_hz)),
      node_status_period_ns_(std::llround(1e9 / config_.node_status_rate_hz)) {}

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
  if (ev.kind != RxEvent::Kind::dronecan) return rx;
  rx.source_node = ev.source_node;
  rx.transfer_id = ev.transfer_id;
  rx.from_controller = ev.source_node == config_.controller_node_id;
  if (rx.from_controller) ++counters_.controller_frames;
  if (const auto* cmd = std::get_if<dc::RawCommand>(&ev.dronecan)) {
    rx.kind = PlantRx::Kind::raw_command;
    ++counters_.raw_commands;
    ++commands_;
    escs_.on_raw_command(*cmd, now_ns);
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

void PlantNode::apply_command(std::int64_t now_ns) noexcept {
  if (esc_mode_) {
    esc_applied_ = {};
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

void PlantNode::housekeeping(std::int64_t now_ns, TxBatch& tx) noexcept {
  if (!housekeeping_started_) {
    housekeeping_started_ = true;
    start_ns_ = now_ns;
    next_status_ns_ = now_ns;
    next_node_status_ns_ = now_ns;
  }
  if (esc_mode_ && now_ns >= next_status_ns_) {
    send_esc_status(next_status_esc_, tx);
    next_status_esc_ = (next_status_esc_ + 1) % config_.esc.count;
    next_status_ns_ = now_ns + status_period_ns_ / static_cast<std::int64_t>(config_.esc.count);
  }
  if (now_ns >= next_node_status_ns_) {
    dc::NodeStatus n;
    n.uptime_sec = static_cast<std::uint32_t>((now_ns - start_ns_) / kNsPerS);
    n.health = dc::NodeStatus::kHealthOk;
    n.mode = dc::NodeStatus::kModeOperational;
    dronecan_.append(n, bench::kNodeStatusPriority, tx);
    ++counters_.node_status_sent;
    if (esc_mode_) {
      for (std::size_t i = 0; i < config_.esc.count; ++i) {
        dronecan_.append_from(n, bench::kNodeStatusPriority,
                              static_cast<std::uint8_t>(config_.esc_node_id_base + i), tx);
        ++counters_.node_status_sent;
      }
    }
    next_node_status_ns_ = now_ns + node_status_period_ns_;
  }
}

void PlantNode::send_esc_status(std::size_t esc, TxBatch& tx) noexcept {
  const double w = plant_.state().motor_speed_rad_s[esc];
  const double shaft_W = config_.plant.vehicle.motor.k_m_Nm_per_rad2s2 * w * w * std::abs(w);
  dc::EscStatus st;
  st.error_count = 0;
  st.voltage = static_cast<float>(config_.battery_voltage_V);
  st.current = static_cast<float>(shaft_W / (kMotorEfficiency * config_.battery_voltage_V));
  st.temperature = static_cast<float>(kTemperature_K);
  st.rpm = static_cast<std::int32_t>(std::lround(w * 60.0 / (2.0 * std::numbers::pi)));
  st.power_rating_pct = static_cast<std::uint8_t>(
      std::lround(100.0 * esc_applied_[esc] / static_cast<double>(control::kEscRawMax)));
  st.esc_index = static_cast<std::uint8_t>(esc);
  dronecan_.append_from(st, bench::kEscStatusPriority,
                        static_cast<std::uint8_t>(config_.esc_node_id_base + esc), tx);
  ++counters_.esc_status_sent;
}

}  // namespace adrc::hil
