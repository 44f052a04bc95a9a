// The DDS side of a HIL process (docs/dds.md, docs/hil.md): two non-RT threads around the RT
// loop's hand-off points, so that the RT thread never calls DDS.
//
//   writer thread  pops the records the RT thread try-pushed into this node's own SpscQueue
//                  (hil/loop/telemetry_tap.hpp: every N-th record, one try_push, drops counted),
//                  and writes them: Telemetry (controller) or PlantTruth (plant). It sleeps on a
//                  Doorbell the RT side rings after a push, so a sample leaves within
//                  microseconds (realtime; in lockstep it polls every 10 ms instead, at
//                  SCHED_IDLE: the CSV log comes first when the RT threads leave little CPU).
//                  Telemetry's DDS source timestamp is the RT push time (the record's sent_ns,
//                  CLOCK_MONOTONIC, shifted once to the wall clock): the latency a subscriber
//                  measures is RT push -> reception.
//   status thread  a WaitSet on the AttitudeReference reader (controller only) and a guard
//                  condition; every reference is validated (dds::ReferenceGate: vehicle id, mode,
//                  finite, unit within a tolerance, tilt / rate / acceleration / frequency
//                  limits); a valid one that asks for something new (dds::same_request) is
//                  converted and written into the reference Mailbox the RT thread reads; a
//                  rejected one is counted and its reason published. BenchStatus goes out at
//                  `status_rate_hz` (>= 3 per liveliness lease), at once after a reference, and
//                  once more at stop(), with the RT loop's counters read from its LoopStatus
//                  mailbox and the writer queue's drops.
//
// Set-up (the constructor) throws dds::DdsError or std::invalid_argument; nothing here is RT-safe
// except the conversions, which are pure.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "dds/reference_validation.hpp"
#include "dds/topics.hpp"
#include "hil/log/summary.hpp"
#include "hil/loop/telemetry_tap.hpp"
#include "hil/node/records.hpp"
#include "hil/node/reference_input.hpp"
#include "hil/node/run_mode.hpp"
#include "rt/spsc_queue.hpp"

namespace adrc::hil {

// Conversions (pure, RT-safe). stamp_ns of Telemetry: the IMU sample's receive time rx_ns.
dds::Telemetry to_telemetry(const ControllerRecord& r, std::uint16_t vehicle_id,
                            std::uint64_t sample_seq) noexcept;
// stamp_ns of PlantTruth: when the IMU sample of this state goes out (the next step boundary in
// realtime: tick - wake latency + period; right after the step in lockstep), so that
// `hil-telemetry record` joins a Telemetry sample with the truth of the state it measured.
dds::PlantTruth to_truth(const PlantRecord& r, std::uint16_t vehicle_id, std::uint64_t sample_seq,
                         std::int64_t period_ns, RunMode mode) noexcept;
// An accepted AttitudeReference as the RT thread's reference command: HOLD -> hold, ATTITUDE ->
// attitude_target (slew rate / acceleration as its limits, the final-approach gain of `base`),
// RATE_PROFILE -> sinusoid (offsets alone: a constant rate). seq is the sender's.
ReferenceCommand to_command(const dds::AttitudeReference& ref,
                            const ReferenceCommand& base) noexcept;
// BenchStatus health: STARTING before the first step; FAILED with NodeStatus health error or
// worse (failsafe); DEGRADED with a warning or while errors are counted; else OK.
adrc_msg_Health bench_health(const LoopStatus& s, std::uint64_t telemetry_dropped,
                             std::uint32_t references_rejected) noexcept;

// The DDS options of hil-controller and hil-plant (hil/process/dds_cli.hpp adds them to a
// CLI::App).
struct DdsOptions {
  bool enabled = true;                      // --dds / --no-dds
  std::optional<int> domain;                // --domain (else ADRC_DDS_DOMAIN, else 0)
  std::optional<std::string> topic_prefix;  // --topic-prefix (else ADRC_DDS_TOPIC_PREFIX, "adrc")
  std::optional<dds::Security> security;    // --dds-security DIR --dds-role ROLE (off: none)
  dds::TopicUse topic_use;                  // what the node publishes / reads (security check)
  std::uint16_t vehicle_id = 1;             // --vehicle-id: key of what it publishes, and the only
                                            // vehicle whose references the controller accepts
  std::uint32_t telemetry_decimation = 1;   // --telemetry-decimation N: every N-th cycle
  double status_rate_hz = 10.0;             // BenchStatus, in [3, 1000] (lease 1 s)
  // --telemetry-queue: the writer's SpscQueue, a power of two in [16, 2^20]. 2048 rides out 2 s
  // of a descheduled writer at 1 kHz (8 s at 250 Hz) in about 1 MB, next to the CSV queue's 4 MB
  // (both are allocated before mlockall, whose limit is 8 MiB for ordinary users).
  std::size_t queue_capacity = 2048;
  // The controller's reference limits (--reference-max-*); vehicle_id is set from vehicle_id.
  dds::ReferenceLimits reference_limits;

