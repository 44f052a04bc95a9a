// hil-controller's non-real-time DroneCAN services on its bus: the dynamic node-ID allocation
// server (can::DnaServer, on by default, --no-dna) with its table in a file (default
// LOG_DIR/dna-table.txt, --dna-table) so that an ESC gets the same ID run after run; the
// preflight before arming (esc actuation: every ESC index the mixer drives, --require-escs N
// overrides, --no-esc-check none): the nodes on the bus and uavcan.equipment.esc.Status from ESC
// indices 0..N-1 within --preflight-timeout, else the run is refused (exit 4); and (esc
// actuation) the ESC telemetry: every esc.Status as a row of LOG_DIR/esc.csv and an EscStatus
// DDS sample, and the silence watch while armed (hil/node/esc_watch.hpp, --esc-timeout): an
// event on stderr and in the summary, BenchStatus counters through the EscLink, and with
// --esc-silence-failsafe the EscLink's esc_fault flag the RT loop turns into a failsafe.
//
// It is its own DronecanNode (its own socket, kernel filters: Allocation, NodeStatus, esc.Status
// and service frames addressed to it) under the controller's node ID, so it answers GetNodeInfo
// for the controller ("org.adrc-hil.controller") and allocates as the controller. It sends no
// NodeStatus (the RT loop does) and ignores the RT loop's NodeStatus under the same ID. The RT
// loop's socket filters pass none of its frames; it shares nothing with the RT loop but the bus.
//
// Threads: preflight() runs in the caller's thread; start() moves the node to its own thread
// ("hil-dna", normal priority), stop() joins it. Not RT-safe.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "can/allocation_file.hpp"
#include "can/dna_server.hpp"
#include "can/dronecan_node.hpp"
#include "hil/log/record_log.hpp"
#include "hil/log/summary.hpp"
#include "hil/node/esc_watch.hpp"
#include "hil/node/records.hpp"

namespace adrc::hil {

struct BusServiceOptions {
  bool dna = true;                   // --no-dna turns the allocation server off
  std::string dna_table;             // --dna-table (empty: LOG_DIR/dna-table.txt)
  int require_escs = -1;             // --require-escs N: ESC indices 0..N-1 must report (0: off;
                                     // -1: the mixer's ESC count in esc actuation, 0 in torque)
  bool esc_check = true;             // --no-esc-check: no preflight at all
  double preflight_timeout_s = 30.0;  // --preflight-timeout (as hil-plant's --start-timeout)
  double esc_timeout_s = 0.5;        // --esc-timeout: esc.Status silence while armed [s]
  bool esc_silence_failsafe = false;  // --esc-silence-failsafe: such a silence is a failsafe
};

// The options on hil-controller's command line. Not RT-safe.
void add_bus_service_options(CLI::App& app, BusServiceOptions& o);

// How many ESC indices the preflight waits for: --no-esc-check 0, --require-escs N, else the
// mixer's ESC count in esc actuation and 0 in torque actuation. Pure.
int preflight_esc_count(const BusServiceOptions& o, bool esc_actuation, std::size_t mixer_escs);

// The ESC telemetry of an esc actuation run (esc_count 0: none, torque actuation).
struct EscTelemetryConfig {
  std::size_t esc_count = 0;  // the mixer's ESCs, watched for silence
  std::string csv_path;       // one row per esc.Status (hil/node/records.hpp EscStatusRecord)
  EscLink* link = nullptr;    // shared with the RT loop (and DDS' BenchStatus); must outlive this
  std::function<void(const EscStatusRecord&)> publish;  // EscStatus over DDS (empty: none)
};

// The table file a run uses: --dna-table, else LOG_DIR/dna-table.txt. Pure.
std::string dna_table_path(const BusServiceOptions& o, const std::string& log_dir);

struct PreflightEsc {
  std::uint8_t esc_index = 0;
  bool seen = false;
  std::uint8_t node_id = 0;  // the node its last esc.Status came from
  std::uint64_t statuses = 0;
};

struct PreflightNode {
  std::uint8_t node_id = 0;
  std::uint8_t health = 0;
  std::uint8_t mode = 0;
  std::uint32_t uptime_sec = 0;
};

struct PreflightResult {
  bool ok = true;
  double waited_s = 0.0;
  double timeout_s = 0.0;
  std::vector<PreflightEsc> escs;    // indices 0..N-1
  std::vector<PreflightNode> nodes;  // every node heard (NodeStatus), by ID

  // "preflight: ESC 0..3 report (nodes 20 21 22 23) after 1.2 s" or
  // "preflight: ESC 2 missing: no uavcan.equipment.esc.Status with esc_index 2 within 5 s on
  //  vcan0; seen: ESC 0 (node 20), ESC 1 (node 21), ESC 3 (node 23); nodes on the bus: 20 21 23".
  std::string line(const std::string& iface) const;
  Json json() const;
};

class BusServices {
 public:
  // Opens the node (throws can::SocketError), locks and loads the table (throws
  // can::AllocationFileError: another server on it, or a corrupt file). Not RT-safe.
  // With `esc`, also the ESC telemetry (creates esc.csv: throws std::runtime_error).
  BusServices(const BusServiceOptions& options, const std::string& iface, std::uint8_t node_id,
              const std::string& log_dir, EscTelemetryConfig esc = {});
  ~BusServices();
  BusServices(const BusServices&) = delete;
  BusServices& operator=(const BusServices&) = delete;

  // Listens (and allocates) until ESC indices 0..escs-1 have each sent esc.Status, the timeout,
  // or stop() returns true. In the caller's thread, before start().
  PreflightResult preflight(int escs, double timeout_s, const std::function<bool()>& stop);

  // The services on their own thread until stop(). Not RT-safe.
  void start();
  void stop() noexcept;

  // Allocations, counters, the table file; after stop().
  Json summary() const;
  // The ESC telemetry and silence watch ({} without it); after stop().
  Json esc_summary() const;
  std::uint64_t allocations() const noexcept;

 private:
  void on_transfer(const can::dronecan::RxTransfer& t);
  void on_esc_status(const can::dronecan::RxTransfer& t, const can::dronecan::EscStatus& s);
  void watch_escs(std::uint64_t now_us);
  void publish_watch();
  void esc_event(Json j);
  void spin(std::uint64_t max_wait_us);

  BusServiceOptions options_;
  std::string iface_;
  std::string table_path_;
  std::unique_ptr<can::FileAllocationStore> store_;
  std::unique_ptr<can::DronecanNode> node_;
  std::unique_ptr<can::DnaServer> dna_;
  std::uint64_t start_us_ = 0;
  Json events_ = Json::array();
  // What preflight() watches.
  std::vector<PreflightEsc> escs_;
  std::vector<PreflightNode> nodes_;
  // The ESC telemetry (esc actuation).
  EscTelemetryConfig esc_;
  std::unique_ptr<CsvSink<EscStatusRecord>> esc_csv_;
  std::optional<EscSilenceWatcher> watcher_;
  std::array<std::int64_t, EscSilenceWatcher::kMaxEscs> esc_last_ns_{};
  std::uint64_t esc_seq_ = 0;
  std::uint64_t esc_statuses_ = 0;
  std::uint64_t esc_events_dropped_ = 0;
  Json esc_events_ = Json::array();
  std::uint64_t spin_us_ = 50'000;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string thread_error_;
};

}  // namespace adrc::hil
