// A non-real-time DroneCAN node on a SocketCAN interface: a CAN_RAW socket, the monotonic clock
// and the pure core (reassembler, transfer IDs, service client and server) wired together. It
// is what hil-can's bus commands are built on (allocation server, node list, parameters,
// restart, motor test) and what an emulated node (tests, hil-esc) runs.
//
// - Node ID: 127 by default (126 and 127 are reserved for maintenance tools; 127 is the DroneCAN
//   GUI tool's). 0 starts the node anonymous: it may then only send anonymous single frames
//   (an allocatee's requests) until set_node_id().
// - While it has an ID it broadcasts uavcan.protocol.NodeStatus at 1 Hz (the first at once, or
//   after first_node_status_delay_us) and answers uavcan.protocol.GetNodeInfo with its name,
//   versions and unique ID.
// - A NodeStatus from another node with the same ID is counted (id_conflicts()): the commands
//   stop with an error, as two nodes with one ID break transfers for both.
// - Requests addressed to the node are served by services() (its ServiceServer); responses go
//   to the handler given with call(); every complete transfer also goes to on_transfer().
//
// Not RT-safe: it uses std::function and may allocate; one thread owns it. Not movable (the
// service handlers keep its address).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "can/dronecan/messages.hpp"
#include "can/dronecan/protocol_types.hpp"
#include "can/dronecan/reassembler.hpp"
#include "can/dronecan/service.hpp"
#include "can/socketcan.hpp"

namespace adrc::can {

inline constexpr std::uint8_t kDefaultToolNodeId = 127;
inline constexpr std::uint8_t kToolNodeStatusPriority = 24;

// Kernel filters for a node's socket (DronecanNodeOptions::filters). Message IDs:
// priority[28:24] data_type_id[23:8] service_not_message[7]=0 source[6:0]; anonymous ones carry
// only the type ID's two low bits [9:8] (with a discriminator above) and source 0; service IDs
// have bit 7 set. Pure.
inline Filter dronecan_message_filter(std::uint16_t data_type_id) noexcept {
  return Filter{static_cast<std::uint32_t>(data_type_id) << 8, 0x00FFFF80u,
                Filter::Format::extended, false};
}
inline Filter dronecan_anonymous_filter(std::uint16_t data_type_id) noexcept {
  return Filter{(static_cast<std::uint32_t>(data_type_id) & 0x3u) << 8, 0x000003FFu,
                Filter::Format::extended, false};
}
inline Filter dronecan_service_filter() noexcept {
  return Filter{0x80u, 0x80u, Filter::Format::extended, false};
}

struct DronecanNodeOptions {
  std::string iface;
  // Kernel filters of the node's socket (OR-ed; empty: every frame). A node next to a busy
  // control loop takes only the frames it handles.
  std::vector<Filter> filters;
  std::uint8_t node_id = kDefaultToolNodeId;  // 0: anonymous until set_node_id()
  // What GetNodeInfo answers.
  std::string name = "org.adrc-hil.tool";  // at most 80 bytes
  dronecan::UniqueId unique_id{};
  dronecan::SoftwareVersion software_version{};
  dronecan::HardwareVersion hardware_version{};
  bool serve_node_info = true;
  // NodeStatus.
  bool send_node_status = true;
  // The first NodeStatus this long after start (0: at once). A tool that waits a NodeStatus
  // period first hears a node that already has its ID before announcing itself, so that it is
  // the newcomer, not the node already running, that sees the conflict.
  std::uint64_t first_node_status_delay_us = 0;
  std::uint8_t health = dronecan::NodeStatus::kHealthOk;
  std::uint8_t mode = dronecan::NodeStatus::kModeOperational;
  std::uint16_t vendor_specific_status_code = 0;
  std::uint8_t node_status_priority = kToolNodeStatusPriority;
  // Service calls.
  std::uint64_t service_timeout_us = 500'000;
  std::uint8_t service_attempts = 3;
  std::uint8_t service_priority = dronecan::kDefaultServicePriority;
};

struct DronecanNodeCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;  // frames the socket refused or dropped
  std::uint64_t node_statuses_sent = 0;
  std::uint64_t id_conflicts = 0;  // NodeStatus from another node with this node's ID
  std::uint64_t error_frames = 0;
};

// The outcome of a blocking call: the decoded response, or what went wrong.
template <class Response>
struct CallResult {
  std::optional<Response> response;
  std::string error;  // empty on success
  std::uint8_t attempts = 0;
  std::uint64_t elapsed_us = 0;
  explicit operator bool() const noexcept { return response.has_value(); }
};

class DronecanNode {
 public:
  // Opens the socket (throws SocketError with the reason and the fix) and checks the options
  // (throws std::invalid_argument). Not RT-safe.
  explicit DronecanNode(const DronecanNodeOptions& options);
  DronecanNode(const DronecanNode&) = delete;
  DronecanNode& operator=(const DronecanNode&) = delete;
  ~DronecanNode();

  std::uint8_t node_id() const noexcept { return node_id_; }
  // The ID an anonymous node was allocated. Throws std::logic_error if it has one already,
  // std::invalid_argument outside 1..127.
  void set_node_id(std::uint8_t node_id);

