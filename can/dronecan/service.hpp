// DroneCAN services without I/O: the client side (requests with their own transfer IDs,
// matching responses, timeouts and retries) and the server side (responses that mirror the
// request, a dispatch table of handlers).
//
// Transfer IDs: a request's transfer ID comes from the client's ServiceTransferIdTable keyed by
// (service type, server): consecutive requests to one server and service count up by one, as
// the receiver expects. A retry is a new transfer with the next transfer ID (libcanard keeps
// dropping a multi-frame request whose ID is one ahead of the one it expects, so repeating the
// same ID could fail every time), and the response to any of a call's attempts completes it.
// The response carries the request's transfer ID, service type and priority back to its
// source.
//
// Memory: ServiceClient holds kMaxPending calls with a copy of their request payload (~7 KiB);
// ServiceServer kMaxServices entries. Every member function is noexcept, allocation free and
// real-time safe except the constructors (configuration: they throw std::invalid_argument).
// Complexity: O(kMaxPending) per call or transfer; O(kMaxServices) per request served.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "can/dronecan/dsdl.hpp"
#include "can/dronecan/reassembler.hpp"
#include "can/dronecan/transport.hpp"

namespace adrc::can::dronecan {

// Lower than every real-time frame of the bench (RawCommand 8, ESC Status and ArmingStatus 16,
// NodeStatus 24 sent at the same level): configuration traffic waits for control traffic.
inline constexpr std::uint8_t kDefaultServicePriority = 24;

struct ServiceClientConfig {
  std::uint8_t local_node_id = 0;       // 1..127: requests need a node ID
  std::uint64_t timeout_us = 500'000;   // per attempt, 1 ms .. 60 s
  std::uint8_t attempts = 3;            // 1..kMaxAttempts
  std::uint8_t priority = kDefaultServicePriority;
};

struct ServiceClientCounters {
  std::uint64_t requests = 0;   // calls started
  std::uint64_t responses = 0;  // calls completed by a response
  std::uint64_t retries = 0;    // requests sent again after a timeout
  std::uint64_t timeouts = 0;   // calls given up after their last attempt
  std::uint64_t cancelled = 0;
  // Rejections:
  std::uint64_t unexpected_responses = 0;  // a response to this node that matches no call
  std::uint64_t table_full = 0;            // no free call slot, or transfer-ID table full
  std::uint64_t encode_errors = 0;         // a request that could not be framed
};

struct ServiceEvent {
  enum class Kind : std::uint8_t {
    response,       // `payload` holds the response
    retransmitted,  // the request went out again: send the frames poll() wrote
    timed_out,      // no response to any attempt: the call is over
  };
  Kind kind = Kind::response;
  int handle = -1;
  std::uint16_t service_type_id = 0;
  std::uint8_t server_node = 0;
  std::uint8_t attempts = 0;       // requests sent so far for this call
  std::uint64_t elapsed_us = 0;    // since the first attempt
  std::uint8_t transfer_id = 0;    // of the response (Kind::response)
  // The response payload: points into the RxTransfer given to on_transfer() and is valid as
  // long as that is.
  std::span<const std::uint8_t> payload;
};

class ServiceClient {
 public:
  static constexpr std::size_t kMaxPending = 16;
  static constexpr std::size_t kMaxAttempts = 8;

  // Throws std::invalid_argument for a node ID outside 1..127, a timeout outside 1 ms .. 60 s,
  // attempts outside 1..kMaxAttempts or a priority above 31. Not RT-safe.
  explicit ServiceClient(const ServiceClientConfig& config);

  // Starts a call: frames of the first request in `out`, the call's handle (>= 0) returned, or
  // -1 (out.count 0) when every slot is busy, the server ID is not 1..127, or the request
  // cannot be framed (counted). RT-safe.
  int request(std::uint64_t now_us, std::uint16_t service_type_id, std::uint64_t signature,
              std::uint8_t server_node, std::span<const std::uint8_t> payload,
              TxFrames& out) noexcept;

  // Typed: S is a service type of protocol_types.hpp / param.hpp.
  template <class S>
  int request(std::uint64_t now_us, const typename S::Request& req, std::uint8_t server_node,
              TxFrames& out) noexcept {
    Payload p;
    const std::optional<std::size_t> len = encode(req, p);
    if (!len) {
      out.count = 0;
      ++counters_.encode_errors;
      return -1;
    }
    return request(now_us, S::kDataTypeId, S::kSignature, server_node, {p.data(), *len}, out);
  }

  // A received transfer: the event of the call it answers, or nullopt (not a response to this
  // node: ignored; a response to this node that answers no call: counted). RT-safe.
  std::optional<ServiceEvent> on_transfer(const RxTransfer& transfer) noexcept;

