// Seeded random numbers for the fault injector: PCG32 (M. E. O'Neill, "PCG: A Family of Simple
// Fast Space-Efficient Statistically Good Algorithms for Random Number Generation", 2014; the
// XSH-RR output on a 64-bit LCG). One generator per (rule, direction, fault), so a run depends
// only on the seed and on the order of the frames each fault sees, and adding a rule does not
// change what the others draw.
//
// Everything here is pure, noexcept, allocation free and real-time safe.
#pragma once

#include <cstdint>

namespace adrc::fault {

// A 64-bit finaliser (the one of MurmurHash3): spreads seed and stream numbers over all bits.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept {
  z ^= z >> 33;
  z *= 0xFF51AFD7ED558CCDULL;
  z ^= z >> 33;
  z *= 0xC4CEB9FE1A85EC53ULL;
  return z ^ (z >> 33);
}

class Pcg32 {
 public:
  // Stream `stream` of seed `seed`: different streams are different sequences.
  constexpr Pcg32(std::uint64_t seed, std::uint64_t stream) noexcept
      : increment_((mix64(stream) << 1) | 1u) {
    next_u32();
    state_ += mix64(seed ^ (stream * 0x9E3779B97F4A7C15ULL));
    next_u32();
  }

  constexpr std::uint32_t next_u32() noexcept {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + increment_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18) ^ old) >> 27);
    const auto rot = static_cast<std::uint32_t>(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform in [0, 1), 53 random bits.
  constexpr double uniform() noexcept {
    const std::uint64_t hi = next_u32() >> 5;  // 27 bits
    const std::uint64_t lo = next_u32() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * 0x1.0p-53;
  }

  // True with probability p (p <= 0: never draws true, p >= 1: always; one draw either way).
  constexpr bool bernoulli(double p) noexcept { return uniform() < p; }

  // Uniform integer in [0, n), n >= 1 (Lemire's multiply-shift with rejection: unbiased).
  constexpr std::uint32_t below(std::uint32_t n) noexcept {
    std::uint64_t m = std::uint64_t{next_u32()} * n;
    auto low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = (0u - n) % n;
      while (low < threshold) {
        m = std::uint64_t{next_u32()} * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32);
  }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t increment_;
};

}  // namespace adrc::fault
