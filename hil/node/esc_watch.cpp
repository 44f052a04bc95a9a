#include "hil/node/esc_watch.hpp"

#include <algorithm>

#include "common/config_error.hpp"

namespace adrc::hil {

EscSilenceWatcher::EscSilenceWatcher(std::size_t esc_count, std::int64_t timeout_ns)
    : count_(esc_count), timeout_ns_(timeout_ns) {
  require_range("EscSilenceWatcher", "esc_count", static_cast<std::int64_t>(esc_count), 1,
                static_cast<std::int64_t>(kMaxEscs));
  require_range("EscSilenceWatcher", "timeout_ns", timeout_ns, 1'000'000, 60'000'000'000);
}

std::optional<std::int64_t> EscSilenceWatcher::on_status(std::uint8_t esc_index,
                                                         std::uint8_t node_id,
                                                         std::int64_t now_ns) noexcept {
  if (esc_index >= count_) {
    ++ignored_;
    return std::nullopt;
  }
  EscWatchState& e = escs_[esc_index];
  e.seen = true;
  e.node_id = node_id;
  e.last_ns = now_ns;
  ++e.statuses;
  if (!e.silent) return std::nullopt;
  e.silent = false;
  const std::int64_t lasted = now_ns - e.silent_from_ns;
  e.longest_silence_ns = std::max(e.longest_silence_ns, lasted);
  return lasted;
}

std::uint32_t EscSilenceWatcher::poll(bool armed, std::int64_t last_sample_ns,
                                      std::int64_t now_ns) noexcept {
  const bool active = armed && now_ns - last_sample_ns <= timeout_ns_;
  if (active && !active_) active_since_ns_ = now_ns;
  active_ = active;
  if (!active) return 0;
  std::uint32_t started = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    EscWatchState& e = escs_[i];
    if (e.silent) continue;
    const std::int64_t from = e.seen ? std::max(e.last_ns, active_since_ns_) : active_since_ns_;
    // Silent while the IMU still came: an ESC and an IMU that stop together (the plant ended) are
    // not an ESC fault. The IMU's rate makes this at most one sample period late.
    if (last_sample_ns - from <= timeout_ns_ || now_ns - from <= timeout_ns_) continue;
    e.silent = true;
    e.silent_from_ns = e.seen ? e.last_ns : active_since_ns_;
    ++e.silences;
    ++silences_;
    started |= std::uint32_t{1} << i;
  }
  return started;
}

std::uint32_t EscSilenceWatcher::silent_mask() const noexcept {
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < count_; ++i)
    if (escs_[i].silent) m |= std::uint32_t{1} << i;
  return m;
}

}  // namespace adrc::hil
