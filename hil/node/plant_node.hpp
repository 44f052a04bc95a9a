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
//   external ESCs:    (plant.actuation.escs = external) no ESC is emulated: no esc.Status and no
//                     NodeStatus for ESC nodes, RawCommand is not applied; each motor's speed is
//                     the rpm the real ESC of that esc_index reports in esc.Status, held until
//                     its next report. Reports are counted per ESC (late: more than
//                     `esc_status_late_ns` after the previous one; stale steps: steps whose held
//                     speed was older than that) and esc_silence() names an ESC silent for longer
//                     than `esc_silence_timeout_ns` (the loop ends the run on it).
// Emulated ESC nodes (esc actuation, plant.actuation.escs = emulated) behave as the firmware
// does (AM32, libcanard's example ESC): by default each starts anonymous and asks the bus's
// allocation server (hil-controller, hil-can dna) for a node ID through
// uavcan.protocol.dynamic_node_id.Allocation (can/dronecan/node_id_allocatee.hpp, preferring
// esc_node_id_base + i, unique ID esc_unique_id_base + i); each hears the others' requests as it
// would on the bus. Until it has an ID an ESC sends nothing but its requests (no esc.Status, no
// NodeStatus); RawCommand and ArmingStatus, broadcasts, apply all the same. With
// esc_static_node_ids the ESCs are nodes esc_node_id_base + i from the start. The allocation
// runs on the housekeeping's node clock (the wall clock in lockstep too: the protocol's timing).
// Times given to on_frame / step are the plant's clock (plant time in ns), so that a lockstep
// run is deterministic; the housekeeping takes whatever clocks the caller runs it on (lockstep:
// esc.Status on plant time, at its rate of plant time; NodeStatus on the wall clock, the bus's
// 1 Hz liveness signal).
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

#include <array>
#include <cstdint>
#include <optional>

#include "can/dronecan/node_id_allocatee.hpp"
#include "control/attitude_controller.hpp"
#include "control/reference_generator.hpp"
#include "hil/node/esc_emulator.hpp"
#include "hil/node/frame_io.hpp"
#include "hil/node/records.hpp"
#include "plant/plant.hpp"

namespace adrc::hil {

// The unique ID of the plant's ESC 0: "hil-plant-esc" in ASCII, zero padded (ESC i: + i, as
// hil-esc's from its own base).
inline constexpr can::dronecan::UniqueId kPlantEscUniqueIdBase = {
    'h', 'i', 'l', '-', 'p', 'l', 'a', 'n', 't', '-', 'e', 's', 'c', 0, 0, 0};

struct PlantNodeConfig {
  plant::PlantConfig plant;
  // The scenario's controller part: its nominal inertia and reference, for the truth's xi.
  control::AttitudeControllerParams controller;
  double step_period_s = 1e-3;  // plant step (realtime: its loop period), (0, 1] s
  double imu_rate_hz = 1000.0;  // sample instants k / rate (the plant's IMU config has the same)
  std::uint8_t node_id = can::bench::kPlantNodeId;
  std::uint8_t esc_node_id_base = can::bench::kEscNodeIdBase;  // ESC i: static or preferred + i
  bool esc_static_node_ids = false;  // false: the emulated ESCs start anonymous and are allocated
  can::dronecan::UniqueId esc_unique_id_base = kPlantEscUniqueIdBase;  // ESC i: + i
  std::uint8_t controller_node_id = can::bench::kControllerNodeId;
  bool fd = false;  // send ImuFd (else ImuRate + ImuAttitude)
  EscConfig esc;
  std::int64_t torque_command_timeout_ns = 250'000'000;  // [1 ms, 10 s]
  double esc_status_rate_hz = 50.0;                      // per ESC, [1, 1000]
  double node_status_rate_hz = 1.0;                      // per node, [1, 1000]
  double battery_voltage_V = 4.0;                        // reported in esc.Status
  // External ESCs only (plant.actuation.escs = external), in plant time:
  std::int64_t esc_status_late_ns = 100'000'000;      // a report gap beyond this is late, [1 ms, 10 s]
  std::int64_t esc_silence_timeout_ns = 500'000'000;  // silence that fails the run, [1 ms, 60 s]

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
  std::uint64_t imu_not_valid_sent = 0;  // samples the sensor gave as NaN, sent flagged not valid
  std::uint64_t torque_commands = 0;
  std::uint64_t raw_commands = 0;
  std::uint64_t arming_status = 0;
  std::uint64_t controller_frames = 0;
  std::uint64_t torque_timeouts = 0;  // torque command stream stopped
  std::uint64_t esc_status_sent = 0;
  std::uint64_t node_status_sent = 0;
  std::uint64_t esc_status_received = 0;  // external ESCs: every esc.Status heard
  std::uint64_t esc_status_ignored = 0;   // external ESCs: its esc_index beyond the ESC count
  std::uint64_t allocation_messages = 0;  // Allocation heard (requests and the server's)
  std::uint64_t allocation_requests = 0;  // sent by the emulated ESCs while anonymous
};

// Every counter of PlantNodeCounters once, with the name the summaries give it: v(name, count)
// (plant-summary.json's "node"). RT-safe if v is.
template <class V>
void visit_counters(const PlantNodeCounters& c, V&& v) {
  v("steps", c.steps);
  v("imu_samples", c.imu_samples);
  v("imu_encode_errors", c.imu_encode_errors);
  v("imu_not_valid_sent", c.imu_not_valid_sent);
  v("torque_commands", c.torque_commands);
  v("raw_commands", c.raw_commands);
  v("arming_status", c.arming_status);
  v("controller_frames", c.controller_frames);
  v("torque_timeouts", c.torque_timeouts);
  v("esc_status_sent", c.esc_status_sent);
  v("node_status_sent", c.node_status_sent);
  v("esc_status_received", c.esc_status_received);
  v("esc_status_ignored", c.esc_status_ignored);
  v("allocation_messages", c.allocation_messages);
  v("allocation_requests", c.allocation_requests);
}

// One emulated ESC's node: its ID (0 while anonymous).
struct EscNodeState {
  std::uint8_t node_id = 0;
  bool allocated = false;  // by the server (false for a static ID)
};

// What the plant heard from one external ESC (its esc_index), in plant time.
struct ExternalEscState {
  std::uint64_t statuses = 0;     // esc.Status received
  std::uint64_t late = 0;         // received more than esc_status_late_ns after the previous one
  std::uint64_t stale_steps = 0;  // steps whose held speed was older than esc_status_late_ns
  std::int64_t last_ns = -1;      // plant time of the last one; -1: none yet
  std::int64_t max_gap_ns = 0;    // longest time between two reports (the first: since t = 0)
  std::int32_t last_rpm = 0;
  std::uint8_t node_id = 0;       // the source of the last report
};

// An external ESC silent for too long (PlantNode::esc_silence()).
struct EscSilence {
  std::size_t esc_index = 0;
  std::int64_t silent_ns = 0;  // since its last report, or since t = 0 if it never reported
  std::int64_t at_ns = 0;      // the plant time it was found
  bool never_reported = false;
  std::uint8_t last_node_id = 0;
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

