// What every DSDL codec of this core shares: the payload buffer, the decoders' status, and the
// dynamic uint8 arrays (DroneCAN spec, "Data structure description language"):
//
// - `uint8[<=N] x` carries a length prefix of ceil(log2(N + 1)) bits before its elements,
//   except when it is the last field of the top-level type (tail array optimisation): then there
//   is no prefix and the receiver takes every remaining whole byte. A type nested in another
//   (param.Value inside GetSet, HardwareVersion inside GetNodeInfo's response) is never
//   tail-optimised, even when the array is its own last field.
// - Decoders reject a prefix above N and a tail array longer than N (array_too_long).
//
// ByteString<N> holds such an array (a name, a string parameter, a unique ID).
// Everything here is noexcept, allocation free and real-time safe.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "can/dronecan/bit_codec.hpp"
#include "can/dronecan/transport.hpp"

namespace adrc::can::dronecan {

using Payload = std::array<std::uint8_t, kMaxTransferPayload>;

// What a decoder found wrong with a payload (the caller counts it).
enum class DecodeStatus : std::int8_t {
  ok = 0,
  wrong_length = -1,    // too short, or longer than the type allows (trailing bytes)
  unknown_type = -2,    // not a type this decoder knows
  bad_union_tag = -3,   // a union tag beyond the union's fields
  array_too_long = -4,  // a dynamic array's length prefix (or tail) above its capacity
};

const char* to_string(DecodeStatus status) noexcept;

// Bits of the length prefix of a dynamic array of capacity N: ceil(log2(N + 1)).
constexpr unsigned length_prefix_bits(std::size_t capacity) noexcept {
  unsigned bits = 0;
  while ((std::size_t{1} << bits) < capacity + 1) ++bits;
  return bits;
}
static_assert(length_prefix_bits(16) == 5 && length_prefix_bits(31) == 5 &&
              length_prefix_bits(80) == 7 && length_prefix_bits(92) == 7 &&
              length_prefix_bits(128) == 8 && length_prefix_bits(255) == 8);

template <std::size_t N>
struct ByteString {
  static_assert(N > 0 && N <= 255, "the length must fit the uint8 len field");
  static constexpr std::size_t kCapacity = N;

  std::array<std::uint8_t, N> data{};
  std::uint8_t len = 0;  // 0..N; encoders refuse more

  std::span<const std::uint8_t> view() const noexcept {
    return {data.data(), std::min<std::size_t>(len, N)};
  }
  std::string_view str() const noexcept {
    return {reinterpret_cast<const char*>(data.data()), std::min<std::size_t>(len, N)};
  }
  // Copies s; false (and unchanged) when it is longer than N.
  bool assign(std::span<const std::uint8_t> s) noexcept {
    if (s.size() > N) return false;
    data = {};
    std::copy(s.begin(), s.end(), data.begin());
    len = static_cast<std::uint8_t>(s.size());
    return true;
  }
  bool assign(std::string_view s) noexcept {
    return assign(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()),
                                                s.size()));
  }
  friend bool operator==(const ByteString& a, const ByteString& b) noexcept {
    return std::ranges::equal(a.view(), b.view());
  }
};

// Writes the array, with its length prefix unless `tail`. False if s.len > N.
template <std::size_t N>
bool write_array(BitWriter& w, const ByteString<N>& s, bool tail) noexcept {
  if (s.len > N) return false;
  if (!tail) w.write_unsigned(s.len, length_prefix_bits(N));
  w.write_bytes(s.view());
  return w.ok();
}

// Reads the array: its length prefix then the elements, or (tail) every remaining whole byte.
template <std::size_t N>
DecodeStatus read_array(BitReader& r, ByteString<N>& s, bool tail) noexcept {
  std::size_t count = 0;
  if (tail) {
    count = r.bits_remaining() / 8;
  } else {
    count = static_cast<std::size_t>(r.read_unsigned(length_prefix_bits(N)));
    if (!r.ok()) return DecodeStatus::wrong_length;
  }
  if (count > N) return DecodeStatus::array_too_long;
  s.data = {};
  s.len = static_cast<std::uint8_t>(count);
  if (!r.read_bytes(std::span<std::uint8_t>(s.data.data(), count))) {
    return DecodeStatus::wrong_length;
  }
  return DecodeStatus::ok;
}

// A fixed-size (or non-tail-terminated) type must end in its last byte: nothing after the
// padding of the last partial byte.
inline DecodeStatus finish(const BitReader& r, std::size_t payload_size) noexcept {
  if (!r.ok()) return DecodeStatus::wrong_length;
  return (r.bit_position() + 7) / 8 == payload_size ? DecodeStatus::ok
                                                    : DecodeStatus::wrong_length;
}

}  // namespace adrc::can::dronecan
