#include "can/dronecan/bit_codec.hpp"

#include <algorithm>
#include <bit>

#include "can/dronecan/float16.hpp"

namespace adrc::can::dronecan {
namespace {

// Bit `index` of a byte stream, counting from the most significant bit of byte 0.
inline void put_bit(std::span<std::uint8_t> buf, std::size_t index, bool bit) noexcept {
  const auto mask = static_cast<std::uint8_t>(0x80u >> (index % 8));
  if (bit) {
    buf[index / 8] = static_cast<std::uint8_t>(buf[index / 8] | mask);
  } else {
    buf[index / 8] = static_cast<std::uint8_t>(buf[index / 8] & ~mask);
  }
}

inline bool get_bit(std::span<const std::uint8_t> buf, std::size_t index) noexcept {
  return (buf[index / 8] & (0x80u >> (index % 8))) != 0;
}

}  // namespace

BitWriter::BitWriter(std::span<std::uint8_t> buffer) noexcept : buffer_(buffer) {
  std::fill(buffer_.begin(), buffer_.end(), std::uint8_t{0});
}

void BitWriter::write_unsigned(std::uint64_t value, unsigned width) noexcept {
  if (!ok_ || width == 0 || width > 64 || bit_ + width > buffer_.size() * 8) {
    ok_ = false;
    return;
  }
  // Full low bytes first, each MSB first; then the remaining high bits, MSB first.
  unsigned done = 0;
  while (width - done >= 8) {
    const auto byte = static_cast<std::uint8_t>(value >> done);
    for (int b = 7; b >= 0; --b) put_bit(buffer_, bit_++, ((byte >> b) & 1u) != 0);
    done += 8;
  }
  const unsigned rest = width - done;
  for (int b = static_cast<int>(rest) - 1; b >= 0; --b) {
    put_bit(buffer_, bit_++, ((value >> (done + static_cast<unsigned>(b))) & 1u) != 0);
  }
}

void BitWriter::write_signed(std::int64_t value, unsigned width) noexcept {
  write_unsigned(static_cast<std::uint64_t>(value), width);
}

void BitWriter::write_float16(float value) noexcept {
  write_unsigned(float16_from_float(value), 16);
}

void BitWriter::write_float32(float value) noexcept {
  write_unsigned(std::bit_cast<std::uint32_t>(value), 32);
}

void BitWriter::write_bytes(std::span<const std::uint8_t> bytes) noexcept {
  if (!ok_ || bit_ + bytes.size() * 8 > buffer_.size() * 8) {
    ok_ = false;
    return;
  }
  if (bit_ % 8 == 0) {  // aligned: a copy
    std::copy(bytes.begin(), bytes.end(), buffer_.begin() + static_cast<std::ptrdiff_t>(bit_ / 8));
    bit_ += bytes.size() * 8;
    return;
  }
  for (std::uint8_t b : bytes) write_unsigned(b, 8);
}

bool BitReader::read_bytes(std::span<std::uint8_t> out) noexcept {
  if (!ok_ || out.size() * 8 > bits_remaining()) {
    ok_ = false;
    std::fill(out.begin(), out.end(), std::uint8_t{0});
    return false;
  }
  if (bit_ % 8 == 0) {
    const auto first = buffer_.begin() + static_cast<std::ptrdiff_t>(bit_ / 8);
    std::copy(first, first + static_cast<std::ptrdiff_t>(out.size()), out.begin());
    bit_ += out.size() * 8;
    return true;
  }
  for (std::uint8_t& b : out) b = static_cast<std::uint8_t>(read_unsigned(8));
  return true;
}

std::uint64_t BitReader::read_unsigned(unsigned width) noexcept {
  if (!ok_ || width == 0 || width > 64 || width > bits_remaining()) {
    ok_ = false;
    return 0;
  }
  std::uint64_t value = 0;
  unsigned done = 0;
  while (width - done >= 8) {
    std::uint64_t byte = 0;
    for (int b = 0; b < 8; ++b) byte = (byte << 1) | (get_bit(buffer_, bit_++) ? 1u : 0u);
    value |= byte << done;
    done += 8;
  }
  std::uint64_t high = 0;
  for (unsigned b = done; b < width; ++b) high = (high << 1) | (get_bit(buffer_, bit_++) ? 1u : 0u);
  if (width > done) value |= high << done;
  return value;
}

std::int64_t BitReader::read_signed(unsigned width) noexcept {
  const std::uint64_t raw = read_unsigned(width);
  if (width == 0 || width >= 64) return static_cast<std::int64_t>(raw);
  const std::uint64_t sign_bit = std::uint64_t{1} << (width - 1);
  // Sign-extend: (raw ^ sign) - sign maps the two's complement pattern to its value.
  return static_cast<std::int64_t>(raw ^ sign_bit) - static_cast<std::int64_t>(sign_bit);
}

float BitReader::read_float16() noexcept {
  return float16_to_float(static_cast<std::uint16_t>(read_unsigned(16)));
}

float BitReader::read_float32() noexcept {
  return std::bit_cast<float>(static_cast<std::uint32_t>(read_unsigned(32)));
}

std::int64_t clamp_signed(std::int64_t value, unsigned width) noexcept {
  const std::int64_t max = (std::int64_t{1} << (width - 1)) - 1;
  return std::clamp(value, -max - 1, max);
}

std::uint64_t clamp_unsigned(std::uint64_t value, unsigned width) noexcept {
  const std::uint64_t max = (std::uint64_t{1} << width) - 1;
  return std::min(value, max);
}

}  // namespace adrc::can::dronecan
