// A double as nine significant digits, the text of the C format "%.9g" in the "C" locale: exactly
// the bytes of std::to_chars(first, last, v, std::chars_format::general, 9), which the CSV log
// wrote before, at a fraction of its cost (no locale, no stream, no general-precision Ryu tables).
//
// How: v = m 2^e is scaled to N = round(|v| 10^k) in [10^8, 10^9) in exact 128-bit integer
// arithmetic (m 10^k fits for 0 <= k <= 22), rounded half to even as to_chars does, then laid out
// as %g would (fixed for exponents -4 ... 8, scientific otherwise, trailing zeros removed). Values
// outside that fast range (|v| below about 1e-14 or from 1e9 up, subnormals, NaN, infinities) are
// handed to std::to_chars itself, so every input gives today's text. tests/sim/test_format_g9.cpp
// compares the two over millions of values, ties and the special cases.
#pragma once

#include <cstddef>

namespace adrc::sim {

// Longest text format_g9 writes: "-1.23456789e-308" (16 characters; "-nan" and "-inf" are shorter).
inline constexpr std::size_t kMaxG9Chars = 16;

// Writes v at `out` (no terminating NUL) and returns the end; `out` must have kMaxG9Chars of room.
// RT-safe: noexcept, no allocation, bounded time.
char* format_g9(char* out, double v) noexcept;

}  // namespace adrc::sim
