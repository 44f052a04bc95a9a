#include "dds/stream_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::dds {

void SequenceTracker::add(std::uint64_t seq) noexcept {
  if (received_ == 0) {
    first_ = last_ = seq;
    received_ = 1;
    return;
  }
  if (seq == last_) {
    ++duplicates_;
    return;
  }
  ++received_;
  if (seq < last_) {
    ++restarts_;
  } else if (seq > last_ + 1) {
    const std::uint64_t missing = seq - last_ - 1;
    lost_ += missing;
    ++gaps_;
    largest_gap_ = std::max(largest_gap_, missing);
  }
  last_ = seq;
}

std::int64_t LatencyStats::min_ns() const noexcept {
  return values_ns_.empty() ? 0 : *std::min_element(values_ns_.begin(), values_ns_.end());
}

std::int64_t LatencyStats::max_ns() const noexcept {
  return values_ns_.empty() ? 0 : *std::max_element(values_ns_.begin(), values_ns_.end());
}

double LatencyStats::mean_ns() const noexcept {
  if (values_ns_.empty()) return 0.0;
  const double sum = std::accumulate(values_ns_.begin(), values_ns_.end(), 0.0);
  return sum / static_cast<double>(values_ns_.size());
}

std::int64_t LatencyStats::percentile_ns(double p) const {
  require_range("LatencyStats", "percentile", p, 0.0, 100.0, "%");
  if (values_ns_.empty()) return 0;
  std::vector<std::int64_t> sorted = values_ns_;
  // Nearest rank: the smallest value with at least p% of the values <= it.
  const auto n = sorted.size();
  std::size_t rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::clamp<std::size_t>(rank, 1, n);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   sorted.end());
  return sorted[rank - 1];
}

void StreamStats::add(std::uint64_t sample_seq, std::int64_t latency_ns, std::int64_t rx_ns,
                      bool with_latency) {
  if (seq.received() == 0) first_rx_ns = rx_ns;
  last_rx_ns = rx_ns;
  seq.add(sample_seq);
  if (with_latency) latency.add(latency_ns);
}

double StreamStats::rate_hz() const noexcept {
  if (seq.received() < 2 || last_rx_ns <= first_rx_ns) return 0.0;
  return static_cast<double>(seq.received() - 1) * 1e9 /
         static_cast<double>(last_rx_ns - first_rx_ns);
}

}  // namespace adrc::dds
