// The controller's watch on its ESCs while it flies (docs/real-escs.md, "ESC silence"):
//
//   EscSilenceWatcher  pure logic, times passed in: the uavcan.equipment.esc.Status of each ESC
//                      index the mixer drives (0..esc_count-1) and the controller's state. An ESC
//                      whose last status is older than `timeout_ns` while the controller is
//                      *active* (armed, and its last IMU sample no older than the timeout) and
//                      IMU samples kept coming for longer than the timeout after it (a stalled
//                      loop, or a plant whose IMU and ESCs stop together, is not an ESC fault)
//                      starts a silence episode; its next status ends it. The watch starts when the controller
//                      becomes active, so an ESC is given `timeout_ns` after arming. Construction
//                      throws ConfigError; the rest is noexcept and allocation free.
//   EscLink            what the RT loop and the bus services thread share, lock-free atomics only:
//                      the RT loop stores its armed state and last sample time every sample and
//                      loads `esc_fault` (set by the services thread when --esc-silence-failsafe
//                      is on and an ESC is silent); the services thread stores the silence
//                      counters BenchStatus reports.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace adrc::hil {

struct EscLink {
  std::atomic<bool> armed{false};                // RT: the failsafe is armed
  std::atomic<std::int64_t> last_sample_ns{0};   // RT: receive time of the last IMU sample
  std::atomic<bool> esc_fault{false};            // services: an ESC is silent (failsafe on)
  std::atomic<std::uint32_t> silent_mask{0};     // services: bit i, ESC index i silent now
  std::atomic<std::uint64_t> silences{0};        // services: episodes since start
  std::atomic<std::uint64_t> statuses{0};        // services: esc.Status received
};
static_assert(std::atomic<bool>::is_always_lock_free);
static_assert(std::atomic<std::int64_t>::is_always_lock_free);
static_assert(std::atomic<std::uint64_t>::is_always_lock_free);

struct EscWatchState {
  bool seen = false;             // a status ever arrived
  std::uint8_t node_id = 0;      // the node of the last one
  std::int64_t last_ns = 0;      // its receive time
  std::uint64_t statuses = 0;
  bool silent = false;           // in a silence episode now
  std::int64_t silent_from_ns = 0;  // the episode's start: the last status (or the watch start)
  std::uint64_t silences = 0;       // episodes
  std::int64_t longest_silence_ns = 0;  // of the episodes that ended
};

class EscSilenceWatcher {
 public:
  static constexpr std::size_t kMaxEscs = 32;  // esc_index is 5 bits on the wire

  // esc_count in [1, 32], timeout_ns in [1 ms, 60 s]; throws ConfigError naming the value.
  EscSilenceWatcher(std::size_t esc_count, std::int64_t timeout_ns);

  // A status from esc_index (outside 0..esc_count-1: ignored, counted in ignored()) at now_ns.
  // When it ends a silence episode, returns how long the ESC was silent [ns].
  std::optional<std::int64_t> on_status(std::uint8_t esc_index, std::uint8_t node_id,
                                        std::int64_t now_ns) noexcept;

  // The controller's state at now_ns: armed, and the receive time of its last IMU sample.
  // Returns the mask of the ESCs whose silence episode starts on this call (bit i: index i).
  std::uint32_t poll(bool armed, std::int64_t last_sample_ns, std::int64_t now_ns) noexcept;

  std::uint32_t silent_mask() const noexcept;
  std::uint64_t silences() const noexcept { return silences_; }
  std::uint64_t ignored() const noexcept { return ignored_; }
  std::size_t esc_count() const noexcept { return count_; }
  std::int64_t timeout_ns() const noexcept { return timeout_ns_; }
  const EscWatchState& esc(std::size_t i) const noexcept { return escs_[i < count_ ? i : 0]; }

 private:
  std::size_t count_;
  std::int64_t timeout_ns_;
  bool active_ = false;
  std::int64_t active_since_ns_ = 0;
  std::uint64_t silences_ = 0;
  std::uint64_t ignored_ = 0;
  std::array<EscWatchState, kMaxEscs> escs_{};
};

}  // namespace adrc::hil
