#include "can/dronecan/protocol_types.hpp"

#include "can/dronecan/param.hpp"

namespace adrc::can::dronecan {
namespace {

constexpr unsigned kNodeIdBits = 7;

template <class T>
constexpr AcceptedType accepted() noexcept {
  return AcceptedType{T::kSignature, T::kMaxPayload};
}

template <class S>
constexpr AcceptedType accepted_service(TransferKind kind) noexcept {
  return AcceptedType{S::kSignature, kind == TransferKind::service_request
                                         ? S::Request::kMaxPayload
                                         : S::Response::kMaxPayload};
}

}  // namespace

const char* log_level_name(std::uint8_t level) noexcept {
  static constexpr const char* kNames[] = {"DEBUG",  "INFO",   "WARNING", "ERROR",
                                           "LEVEL4", "LEVEL5", "LEVEL6",  "LEVEL7"};
  return kNames[level & 7u];
}

std::optional<std::size_t> encode(const Allocation& msg, Payload& out) noexcept {
  if (msg.node_id > kMaxNodeId) return std::nullopt;
  BitWriter w(out);
  w.write_unsigned(msg.node_id, kNodeIdBits);
  w.write_bool(msg.first_part_of_unique_id);
  if (!write_array(w, msg.unique_id, true)) return std::nullopt;
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, Allocation& out) noexcept {
  out = Allocation{};
  BitReader r(payload);
  out.node_id = static_cast<std::uint8_t>(r.read_unsigned(kNodeIdBits));
  out.first_part_of_unique_id = r.read_bool();
  if (!r.ok()) return DecodeStatus::wrong_length;
  return read_array(r, out.unique_id, true);
}

std::optional<std::size_t> encode(const LogMessage& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(clamp_unsigned(msg.level, 3), 3);
  if (!write_array(w, msg.source, false)) return std::nullopt;
  if (!write_array(w, msg.text, true)) return std::nullopt;
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, LogMessage& out) noexcept {
  out = LogMessage{};
  BitReader r(payload);
  out.level = static_cast<std::uint8_t>(r.read_unsigned(3));
  if (!r.ok()) return DecodeStatus::wrong_length;
  if (const DecodeStatus s = read_array(r, out.source, false); s != DecodeStatus::ok) return s;
  return read_array(r, out.text, true);
}

std::optional<std::size_t> encode(const GetNodeInfo::Request&, Payload&) noexcept {
  return std::size_t{0};
}

DecodeStatus decode(std::span<const std::uint8_t> payload, GetNodeInfo::Request&) noexcept {
  return payload.empty() ? DecodeStatus::ok : DecodeStatus::wrong_length;
}

std::optional<std::size_t> encode(const GetNodeInfo::Response& msg, Payload& out) noexcept {
  BitWriter w(out);
  write_fields(w, msg.status);
  const SoftwareVersion& sw = msg.software_version;
  w.write_unsigned(sw.major, 8);
  w.write_unsigned(sw.minor, 8);
  w.write_unsigned(sw.optional_field_flags, 8);
  w.write_unsigned(sw.vcs_commit, 32);
  w.write_unsigned(sw.image_crc, 64);
  const HardwareVersion& hw = msg.hardware_version;
  w.write_unsigned(hw.major, 8);
  w.write_unsigned(hw.minor, 8);
  w.write_bytes(hw.unique_id);
  if (!write_array(w, hw.certificate_of_authenticity, false)) return std::nullopt;
  if (!write_array(w, msg.name, true)) return std::nullopt;
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, GetNodeInfo::Response& out) noexcept {
  out = GetNodeInfo::Response{};
  if (payload.size() < GetNodeInfo::Response::kMinPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  read_fields(r, out.status);
  SoftwareVersion& sw = out.software_version;
  sw.major = static_cast<std::uint8_t>(r.read_unsigned(8));
  sw.minor = static_cast<std::uint8_t>(r.read_unsigned(8));
  sw.optional_field_flags = static_cast<std::uint8_t>(r.read_unsigned(8));
  sw.vcs_commit = static_cast<std::uint32_t>(r.read_unsigned(32));
  sw.image_crc = r.read_unsigned(64);
  HardwareVersion& hw = out.hardware_version;
  hw.major = static_cast<std::uint8_t>(r.read_unsigned(8));
  hw.minor = static_cast<std::uint8_t>(r.read_unsigned(8));
  r.read_bytes(hw.unique_id);
  const DecodeStatus s = read_array(r, hw.certificate_of_authenticity, false);
  if (s != DecodeStatus::ok) return s;
  return read_array(r, out.name, true);
}

std::optional<std::size_t> encode(const RestartNode::Request& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_unsigned(clamp_unsigned(msg.magic_number, 40), 40);
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, RestartNode::Request& out) noexcept {
  if (payload.size() != RestartNode::Request::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  out.magic_number = r.read_unsigned(40);
  return DecodeStatus::ok;
}

std::optional<std::size_t> encode(const RestartNode::Response& msg, Payload& out) noexcept {
  BitWriter w(out);
  w.write_bool(msg.ok);
  return w.byte_count();
}

DecodeStatus decode(std::span<const std::uint8_t> payload, RestartNode::Response& out) noexcept {
  if (payload.size() != RestartNode::Response::kMaxPayload) return DecodeStatus::wrong_length;
  BitReader r(payload);
  out.ok = r.read_bool();
  return DecodeStatus::ok;
}

std::optional<AcceptedType> accept_node_types(std::uint16_t data_type_id,
                                              TransferKind kind) noexcept {
  if (kind == TransferKind::message) {
    switch (data_type_id) {
      case Allocation::kDataTypeId:
        return accepted<Allocation>();
      case LogMessage::kDataTypeId:
        return accepted<LogMessage>();
      default:
        return accept_bench_messages(data_type_id, kind);
    }
  }
  switch (data_type_id) {
    case GetNodeInfo::kDataTypeId:
      return accepted_service<GetNodeInfo>(kind);
    case RestartNode::kDataTypeId:
      return accepted_service<RestartNode>(kind);
    case GetSet::kDataTypeId:
      return accepted_service<GetSet>(kind);
    case ExecuteOpcode::kDataTypeId:
      return accepted_service<ExecuteOpcode>(kind);
    default:
      return std::nullopt;
  }
}

std::string_view node_type_name(std::uint16_t data_type_id, TransferKind kind) noexcept {
  if (kind == TransferKind::message) {
    switch (data_type_id) {
      case Allocation::kDataTypeId:
        return Allocation::kName;
      case LogMessage::kDataTypeId:
        return LogMessage::kName;
      default:
        return message_name(data_type_id);
    }
  }
  switch (data_type_id) {
    case GetNodeInfo::kDataTypeId:
      return GetNodeInfo::kName;
    case RestartNode::kDataTypeId:
      return RestartNode::kName;
    case GetSet::kDataTypeId:
      return GetSet::kName;
    case ExecuteOpcode::kDataTypeId:
      return ExecuteOpcode::kName;
    default:
      return {};
  }
}

void format_unique_id(const UniqueId& id, char (&out)[33]) noexcept {
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < id.size(); ++i) {
    out[2 * i] = kHex[id[i] >> 4];
    out[2 * i + 1] = kHex[id[i] & 0xF];
  }
  out[32] = '\0';
}

std::string unique_id_text(const UniqueId& id) {
  char buf[33];
  format_unique_id(id, buf);
  return buf;
}

std::optional<UniqueId> parse_unique_id(std::string_view text) noexcept {
  const auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  UniqueId id{};
  std::size_t n = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    if (n > 0 && (text[i] == ':' || text[i] == '-')) {
      ++i;
      continue;
    }
    if (i + 1 >= text.size() || n == id.size()) return std::nullopt;
    const int hi = nibble(text[i]);
    const int lo = nibble(text[i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    id[n++] = static_cast<std::uint8_t>(hi << 4 | lo);
    i += 2;
  }
  if (n != id.size()) return std::nullopt;
  return id;
}

}  // namespace adrc::can::dronecan
