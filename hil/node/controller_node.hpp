// The controller node's logic, with no I/O: frames in (with their receive times), frames out
// (a TxBatch the caller sends) and one telemetry record per sample. The RT loop
// (hil/loop/controller_loop.hpp) wires it to a socket; tests and the in-process loopback
// (hil/node/loopback.hpp) drive it directly.
//
// Per IMU sample (ImuRate + ImuAttitude paired by counter, or one ImuFd):
//   check (ImuSampleChecker: validity, finite, unit quaternion, counter) -> failsafe decision
//   armed: reference + ESO + law + mixer (control::AttitudeController at the sample's step index,
//          counted from the sample it armed on), scaled by the re-arm ramp; the command goes out
//          in the same call: TorqueCommand(Fd) answering the sample's counter (torque actuation) or
//          RawCommand (esc actuation).
//   not armed: a zero command (armed bit clear, RawCommand of zeros).
//   invalid while armed: the last command again (held), until the failsafe trips.
//   duplicate (the same counter again, a lockstep re-send): the last command frames re-sent,
//          unchanged, so that every sample is answered exactly once by the law.
// ArmingStatus (255 armed / 0 not) goes out at `arming_status_rate_hz` and at once, before the
// command, when the armed state changes; NodeStatus at `node_status_rate_hz` (health and mode
// from the failsafe, hil/node/failsafe.hpp; vendor code = arm state | reason << 8). While not armed
// and the IMU is silent, a zero command goes out with each ArmingStatus (not in lockstep).
//
// Another node with this node's ID (a DroneCAN transfer from it) or another controller (a command
// frame: this node's own never come back to its socket) is counted; before the node first armed
// it also stops the node from arming (conflict_before_arming()).
//
// Construction validates (throws std::invalid_argument). Every other call is noexcept, allocation
// free and RT-safe.
#pragma once

#include <cstdint>
#include <optional>

#include "can/bench_frames.hpp"
#include "control/attitude_controller.hpp"
#include "hil/node/esc_watch.hpp"
#include "hil/node/failsafe.hpp"
#include "hil/node/frame_io.hpp"
#include "hil/node/imu_check.hpp"
#include "hil/node/records.hpp"
#include "hil/node/reference_input.hpp"
#include "hil/node/run_mode.hpp"

namespace adrc::hil {

struct ControllerNodeConfig {
  control::AttitudeControllerParams controller;  // period_s is the IMU period
  std::uint8_t node_id = can::bench::kControllerNodeId;
  bool fd = false;  // expect ImuFd and send TorqueCommandFd (else the classic frames)
  // Lockstep: no command the plant did not ask for (no zeros while silent: in esc lockstep the
  // plant takes the first RawCommand after sample k as the answer to k).
  RunMode mode = RunMode::realtime;
  std::size_t esc_count = 4;  // RawCommand length, 1..4
  // Esc actuation: no RawCommand value above max_throttle * 8191 (a bench with real motors
  // starts low; hil-controller --max-throttle), (0, 1].
  double max_throttle = 1.0;
  FailsafeConfig failsafe;
  double arming_status_rate_hz = 10.0;   // (0, 1000]
  double node_status_rate_hz = 1.0;      // [1, 1000] (DroneCAN: at least 1 Hz)
  std::uint32_t max_counter_gap = 1000;  // larger counter steps are discontinuities [periods]
  // Realtime: how far a counter step may stray from the time that passed between the kernel
  // receive stamps (the senders' jitter) before it is a discontinuity, [1 us, 10 s].
  std::int64_t counter_slack_ns = 20'000'000;

