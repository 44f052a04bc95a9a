// Lockstep on the plant's side: after sending IMU sample k, which received frame is the command
// that answers it.
//   torque actuation: the TorqueCommand(Fd) whose imu_counter is k (mod 2^8 classic, 2^32 FD);
//                     any other counter is stale (a late answer to an earlier sample).
//   esc actuation:    RawCommand carries no counter. On one bus frames arrive in the order they
//                     were sent (FIFO), and the controller answers every sample once, so the
//                     first RawCommand after IMU k answers k. A repeated answer (the controller
//                     re-sends its answer when the plant re-sends a sample after a timeout) has
//                     the transfer ID of the answer already taken and is stale, as a DroneCAN
//                     receiver drops a repeated transfer.
// Pure; every call noexcept, O(1), RT-safe.
#pragma once

#include <cstdint>

#include "hil/node/plant_node.hpp"

namespace adrc::hil {

struct LockstepCounters {
  std::uint64_t matched = 0;
  std::uint64_t stale = 0;        // an answer to another sample, or a repeated answer
  std::uint64_t unsolicited = 0;  // a command while no sample was waiting (esc)
};

class LockstepMatcher {
 public:
  // esc: RawCommand matching (else TorqueCommand counters); counter_bits 8 or 32.
  LockstepMatcher(bool esc, unsigned counter_bits) noexcept
      : esc_(esc), mask_(counter_bits >= 32 ? 0xFFFFFFFFu : (1u << counter_bits) - 1u) {}

  // Sample k went out (or out again): its answer is awaited.
  void expect(std::uint64_t k) noexcept {
    expected_ = static_cast<std::uint32_t>(k) & mask_;
    waiting_ = true;
  }
  // True if `rx` answers the awaited sample (which is then no longer awaited).
  bool on_rx(const PlantRx& rx) noexcept {
    if (esc_) {
      if (rx.kind != PlantRx::Kind::raw_command) return false;
      if (have_last_ && rx.source_node == last_source_ && rx.transfer_id == last_tid_) {
        ++counters_.stale;
        return false;
      }
      if (!waiting_) {
        ++counters_.unsolicited;
        return false;
      }
      have_last_ = true;
      last_source_ = rx.source_node;
      last_tid_ = rx.transfer_id;
      return take();
    }
    if (rx.kind != PlantRx::Kind::torque_command) return false;
    if (!waiting_ || (rx.counter & mask_) != expected_) {
      ++counters_.stale;
      return false;
    }
    return take();
  }
  bool waiting() const noexcept { return waiting_; }
  const LockstepCounters& counters() const noexcept { return counters_; }

 private:
  bool take() noexcept {
    waiting_ = false;
    ++counters_.matched;
    return true;
  }
  bool esc_;
  std::uint32_t mask_;
  std::uint32_t expected_ = 0;
  bool waiting_ = false;
  bool have_last_ = false;
  std::uint8_t last_source_ = 0;
  std::uint8_t last_tid_ = 0;
  LockstepCounters counters_;
};

}  // namespace adrc::hil
