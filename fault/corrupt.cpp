#include "fault/corrupt.hpp"

#include <algorithm>
#include <array>

namespace adrc::fault {

namespace {
constexpr std::uint8_t kTailStart = 0x80;
constexpr std::uint8_t kTailEnd = 0x40;
constexpr std::uint8_t kTailToggle = 0x20;
constexpr std::uint8_t kTailTransferId = 0x1F;
}  // namespace

void flip_distinct_bits(std::uint8_t* data, std::uint32_t first_bit, std::uint32_t nbits,
                        std::uint32_t bits, Pcg32& rng) noexcept {
  // A partial Fisher-Yates shuffle of the candidate positions: `bits` draws, no repeats, no
  // rejection loop.
  std::array<std::uint16_t, can::kFdMaxLen * 8> pos{};
  nbits = std::min<std::uint32_t>(nbits, static_cast<std::uint32_t>(pos.size()));
  for (std::uint32_t i = 0; i < nbits; ++i) pos[i] = static_cast<std::uint16_t>(first_bit + i);
  const std::uint32_t n = std::min(bits, nbits);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = i + rng.below(nbits - i);
    std::swap(pos[i], pos[j]);
    data[pos[i] / 8] ^= static_cast<std::uint8_t>(1u << (pos[i] % 8));
  }
}

bool corrupt_frame(can::Frame& frame, const Corrupt& c, Pcg32& rng) noexcept {
  if (frame.rtr || frame.len == 0) return false;
  std::uint8_t& tail = frame.data[frame.len - 1u];
  switch (c.target) {
    case CorruptTarget::payload: {
      if (c.first_byte >= frame.len) return false;
      const std::uint32_t last = std::min<std::uint32_t>(c.last_byte, frame.len - 1u);
      flip_distinct_bits(frame.data.data(), c.first_byte * 8, (last - c.first_byte + 1) * 8,
                         c.bits, rng);
      return true;
    }
    case CorruptTarget::tail_byte:
      flip_distinct_bits(&tail, 0, 8, c.bits, rng);
      return true;
    case CorruptTarget::toggle:
      tail ^= kTailToggle;
      return true;
    case CorruptTarget::transfer_id: {
      const auto tid = static_cast<std::uint32_t>(tail & kTailTransferId);
      const std::uint32_t other = (tid + 1 + rng.below(31)) % 32;
      tail = static_cast<std::uint8_t>((tail & ~kTailTransferId) | other);
      return true;
    }
    case CorruptTarget::crc:
      if (frame.len < 3 || (tail & kTailStart) == 0 || (tail & kTailEnd) != 0) return false;
      flip_distinct_bits(frame.data.data(), 0, 16, c.bits, rng);
      return true;
  }
  return false;
}

}  // namespace adrc::fault
