#include "can/dronecan/reassembler.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "can/dronecan/crc.hpp"
#include "common/config_error.hpp"

namespace adrc::can::dronecan {

std::uint64_t RxCounters::rejected_frames() const noexcept {
  std::uint64_t sum = 0;
  visit_rejections(*this, [&sum](const char*, std::uint64_t n) noexcept { sum += n; });
  return sum;
}

Reassembler::Reassembler(const ReassemblerConfig& config) : config_(config) {
  if (config.accept == nullptr) {
    throw ConfigError({"Reassembler", "accept", -1, "", "", "", "must not be null"});
  }
  require_range("Reassembler", "timeout_us", static_cast<std::int64_t>(config.timeout_us), 1'000,
                60'000'000);
  require_range("Reassembler", "local_node_id", std::int64_t{config.local_node_id}, 0, kMaxNodeId);
}

RxStatus Reassembler::reject(RxStatus status) noexcept {
  switch (status) {
    case RxStatus::not_extended:
      ++counters_.not_extended;
      break;
    case RxStatus::fd_frame:
      ++counters_.fd_frame;
      break;
    case RxStatus::empty_frame:
      ++counters_.empty_frame;
      break;
    case RxStatus::not_addressed:
      ++counters_.not_addressed;
      break;
    case RxStatus::unaccepted_type:
      ++counters_.unaccepted_type;
      break;
    case RxStatus::anonymous_multi_frame:
      ++counters_.anonymous_multi_frame;
      break;
    case RxStatus::missed_start:
      ++counters_.missed_start;
      break;
    case RxStatus::wrong_toggle:
      ++counters_.wrong_toggle;
      break;
    case RxStatus::unexpected_transfer_id:
      ++counters_.unexpected_transfer_id;
      break;
    case RxStatus::short_first_frame:
      ++counters_.short_first_frame;
      break;
    case RxStatus::payload_overflow:
      ++counters_.payload_overflow;
      break;
    case RxStatus::bad_crc:
      ++counters_.bad_crc;
      break;
    case RxStatus::sessions_full:
      ++counters_.sessions_full;
      break;
    case RxStatus::anonymous_service:
      ++counters_.anonymous_service;
      break;
    case RxStatus::discarded:
      ++counters_.discarded;
      break;
    case RxStatus::complete:
    case RxStatus::in_progress:
      break;
  }
  return status;
}

bool Reassembler::stale(const Session& s, std::uint64_t now_us) const noexcept {
  return now_us > s.last_timestamp_us && now_us - s.last_timestamp_us > config_.timeout_us;
}

Reassembler::Session* Reassembler::find(const CanId& id) noexcept {
  for (Session& s : sessions_) {
    if (s.in_use && s.data_type_id == id.data_type_id && s.kind == id.kind &&
        s.source_node == id.source_node && s.destination_node == id.destination_node) {
      return &s;
    }
  }
  return nullptr;
}

Reassembler::Session* Reassembler::allocate(std::uint64_t now_us) noexcept {
  for (Session& s : sessions_) {
    if (!s.in_use) return &s;
  }
  expire(now_us);
  for (Session& s : sessions_) {
    if (!s.in_use) return &s;
  }
  return nullptr;
}

Reassembler::Session& Reassembler::open(Session& s, const CanId& id, std::uint8_t transfer_id,
                                        std::uint64_t timestamp_us) noexcept {
  s.in_use = true;
  s.failed = false;
  s.kind = id.kind;
  s.data_type_id = id.data_type_id;
  s.source_node = id.source_node;
  s.destination_node = id.destination_node;
  s.priority = id.priority;
  s.transfer_id = transfer_id;
  s.next_toggle = false;
  s.expected_crc = 0;
  s.signature = 0;
  s.max_payload = 0;
  s.first_timestamp_us = timestamp_us;
  s.last_timestamp_us = timestamp_us;
  s.len = 0;
  return s;
}

void Reassembler::expire(std::uint64_t now_us) noexcept {
  for (Session& s : sessions_) {
    if (s.in_use && stale(s, now_us)) {
      s.in_use = false;
      // A transfer already rejected was counted then.
      if (!s.failed) ++counters_.timeout;
    }
  }
}

bool Reassembler::set_local_node_id(std::uint8_t node_id) noexcept {
  if (node_id > kMaxNodeId) return false;
  config_.local_node_id = node_id;
  return true;
}

std::size_t Reassembler::sessions_in_use() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(sessions_.begin(), sessions_.end(), [](const Session& s) { return s.in_use; }));
}