  // Validates this and the controller's parameters; throws std::invalid_argument.
  void validate() const;
};

// What a frame was to the controller.
enum class FrameOutcome : std::uint8_t {
  none,       // not an IMU sample (ESC Status, NodeStatus, half a sample, rejected)
  sample,     // a complete sample: a record was filled, commands are in the batch
  duplicate,  // a repeated sample: the last answer is in the batch, a record was filled
};

struct ControllerNodeCounters {
  std::uint64_t samples = 0;  // complete samples
  std::uint64_t steps = 0;    // samples that ran the law
  std::uint64_t held = 0;     // invalid samples answered with the held command
  std::uint64_t zero_commands = 0;
  std::uint64_t throttle_capped = 0;  // RawCommands with a value cut to max_throttle
  std::uint64_t duplicates_answered = 0;
  std::uint64_t unexpected_format = 0;  // classic IMU frames on an FD node or the reverse
  std::uint64_t esc_status = 0;         // uavcan.equipment.esc.Status received
  std::uint64_t node_status = 0;        // NodeStatus received (other nodes)
  std::uint64_t arming_status_sent = 0;
  std::uint64_t node_status_sent = 0;
  std::uint64_t records = 0;
  std::uint64_t references_accepted = 0;  // new values from the reference mailbox
  std::uint64_t references_rejected = 0;  // ... that the reference generator refused
  // Another node where only this one should be (issue 12.2): a DroneCAN transfer from this node's
  // own ID, or a command (TorqueCommand(Fd), RawCommand, ArmingStatus) this node did not send.
  std::uint64_t id_conflicts = 0;
  std::uint64_t foreign_commands = 0;
};

// Every counter of ControllerNodeCounters once, with the name the summaries give it:
// v(name, count) (controller-summary.json's "node"). RT-safe if v is.
template <class V>
void visit_counters(const ControllerNodeCounters& c, V&& v) {
  v("samples", c.samples);
  v("steps", c.steps);
  v("held_commands", c.held);
  v("zero_commands", c.zero_commands);
  v("throttle_capped", c.throttle_capped);
  v("duplicates_answered", c.duplicates_answered);
  v("unexpected_format", c.unexpected_format);
  v("esc_status_received", c.esc_status);
  v("node_status_received", c.node_status);
  v("arming_status_sent", c.arming_status_sent);
  v("node_status_sent", c.node_status_sent);
  v("records", c.records);
  v("references_accepted", c.references_accepted);
  v("references_rejected", c.references_rejected);
  v("id_conflicts", c.id_conflicts);
  v("foreign_commands", c.foreign_commands);
}

class ControllerNode {
 public:
  // start_ns: the node's start on the caller's monotonic clock (uptime, first housekeeping).
  ControllerNode(const ControllerNodeConfig& config, std::int64_t start_ns);

  // The reference input read before every law step (hil/node/reference_input.hpp); the mailbox must
  // outlive the node. Without one the scenario's reference runs unchanged. Not RT-safe (set it
  // before the loop starts).
  void set_reference_input(ReferenceMailbox* mailbox) noexcept { reference_input_ = mailbox; }

  // The link to the ESC watch of the bus services thread (hil/node/esc_watch.hpp): every sample
  // stores the armed state and the sample's time into it and loads its esc_fault flag into the
  // failsafe (Failsafe::set_esc_fault) before deciding: atomics only. The link must outlive the
  // node. Without one there is no ESC silence failsafe. Not RT-safe (set it before the loop).
  void set_esc_link(EscLink* link) noexcept { esc_link_ = link; }

  // One received frame. Appends what must be sent now to `tx`; for a sample or duplicate fills
  // `rec` (the caller sets rec.sent_ns and the timing once it has sent). RT-safe.
  FrameOutcome on_frame(const can::Frame& frame, const RxTime& time, TxBatch& tx,
                        ControllerRecord& rec) noexcept;

  // No sample at now_ns: checks the silence. On entering failsafe appends the zero command and
  // ArmingStatus 0 and fills `rec` (event timeout); returns true then. RT-safe.
  bool on_idle(std::int64_t now_ns, TxBatch& tx, ControllerRecord& rec) noexcept;

