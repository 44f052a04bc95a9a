// The DroneCAN messages the bench uses, with their DSDL serialization (see bit_codec.hpp).
//
//   uavcan.equipment.esc.RawCommand      1030  int14[<=20] cmd (tail array: no length prefix)
//   uavcan.equipment.esc.Status          1034  uint32 error_count, float16 voltage [V],
//                                              float16 current [A], float16 temperature [K],
//                                              int18 rpm, uint7 power_rating_pct, uint5 esc_index
//   uavcan.protocol.NodeStatus            341  uint32 uptime_sec, uint2 health, uint3 mode,
//                                              uint3 sub_mode, uint16 vendor_specific_status_code
//   uavcan.equipment.safety.ArmingStatus 1100  uint8 status
//
// Encoders clamp every integer to its DSDL range (an out-of-range value would wrap otherwise)
// and convert floats to float16 with saturation (float16.hpp). Decoders check the payload
// length: exactly the fixed size, or for RawCommand a whole number of int14 up to 20 (the
// padding bits of the last byte are ignored). float16 fields may decode to inf or NaN: DSDL
// allows them; the consumer decides.
//
// All encode/decode functions are noexcept, allocation free, real-time safe, O(payload size).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <variant>

#include "can/dronecan/dsdl.hpp"
#include "can/dronecan/reassembler.hpp"
#include "can/dronecan/transport.hpp"

namespace adrc::can::dronecan {

struct RawCommand {
  static constexpr std::uint16_t kDataTypeId = 1030;
  static constexpr std::uint64_t kSignature = 0x217F5C87D7EC951DULL;
  static constexpr std::string_view kName = "uavcan.equipment.esc.RawCommand";
  static constexpr std::size_t kMaxCmd = 20;
  static constexpr std::size_t kMaxPayload = (kMaxCmd * 14 + 7) / 8;  // 35
  static constexpr std::int32_t kCmdMin = -8192;
  static constexpr std::int32_t kCmdMax = 8191;

  std::array<std::int32_t, kMaxCmd> cmd{};  // index = ESC index; encode clamps to kCmdMin..kCmdMax
  std::uint8_t count = 0;                   // number of ESCs, 0..kMaxCmd
};

struct EscStatus {
  static constexpr std::uint16_t kDataTypeId = 1034;
  static constexpr std::uint64_t kSignature = 0xA9AF28AEA2FBB254ULL;
  static constexpr std::string_view kName = "uavcan.equipment.esc.Status";
  static constexpr std::size_t kMaxPayload = 14;  // 110 bits

  std::uint32_t error_count = 0;
  float voltage = 0.0f;               // [V]
  float current = 0.0f;               // [A]
  float temperature = 0.0f;           // [K]
  std::int32_t rpm = 0;               // clamped to int18: -131072..131071
  std::uint8_t power_rating_pct = 0;  // clamped to 0..127
  std::uint8_t esc_index = 0;         // clamped to 0..31
};

struct NodeStatus {
  static constexpr std::uint16_t kDataTypeId = 341;
  static constexpr std::uint64_t kSignature = 0x0F0868D0C1A7C6F1ULL;
  static constexpr std::string_view kName = "uavcan.protocol.NodeStatus";
  static constexpr std::size_t kMaxPayload = 7;

  enum Health : std::uint8_t {
    kHealthOk = 0,
    kHealthWarning = 1,
    kHealthError = 2,
    kHealthCritical = 3
  };
  enum Mode : std::uint8_t {
    kModeOperational = 0,
    kModeInitialization = 1,
    kModeMaintenance = 2,
    kModeSoftwareUpdate = 3,
    kModeOffline = 7,
  };
  static constexpr std::uint32_t kMaxBroadcastPeriodMs = 1000;  // every node, at least 1 Hz
  static constexpr std::uint32_t kOfflineTimeoutMs = 3000;      // silent this long: offline

  std::uint32_t uptime_sec = 0;
  std::uint8_t health = kHealthOk;       // clamped to 0..3
  std::uint8_t mode = kModeOperational;  // clamped to 0..7
  std::uint8_t sub_mode = 0;             // clamped to 0..7
  std::uint16_t vendor_specific_status_code = 0;
};

struct ArmingStatus {
  static constexpr std::uint16_t kDataTypeId = 1100;
  static constexpr std::uint64_t kSignature = 0x8700F375556A8003ULL;
  static constexpr std::string_view kName = "uavcan.equipment.safety.ArmingStatus";
  static constexpr std::size_t kMaxPayload = 1;
  static constexpr std::uint8_t kDisarmed = 0;
  static constexpr std::uint8_t kFullyArmed = 255;

  std::uint8_t status = kDisarmed;
};


// Encoders: payload bytes written to `out`, or nullopt (RawCommand with count > kMaxCmd).
std::optional<std::size_t> encode(const RawCommand& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const EscStatus& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const NodeStatus& msg, Payload& out) noexcept;
std::optional<std::size_t> encode(const ArmingStatus& msg, Payload& out) noexcept;



DecodeStatus decode(std::span<const std::uint8_t> payload, RawCommand& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, EscStatus& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, NodeStatus& out) noexcept;
// NodeStatus as a field of another type (GetNodeInfo's response): its 56 bits.
void write_fields(BitWriter& w, const NodeStatus& msg) noexcept;
void read_fields(BitReader& r, NodeStatus& out) noexcept;
DecodeStatus decode(std::span<const std::uint8_t> payload, ArmingStatus& out) noexcept;

// Any of the bench's DroneCAN messages.
using Message = std::variant<RawCommand, EscStatus, NodeStatus, ArmingStatus>;

// Decodes a complete message transfer by its data type ID (services: unknown_type).
DecodeStatus decode_transfer(const RxTransfer& transfer, Message& out) noexcept;

// The accept function for Reassembler: the four message types above, nothing else.
std::optional<AcceptedType> accept_bench_messages(std::uint16_t data_type_id,
                                                  TransferKind kind) noexcept;

// Full DSDL name of a known message type ID, or empty.
std::string_view message_name(std::uint16_t data_type_id) noexcept;

// Encodes msg and splits it into frames, taking the transfer ID from `tids` (key: type, source,
// broadcast). TxStatus::invalid_transfer_id when the table is full.
template <class M>
TxStatus encode_message(const M& msg, std::uint8_t priority, std::uint8_t source_node,
                        TransferIdTable& tids, TxFrames& out) noexcept {
  out.count = 0;
  Payload payload;
  const std::optional<std::size_t> len = encode(msg, payload);
  if (!len) return TxStatus::payload_too_long;
  if (priority > kMaxPriority) return TxStatus::invalid_priority;
  if (source_node == 0 || source_node > kMaxNodeId) return TxStatus::invalid_node_id;
  const int tid = tids.next(M::kDataTypeId, TransferKind::message, source_node, 0);
  if (tid < 0) return TxStatus::invalid_transfer_id;
  const TxTransfer t{M::kDataTypeId,
                     M::kSignature,
                     priority,
                     TransferKind::message,
                     source_node,
                     0,
                     static_cast<std::uint8_t>(tid)};
  return encode_transfer(t, std::span<const std::uint8_t>(payload.data(), *len), out);
}

}  // namespace adrc::can::dronecan
