#include "can/dronecan/service.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace adrc::can::dronecan {

ServiceClient::ServiceClient(const ServiceClientConfig& config) : config_(config) {
  if (config.local_node_id == 0 || config.local_node_id > kMaxNodeId) {
    throw std::invalid_argument("ServiceClient: local_node_id = " +
                                std::to_string(config.local_node_id) +
                                " outside [1, 127] (an anonymous node cannot call services)");
  }
  if (config.timeout_us < 1'000 || config.timeout_us > 60'000'000) {
    throw std::invalid_argument("ServiceClient: timeout_us = " + std::to_string(config.timeout_us) +
                                " outside [1000, 60000000]");
  }
  if (config.attempts < 1 || config.attempts > kMaxAttempts) {
    throw std::invalid_argument("ServiceClient: attempts = " + std::to_string(config.attempts) +
                                " outside [1, " + std::to_string(kMaxAttempts) + "]");
  }
  if (config.priority > kMaxPriority) {
    throw std::invalid_argument("ServiceClient: priority = " + std::to_string(config.priority) +
                                " outside [0, 31]");
  }
}

bool ServiceClient::send_attempt(Call& call, std::uint64_t now_us, TxFrames& out) noexcept {
  const int tid = tids_.next(call.service_type_id, TransferKind::service_request,
                             config_.local_node_id, call.server_node);
  if (tid < 0) {
    out.count = 0;
    ++counters_.table_full;
    return false;
  }
  const TxTransfer t{call.service_type_id,         call.signature,       config_.priority,
                     TransferKind::service_request, config_.local_node_id, call.server_node,
                     static_cast<std::uint8_t>(tid)};
  if (encode_transfer(t, {call.payload.data(), call.len}, out) != TxStatus::ok) {
    ++counters_.encode_errors;
    return false;
  }
  call.transfer_ids[call.attempts++] = static_cast<std::uint8_t>(tid);
  call.deadline_us = now_us + config_.timeout_us;
  return true;
}

int ServiceClient::request(std::uint64_t now_us, std::uint16_t service_type_id,
                           std::uint64_t signature, std::uint8_t server_node,
                           std::span<const std::uint8_t> payload, TxFrames& out) noexcept {
  out.count = 0;
  if (server_node == 0 || server_node > kMaxNodeId || service_type_id > 0xFF ||
      payload.size() > kMaxTransferPayload) {
    ++counters_.encode_errors;
    return -1;
  }
  const auto it = std::find_if(calls_.begin(), calls_.end(), [](const Call& c) { return !c.in_use; });
  if (it == calls_.end()) {
    ++counters_.table_full;
    return -1;
  }
  Call& call = *it;
  call = Call{};
  call.service_type_id = service_type_id;
  call.signature = signature;
  call.server_node = server_node;
  call.started_us = now_us;
  call.len = payload.size();
  std::copy(payload.begin(), payload.end(), call.payload.begin());
  if (!send_attempt(call, now_us, out)) return -1;
  call.in_use = true;
  ++counters_.requests;
  return static_cast<int>(it - calls_.begin());
}

std::optional<ServiceEvent> ServiceClient::on_transfer(const RxTransfer& t) noexcept {
  if (t.kind != TransferKind::service_response || t.destination_node != config_.local_node_id) {
    return std::nullopt;
  }
  for (std::size_t i = 0; i < calls_.size(); ++i) {
    Call& c = calls_[i];
    if (!c.in_use || c.service_type_id != t.data_type_id || c.server_node != t.source_node) {
      continue;
    }
    const auto tids_end = c.transfer_ids.begin() + c.attempts;
    if (std::find(c.transfer_ids.begin(), tids_end, t.transfer_id) == tids_end) continue;
    c.in_use = false;
    ++counters_.responses;
    ServiceEvent ev;
    ev.kind = ServiceEvent::Kind::response;
    ev.handle = static_cast<int>(i);
    ev.service_type_id = c.service_type_id;
    ev.server_node = c.server_node;
    ev.attempts = c.attempts;
    ev.elapsed_us = t.timestamp_us > c.started_us ? t.timestamp_us - c.started_us : 0;
    ev.transfer_id = t.transfer_id;
    ev.payload = t.payload;
    return ev;
  }
  ++counters_.unexpected_responses;
  return std::nullopt;
}

