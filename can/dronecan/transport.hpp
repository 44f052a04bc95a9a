// DroneCAN (UAVCAN v0) transport on classic CAN: 29-bit identifiers, tail byte, transfer IDs
// and the splitting of a transfer into frames (DroneCAN spec, "CAN bus transport layer").
//
// CAN ID layouts (bit 28 = MSB of the 29-bit ID):
//   message:            priority[28:24] data_type_id[23:8]            0[7] source[6:0]
//   anonymous message:  priority[28:24] discriminator[23:10] type[9:8] 0[7] 0[6:0]
//   service:            priority[28:24] service_type[23:16] request[15] destination[14:8]
//                       1[7] source[6:0]
// Tail byte (last data byte of every frame): start[7] end[6] toggle[5] transfer_id[4:0].
// A payload of 7 bytes or fewer goes in one frame (payload + tail 0xC0|tid). A longer one is
// split: the first frame carries the transfer CRC (low byte first) and 5 payload bytes, the
// following frames 7 payload bytes each, the last frame is not padded; the toggle bit starts at
// 0 and alternates. See crc.hpp for the CRC.
//
// Anonymous messages (a node without a node ID, e.g. asking for one with
// uavcan.protocol.dynamic_node_id.Allocation) are single-frame only; their 14-bit discriminator
// should differ between senders: anonymous_discriminator() derives it from the payload's CRC as
// libcanard does, so that two allocatees whose frames share an ID also share the payload (equal
// frames merge on the wire instead of corrupting each other).
// Service transfers: the request's transfer ID comes from the requester's table, keyed by
// (service type, request kind, requester, server); the response repeats it.
//
// Memory: TxFrames holds kMaxTxFrames frames (~4 KiB); BasicTransferIdTable<N> N slots of 6 bytes.
// Every function is noexcept, allocation free and real-time safe unless stated otherwise.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "can/frame.hpp"

namespace adrc::can::dronecan {

inline constexpr std::uint8_t kMaxPriority = 31;       // 0 is the highest priority
inline constexpr std::uint8_t kMaxNodeId = 127;        // node IDs 1..127; 0 = anonymous/broadcast
inline constexpr std::uint8_t kTransferIdModulo = 32;  // 5-bit transfer ID
// Largest transfer payload this core sends or reassembles [bytes]. The bench's largest message,
// RawCommand with 20 ESCs, needs 35; the largest standard service payloads the tools exchange,
// uavcan.protocol.GetNodeInfo's response and param.GetSet's, need 376 and 370 (services.hpp).
inline constexpr std::size_t kMaxTransferPayload = 384;
inline constexpr std::size_t kSingleFramePayload = 7;
inline constexpr std::size_t kFirstFramePayload = 5;  // after the 2-byte CRC
// Frames for kMaxTransferPayload: 1 + ceil((128 - 5) / 7).
inline constexpr std::size_t kMaxTxFrames =
    1 + (kMaxTransferPayload - kFirstFramePayload + kSingleFramePayload - 1) / kSingleFramePayload;

enum class TransferKind : std::uint8_t { message, service_request, service_response };

// Decoded 29-bit identifier.
struct CanId {
  std::uint8_t priority = 0;
  TransferKind kind = TransferKind::message;
  // Message: 16-bit data type ID (anonymous: only its 2 low bits). Service: 8-bit type ID.
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node = 0;       // 0 for anonymous messages
  std::uint8_t destination_node = 0;  // services only; 0 (broadcast) for messages
  bool anonymous = false;
  std::uint16_t discriminator = 0;  // anonymous messages only (14 bits)
};

// Composes a message ID. Arguments are masked to their field widths (validate them first).
std::uint32_t compose_message_id(std::uint8_t priority, std::uint16_t data_type_id,
                                 std::uint8_t source_node) noexcept;
std::uint32_t compose_anonymous_message_id(std::uint8_t priority, std::uint16_t discriminator,
                                           std::uint16_t data_type_id) noexcept;
std::uint32_t compose_service_id(std::uint8_t priority, std::uint8_t service_type_id, bool request,
                                 std::uint8_t destination_node, std::uint8_t source_node) noexcept;
// Compose from a CanId (inverse of parse_can_id for every 29-bit value parse produces).
std::uint32_t compose_can_id(const CanId& id) noexcept;
// Parses any 29-bit value (bits above 28 are ignored).
CanId parse_can_id(std::uint32_t id) noexcept;

struct Tail {
  bool start = false;
  bool end = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;  // 0..31
};

inline constexpr std::uint8_t make_tail(const Tail& t) noexcept {
  return static_cast<std::uint8_t>((t.start ? 0x80u : 0u) | (t.end ? 0x40u : 0u) |
                                   (t.toggle ? 0x20u : 0u) | (t.transfer_id & 0x1Fu));
}
inline constexpr Tail parse_tail(std::uint8_t byte) noexcept {
  return Tail{(byte & 0x80u) != 0, (byte & 0x40u) != 0, (byte & 0x20u) != 0,
              static_cast<std::uint8_t>(byte & 0x1Fu)};
}

// Sending-side transfer-ID bookkeeping: a fixed table of Slots keys (data type, kind, source,
// destination); each key's transfer ID starts at 0 and increments mod 32 per transfer (so a
// receiver never sees a key's transfer ID skip one: libcanard drops a multi-frame transfer whose
// ID is one ahead of the expected one).
template <std::size_t Slots>
class BasicTransferIdTable {
 public:
  static constexpr std::size_t kTransferIdSlots = Slots;

