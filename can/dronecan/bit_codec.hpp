// DSDL bit-level serialization (DroneCAN spec, "Data structure description language").
//
// - Fields are packed back to back with no alignment; the last byte is zero padded.
// - Bits fill each byte from its most significant bit.
// - A multi-byte value goes out low byte first; when the width is not a multiple of 8, the last
//   (most significant) partial byte goes out as its top bits only, i.e. its value left-aligned.
//   Equivalently: the value's full low bytes, 8 bits each MSB first, then its remaining
//   (width mod 8) high bits MSB first. Same as libcanard's canardEncodeScalar.
// - Signed values are two's complement in their width; readers sign-extend.
//
// BitWriter / BitReader work on caller-owned buffers; they never allocate. An overrun sets a
// sticky error flag (ok() == false) and writes / reads nothing more. Every member function is
// noexcept and real-time safe; complexity O(width) per field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace adrc::can::dronecan {

class BitWriter {
 public:
  // Zero-fills `buffer` (so that padding bits are zero) and writes from bit 0.
  explicit BitWriter(std::span<std::uint8_t> buffer) noexcept;

  // Writes the low `width` bits of value (1..64).
  void write_unsigned(std::uint64_t value, unsigned width) noexcept;
  // Writes value in two's complement, `width` bits (1..64). The caller clamps to the range.
  void write_signed(std::int64_t value, unsigned width) noexcept;
  void write_bool(bool value) noexcept { write_unsigned(value ? 1u : 0u, 1); }
  void write_float16(float value) noexcept;
  void write_float32(float value) noexcept;
  // Writes each byte as a uint8 field (DSDL uint8[] elements).
  void write_bytes(std::span<const std::uint8_t> bytes) noexcept;

  std::size_t bit_count() const noexcept { return bit_; }
  // Bytes used, the last one padded: ceil(bit_count / 8).
  std::size_t byte_count() const noexcept { return (bit_ + 7) / 8; }
  bool ok() const noexcept { return ok_; }

 private:
  std::span<std::uint8_t> buffer_;
  std::size_t bit_ = 0;
  bool ok_ = true;
};

class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> buffer) noexcept : buffer_(buffer) {}

  // Reads `width` bits (1..64); 0 (and ok() == false) past the end.
  std::uint64_t read_unsigned(unsigned width) noexcept;
  std::int64_t read_signed(unsigned width) noexcept;
  bool read_bool() noexcept { return read_unsigned(1) != 0; }
  float read_float16() noexcept;
  float read_float32() noexcept;
  // Reads out.size() uint8 fields into `out`; false (ok() == false, out zeroed) past the end.
  bool read_bytes(std::span<std::uint8_t> out) noexcept;

  std::size_t bit_position() const noexcept { return bit_; }
  std::size_t bits_remaining() const noexcept { return buffer_.size() * 8 - bit_; }
  bool ok() const noexcept { return ok_; }

 private:
  std::span<const std::uint8_t> buffer_;
  std::size_t bit_ = 0;
  bool ok_ = true;
};

// Clamps value to the range of a signed / unsigned integer of `width` bits (1..63).
std::int64_t clamp_signed(std::int64_t value, unsigned width) noexcept;
std::uint64_t clamp_unsigned(std::uint64_t value, unsigned width) noexcept;

}  // namespace adrc::can::dronecan
