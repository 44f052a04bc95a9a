// One emulated DroneCAN ESC on a SocketCAN bus, behaving as the firmware does (AM32's CAN
// firmware, libcanard's example ESC node):
//   - anonymous at start and allocated by the bus's allocation server through
//     uavcan.protocol.dynamic_node_id.Allocation (can/dronecan/node_id_allocatee.hpp), or a
//     static node ID; NodeStatus at 1 Hz and GetNodeInfo (name, versions, unique ID) once it has
//     one (can/dronecan_node.hpp);
//   - a parameter server (can/param_server.hpp) with ESC_INDEX, CMD_TIMEOUT_MS, TELEM_RATE_HZ and
//     the motor model's MOTOR_W_MAX [rad/s], MOTOR_TAU_MS, MOTOR_KM [N m s^2] and BATTERY_V,
//     saved to / erased in a state file by ExecuteOpcode;
//   - RestartNode: 50 ms after the response the node reboots: new socket, anonymous again (or
//     its static ID), the saved parameters re-read (unsaved changes lost), the motor stopped;
//   - ArmingStatus and RawCommand through hil/node's EscBank (the plant's ESCs): commands
//     ignored until armed, disarm at once, the CMD_TIMEOUT_MS command timeout; the applied
//     command drives plant/motor.hpp's first-order motor (the plant's model, stepped exactly to
//     each command, each timeout instant and each report);
//   - uavcan.equipment.esc.Status at TELEM_RATE_HZ (hil/node's esc_status_report, the plant's
//     formula): rpm in whole rpm, voltage, current, temperature, power_rating_pct, error_count
//     (frames not sent + commands that did not decode), esc_index.
//
// One thread owns it; poll() it with the others over fd() (hil/esc/esc_bench.hpp). Not RT-safe
// (it is a bus node, not a control loop), not movable.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "can/dronecan/node_id_allocatee.hpp"
#include "can/dronecan_node.hpp"
#include "can/param_server.hpp"
#include "control/vehicle.hpp"
#include "hil/node/esc_emulator.hpp"

namespace adrc::hil {

struct EscNodeConfig {
  std::string iface;
  can::dronecan::UniqueId unique_id{};
  std::uint8_t node_id = 0;            // static node ID; 0: anonymous, allocated
  std::uint8_t preferred_node_id = 0;  // asked for in the allocation; 0: none
  std::string state_file;              // saved parameters; "": SAVE answers not ok
  std::string name = "org.adrc-hil.hil-esc";
  // The parameters' defaults (what ERASE restores).
  std::uint8_t esc_index = 0;             // [0, 19]
  std::int64_t command_timeout_ms = 250;  // [1, 10000]
  std::int64_t status_rate_hz = 50;       // [1, 1000]
  control::MotorParams motor;             // k_m, w_max, tau of the scenario's vehicle.motor
  double battery_voltage_V = 4.0;         // (0.1, 100]
  std::uint64_t seed = 1;                 // of the allocation request timing

  void validate() const;  // throws ConfigError
};

struct EscNodeCounters {
  std::uint64_t boots = 0;
  std::uint64_t allocations = 0;
  std::uint64_t raw_commands = 0;  // RawCommand transfers heard
  std::uint64_t arming_status = 0;
  std::uint64_t malformed = 0;  // RawCommand / ArmingStatus / Allocation that did not decode
  std::uint64_t status_sent = 0;
  std::uint64_t restarts = 0;
};

class EscNode {
 public:
  using Say = std::function<void(const std::string&)>;  // one event line ("allocated node 125")

  // Validates, loads the state file and starts the node (throws ConfigError, or SocketError
  // when the interface cannot be opened).
  EscNode(const EscNodeConfig& config, Say say);
  EscNode(const EscNode&) = delete;
  EscNode& operator=(const EscNode&) = delete;
  ~EscNode();

  int fd() const noexcept { return node_->native_handle(); }
  // Handles every frame queued on fd() (throws std::runtime_error when the interface fails).
  void on_readable();
  // Sends what is due at now_us: allocation requests, esc.Status, NodeStatus; reboots when a
  // RestartNode asked for it.
  void poll(std::uint64_t now_us);
  // When poll() has something to do next [CLOCK_MONOTONIC us].
  std::uint64_t next_event_us() const noexcept;

  std::uint8_t node_id() const noexcept { return node_->node_id(); }
  std::uint8_t esc_index() const noexcept;
  double speed_rad_s() const noexcept { return speed_rad_s_; }
  const EscState& esc_state() const noexcept { return bank_->esc(0); }
  const EscNodeCounters& counters() const noexcept { return counters_; }
  const can::DronecanNodeCounters& node_counters() const noexcept { return node_->counters(); }
  const can::ParamServer& params() const noexcept { return params_; }
  const EscNodeConfig& config() const noexcept { return config_; }

 private:
  void boot();
  void on_transfer(const can::dronecan::RxTransfer& t);
  void advance(std::int64_t now_ns) noexcept;
  void step_to(std::int64_t t_ns) noexcept;
  // The target of the bank's output at the model's time (after a command or an arming change,
  // which take effect from there).
  void retarget() noexcept;
  void send_status(std::uint64_t now_us);
  void make_bank();
  control::MotorParams motor() const noexcept;
  std::uint64_t status_period_us() const noexcept;
  static bool restart_handler(void* self, const can::dronecan::RestartNode::Request& req,
                              const can::dronecan::RxTransfer&,
                              can::dronecan::RestartNode::Response& resp) noexcept;

  EscNodeConfig config_;
  Say say_;
  can::ParamServer params_;
  std::unique_ptr<can::DronecanNode> node_;
  std::optional<can::dronecan::NodeIdAllocatee> allocatee_;
  std::optional<EscBank> bank_;
  std::optional<std::uint64_t> restart_at_us_;
  std::uint64_t next_status_us_ = 0;
  double speed_rad_s_ = 0.0;
  double target_rad_s_ = 0.0;
  int applied_raw_ = 0;
  std::int64_t model_t_ns_ = 0;
  EscNodeCounters counters_;
};

// The unique ID of ESC `i` of a bench whose first has `base`: base + i as a 128-bit big-endian
// number (so "...00", "...01", ...). Pure.
can::dronecan::UniqueId esc_unique_id(const can::dronecan::UniqueId& base, unsigned i) noexcept;

}  // namespace adrc::hil