RxStatus Reassembler::accept(const Frame& frame, std::uint64_t timestamp_us,
                             RxTransfer& out) noexcept {
  ++counters_.frames;
  if (!frame.extended || frame.rtr) return reject(RxStatus::not_extended);
  if (frame.fd) return reject(RxStatus::fd_frame);
  if (frame.len == 0 || frame.len > kClassicMaxLen) return reject(RxStatus::empty_frame);

  const CanId id = parse_can_id(frame.id);
  if (id.kind != TransferKind::message && id.source_node == 0) {
    return reject(RxStatus::anonymous_service);
  }
  if (id.kind != TransferKind::message && config_.local_node_id != 0 &&
      id.destination_node != config_.local_node_id) {
    return reject(RxStatus::not_addressed);
  }
  const std::optional<AcceptedType> type = config_.accept(id.data_type_id, id.kind);
  if (!type) return reject(RxStatus::unaccepted_type);
  const std::size_t max_payload = std::min(type->max_payload, kMaxTransferPayload);

  const Tail tail = parse_tail(frame.data[frame.len - 1]);
  const std::size_t data_len = frame.len - 1u;
  const std::uint8_t* data = frame.data.data();

  Session* session = find(id);
  if (session != nullptr && stale(*session, timestamp_us)) {
    session->in_use = false;
    if (!session->failed) ++counters_.timeout;
    session = nullptr;
  }

  if (tail.start) {
    if (tail.toggle) return reject(RxStatus::wrong_toggle);
    if (session != nullptr) {
      // The sender started anew: its previous transfer lost its end.
      if (!session->failed) ++counters_.incomplete;
      session->in_use = false;
    }
    if (tail.end) {  // single frame
      if (data_len > max_payload) return reject(RxStatus::payload_overflow);
      std::copy_n(data, data_len, single_.begin());
      out = RxTransfer{timestamp_us,
                       id.data_type_id,
                       id.kind,
                       id.priority,
                       id.source_node,
                       id.destination_node,
                       tail.transfer_id,
                       id.anonymous,
                       std::span<const std::uint8_t>(single_.data(), data_len)};
      ++counters_.transfers;
      ++counters_.single_frame_transfers;
      return RxStatus::complete;
    }
    if (id.anonymous) return reject(RxStatus::anonymous_multi_frame);
    if (data_len < 3) return reject(RxStatus::short_first_frame);
    if (data_len - 2 > max_payload) return reject(RxStatus::payload_overflow);
    session = allocate(timestamp_us);
    if (session == nullptr) return reject(RxStatus::sessions_full);
    Session& s = open(*session, id, tail.transfer_id, timestamp_us);
    s.next_toggle = true;
    s.expected_crc = static_cast<std::uint16_t>(data[0] | (data[1] << 8));
    s.signature = type->signature;
    s.max_payload = max_payload;
    s.len = data_len - 2;
    std::copy_n(data + 2, s.len, s.payload.begin());
    return RxStatus::in_progress;
  }

  // Continuation frame.
  if (session == nullptr) {
    // Its first frame was lost. Remember the transfer as failed so that its remaining frames
    // are discarded rather than counted again (when a session is free).
    if (!tail.end) {
      Session* f = allocate(timestamp_us);
      if (f != nullptr) open(*f, id, tail.transfer_id, timestamp_us).failed = true;
    }
    return reject(RxStatus::missed_start);
  }
  Session& s = *session;
  if (tail.transfer_id != s.transfer_id) return reject(RxStatus::unexpected_transfer_id);
  s.last_timestamp_us = std::max(s.last_timestamp_us, timestamp_us);
  if (s.failed) {
    if (tail.end) s.in_use = false;
    return reject(RxStatus::discarded);
  }
  auto fail = [&](RxStatus status) {
    s.failed = true;
    if (tail.end) s.in_use = false;
    return reject(status);
  };
  if (tail.toggle != s.next_toggle) return fail(RxStatus::wrong_toggle);
  if (s.len + data_len > s.max_payload) return fail(RxStatus::payload_overflow);
  std::copy_n(data, data_len, s.payload.begin() + static_cast<std::ptrdiff_t>(s.len));
  s.len += data_len;
  s.next_toggle = !s.next_toggle;
  if (!tail.end) return RxStatus::in_progress;

  s.in_use = false;
  const std::span<const std::uint8_t> payload(s.payload.data(), s.len);
  if (transfer_crc(s.signature, payload) != s.expected_crc) return reject(RxStatus::bad_crc);
  out = RxTransfer{s.first_timestamp_us, s.data_type_id, s.kind, s.priority, s.source_node,
                   s.destination_node,   s.transfer_id,  false,  payload};
  ++counters_.transfers;
  ++counters_.multi_frame_transfers;
  return RxStatus::complete;
}

const char* to_string(RxStatus status) noexcept {
  switch (status) {
    case RxStatus::complete:
      return "complete";
    case RxStatus::in_progress:
      return "in_progress";
    case RxStatus::discarded:
      return "discarded";
    case RxStatus::not_extended:
      return "not_extended";
    case RxStatus::fd_frame:
      return "fd_frame";
    case RxStatus::empty_frame:
      return "empty_frame";
    case RxStatus::not_addressed:
      return "not_addressed";
    case RxStatus::unaccepted_type:
      return "unaccepted_type";
    case RxStatus::anonymous_multi_frame:
      return "anonymous_multi_frame";
    case RxStatus::missed_start:
      return "missed_start";
    case RxStatus::wrong_toggle:
      return "wrong_toggle";
    case RxStatus::unexpected_transfer_id:
      return "unexpected_transfer_id";
    case RxStatus::short_first_frame:
      return "short_first_frame";
    case RxStatus::payload_overflow:
      return "payload_overflow";
    case RxStatus::bad_crc:
      return "bad_crc";
    case RxStatus::sessions_full:
      return "sessions_full";
    case RxStatus::anonymous_service:
      return "anonymous_service";
  }
  return "unknown";
}

}  // namespace adrc::can::dronecan
