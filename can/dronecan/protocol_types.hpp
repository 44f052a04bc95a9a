// The uavcan.protocol types a bench needs to bring real nodes up: node-ID allocation, discovery,
// restart and log messages, with their DSDL serialization (bit_codec.hpp, dsdl.hpp). The
// parameter services are in param.hpp.
//
//   type                                        kind     ID     signature           payload [B]
//   uavcan.protocol.dynamic_node_id.Allocation  message      1  0x0B2A812620A11D40  1..17
//       uint7 node_id, bool first_part_of_unique_id, uint8[<=16] unique_id (tail array)
//   uavcan.protocol.debug.LogMessage            message  16383  0xD654A48E0C049D75  1..122
//       LogLevel level (uint3), uint8[<=31] source (5-bit prefix), uint8[<=90] text (tail)
//   uavcan.protocol.GetNodeInfo                 service      1  0xEE468A8121C46A9E  0 / 41..376
//       (empty) --- NodeStatus status, SoftwareVersion software_version,
//       HardwareVersion hardware_version, uint8[<=80] name (tail)
//   uavcan.protocol.RestartNode                 service      5  0x569E05394A3017F0  5 / 1
//       uint40 magic_number --- bool ok
//
// SoftwareVersion: uint8 major, uint8 minor, uint8 optional_field_flags (1: vcs_commit valid,
// 2: image_crc valid), uint32 vcs_commit, uint64 image_crc (always on the wire: the flags only
// say which of them mean something). HardwareVersion: uint8 major, uint8 minor,
// uint8[16] unique_id, uint8[<=255] certificate_of_authenticity (8-bit length prefix: nested,
// so never tail-optimised).
//
// Encoders return the payload size, or nullopt when a field cannot be represented (a node ID
// above 127, an array longer than its capacity); integers that are quantities are clamped.
// Decoders check the payload length (fixed parts complete, nothing after the last field) and
// every length prefix. All functions are noexcept, allocation free and real-time safe,
// O(payload size).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "can/dronecan/dsdl.hpp"
#include "can/dronecan/messages.hpp"
#include "can/dronecan/reassembler.hpp"

namespace adrc::can::dronecan {

inline constexpr std::size_t kUniqueIdLength = 16;
using UniqueId = std::array<std::uint8_t, kUniqueIdLength>;

struct Allocation {
  static constexpr std::uint16_t kDataTypeId = 1;
  static constexpr std::uint64_t kSignature = 0x0B2A812620A11D40ULL;
  static constexpr std::string_view kName = "uavcan.protocol.dynamic_node_id.Allocation";
  static constexpr std::size_t kMaxPayload = 1 + kUniqueIdLength;  // 17: three frames
  // Constants of the DSDL definition.
  static constexpr std::uint32_t kMinRequestPeriodMs = 600;
  static constexpr std::uint32_t kMaxRequestPeriodMs = 1000;
  static constexpr std::uint32_t kMinFollowupDelayMs = 0;
  static constexpr std::uint32_t kMaxFollowupDelayMs = 400;
  static constexpr std::uint32_t kFollowupTimeoutMs = 500;
  static constexpr std::size_t kMaxUniqueIdInRequest = 6;  // keeps every request one frame
  static constexpr std::uint8_t kAnyNodeId = 0;

  // Anonymous (request): the preferred node ID, 0 for none. From the allocator: the allocated
  // ID, 0 while the exchange is still going on.
  std::uint8_t node_id = 0;
  bool first_part_of_unique_id = false;  // requests only: this is the first stage
  ByteString<kUniqueIdLength> unique_id;
};

struct LogMessage {
  static constexpr std::uint16_t kDataTypeId = 16383;
  static constexpr std::uint64_t kSignature = 0xD654A48E0C049D75ULL;
  static constexpr std::string_view kName = "uavcan.protocol.debug.LogMessage";
  static constexpr std::size_t kMaxPayload = 122;  // 3 + 5 + 31 * 8 + 90 * 8 bits
  enum Level : std::uint8_t { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

  std::uint8_t level = kDebug;  // uint3: clamped to 0..7
  ByteString<31> source;
  ByteString<90> text;
};

// "DEBUG", "INFO", "WARNING", "ERROR", or "LEVEL4".."LEVEL7". Pure, RT-safe.
const char* log_level_name(std::uint8_t level) noexcept;

struct SoftwareVersion {
  static constexpr std::uint8_t kFlagVcsCommit = 1;
  static constexpr std::uint8_t kFlagImageCrc = 2;
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t optional_field_flags = 0;
  std::uint32_t vcs_commit = 0;
  std::uint64_t image_crc = 0;
};

struct HardwareVersion {
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  UniqueId unique_id{};
  ByteString<255> certificate_of_authenticity;
};

struct GetNodeInfo {
  static constexpr std::uint16_t kDataTypeId = 1;
  static constexpr std::uint64_t kSignature = 0xEE468A8121C46A9EULL;
  static constexpr std::string_view kName = "uavcan.protocol.GetNodeInfo";

  struct Request {
    static constexpr std::size_t kMaxPayload = 0;
  };
  struct Response {
    static constexpr std::size_t kMinPayload = 41;   // no certificate, no name
    static constexpr std::size_t kMaxPayload = 376;  // 3008 bits
    NodeStatus status;
    SoftwareVersion software_version;
    HardwareVersion hardware_version;
    ByteString<80> name;
  };
};

struct RestartNode {
  static constexpr std::uint16_t kDataTypeId = 5;
  static constexpr std::uint64_t kSignature = 0x569E05394A3017F0ULL;
  static constexpr std::string_view kName = "uavcan.protocol.RestartNode";
  static constexpr std::uint64_t kMagicNumber = 0xACCE551B1EULL;  // uint40

  struct Request {
    static constexpr std::size_t kMaxPayload = 5;
    std::uint64_t magic_number = kMagicNumber;  // clamped to uint40
  };
  struct Response {
    static constexpr std::size_t kMaxPayload = 1;
    bool ok = false;
  };
};

std::optional<std::size_t> encode(const Allocation& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const LogMessage& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const GetNodeInfo::Request& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const GetNodeInfo::Response& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const RestartNode::Request& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const RestartNode::Response& msg, Payload& out) noexcept;

DecodeStatus decode(std::span<const std::uint8_t> payload, Allocation& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, LogMessage& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, GetNodeInfo::Request& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, GetNodeInfo::Response& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, RestartNode::Request& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, RestartNode::Response& out) noexcept;

// Accept function for a node or tool that speaks the types above, param.hpp's services and the
// bench's messages (messages.hpp): requests and responses of the four services, Allocation
// (anonymous or not), LogMessage, NodeStatus, RawCommand, ESC Status, ArmingStatus.
std::optional<AcceptedType> accept_node_types(std::uint16_t data_type_id,
                                              TransferKind kind) noexcept;

// Full DSDL name of a message or service type known to accept_node_types, or empty.
std::string_view node_type_name(std::uint16_t data_type_id, TransferKind kind) noexcept;

// The unique ID as 32 lowercase hex digits (into `out`, 33 bytes with the terminator).
void format_unique_id(const UniqueId& id, char (&out)[33]) noexcept;
// The same as a string, for logs, tables and JSON. Not RT-safe (allocates).
std::string unique_id_text(const UniqueId& id);
// Parses 32 hex digits (case-insensitive, optional ':' or '-' between bytes). Pure.
std::optional<UniqueId> parse_unique_id(std::string_view text) noexcept;

}  // namespace adrc::can::dronecan
