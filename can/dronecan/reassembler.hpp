// Reception of DroneCAN transfers: classic frames in, complete transfers out.
//
// Single-frame transfers are delivered at once and need no state. Multi-frame transfers are
// reassembled in a fixed table of kSessions sessions keyed by (data type, kind, source,
// destination): several sources (and several types) may interleave freely. The transfer CRC is
// checked against the data type signature that the accept function returns.
//
// Every frame gets exactly one RxStatus. Rejections are counted in RxCounters, each kind under
// its own counter. How a lost frame shows up depends on where it was lost:
//   first frame lost            -> the following frames count as `missed_start` (once per transfer)
//   one middle frame lost       -> `wrong_toggle` (the protocol cannot tell it from a flipped bit)
//   two middle frames lost      -> the toggle matches again: `bad_crc`
//   last frame lost             -> `incomplete` when the same sender starts its next transfer,
//                                  or `timeout` when the session goes stale
// After a rejection inside a transfer the session is marked failed: its remaining frames count
// as `discarded` (not as a second rejection) until its last frame or the next start.
// A session with no frame for `timeout_us` (default 2 s, as libcanard) is stale: it is dropped
// and counted as `timeout` by expire() or when its slot or key is needed again. Timestamps that
// go backwards (log replay) count as no time elapsed.
//
// Memory: sizeof(Reassembler) is about kSessions * (kMaxTransferPayload + 72) bytes (~15 KiB):
// fixed, no heap. Complexity: O(kSessions) per frame. Not thread safe; one owner.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "can/dronecan/transport.hpp"
#include "can/frame.hpp"

namespace adrc::can::dronecan {

// A complete transfer. `payload` points into the reassembler and stays valid until its next
// accept() or expire() call.
struct RxTransfer {
  std::uint64_t timestamp_us = 0;  // of the first frame
  std::uint16_t data_type_id = 0;
  TransferKind kind = TransferKind::message;
  std::uint8_t priority = 0;
  std::uint8_t source_node = 0;
  std::uint8_t destination_node = 0;
  std::uint8_t transfer_id = 0;
  bool anonymous = false;
  std::span<const std::uint8_t> payload;
};

enum class RxStatus : std::int8_t {
  complete = 1,     // `out` holds a transfer
  in_progress = 0,  // frame accepted into a multi-frame transfer
  discarded = -1,   // remaining frame of a transfer already rejected
  // Rejections (counted):
  not_extended = -2,     // standard (11-bit) ID or remote frame: not DroneCAN
  fd_frame = -3,         // CAN FD: this core speaks classic DroneCAN only
  empty_frame = -4,      // no tail byte
  not_addressed = -5,    // service transfer for another node
  unaccepted_type = -6,  // the accept function does not know the data type
  anonymous_multi_frame = -7,
  missed_start = -8,             // continuation without a transfer in progress
  wrong_toggle = -9,             // toggle bit out of sequence
  unexpected_transfer_id = -10,  // continuation of another transfer ID than in progress
  short_first_frame = -11,       // first frame of a multi-frame transfer with no payload
  payload_overflow = -12,        // longer than the type's maximum or kMaxTransferPayload
  bad_crc = -13,
  sessions_full = -14,  // no free session for a new multi-frame transfer
  anonymous_service = -15,  // service frame from source 0: only messages may be anonymous
};

struct RxCounters {
  std::uint64_t frames = 0;
  std::uint64_t transfers = 0;  // complete transfers delivered
  std::uint64_t single_frame_transfers = 0;
  std::uint64_t multi_frame_transfers = 0;
  std::uint64_t discarded = 0;
  // Rejections of the current frame:
  std::uint64_t not_extended = 0;
  std::uint64_t fd_frame = 0;
  std::uint64_t empty_frame = 0;
  std::uint64_t not_addressed = 0;
  std::uint64_t unaccepted_type = 0;
  std::uint64_t anonymous_multi_frame = 0;
  std::uint64_t missed_start = 0;
  std::uint64_t wrong_toggle = 0;
  std::uint64_t unexpected_transfer_id = 0;
  std::uint64_t short_first_frame = 0;
  std::uint64_t payload_overflow = 0;
  std::uint64_t bad_crc = 0;
  std::uint64_t sessions_full = 0;
  std::uint64_t anonymous_service = 0;
  // Earlier transfers given up (in addition to the current frame's status):
  std::uint64_t incomplete = 0;  // a new start arrived before the end
  std::uint64_t timeout = 0;     // stale for longer than the timeout