  // The next due timeout at now_us, if any: a retry (its frames in `out`) or a call given up.
  // Call it until it returns nullopt. RT-safe.
  std::optional<ServiceEvent> poll(std::uint64_t now_us, TxFrames& out) noexcept;

  // When poll() has something to do next; nullopt when no call is pending. RT-safe.
  std::optional<std::uint64_t> next_deadline_us() const noexcept;

  // Forgets a call (its response, should it come, counts as unexpected). RT-safe.
  bool cancel(int handle) noexcept;

  std::size_t pending() const noexcept;
  bool is_pending(int handle) const noexcept;
  const ServiceClientCounters& counters() const noexcept { return counters_; }
  const ServiceClientConfig& config() const noexcept { return config_; }

 private:
  struct Call {
    bool in_use = false;
    std::uint16_t service_type_id = 0;
    std::uint64_t signature = 0;
    std::uint8_t server_node = 0;
    std::uint8_t attempts = 0;
    std::array<std::uint8_t, kMaxAttempts> transfer_ids{};
    std::uint64_t started_us = 0;
    std::uint64_t deadline_us = 0;
    std::size_t len = 0;
    Payload payload{};
  };
  bool send_attempt(Call& call, std::uint64_t now_us, TxFrames& out) noexcept;

  ServiceClientConfig config_;
  ServiceTransferIdTable tids_;
  std::array<Call, kMaxPending> calls_{};
  ServiceClientCounters counters_;
};

// The response to `request` (a service request transfer): same service type, transfer ID and
// priority, from local_node_id back to the requester. RT-safe.
TxStatus encode_response(const RxTransfer& request, std::uint64_t signature,
                         std::uint8_t local_node_id, std::span<const std::uint8_t> payload,
                         TxFrames& out) noexcept;

enum class ServeStatus : std::int8_t {
  responded = 1,        // the response is in `out`
  declined = 0,         // the handler chose not to answer
  not_a_request = -1,   // a message or a response: not the server's business
  not_addressed = -2,   // a request for another node
  unknown_service = -3,
  bad_request = -4,     // the request payload did not decode
  encode_failed = -5,   // the handler's response could not be encoded or framed
};

struct ServiceServerCounters {
  std::uint64_t requests = 0;  // requests addressed to this node
  std::uint64_t responded = 0;
  std::uint64_t declined = 0;
  // Rejections:
  std::uint64_t unknown_service = 0;
  std::uint64_t bad_request = 0;
  std::uint64_t encode_failed = 0;
};

// A node's service dispatch: typed handlers registered at configuration time; handle() decodes
// the request, calls the handler and frames its response.
class ServiceServer {
 public:
  static constexpr std::size_t kMaxServices = 16;

  // The handler of service S: fill `response` and return true to answer, false to stay silent.
  template <class S>
  using Handler = bool (*)(void* context, const typename S::Request& request,
                           const RxTransfer& transfer, typename S::Response& response) noexcept;

  // Registers the handler of S (replacing an earlier one). Throws std::length_error when
  // kMaxServices are registered. Not RT-safe (configuration).
  template <class S>
  void add(Handler<S> handler, void* context) {
    add_entry(Entry{S::kDataTypeId, S::kSignature, reinterpret_cast<void (*)()>(handler), context,
                    &trampoline<S>});
  }

  // Serves one received transfer addressed to local_node_id. RT-safe.
  ServeStatus handle(const RxTransfer& transfer, std::uint8_t local_node_id,
                     TxFrames& out) noexcept;

  const ServiceServerCounters& counters() const noexcept { return counters_; }

 private:
  using Trampoline = ServeStatus (*)(void (*handler)(), void* context, const RxTransfer& transfer,
                                     Payload& response, std::size_t& len) noexcept;
  struct Entry {
    std::uint16_t service_type_id = 0;
    std::uint64_t signature = 0;
    void (*handler)() = nullptr;
    void* context = nullptr;
    Trampoline trampoline = nullptr;
  };

  template <class S>
  static ServeStatus trampoline(void (*handler)(), void* context, const RxTransfer& transfer,
                                Payload& response, std::size_t& len) noexcept {
    typename S::Request request;
    if (decode(transfer.payload, request) != DecodeStatus::ok) return ServeStatus::bad_request;
    typename S::Response resp{};
    if (!reinterpret_cast<Handler<S>>(handler)(context, request, transfer, resp)) {
      return ServeStatus::declined;
    }
    const std::optional<std::size_t> n = encode(resp, response);
    if (!n) return ServeStatus::encode_failed;
    len = *n;
    return ServeStatus::responded;
  }

  void add_entry(const Entry& entry);

  std::array<Entry, kMaxServices> entries_{};
  std::size_t used_ = 0;
  ServiceServerCounters counters_;
};

const char* to_string(ServeStatus status) noexcept;

}  // namespace adrc::can::dronecan