std::optional<ServiceEvent> ServiceClient::poll(std::uint64_t now_us, TxFrames& out) noexcept {
  out.count = 0;
  for (std::size_t i = 0; i < calls_.size(); ++i) {
    Call& c = calls_[i];
    if (!c.in_use || now_us < c.deadline_us) continue;
    ServiceEvent ev;
    ev.handle = static_cast<int>(i);
    ev.service_type_id = c.service_type_id;
    ev.server_node = c.server_node;
    ev.elapsed_us = now_us - c.started_us;
    if (c.attempts < config_.attempts && send_attempt(c, now_us, out)) {
      ++counters_.retries;
      ev.kind = ServiceEvent::Kind::retransmitted;
    } else {
      c.in_use = false;
      ++counters_.timeouts;
      ev.kind = ServiceEvent::Kind::timed_out;
    }
    ev.attempts = c.attempts;
    return ev;
  }
  return std::nullopt;
}

std::optional<std::uint64_t> ServiceClient::next_deadline_us() const noexcept {
  std::optional<std::uint64_t> next;
  for (const Call& c : calls_) {
    if (c.in_use && (!next || c.deadline_us < *next)) next = c.deadline_us;
  }
  return next;
}

bool ServiceClient::cancel(int handle) noexcept {
  if (!is_pending(handle)) return false;
  calls_[static_cast<std::size_t>(handle)].in_use = false;
  ++counters_.cancelled;
  return true;
}

bool ServiceClient::is_pending(int handle) const noexcept {
  return handle >= 0 && static_cast<std::size_t>(handle) < calls_.size() &&
         calls_[static_cast<std::size_t>(handle)].in_use;
}

std::size_t ServiceClient::pending() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(calls_.begin(), calls_.end(), [](const Call& c) { return c.in_use; }));
}

TxStatus encode_response(const RxTransfer& request, std::uint64_t signature,
                         std::uint8_t local_node_id, std::span<const std::uint8_t> payload,
                         TxFrames& out) noexcept {
  out.count = 0;
  if (request.kind != TransferKind::service_request) return TxStatus::invalid_data_type_id;
  const TxTransfer t{request.data_type_id, signature,          request.priority,
                     TransferKind::service_response, local_node_id, request.source_node,
                     request.transfer_id};
  return encode_transfer(t, payload, out);
}

void ServiceServer::add_entry(const Entry& entry) {
  for (std::size_t i = 0; i < used_; ++i) {
    if (entries_[i].service_type_id == entry.service_type_id) {
      entries_[i] = entry;
      return;
    }
  }
  if (used_ == entries_.size()) {
    throw std::length_error("ServiceServer: more than " + std::to_string(kMaxServices) +
                            " services");
  }
  entries_[used_++] = entry;
}

ServeStatus ServiceServer::handle(const RxTransfer& t, std::uint8_t local_node_id,
                                  TxFrames& out) noexcept {
  out.count = 0;
  if (t.kind != TransferKind::service_request) return ServeStatus::not_a_request;
  if (local_node_id == 0 || t.destination_node != local_node_id) {
    return ServeStatus::not_addressed;
  }
  ++counters_.requests;
  const Entry* entry = nullptr;
  for (std::size_t i = 0; i < used_; ++i) {
    if (entries_[i].service_type_id == t.data_type_id) entry = &entries_[i];
  }
  if (entry == nullptr) {
    ++counters_.unknown_service;
    return ServeStatus::unknown_service;
  }
  Payload response;
  std::size_t len = 0;
  const ServeStatus s = entry->trampoline(entry->handler, entry->context, t, response, len);
  switch (s) {
    case ServeStatus::responded:
      break;
    case ServeStatus::declined:
      ++counters_.declined;
      return s;
    case ServeStatus::bad_request:
      ++counters_.bad_request;
      return s;
    default:
      ++counters_.encode_failed;
      return ServeStatus::encode_failed;
  }
  if (encode_response(t, entry->signature, local_node_id, {response.data(), len}, out) !=
      TxStatus::ok) {
    ++counters_.encode_failed;
    return ServeStatus::encode_failed;
  }
  ++counters_.responded;
  return ServeStatus::responded;
}

const char* to_string(ServeStatus status) noexcept {
  switch (status) {
    case ServeStatus::responded:
      return "responded";
    case ServeStatus::declined:
      return "declined";
    case ServeStatus::not_a_request:
      return "not_a_request";
    case ServeStatus::not_addressed:
      return "not_addressed";
    case ServeStatus::unknown_service:
      return "unknown_service";
    case ServeStatus::bad_request:
      return "bad_request";
    case ServeStatus::encode_failed:
      return "encode_failed";
  }
  return "unknown";
}

}  // namespace adrc::can::dronecan