  // The transfer ID to use for the next transfer of this key (and advances it), or -1 when the
  // table is full (counted in full_count()). RT-safe, O(Slots).
  int next(std::uint16_t data_type_id, TransferKind kind, std::uint8_t source_node,
           std::uint8_t destination_node = 0) noexcept {
    for (std::size_t i = 0; i < used_; ++i) {
      Slot& s = slots_[i];
      if (s.data_type_id == data_type_id && s.kind == kind && s.source_node == source_node &&
          s.destination_node == destination_node) {
        const int tid = s.next_transfer_id;
        s.next_transfer_id = static_cast<std::uint8_t>((tid + 1) % kTransferIdModulo);
        return tid;
      }
    }
    if (used_ == slots_.size()) {
      ++full_count_;
      return -1;
    }
    slots_[used_++] = Slot{data_type_id, kind, source_node, destination_node, 1};
    return 0;
  }
  std::size_t used() const noexcept { return used_; }
  std::uint64_t full_count() const noexcept { return full_count_; }

 private:
  struct Slot {
    std::uint16_t data_type_id;
    TransferKind kind;
    std::uint8_t source_node;
    std::uint8_t destination_node;
    std::uint8_t next_transfer_id;
  };
  std::array<Slot, Slots> slots_{};
  std::size_t used_ = 0;
  std::uint64_t full_count_ = 0;
};

// A node's broadcasts (a handful of message types).
using TransferIdTable = BasicTransferIdTable<16>;
// A service client's requests: one key per (service type, server) it talks to.
using ServiceTransferIdTable = BasicTransferIdTable<256>;

// What to send: one transfer.
struct TxTransfer {
  std::uint16_t data_type_id = 0;  // message: 0..65535; service: 0..255
  std::uint64_t signature = 0;     // data type signature (for the multi-frame CRC)
  std::uint8_t priority = 0;       // 0..31
  TransferKind kind = TransferKind::message;
  std::uint8_t source_node = 0;       // 1..127
  std::uint8_t destination_node = 0;  // services: 1..127; messages: ignored
  std::uint8_t transfer_id = 0;       // 0..31
};

enum class TxStatus : std::int8_t {
  ok = 0,
  invalid_priority = -1,
  invalid_node_id = -2,
  invalid_data_type_id = -3,
  invalid_transfer_id = -4,
  payload_too_long = -5,
  invalid_discriminator = -6,  // anonymous: above 14 bits
};

struct TxFrames {
  std::array<Frame, kMaxTxFrames> frames{};
  std::size_t count = 0;
  std::span<const Frame> view() const noexcept { return {frames.data(), count}; }
};

// Splits one transfer into classic extended frames (out.count frames; 0 on error).
// O(payload size). RT-safe. Anonymous messages: encode_anonymous_transfer.
TxStatus encode_transfer(const TxTransfer& transfer, std::span<const std::uint8_t> payload,
                         TxFrames& out) noexcept;

// The 14-bit discriminator of an anonymous frame carrying `payload`: bits 14..1 of the payload's
// CRC-16-CCITT-FALSE (libcanard's choice). RT-safe.
std::uint16_t anonymous_discriminator(std::span<const std::uint8_t> payload) noexcept;

// One anonymous message frame (source 0): `payload` of at most 7 bytes, data_type_id 0..3 (its
// two low bits are all the ID carries), discriminator 0..0x3FFF. `out` untouched on error.
// RT-safe.
TxStatus encode_anonymous_transfer(std::uint16_t data_type_id, std::uint8_t priority,
                                   std::uint16_t discriminator, std::uint8_t transfer_id,
                                   std::span<const std::uint8_t> payload, Frame& out) noexcept;

const char* to_string(TxStatus status) noexcept;

}  // namespace adrc::can::dronecan
