// Frame-level glue shared by the controller and the plant, with no I/O of its own:
//   TxBatch         the frames one cycle sends, in order (fixed capacity);
//   DronecanSender  a node's DroneCAN output: encode -> transfer ID (TransferIdTable) -> frames;
//   RxDispatcher    every received frame to one event: a bench frame by its 11-bit ID, or an
//                   extended frame through the Reassembler into a decoded DroneCAN message.
// The sockets (hil/loop/can_bus.hpp) send a TxBatch and feed the dispatcher; the in-process
// loopback (hil/node/loopback.hpp) passes the same batches from one node to the other.
//
// Every function is noexcept, allocation free and RT-safe, except the constructors where noted.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "can/frame.hpp"

namespace adrc::hil {

class TxBatch {
 public:
  static constexpr std::size_t kCapacity = 32;

  // Appends a frame; false (and counted) when full. RT-safe.
  bool push(const can::Frame& f) noexcept {
    if (count_ >= kCapacity) {
      ++overflows_;
      return false;
    }
    frames_[count_++] = f;
    return true;
  }
  void append(std::span<const can::Frame> frames) noexcept {
    for (const can::Frame& f : frames) push(f);
  }
  void clear() noexcept { count_ = 0; }
  std::span<const can::Frame> view() const noexcept { return {frames_.data(), count_}; }
  std::size_t size() const noexcept { return count_; }
  bool empty() const noexcept { return count_ == 0; }
  std::uint64_t overflows() const noexcept { return overflows_; }

 private:
  std::array<can::Frame, kCapacity> frames_{};
  std::size_t count_ = 0;
  std::uint64_t overflows_ = 0;
};

// When a received frame arrived (filled by the socket side, hil/loop/can_bus.hpp).
struct RxTime {
  std::int64_t kernel_realtime_ns = 0;  // the kernel's receive time stamp, CLOCK_REALTIME [ns]
  std::int64_t rx_ns = 0;               // the same on CLOCK_MONOTONIC [ns] (now if no stamp)
  std::int64_t woke_ns = 0;             // when receive() returned, CLOCK_MONOTONIC [ns]
};

struct TxCounters {
  std::uint64_t transfers = 0;
  std::uint64_t encode_errors = 0;  // TxStatus != ok (bad node ID, table full, ...)
};

// One DroneCAN node's sending side.
class DronecanSender {
 public:
  // node_id in 1..127; throws std::invalid_argument otherwise. Not RT-safe.
  explicit DronecanSender(std::uint8_t node_id);

  // Encodes msg from this node and appends its frames to out. RT-safe.
  template <class M>
  can::dronecan::TxStatus append(const M& msg, std::uint8_t priority, TxBatch& out) noexcept {
    return append_from(msg, priority, node_id_, out);
  }
  // The same from another node ID this process speaks for (the plant's emulated ESCs).
  template <class M>
  can::dronecan::TxStatus append_from(const M& msg, std::uint8_t priority, std::uint8_t node_id,
                                      TxBatch& out) noexcept {
    const can::dronecan::TxStatus s =
        can::dronecan::encode_message(msg, priority, node_id, tids_, frames_);
    if (s != can::dronecan::TxStatus::ok) {
      ++counters_.encode_errors;
      return s;
    }
    ++counters_.transfers;
    out.append(frames_.view());
    return s;
  }

  std::uint8_t node_id() const noexcept { return node_id_; }
  const TxCounters& counters() const noexcept { return counters_; }

 private:
  std::uint8_t node_id_;
  can::dronecan::TransferIdTable tids_;
  can::dronecan::TxFrames frames_;
  TxCounters counters_;
};

// What one received frame turned out to be.
struct RxEvent {
  enum class Kind : std::uint8_t {
    bench,        // `bench` holds a decoded bench frame
    dronecan,     // `dronecan` holds a decoded message from `source_node`
    in_progress,  // a frame of a multi-frame DroneCAN transfer (or its duplicate-free remainder)
    rejected,     // failed decoding (counted by kind in the counters)
  };
  Kind kind = Kind::rejected;
  can::bench::Message bench;
  can::dronecan::Message dronecan;
  std::uint8_t source_node = 0;
  std::uint8_t transfer_id = 0;
};

struct RxDispatchCounters {
  std::uint64_t frames = 0;
  std::uint64_t bench = 0;
  std::uint64_t dronecan = 0;
  std::uint64_t rejected = 0;       // bench or DroneCAN frames that failed
  std::uint64_t decode_errors = 0;  // complete transfers whose payload did not decode
};

class RxDispatcher {
 public:
  // Not RT-safe (the Reassembler's construction).
  RxDispatcher();

  // One frame received at timestamp_us (any monotonic clock, for the reassembler's timeout).
  // RT-safe.
  RxEvent dispatch(const can::Frame& frame, std::uint64_t timestamp_us) noexcept;

  const RxDispatchCounters& counters() const noexcept { return counters_; }
  const can::bench::BenchCounters& bench_counters() const noexcept { return bench_.counters(); }
  const can::dronecan::RxCounters& dronecan_counters() const noexcept {
    return reassembler_.counters();
  }

 private:
  can::bench::BenchDecoder bench_;
  can::dronecan::Reassembler reassembler_;
  RxDispatchCounters counters_;
};

}  // namespace adrc::hil