  // Periodic frames due at now_ns (ArmingStatus, NodeStatus, zero commands while silent). RT-safe.
  void housekeeping(std::int64_t now_ns, TxBatch& tx) noexcept;
  // When housekeeping next has something to send [ns]. RT-safe.
  std::int64_t next_housekeeping_ns() const noexcept;

  // Shutting down: zero command, ArmingStatus 0, NodeStatus OFFLINE; fills `rec` (event stop).
  // RT-safe.
  void stop(std::int64_t now_ns, TxBatch& tx, ControllerRecord& rec) noexcept;

  const Failsafe& failsafe() const noexcept { return failsafe_; }
  const ImuSampleChecker& checker() const noexcept { return checker_; }
  const can::bench::ImuPairer& pairer() const noexcept { return pairer_; }
  const RxDispatcher& dispatcher() const noexcept { return rx_; }
  const DronecanSender& sender() const noexcept { return dronecan_; }
  const control::AttitudeController& controller() const noexcept { return controller_; }
  const ControllerNodeCounters& counters() const noexcept { return counters_; }
  const ControllerNodeConfig& config() const noexcept { return config_; }
  // Another node with this ID, or another controller, was heard before this one first armed: the
  // node does not arm, and the loop ends with an error. RT-safe.
  bool conflict_before_arming() const noexcept { return conflict_before_arming_; }

 private:
  void note_conflict() noexcept;
  FrameOutcome on_sample(const can::bench::ImuSample& s, const RxTime& time, TxBatch& tx,
                         ControllerRecord& rec) noexcept;
  void append_command(std::uint32_t counter, std::int64_t now_ns, TxBatch& tx) noexcept;
  void append_zero_command(std::uint32_t counter, std::int64_t now_ns, TxBatch& tx) noexcept;
  // The command frame(s) of torque_sent_ / esc_sent_, kept as the last answer.
  void append_actuation(std::uint32_t counter, std::int64_t now_ns, bool armed,
                        TxBatch& tx) noexcept;
  void append_arming(std::int64_t now_ns, TxBatch& tx) noexcept;
  void append_node_status(std::int64_t now_ns, std::uint8_t mode, TxBatch& tx) noexcept;
  void fill_record(ControllerEvent event, ControllerRecord& rec) noexcept;
  void read_reference_input() noexcept;

  ControllerNodeConfig config_;
  control::AttitudeController controller_;
  Failsafe failsafe_;
  ImuSampleChecker checker_;
  can::bench::ImuPairer pairer_;
  RxDispatcher rx_;
  DronecanSender dronecan_;
  ReferenceMailbox* reference_input_ = nullptr;
  EscLink* esc_link_ = nullptr;
  bool reference_override_ = false;  // a reference came through the input (kept over re-arms)
  control::ReferenceProfile reference_;
  std::int64_t start_ns_;
  std::int64_t arming_period_ns_;
  std::int64_t node_status_period_ns_;
  std::int64_t next_arming_ns_;
  std::int64_t next_node_status_ns_;
  bool armed_sent_ = false;  // the armed state the bus was last told
  bool ever_armed_ = false;
  bool conflict_before_arming_ = false;
  std::uint64_t arm_index_ = 0;  // sample index the controller (re-)armed on
  // The last answer, for duplicates and held commands.
  TxBatch last_command_;
  control::ControllerOutput out_;  // the last law output (zero before the first)
  double scale_ = 0.0;             // ramp factor of the last armed sample
  std::int32_t max_raw_ = 8191;    // max_throttle as a RawCommand value
  Vec3d torque_sent_{};
  Motor4i esc_sent_{};
  // The sample of the current record.
  can::bench::ImuSample sample_;
  CheckedSample checked_;
  RxTime time_;
  std::int64_t last_rx_ns_ = 0;
  std::int64_t wake_latency_max_ns_ = 0;
  std::uint64_t seq_ = 0;
  ControllerNodeCounters counters_;
};

}  // namespace adrc::hil
