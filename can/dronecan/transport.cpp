#include "can/dronecan/transport.hpp"

#include <algorithm>

#include "can/dronecan/crc.hpp"

namespace adrc::can::dronecan {

std::uint32_t compose_message_id(std::uint8_t priority, std::uint16_t data_type_id,
                                 std::uint8_t source_node) noexcept {
  return (std::uint32_t{priority} & 0x1Fu) << 24 | std::uint32_t{data_type_id} << 8 |
         (std::uint32_t{source_node} & 0x7Fu);
}

std::uint32_t compose_anonymous_message_id(std::uint8_t priority, std::uint16_t discriminator,
                                           std::uint16_t data_type_id) noexcept {
  return (std::uint32_t{priority} & 0x1Fu) << 24 | (std::uint32_t{discriminator} & 0x3FFFu) << 10 |
         (std::uint32_t{data_type_id} & 0x3u) << 8;
}

std::uint32_t compose_service_id(std::uint8_t priority, std::uint8_t service_type_id, bool request,
                                 std::uint8_t destination_node, std::uint8_t source_node) noexcept {
  return (std::uint32_t{priority} & 0x1Fu) << 24 | std::uint32_t{service_type_id} << 16 |
         (request ? 1u : 0u) << 15 | (std::uint32_t{destination_node} & 0x7Fu) << 8 | 0x80u |
         (std::uint32_t{source_node} & 0x7Fu);
}

std::uint32_t compose_can_id(const CanId& id) noexcept {
  if (id.kind != TransferKind::message) {
    return compose_service_id(id.priority, static_cast<std::uint8_t>(id.data_type_id),
                              id.kind == TransferKind::service_request, id.destination_node,
                              id.source_node);
  }
  if (id.anonymous) {
    return compose_anonymous_message_id(id.priority, id.discriminator, id.data_type_id);
  }
  return compose_message_id(id.priority, id.data_type_id, id.source_node);
}

CanId parse_can_id(std::uint32_t raw) noexcept {
  CanId id;
  id.priority = static_cast<std::uint8_t>((raw >> 24) & 0x1Fu);
  id.source_node = static_cast<std::uint8_t>(raw & 0x7Fu);
  if ((raw & 0x80u) != 0) {
    id.kind = (raw & 0x8000u) != 0 ? TransferKind::service_request : TransferKind::service_response;
    id.data_type_id = static_cast<std::uint16_t>((raw >> 16) & 0xFFu);
    id.destination_node = static_cast<std::uint8_t>((raw >> 8) & 0x7Fu);
    return id;
  }
  id.kind = TransferKind::message;
  if (id.source_node == 0) {
    id.anonymous = true;
    id.discriminator = static_cast<std::uint16_t>((raw >> 10) & 0x3FFFu);
    id.data_type_id = static_cast<std::uint16_t>((raw >> 8) & 0x3u);
  } else {
    id.data_type_id = static_cast<std::uint16_t>((raw >> 8) & 0xFFFFu);
  }
  return id;
}

TxStatus encode_transfer(const TxTransfer& t, std::span<const std::uint8_t> payload,
                         TxFrames& out) noexcept {
  out.count = 0;
  if (t.priority > kMaxPriority) return TxStatus::invalid_priority;
  if (t.source_node == 0 || t.source_node > kMaxNodeId) return TxStatus::invalid_node_id;
  const bool service = t.kind != TransferKind::message;
  if (service && (t.destination_node == 0 || t.destination_node > kMaxNodeId)) {
    return TxStatus::invalid_node_id;
  }
  if (service && t.data_type_id > 0xFFu) return TxStatus::invalid_data_type_id;
  if (t.transfer_id >= kTransferIdModulo) return TxStatus::invalid_transfer_id;
  if (payload.size() > kMaxTransferPayload) return TxStatus::payload_too_long;

  const std::uint32_t id =
      service ? compose_service_id(t.priority, static_cast<std::uint8_t>(t.data_type_id),
                                   t.kind == TransferKind::service_request, t.destination_node,
                                   t.source_node)
              : compose_message_id(t.priority, t.data_type_id, t.source_node);

  auto start_frame = [&](Frame& f) {
    f = Frame{};
    f.id = id;
    f.extended = true;
  };

  if (payload.size() <= kSingleFramePayload) {
    Frame& f = out.frames[0];
    start_frame(f);
    std::copy(payload.begin(), payload.end(), f.data.begin());
    f.data[payload.size()] = make_tail({true, true, false, t.transfer_id});
    f.len = static_cast<std::uint8_t>(payload.size() + 1);
    out.count = 1;
    return TxStatus::ok;
  }

  const std::uint16_t crc = transfer_crc(t.signature, payload);
  std::size_t offset = 0;
  bool toggle = false;
  while (offset < payload.size()) {
    Frame& f = out.frames[out.count];
    start_frame(f);
    std::size_t pos = 0;
    if (out.count == 0) {
      f.data[pos++] = static_cast<std::uint8_t>(crc & 0xFFu);
      f.data[pos++] = static_cast<std::uint8_t>(crc >> 8);
    }
    const std::size_t n = std::min(kClassicMaxLen - 1 - pos, payload.size() - offset);
    std::copy_n(payload.begin() + static_cast<std::ptrdiff_t>(offset), n, f.data.begin() + pos);
    pos += n;
    offset += n;
    f.data[pos++] = make_tail({out.count == 0, offset == payload.size(), toggle, t.transfer_id});
    f.len = static_cast<std::uint8_t>(pos);
    toggle = !toggle;
    ++out.count;
  }
  return TxStatus::ok;
}

std::uint16_t anonymous_discriminator(std::span<const std::uint8_t> payload) noexcept {
  return static_cast<std::uint16_t>((crc16_ccitt_false(payload) >> 1) & 0x3FFFu);
}

TxStatus encode_anonymous_transfer(std::uint16_t data_type_id, std::uint8_t priority,
                                   std::uint16_t discriminator, std::uint8_t transfer_id,
                                   std::span<const std::uint8_t> payload, Frame& out) noexcept {
  if (priority > kMaxPriority) return TxStatus::invalid_priority;
  if (data_type_id > 0x3u) return TxStatus::invalid_data_type_id;
  if (discriminator > 0x3FFFu) return TxStatus::invalid_discriminator;
  if (transfer_id >= kTransferIdModulo) return TxStatus::invalid_transfer_id;
  if (payload.size() > kSingleFramePayload) return TxStatus::payload_too_long;
  out = Frame{};
  out.id = compose_anonymous_message_id(priority, discriminator, data_type_id);
  out.extended = true;
  std::copy(payload.begin(), payload.end(), out.data.begin());
  out.data[payload.size()] = make_tail({true, true, false, transfer_id});
  out.len = static_cast<std::uint8_t>(payload.size() + 1);
  return TxStatus::ok;
}

const char* to_string(TxStatus status) noexcept {
  switch (status) {
    case TxStatus::ok:
      return "ok";
    case TxStatus::invalid_priority:
      return "invalid priority (allowed 0..31)";
    case TxStatus::invalid_node_id:
      return "invalid node ID (allowed 1..127)";
    case TxStatus::invalid_data_type_id:
      return "invalid data type ID";
    case TxStatus::invalid_transfer_id:
      return "invalid transfer ID (allowed 0..31)";
    case TxStatus::payload_too_long:
      return "payload too long";
    case TxStatus::invalid_discriminator:
      return "invalid anonymous discriminator (allowed 0..0x3FFF)";
  }
  return "unknown";
}

}  // namespace adrc::can::dronecan
