#include "hil/esc/esc_node.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "can/bench_frames.hpp"
#include "common/config_error.hpp"
#include "plant/motor.hpp"

namespace adrc::hil {
namespace {

namespace dc = can::dronecan;
using Value = dc::param::Value;

constexpr std::uint64_t kRestartDelayUs = 50'000;  // lets the RestartNode response go out
constexpr std::uint8_t kMaxEscIndex = 19;          // esc.Status esc_index is uint5; AM32's range

constexpr const char* kEscIndex = "ESC_INDEX";
constexpr const char* kCmdTimeout = "CMD_TIMEOUT_MS";
constexpr const char* kTelemRate = "TELEM_RATE_HZ";
constexpr const char* kWMax = "MOTOR_W_MAX";
constexpr const char* kTau = "MOTOR_TAU_MS";
constexpr const char* kKm = "MOTOR_KM";
constexpr const char* kBattery = "BATTERY_V";

can::ParamEntry integer(const char* name, std::int64_t v, double lo, double hi) {
  return {name, Value::integer(v), Value::integer(v), lo, hi};
}
can::ParamEntry real(const char* name, double v, double lo, double hi) {
  return {name, Value::real(static_cast<float>(v)), Value::real(static_cast<float>(v)), lo, hi};
}

std::vector<can::ParamEntry> esc_params(const EscNodeConfig& c) {
  return {
      integer(kEscIndex, c.esc_index, 0, kMaxEscIndex),
      integer(kCmdTimeout, c.command_timeout_ms, 1, 10'000),
      integer(kTelemRate, c.status_rate_hz, 1, 1000),
      real(kWMax, c.motor.w_max_rad_s, 1.0, 1e5),
      real(kTau, c.motor.tau_motor_s * 1e3, 0.1, 1e4),
      real(kKm, c.motor.k_m_Nm_per_rad2s2, 0.0, 1.0),
      real(kBattery, c.battery_voltage_V, 0.1, 100.0),
  };
}

const EscNodeConfig& validated(const EscNodeConfig& c) {
  c.validate();
  return c;
}

}  // namespace

void EscNodeConfig::validate() const {
  constexpr const char* kOwner = "EscNodeConfig";
  require_range(kOwner, "node_id", node_id, 0, dc::kMaxNodeId);
  require_range(kOwner, "preferred_node_id", preferred_node_id, 0, dc::kMaxNodeId);
  require_range(kOwner, "esc_index", esc_index, 0, kMaxEscIndex);
  require_range(kOwner, "command_timeout_ms", command_timeout_ms, 1, 10'000);
  require_range(kOwner, "status_rate_hz", status_rate_hz, 1, 1000);
  require_range(kOwner, "motor.w_max_rad_s", motor.w_max_rad_s, 1.0, 1e5, "rad/s");
  require_range(kOwner, "motor.tau_motor_s", motor.tau_motor_s, 1e-4, 10.0, "s");
  require_range(kOwner, "motor.k_m_Nm_per_rad2s2", motor.k_m_Nm_per_rad2s2, 0.0, 1.0, "N m s^2");
  require_range(kOwner, "battery_voltage_V", battery_voltage_V, 0.1, 100.0, "V");
  if (name.empty() || name.size() > 80) {
    throw ConfigError({kOwner, "name", -1, name, "1..80 bytes", "", "has a bad length"});
  }
}

can::dronecan::UniqueId esc_unique_id(const dc::UniqueId& base, unsigned i) noexcept {
  dc::UniqueId id = base;
  unsigned carry = i;
  for (std::size_t k = id.size(); k-- > 0 && carry != 0;) {
    const unsigned sum = id[k] + (carry & 0xffu);
    id[k] = static_cast<std::uint8_t>(sum & 0xffu);
    carry = (carry >> 8) + (sum >> 8);
  }
  return id;
}

EscNode::EscNode(const EscNodeConfig& config, Say say)
    : config_(validated(config)),
      say_(std::move(say)),
      params_(esc_params(config_), config_.state_file) {
  params_.on_set = [this](const can::ParamEntry& p) {
    say_("set " + p.name + " = " + can::param_value_text(p.value));
    if (p.name == kCmdTimeout) make_bank();
  };
  params_.on_opcode = [this](std::uint8_t opcode, bool ok) {
    const char* what = opcode == dc::ExecuteOpcode::kOpcodeSave ? "saved" : "erased";
    say_(ok ? std::string(what) : std::string(what) + " failed (no --state folder?)");
  };
  boot();
}

EscNode::~EscNode() = default;

void EscNode::boot() {
  ++counters_.boots;
  for (const std::string& problem : params_.load()) say_("state file: " + problem);
  node_.reset();  // the old socket first: the reboot is a new node on the bus
  can::DronecanNodeOptions n;
  n.iface = config_.iface;
  n.node_id = config_.node_id;
  n.name = config_.name;
  n.unique_id = config_.unique_id;
  n.software_version = {1, 0, 0, 0, 0};
  n.hardware_version.major = 1;
  n.node_status_priority = can::bench::kNodeStatusPriority;
  // Only what an ESC handles: next to a 1 kHz control loop and the other ESCs' esc.Status, the
  // socket stays quiet (service frames for any node: the ID changes at allocation).
  n.filters = {can::dronecan_anonymous_filter(dc::Allocation::kDataTypeId),
               can::dronecan_message_filter(dc::Allocation::kDataTypeId),
               can::dronecan_message_filter(dc::ArmingStatus::kDataTypeId),
               can::dronecan_message_filter(dc::RawCommand::kDataTypeId),
               can::dronecan_message_filter(dc::NodeStatus::kDataTypeId),
               can::dronecan_service_filter()};
  node_ = std::make_unique<can::DronecanNode>(n);
  params_.serve(*node_);
  node_->services().add<dc::RestartNode>(&EscNode::restart_handler, this);
  node_->on_transfer([this](const dc::RxTransfer& t) { on_transfer(t); });
  restart_at_us_.reset();
  speed_rad_s_ = 0.0;
  target_rad_s_ = 0.0;
  applied_raw_ = 0;
  bank_.reset();
  make_bank();
  const std::uint64_t now = can::DronecanNode::now_us();
  model_t_ns_ = static_cast<std::int64_t>(now * 1000);
  next_status_us_ = now;
  allocatee_.reset();
  if (config_.node_id == 0) {
    allocatee_.emplace(dc::AllocateeConfig{config_.unique_id, config_.preferred_node_id, 30,
                                           config_.seed + counters_.boots});
    allocatee_->start(now);
    say_("anonymous, asking for a node ID");
  } else {
    say_("ready node " + std::to_string(config_.node_id));
  }
}

void EscNode::make_bank() {
  EscConfig c;
  c.count = 1;
  c.command_timeout_ns = params_.integer(kCmdTimeout) * 1'000'000;
  const bool armed = bank_ && bank_->any_armed();
  bank_.emplace(c);
  if (armed) bank_->on_arming_status(dc::ArmingStatus::kFullyArmed, 0);
}

std::uint8_t EscNode::esc_index() const noexcept {
  return static_cast<std::uint8_t>(params_.integer(kEscIndex));
}

control::MotorParams EscNode::motor() const noexcept {
  control::MotorParams m = config_.motor;
  m.w_max_rad_s = params_.real(kWMax);
  m.tau_motor_s = params_.real(kTau) / 1e3;
  m.k_m_Nm_per_rad2s2 = params_.real(kKm);
  return m;
}

std::uint64_t EscNode::status_period_us() const noexcept {
  return static_cast<std::uint64_t>(
      std::llround(1e6 / static_cast<double>(params_.integer(kTelemRate))));
}

void EscNode::step_to(std::int64_t t_ns) noexcept {
  if (t_ns <= model_t_ns_) return;
  speed_rad_s_ = plant::motor_speed_after(speed_rad_s_, target_rad_s_,
                                          static_cast<double>(t_ns - model_t_ns_) * 1e-9, motor());
  model_t_ns_ = t_ns;
  retarget();
}

void EscNode::retarget() noexcept {
  applied_raw_ = bank_->output(model_t_ns_)[0];
  target_rad_s_ = control::motor_speed_from_esc_raw(applied_raw_, motor());
}

void EscNode::advance(std::int64_t now_ns) noexcept {
  const EscState& e = bank_->esc(0);
  if (e.armed && !e.timed_out) {
    // The command times out between two calls: the motor coasts down from that instant.
    const std::int64_t timeout_at = e.last_command_ns + bank_->config().command_timeout_ns + 1;
    if (timeout_at < now_ns) step_to(timeout_at);
  }
  step_to(now_ns);
}

void EscNode::on_transfer(const dc::RxTransfer& t) {
  if (t.kind != dc::TransferKind::message) return;
  const auto t_ns = static_cast<std::int64_t>(t.timestamp_us * 1000);
  if (t.data_type_id == dc::Allocation::kDataTypeId) {
    if (!allocatee_ || allocatee_->allocated()) return;
    dc::Allocation msg;
    if (dc::decode(t.payload, msg) != dc::DecodeStatus::ok) {
      ++counters_.malformed;
      return;
    }
    allocatee_->on_allocation(msg, t.anonymous, t.timestamp_us);
    if (allocatee_->allocated()) {
      node_->set_node_id(allocatee_->node_id());
      ++counters_.allocations;
      say_("allocated node " + std::to_string(allocatee_->node_id()));
    }
  } else if (t.anonymous) {
    return;
  } else if (t.data_type_id == dc::ArmingStatus::kDataTypeId) {
    dc::ArmingStatus a;
    if (dc::decode(t.payload, a) != dc::DecodeStatus::ok) {
      ++counters_.malformed;
      return;
    }
    ++counters_.arming_status;
    advance(t_ns);
    const bool was = bank_->any_armed();
    bank_->on_arming_status(a.status, t_ns);
    if (was != bank_->any_armed()) say_(was ? "disarmed" : "armed");
    retarget();
  } else if (t.data_type_id == dc::RawCommand::kDataTypeId) {
    dc::RawCommand c;
    if (dc::decode(t.payload, c) != dc::DecodeStatus::ok) {
      ++counters_.malformed;
      return;
    }
    ++counters_.raw_commands;
    // This ESC's entry, as entry 0 of a one-ESC bank.
    const std::uint8_t index = esc_index();
    dc::RawCommand one;
    one.count = index < c.count ? 1 : 0;
    one.cmd[0] = one.count != 0 ? c.cmd[index] : 0;
    advance(t_ns);
    bank_->on_raw_command(one, t_ns);
    retarget();
  }
}

void EscNode::on_readable() {
  // spin_once(0) handles at most one frame; drain what is queued.
  for (int i = 0; i < 256; ++i) {
    const can::DronecanNodeCounters before = node_->counters();
    node_->spin_once(0);
    const can::DronecanNodeCounters& after = node_->counters();
    if (after.frames_received == before.frames_received &&
        after.error_frames == before.error_frames) {
      break;
    }
    if (restart_at_us_) break;
  }
}

void EscNode::poll(std::uint64_t now_us) {
  if (restart_at_us_ && now_us >= *restart_at_us_) {
    ++counters_.restarts;
    say_("restarting");
    boot();
    return;
  }
  if (allocatee_ && !allocatee_->allocated()) {
    if (auto f = allocatee_->poll(now_us)) node_->send(*f);
  }
  advance(static_cast<std::int64_t>(now_us * 1000));
  if (node_->node_id() != 0 && now_us >= next_status_us_) {
    send_status(now_us);
    const std::uint64_t period = status_period_us();
    next_status_us_ += period;
    if (next_status_us_ <= now_us) next_status_us_ = now_us + period;
  }
  node_->spin_once(0);  // NodeStatus and anything else the node has due
}

std::uint64_t EscNode::next_event_us() const noexcept {
  std::uint64_t next = can::DronecanNode::now_us() + 100'000;  // NodeStatus and the like
  if (restart_at_us_) next = std::min(next, *restart_at_us_);
  if (allocatee_) {
    if (const auto a = allocatee_->next_event_us()) next = std::min(next, *a);
  }
  if (node_->node_id() != 0) next = std::min(next, next_status_us_);
  const EscState& e = bank_->esc(0);
  if (e.armed && !e.timed_out) {
    const auto timeout_at = static_cast<std::uint64_t>(
        (e.last_command_ns + bank_->config().command_timeout_ns) / 1000 + 1);
    next = std::min(next, timeout_at);
  }
  return next;
}

void EscNode::send_status(std::uint64_t now_us) {
  advance(static_cast<std::int64_t>(now_us * 1000));
  EscReport r;
  r.speed_rad_s = speed_rad_s_;
  r.applied_raw = applied_raw_;
  r.battery_voltage_V = params_.real(kBattery);
  r.error_count = static_cast<std::uint32_t>(node_->counters().send_failures + counters_.malformed);
  r.esc_index = esc_index();
  if (node_->broadcast(esc_status_report(r, motor()), can::bench::kEscStatusPriority)) {
    ++counters_.status_sent;
  }
}

bool EscNode::restart_handler(void* self, const dc::RestartNode::Request& req,
                              const dc::RxTransfer&, dc::RestartNode::Response& resp) noexcept {
  auto* esc = static_cast<EscNode*>(self);
  resp.ok = req.magic_number == dc::RestartNode::kMagicNumber;
  if (resp.ok) esc->restart_at_us_ = can::DronecanNode::now_us() + kRestartDelayUs;
  return true;
}

}  // namespace adrc::hil