  // CLOCK_MONOTONIC [us], the time base of every timestamp the node hands out.
  static std::uint64_t now_us() noexcept;
  std::uint32_t uptime_sec() const noexcept;
  // Health, mode and vendor code of the next NodeStatus.
  void set_status(std::uint8_t health, std::uint8_t mode, std::uint16_t vendor_code) noexcept;

  // Every complete transfer received (after the node's own handling).
  void on_transfer(std::function<void(const dronecan::RxTransfer&)> handler);
  dronecan::ServiceServer& services() noexcept { return server_; }

  // Waits up to max_wait_us for one frame and handles it, then sends what is due (NodeStatus,
  // service retries). Throws std::runtime_error when the socket fails (interface gone).
  void spin_once(std::uint64_t max_wait_us);
  // Spins until done() is true (returns true) or timeout_us passed (false).
  bool spin_until(const std::function<bool()>& done, std::uint64_t timeout_us);
  void spin_for(std::uint64_t duration_us);

  bool send(const Frame& frame) noexcept;
  bool send(const dronecan::TxFrames& frames) noexcept;
  // Broadcasts a message from this node's ID (transfer IDs from its table). False when the node
  // is anonymous, the message cannot be encoded, or a frame was not sent (counted).
  template <class M>
  bool broadcast(const M& msg, std::uint8_t priority) {
    if (node_id_ == 0) return false;
    dronecan::TxFrames tx;
    if (dronecan::encode_message(msg, priority, node_id_, tids_, tx) != dronecan::TxStatus::ok) {
      return false;
    }
    return send(tx);
  }

  // Starts a call; `done` gets the response or the timeout. Returns the call's handle, or -1
  // (with `done` not called) when it cannot start: no node ID, no free slot, bad arguments.
  using ResponseHandler = std::function<void(const dronecan::ServiceEvent&)>;
  int call(std::uint16_t service_type_id, std::uint64_t signature, std::uint8_t server_node,
           std::span<const std::uint8_t> payload, ResponseHandler done);

  // A typed call that spins until it is answered or given up.
  template <class S>
  CallResult<typename S::Response> call_blocking(std::uint8_t server_node,
                                                 const typename S::Request& request) {
    CallResult<typename S::Response> result;
    dronecan::Payload p;
    const std::optional<std::size_t> len = encode(request, p);
    if (!len) {
      result.error = "the request cannot be encoded";
      return result;
    }
    bool finished = false;
    const int h = call(S::kDataTypeId, S::kSignature, server_node, {p.data(), *len},
                       [&](const dronecan::ServiceEvent& ev) {
                         finished = true;
                         result.attempts = ev.attempts;
                         result.elapsed_us = ev.elapsed_us;
                         if (ev.kind != dronecan::ServiceEvent::Kind::response) {
                           result.error = timeout_text(ev);
                           return;
                         }
                         typename S::Response r;
                         const dronecan::DecodeStatus st = decode(ev.payload, r);
                         if (st == dronecan::DecodeStatus::ok) {
                           result.response = r;
                         } else {
                           result.error =
                               std::string("malformed response (") + dronecan::to_string(st) + ")";
                         }
                       });
    if (h < 0) {
      result.error =
          node_id_ == 0 ? "an anonymous node cannot call services" : "no free service call slot";
      return result;
    }
    (void)spin_until([&] { return finished; }, call_budget_us());
    if (!finished) result.error = "no answer";
    return result;
  }

  const DronecanNodeCounters& counters() const noexcept { return counters_; }
  std::uint64_t id_conflicts() const noexcept { return counters_.id_conflicts; }
  const dronecan::RxCounters& rx_counters() const noexcept { return rx_.counters(); }
  const dronecan::ServiceClientCounters* client_counters() const noexcept;
  const DronecanNodeOptions& options() const noexcept { return options_; }
  const std::string& iface() const noexcept { return options_.iface; }
  // The socket's descriptor, for a poll() over several nodes (then spin_once(0) on the readable
  // ones). Ownership stays here.
  int native_handle() const noexcept { return socket_.native_handle(); }

 private:
  void handle(const dronecan::RxTransfer& t);
  void send_due();
  std::uint64_t call_budget_us() const noexcept;
  std::string timeout_text(const dronecan::ServiceEvent& ev) const;
  static bool serve_node_info(void* self, const dronecan::GetNodeInfo::Request&,
                              const dronecan::RxTransfer&,
                              dronecan::GetNodeInfo::Response& out) noexcept;

  DronecanNodeOptions options_;
  Socket socket_;
  std::uint8_t node_id_ = 0;
  std::uint64_t started_us_ = 0;
  std::uint64_t next_node_status_us_ = 0;
  dronecan::Reassembler rx_;
  dronecan::TransferIdTable tids_;
  std::optional<dronecan::ServiceClient> client_;
  std::array<ResponseHandler, dronecan::ServiceClient::kMaxPending> pending_;
  dronecan::ServiceServer server_;
  std::function<void(const dronecan::RxTransfer&)> on_transfer_;
  DronecanNodeCounters counters_;
};

}  // namespace adrc::can