  // esc.Status due at esc_clock_ns and NodeStatus due at node_clock_ns (the caller's clocks).
  // esc.Status keeps its rate on average whatever the step: up to one report per ESC per call,
  // and a schedule more than one period behind (an overrun) starts again instead of catching
  // up. RT-safe.
  void housekeeping(std::int64_t esc_clock_ns, std::int64_t node_clock_ns, TxBatch& tx) noexcept;
  // Both on one clock. RT-safe.
  void housekeeping(std::int64_t now_ns, TxBatch& tx) noexcept { housekeeping(now_ns, now_ns, tx); }
  // The esc.Status schedule starts again at the next housekeeping call, on whatever clock that
  // call gives (the lockstep loop: the wall clock while it waits, then plant time). RT-safe.
  void restart_esc_status_schedule() noexcept { esc_schedule_started_ = false; }

  // External ESCs: the first ESC silent for longer than esc_silence_timeout_ns at the current
  // plant time; nullopt when all report (or the ESCs are emulated). RT-safe.
  std::optional<EscSilence> esc_silence() const noexcept;
  bool external_escs() const noexcept { return external_escs_; }
  const ExternalEscState& external_esc(std::size_t i) const noexcept {
    return external_[i < kMaxEscs ? i : 0];
  }

  // Emulated ESC i's node; every ESC has its node ID (static, or allocated); RT-safe.
  const EscNodeState& esc_node(std::size_t i) const noexcept {
    return esc_nodes_[i < kMaxEscs ? i : 0];
  }
  bool esc_nodes_ready() const noexcept;
  // The allocation's timing wants the housekeeping at least this often while an ESC is anonymous
  // (the loops wait no longer between calls). RT-safe.
  static constexpr std::int64_t kAllocationPollNs = 5'000'000;
  bool allocating() const noexcept { return emulated_escs() && !esc_nodes_ready(); }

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
  void on_external_status(const can::dronecan::EscStatus& st, std::uint8_t source,
                          std::int64_t now_ns) noexcept;
  void count_stale_reports() noexcept;
  bool emulated_escs() const noexcept { return esc_mode_ && !external_escs_; }
  void on_allocation(const can::dronecan::Allocation& msg, bool anonymous, std::size_t except,
                     std::uint64_t now_us) noexcept;
  void poll_allocatees(std::int64_t node_clock_ns, TxBatch& tx) noexcept;

  PlantNodeConfig config_;
  plant::Plant plant_;
  control::ReferenceGenerator reference_;
  control::Mat3 J_nominal_;
  EscBank escs_;
  RxDispatcher rx_;
  DronecanSender dronecan_;
  bool esc_mode_;
  bool external_escs_;  // esc_mode_ with plant.actuation.escs = external
  std::array<ExternalEscState, kMaxEscs> external_{};
  // Emulated ESC nodes: their IDs and, while anonymous, their allocatees.
  std::array<EscNodeState, kMaxEscs> esc_nodes_{};
  std::array<std::optional<can::dronecan::NodeIdAllocatee>, kMaxEscs> allocatees_{};
  std::int64_t node_clock_ns_ = 0;  // the last housekeeping's node clock (allocation timing)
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
  bool esc_schedule_started_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t next_status_ns_ = 0;
  std::size_t next_status_esc_ = 0;
  std::int64_t next_node_status_ns_ = 0;
  std::uint64_t step_ = 0;
  PlantNodeCounters counters_;
};

}  // namespace adrc::hil