  // The bus after the environment and the options; throws std::invalid_argument.
  dds::BusConfig bus() const;
  // Throws std::invalid_argument naming the bad value and its range.
  void validate() const;
};

// Counters of the DDS threads; readable from any thread.
struct DdsNodeCounters {
  std::atomic<std::uint64_t> written{0};       // samples written
  std::atomic<std::uint64_t> write_errors{0};  // dds_write failed
  std::atomic<std::uint64_t> status_written{0};
  std::atomic<std::uint64_t> status_errors{0};
  std::atomic<std::uint64_t> references_forwarded{0};  // new requests into the mailbox
  std::atomic<std::uint32_t> references_accepted{0};   // the gate's counts, mirrored
  std::atomic<std::uint32_t> references_rejected{0};
  std::atomic<std::uint8_t> last_reject_reason{0};  // dds::RejectReason
};

template <class R>
struct DdsSampleOf;
template <>
struct DdsSampleOf<ControllerRecord> {
  using type = dds::Telemetry;
  static constexpr adrc_msg_Node kNode = adrc_msg_NODE_CONTROLLER;
};
template <>
struct DdsSampleOf<PlantRecord> {
  using type = dds::PlantTruth;
  static constexpr adrc_msg_Node kNode = adrc_msg_NODE_PLANT;
};

// The DDS side of one node: R = ControllerRecord (Telemetry, references) or PlantRecord
// (PlantTruth). The threads run from construction to stop().
template <class R>
class DdsNode {
 public:
  using Sample = typename DdsSampleOf<R>::type;

  struct Config {
    DdsOptions options;
    std::int64_t period_ns = 1'000'000;  // the loop's period (PlantTruth stamps)
    RunMode mode = RunMode::realtime;
    std::int64_t start_ns = 0;  // the process's start, CLOCK_MONOTONIC (uptime)
    // A test seam (tests/hil/bridge): called by the writer thread after each sample it wrote,
    // with the time since its first write [ns]. Empty in the programs.
    std::function<void(std::int64_t since_first_write_ns)> writer_hook;
  };

  // `reference`: the controller's reference mailbox (this node becomes its only writer), with
  // `base` the command it started with; nullptr for the plant. Throws on a bad option or when
  // DDS cannot start (dds::DdsError).
  DdsNode(const Config& config, ReferenceMailbox* reference, const ReferenceCommand& base);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  // For the RT loop's set_telemetry_tap(). Not RT-safe (call before the loop starts). In lockstep
  // the tap does not ring: time is not real there, and a wake-up per sample would only cost CPU
  // (in User-Mode Linux a context switch costs about a millisecond); the writer polls every 10 ms.
  TelemetryTap<R> tap() noexcept {
    return TelemetryTap<R>(&queue_, config_.options.telemetry_decimation,
                           config_.mode == RunMode::lockstep ? nullptr : &bell_, &loop_status_);
  }
  // Writes what is queued, publishes the last BenchStatus, joins. Idempotent. Call it after the
  // RT thread has ended, so that the last status carries its final counters.
  void stop();

  std::uint64_t telemetry_dropped() const noexcept { return queue_.dropped(); }
  const DdsNodeCounters& counters() const noexcept { return counters_; }
  // After stop() (while running: counters()): the gate's counters (controller).
  const dds::ReferenceGate& gate() const noexcept { return gate_; }
  const dds::BusConfig& bus_config() const noexcept { return bus_.config(); }
  // The Telemetry / PlantTruth writer (matched readers, e.g. to wait for a subscriber).
  const dds::WriterBase& sample_writer() const noexcept { return writer_; }
  // Options, counters and the reference gate, for the process's summary. After stop().
  Json summary() const;

 private:
  void writer_body() noexcept;
  void status_body() noexcept;
  void take_references() noexcept;
  void publish_status() noexcept;

  Config config_;
  dds::Bus bus_;
  dds::Writer<Sample> writer_;
  dds::Writer<dds::BenchStatus> status_writer_;
  std::optional<dds::Reader<dds::AttitudeReference>> reference_reader_;
  std::optional<dds::ReadCondition> reference_ready_;
  dds::GuardCondition wake_;
  dds::WaitSet waitset_;
  rt::SpscQueue<R> queue_;
  Doorbell bell_;
  LoopStatusMailbox loop_status_;
  dds::ReferenceGate gate_;
  ReferenceMailbox* reference_;
  ReferenceCommand base_;
  std::optional<dds::AttitudeReference> current_;  // the last request forwarded
  std::int64_t wall_minus_monotonic_ns_ = 0;
  std::uint64_t status_seq_ = 0;
  DdsNodeCounters counters_;
  std::atomic<bool> stop_{false};
  std::thread writer_thread_;
  std::thread status_thread_;
};

// ", DDS: 5000 Telemetry written, 0 dropped, references 3 accepted / 4 rejected" (the latter for
// the controller), appended to the process's summary line. After stop().
template <class R>
std::string dds_line(const DdsNode<R>& node);

// The DDS side of a process as its main starts it: nullptr with --no-dds; otherwise a running
// DdsNode (start_ns: now). Throws std::invalid_argument on a bad option, std::runtime_error
// "DDS: <why> (domain .., CYCLONEDDS_URI=..); --no-dds runs without it" when DDS cannot start.
template <class R>
std::unique_ptr<DdsNode<R>> start_dds_node(
    const DdsOptions& options, std::int64_t period_ns, RunMode mode, ReferenceMailbox* reference,
    const ReferenceCommand& base, const std::function<void(std::int64_t)>& writer_hook = {});
// The summary's "dds" part: node->summary(), or {"enabled": false} for nullptr. After stop().
template <class R>
Json dds_summary(const DdsNode<R>* node);

extern template class DdsNode<ControllerRecord>;
extern template class DdsNode<PlantRecord>;

}  // namespace adrc::hil