  // Sum of the rejection counters above (not discarded / incomplete / timeout).
  std::uint64_t rejected_frames() const noexcept;
};

// Every rejection kind of RxCounters once, with the name the summaries give it: v(name, count).
// rejected_frames() is their sum; hil/log/summary.cpp reports them by kind. RT-safe if v is.
template <class V>
void visit_rejections(const RxCounters& c, V&& v) {
  v("not_extended", c.not_extended);
  v("fd_frame", c.fd_frame);
  v("empty_frame", c.empty_frame);
  v("not_addressed", c.not_addressed);
  v("unaccepted_type", c.unaccepted_type);
  v("anonymous_multi_frame", c.anonymous_multi_frame);
  v("missed_start", c.missed_start);
  v("wrong_toggle", c.wrong_toggle);
  v("unexpected_transfer_id", c.unexpected_transfer_id);
  v("short_first_frame", c.short_first_frame);
  v("payload_overflow", c.payload_overflow);
  v("bad_crc", c.bad_crc);
  v("sessions_full", c.sessions_full);
  v("anonymous_service", c.anonymous_service);
}

// What the receiver knows of a data type: its signature and maximum payload. Return nullopt for
// types that should be ignored. Must be noexcept and real-time safe.
struct AcceptedType {
  std::uint64_t signature = 0;
  std::size_t max_payload = kMaxTransferPayload;
};
using AcceptFn = std::optional<AcceptedType> (*)(std::uint16_t data_type_id,
                                                 TransferKind kind) noexcept;

struct ReassemblerConfig {
  AcceptFn accept = nullptr;             // required
  std::uint64_t timeout_us = 2'000'000;  // stale-transfer timeout, 1 ms .. 60 s
  // Services addressed to other nodes are rejected (not_addressed) unless this is 0: a monitor,
  // or a node still without an ID, sees every service transfer.
  std::uint8_t local_node_id = 0;
};

class Reassembler {
 public:
  static constexpr std::size_t kSessions = 32;

  // Throws std::invalid_argument for a null accept function, a timeout outside 1 ms .. 60 s or a
  // node ID above 127. Not RT-safe (construct during configuration).
  explicit Reassembler(const ReassemblerConfig& config);

  // Feeds one received frame. RT-safe, O(kSessions).
  RxStatus accept(const Frame& frame, std::uint64_t timestamp_us, RxTransfer& out) noexcept;

  // Drops sessions stale at now_us (each counted as timeout). RT-safe, O(kSessions).
  void expire(std::uint64_t now_us) noexcept;

  // The node ID services must be addressed to from now on (a node that was just allocated
  // one); 0 passes every service again. Values above 127 are ignored (returns false). RT-safe.
  bool set_local_node_id(std::uint8_t node_id) noexcept;
  std::uint8_t local_node_id() const noexcept { return config_.local_node_id; }

  const RxCounters& counters() const noexcept { return counters_; }
  std::size_t sessions_in_use() const noexcept;

 private:
  struct Session {
    bool in_use = false;
    bool failed = false;  // rejected: discard the rest of this transfer
    TransferKind kind = TransferKind::message;
    std::uint16_t data_type_id = 0;
    std::uint8_t source_node = 0;
    std::uint8_t destination_node = 0;
    std::uint8_t priority = 0;
    std::uint8_t transfer_id = 0;
    bool next_toggle = false;
    std::uint16_t expected_crc = 0;
    std::uint64_t signature = 0;
    std::size_t max_payload = 0;
    std::uint64_t first_timestamp_us = 0;
    std::uint64_t last_timestamp_us = 0;
    std::size_t len = 0;
    std::array<std::uint8_t, kMaxTransferPayload> payload{};
  };

  RxStatus reject(RxStatus status) noexcept;
  bool stale(const Session& s, std::uint64_t now_us) const noexcept;
  Session* find(const CanId& id) noexcept;
  Session* allocate(std::uint64_t now_us) noexcept;
  static Session& open(Session& s, const CanId& id, std::uint8_t transfer_id,
                       std::uint64_t timestamp_us) noexcept;

  ReassemblerConfig config_;
  RxCounters counters_;
  std::array<Session, kSessions> sessions_{};
  std::array<std::uint8_t, kSingleFramePayload> single_{};
};

const char* to_string(RxStatus status) noexcept;

}  // namespace adrc::can::dronecan
