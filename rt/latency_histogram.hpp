// Fixed-size latency histogram for use inside a real-time thread: recording is O(1), never
// allocates, and the whole object is trivially copyable, so a snapshot can be handed to a non-RT
// reader through a Mailbox or SpscQueue and merged or summarised there.
//
// Bins (values in ns, truncated to whole microseconds first):
//   [0, 128) us                 128 linear bins of 1 us
//   [128 us, 2^20 us = 1.05 s)  13 octaves [128 * 2^k, 128 * 2^(k+1)) us, 64 bins each
//                               (width 2^(k+1) us: at most 1/64 = 1.6 % of the value)
//   >= 2^20 us                  one overflow bin
// Resolution: a bin is max(1 us, value / 64) wide. min, max, count and sum are kept exactly.
// Percentiles (nearest rank) report the largest value the bin holding that rank can contain,
// clamped to the exact max: never below the true percentile, less than one bin width above it.
// Negative values (a clock stepping back, an event stamped after the wake-up) are counted in
// negative_count() and binned as 0.
// Memory: kBins * 8 B = 7.7 KB. Single writer; copy it to read it from another thread.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

namespace adrc::rt {

struct LatencySummary {
  std::uint64_t count = 0;
  std::uint64_t negative_count = 0;
  std::int64_t min_ns = 0;  // exact
  std::int64_t mean_ns = 0;
  std::int64_t p50_ns = 0;  // upper bounds within one bin width (see above)
  std::int64_t p99_ns = 0;
  std::int64_t p999_ns = 0;
  std::int64_t max_ns = 0;  // exact
};

// Every field of LatencySummary once, with the name the summaries give it: v(name, value).
template <class V>
void visit_fields(const LatencySummary& s, V&& v) {
  v("count", s.count);
  v("min_ns", s.min_ns);
  v("mean_ns", s.mean_ns);
  v("p50_ns", s.p50_ns);
  v("p99_ns", s.p99_ns);
  v("p999_ns", s.p999_ns);
  v("max_ns", s.max_ns);
  v("negative_count", s.negative_count);
}

class LatencyHistogram {
 public:
  static constexpr std::int64_t kUnitNs = 1'000;
  static constexpr std::size_t kLinearBins = 128;
  static constexpr std::size_t kSubBins = 64;
  static constexpr std::size_t kOctaves = 13;
  static constexpr std::size_t kOverflowBin = kLinearBins + kOctaves * kSubBins;
  static constexpr std::size_t kBins = kOverflowBin + 1;
  // Values at or above this go to the overflow bin [ns] (2^20 us).
  static constexpr std::int64_t kOverflowNs =
      static_cast<std::int64_t>(kLinearBins << kOctaves) * kUnitNs;

  // Adds one value [ns]. RT-safe, O(1).
  void record(std::int64_t value_ns) noexcept;
  // Adds all of other's values. RT-safe, O(kBins).
  void merge(const LatencyHistogram& other) noexcept;
  // Forgets everything. RT-safe, O(kBins).
  void reset() noexcept;

  // RT-safe accessors. min/max are 0 while empty.
  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t negative_count() const noexcept { return negative_; }
  std::int64_t min_ns() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max_ns() const noexcept { return count_ ? max_ : 0; }
  std::int64_t mean_ns() const noexcept;
  std::uint64_t bin_count(std::size_t bin) const noexcept { return bin < kBins ? bins_[bin] : 0; }

  // Nearest-rank percentile for fraction in [0, 1] (0.99 = p99): the upper bound described above.
  // Empty when the histogram is empty or fraction is outside [0, 1] or NaN. RT-safe, O(kBins).
  std::optional<std::int64_t> percentile_ns(double fraction) const noexcept;
  // count, min, mean, p50, p99, p99.9, max in one pass each. RT-safe, O(kBins).
  LatencySummary summary() const noexcept;

  // The bin a value [ns] falls into, and the bin's bounds [lower, upper) [ns]. RT-safe.
  static constexpr std::size_t bin_index(std::int64_t value_ns) noexcept;
  static constexpr std::int64_t bin_lower_ns(std::size_t bin) noexcept;
  static constexpr std::int64_t bin_upper_ns(std::size_t bin) noexcept;

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::uint64_t negative_ = 0;
  std::int64_t min_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ = std::numeric_limits<std::int64_t>::min();
  std::int64_t sum_ = 0;  // saturating
};

constexpr std::size_t LatencyHistogram::bin_index(std::int64_t value_ns) noexcept {
  if (value_ns < kOverflowNs) {
    const auto us = static_cast<std::uint64_t>(value_ns < 0 ? 0 : value_ns / kUnitNs);
    if (us < kLinearBins) return static_cast<std::size_t>(us);
    // us in [128 * 2^k, 128 * 2^(k+1)): bit width 8 + k; 64 bins of 2^(k+1) us.
    const auto octave = static_cast<std::size_t>(std::bit_width(us)) - 8;
    const std::size_t sub = static_cast<std::size_t>(us >> (octave + 1)) - kSubBins;
    return kLinearBins + octave * kSubBins + sub;
  }
  return kOverflowBin;
}

constexpr std::int64_t LatencyHistogram::bin_lower_ns(std::size_t bin) noexcept {
  if (bin < kLinearBins) return static_cast<std::int64_t>(bin) * kUnitNs;
  if (bin >= kOverflowBin) return kOverflowNs;
  const std::size_t octave = (bin - kLinearBins) / kSubBins;
  const std::size_t sub = (bin - kLinearBins) % kSubBins;
  return static_cast<std::int64_t>((kSubBins + sub) << (octave + 1)) * kUnitNs;
}

constexpr std::int64_t LatencyHistogram::bin_upper_ns(std::size_t bin) noexcept {
  return bin >= kOverflowBin ? std::numeric_limits<std::int64_t>::max() : bin_lower_ns(bin + 1);
}

}  // namespace adrc::rt
