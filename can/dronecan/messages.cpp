#include "can/dronecan/messages.hpp"

#include <algorithm>

#include "can/dronecan/bit_codec.hpp"

namespace adrc::can::dronecan {
namespace {

constexpr unsigned kCmdBits = 14;

template <class M>
constexpr AcceptedType accepted() noexcept {
  return AcceptedType{M::kSignature, M::kMaxPayload};
}

}  // namespace

std::optional<std::size_t> encode(const RawCommand& msg, Payload& out) noexcept {
  if (msg.count > RawCommand::kMaxCmd) return std::nullopt;
  BitWriter w(out);
  for (std::size_t i = 0; i < msg.count; ++i) {
    w.write_signed(std::clamp(msg.cmd[i], RawCommand::kCmdMin, RawCommand::kCmdMax), kCmdBits);
  }
  return w.byte_count();
}

std::optional<std::size_t> encode(const EscStatus& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(msg.error_count, 32);
  w.write_float16(msg.voltage);
  w.write_float16(msg.current);
  w.write_float16(msg.temperature);
  w.write_signed(clamp_signed(msg.rpm, 18), 18);
  w.write_unsigned(clamp_unsigned(msg.power_rating_pct, 7), 7);
  w.write_unsigned(clamp_unsigned(msg.esc_index, 5), 5);
  return w.byte_count();
}

void write_fields(BitWriter& w, const NodeStatus& msg) noexcept {
  w.write_unsigned(msg.uptime_sec, 32);
  w.write_unsigned(clamp_unsigned(msg.health, 2), 2);
  w.write_unsigned(clamp_unsigned(msg.mode, 3), 3);
  w.write_unsigned(clamp_unsigned(msg.sub_mode, 3), 3);
  w.write_unsigned(msg.vendor_specific_status_code, 16);
}

void read_fields(BitReader& r, NodeStatus& out) noexcept {
  out.uptime_sec = static_cast<std::uint32_t>(r.read_unsigned(32));
  out.health = static_cast<std::uint8_t>(r.read_unsigned(2));
  out.mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  out.sub_mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  out.vendor_specific_status_code = static_cast<std::uint16_t>(r.read_unsigned(16));
}

std::optional<std::size_t> encode(const NodeStatus& msg, Payload& out) noexcept {
  BitWriter w(out);
  write_fields(w, msg);
  return w.byte_count();
}

std::optional<std::size_t> encode(const ArmingStatus& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(msg.status, 8);
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, RawCommand& out) noexcept {
  // Tail array: the element count is what fits; fewer than 8 bits may be left as padding.
  const std::size_t count = payload.size() * 8 / kCmdBits;
  if (count > RawCommand::kMaxCmd || (count * kCmdBits + 7) / 8 != payload.size()) {
    return DecodeStatus::wrong_length;
  }
  BitReader r(payload);
  out = RawCommand{};
  out.count = static_cast<std::uint8_t>(count);
  for (std::size_t i = 0; i < count; ++i) {
    out.cmd[i] = static_cast<std::int32_t>(r.read_signed(kCmdBits));
  }
  return DecodeStatus::ok;
}

DecodeStatus decode(std::span<const std::uint8_t> payload, EscStatus& out) noexcept {
  if (payload.size() != EscStatus::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  out.error_count = static_cast<std::uint32_t>(r.read_unsigned(32));
  out.voltage = r.read_float16();
  out.current = r.read_float16();
  out.temperature = r.read_float16();
  out.rpm = static_cast<std::int32_t>(r.read_signed(18));
  out.power_rating_pct = static_cast<std::uint8_t>(r.read_unsigned(7));
  out.esc_index = static_cast<std::uint8_t>(r.read_unsigned(5));
  return DecodeStatus::ok;
}

DecodeStatus decode(std::span<const std::uint8_t> payload, NodeStatus& out) noexcept {
  if (payload.size() != NodeStatus::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  read_fields(r, out);
  return DecodeStatus::ok;
}

DecodeStatus decode(std::span<const std::uint8_t> payload, ArmingStatus& out) noexcept {
  if (payload.size() != ArmingStatus::kMaxPayload) return DecodeStatus::wrong_length;
  out.status = payload[0];
  return DecodeStatus::ok;
}

namespace {
template <class M>
DecodeStatus decode_as(std::span<const std::uint8_t> payload, Message& out) noexcept {
  M msg;
  const DecodeStatus status = decode(payload, msg);
  if (status == DecodeStatus::ok) out = msg;
  return status;
}
}  // namespace

DecodeStatus decode_transfer(const RxTransfer& t, Message& out) noexcept {
  if (t.kind != TransferKind::message || t.anonymous) return DecodeStatus::unknown_type;
  switch (t.data_type_id) {
    case RawCommand::kDataTypeId:
      return decode_as<RawCommand>(t.payload, out);
    case EscStatus::kDataTypeId:
      return decode_as<EscStatus>(t.payload, out);
    case NodeStatus::kDataTypeId:
      return decode_as<NodeStatus>(t.payload, out);
    case ArmingStatus::kDataTypeId:
      return decode_as<ArmingStatus>(t.payload, out);
    default:
      return DecodeStatus::unknown_type;
  }
}

std::optional<AcceptedType> accept_bench_messages(std::uint16_t data_type_id,
                                                  TransferKind kind) noexcept {
  if (kind != TransferKind::message) return std::nullopt;
  switch (data_type_id) {
    case RawCommand::kDataTypeId:
      return accepted<RawCommand>();
    case EscStatus::kDataTypeId:
      return accepted<EscStatus>();
    case NodeStatus::kDataTypeId:
      return accepted<NodeStatus>();
    case ArmingStatus::kDataTypeId:
      return accepted<ArmingStatus>();
    default:
      return std::nullopt;
  }
}

const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::ok:
      return "ok";
    case DecodeStatus::wrong_length:
      return "wrong_length";
    case DecodeStatus::unknown_type:
      return "unknown_type";
    case DecodeStatus::bad_union_tag:
      return "bad_union_tag";
    case DecodeStatus::array_too_long:
      return "array_too_long";
  }
  return "unknown";
}

std::string_view message_name(std::uint16_t data_type_id) noexcept {
  switch (data_type_id) {
    case RawCommand::kDataTypeId:
      return RawCommand::kName;
    case EscStatus::kDataTypeId:
      return EscStatus::kName;
    case NodeStatus::kDataTypeId:
      return NodeStatus::kName;
    case ArmingStatus::kDataTypeId:
      return ArmingStatus::kName;
    default:
      return {};
  }
}

}  // namespace adrc::can::dronecan
