// The plant emulator node's logic, with no I/O: the simulated multirotor (plant::Plant), its
// emulated ESCs (hil/node/esc_emulator.hpp) or torque actuator, the IMU frames it sends, its
// DroneCAN housekeeping (esc.Status per ESC, NodeStatus for itself and each ESC node) and one
// truth record per step. The loops (hil/loop/plant_loop.hpp) wire it to a socket and a clock.
//
// Commands are zero-order held: the latest one received applies from the next step on.
//   torque actuation: TorqueCommand(Fd); a command whose armed bit is clear, or no command for
//                     `torque_command_timeout_ns`, applies zero torque.
//   esc actuation:    RawCommand and ArmingStatus through the EscBank (ignored until
//                     ArmingStatus 255, zero after `esc.command_timeout_ns` without a command).
// Times given to on_frame / step are the plant's clock (plant time in ns), so that a lockstep
// run is deterministic; the housekeeping takes whatever clock the caller runs it on.
//
// IMU samples: plant::Plant::poll_imu() at the current plant time; the sample index is the
// sample instant, round(t * imu_rate) (so a realtime overrun shows as a gap in the counter, as
// it would on a real bus), sent as ImuRate + ImuAttitude (counter mod 256) or ImuFd (32 bits).
//
// The truth record's xi_B is eq (7) with the plant's own copy of the scenario's reference
// (q_WD, w_d, dw_d at the plant's step), which is the controller's reference while the controller
// time equals the plant time (lockstep; realtime until a re-arm). hil/log/run_join.hpp recomputes it
// from the controller's own reference for the run's metrics.
//
// Construction validates and allocates (throws std::invalid_argument); every other call is
// noexcept, allocation free and RT-safe.
#pragma once

#include <cstdint>

#include "control/attitude_controller.hpp"
#include "control/reference_generator.hpp"
#include "hil/node/esc_emulator.hpp"
#include "hil/node/frame_io.hpp"
#include "hil/node/records.hpp"
#include "plant/plant.hpp"

namespace adrc::hil {

struct PlantNodeConfig {
  plant::PlantConfig plant;
  // The scenario's controller part: its nominal inertia and reference, for the truth's xi.
  control::AttitudeControllerParams controller;
  double step_period_s = 1e-3;  // plant step (realtime: its loop period), (0, 1] s
  double imu_rate_hz = 1000.0;  // sample instants k / rate (the plant's IMU config has the same)
  std::uint8_t node_id = can::bench::kPlantNodeId;
  std::uint8_t esc_node_id_base = can::bench::kEscNodeIdBase;
  std::uint8_t controller_node_id = can::bench::kControllerNodeId;
  bool fd = false;  // send ImuFd (else ImuRate + ImuAttitude)
  EscConfig esc;
  std::int64_t torque_command_timeout_ns = 250'000'000;  // [1 ms, 10 s]
  double esc_status_rate_hz = 50.0;                      // per ESC, [1, 1000]
  double node_status_rate_hz = 1.0;                      // per node, [1, 1000]
  double battery_voltage_V = 4.0;                        // reported in esc.Status

  void validate() const;  // throws std::invalid_argument
};

// What a received frame was, for the lockstep matcher.
struct PlantRx {
  enum class Kind : std::uint8_t { other, torque_command, raw_command, arming_status };
  Kind kind = Kind::other;
  std::uint32_t counter = 0;     // torque_command: imu_counter
  std::uint8_t source_node = 0;  // DroneCAN
  std::uint8_t transfer_id = 0;  // DroneCAN
  bool from_controller = false;  // any frame of the controller's (by node ID, or a bench command)
};

struct PlantNodeCounters {
  std::uint64_t steps = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_encode_errors = 0;
  std::uint64_t torque_commands = 0;
  std::uint64_t raw_commands = 0;
  std::uint64_t arming_status = 0;
  std::uint64_t controller_frames = 0;
  std::uint64_t torque_timeouts = 0;  // torque command stream stopped
  std::uint64_t esc_status_sent = 0;
  std::uint64_t node_status_sent = 0;
};

class PlantNode {
 public:
  explicit PlantNode(const PlantNodeConfig& config);

  // One received frame at plant time now_ns. RT-safe.
  PlantRx on_frame(const can::Frame& frame, std::int64_t now_ns) noexcept;

  // The IMU sample of the current state, if one is due: its frames appended to tx, true.
  // timestamp_us: for ImuFd. RT-safe.
  bool poll_imu(TxBatch& tx, std::uint64_t timestamp_us) noexcept;
  // The frames of the last IMU sample again (lockstep retry). RT-safe.
  void repeat_imu(TxBatch& tx) const noexcept { tx.append(last_imu_.view()); }

  // Applies the held command at the current plant time, fills the truth record of the current
  // state (rec.tick_ns etc. are the caller's), then integrates dt_s. RT-safe.
  void step(double dt_s, PlantRecord& rec) noexcept;

  // esc.Status and NodeStatus due at now_ns (the caller's clock). RT-safe.
  void housekeeping(std::int64_t now_ns, TxBatch& tx) noexcept;

  bool controller_seen() const noexcept { return counters_.controller_frames > 0; }
  std::int64_t plant_time_ns() const noexcept;
  std::uint64_t last_imu_index() const noexcept { return last_imu_index_; }
  const plant::Plant& plant() const noexcept { return plant_; }
  const EscBank& escs() const noexcept { return escs_; }
  const RxDispatcher& dispatcher() const noexcept { return rx_; }
  const DronecanSender& sender() const noexcept { return dronecan_; }
  const PlantNodeCounters& counters() const noexcept { return counters_; }
  const PlantNodeConfig& config() const noexcept { return config_; }

 private:
  void apply_command(std::int64_t now_ns) noexcept;
  void send_esc_status(std::size_t esc, TxBatch& tx) noexcept;

  PlantNodeConfig config_;
  plant::Plant plant_;
  control::ReferenceGenerator reference_;
  control::Mat3 J_nominal_;
  EscBank escs_;
  RxDispatcher rx_;
  DronecanSender dronecan_;
  bool esc_mode_;
  // Held torque command.
  Vec3d torque_rx_{};
  bool torque_armed_ = false;
  bool torque_timed_out_ = true;
  std::uint32_t torque_counter_ = 0;
  std::int64_t torque_rx_ns_ = 0;
  std::uint64_t commands_ = 0;
  Motor4i esc_applied_{};
  // IMU.
  TxBatch last_imu_;
  std::uint64_t last_imu_index_ = 0;
  bool imu_sent_ = false;
  // Housekeeping schedule.
  std::int64_t status_period_ns_;
  std::int64_t node_status_period_ns_;
  bool housekeeping_started_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t next_status_ns_ = 0;
  std::size_t next_status_esc_ = 0;
  std::int64_t next_node_status_ns_ = 0;
  std::uint64_t step_ = 0;
  PlantNodeCounters counters_;
};

}  // namespace adrc::hil
