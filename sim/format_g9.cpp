// "%.9g" by scaling to a nine-digit integer, std::to_chars for the rest (format_g9.hpp).
#include "sim/format_g9.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace adrc::sim {

namespace {

__extension__ typedef unsigned __int128 U128;  // gcc and clang; __extension__: no -Wpedantic

constexpr int kDigits = 9;
constexpr std::uint64_t kLow = 100'000'000;     // 10^8: N has exactly nine digits in
constexpr std::uint64_t kHigh = 1'000'000'000;  // [10^8, 10^9)
constexpr int kMaxScale = 22;  // 10^k exact as a double, and m 10^k < 2^53 10^22 < 2^127
constexpr int kMinExp10 = kDigits - 1 - kMaxScale;  // -14: the fast range is 1e-14 <= |v| < 1e9

constexpr std::array<double, kMaxScale + 1> kPow10 = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};  // all exact

// 10^e for e = -14 ... 9 (the nearest double for e < 0): a first guess of floor(log10 |v|)
// that the scaling then confirms or corrects.
constexpr std::array<double, kDigits - kMinExp10 + 1> kPow10From14 = {
    1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3,
    1e-2,  1e-1,  1e0,   1e1,   1e2,   1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9};

// round(m 2^-s 10^k) exactly, ties to even: the integer m 10^k (for k > 19 as m 10^(k - 19)
// < 2^63 times 10^19, so one 64 x 64 -> 128 bit product) shifted right by s with its remainder.
std::uint64_t scaled_exact(std::uint64_t m, int s, int k) noexcept {
  const auto p10 = [](int e) {
    return static_cast<std::uint64_t>(kPow10[static_cast<std::size_t>(e)]);
  };
  const U128 p =
      k <= 19 ? static_cast<U128>(m) * p10(k) : static_cast<U128>(m * p10(k - 19)) * p10(19);
  const U128 q = p >> s;
  const U128 r = p - (q << s);
  const U128 half = static_cast<U128>(1) << (s - 1);
  return static_cast<std::uint64_t>(q) + ((r > half || (r == half && (q & 1) != 0)) ? 1 : 0);
}

// round(|v| 10^k), ties to even. y = |v| 10^k in double arithmetic is the exact product within
// half an ulp of y (10^k is exact), below 2^-19 for y < 2^34; unless y is that close to a half
// integer, it rounds like the exact product. The close cases go to the integer arithmetic.
std::uint64_t scaled(double a, std::uint64_t m, int s, int k) noexcept {
  const double y = a * kPow10[static_cast<std::size_t>(k)];
  const auto i = static_cast<std::uint64_t>(y);    // floor: 0 <= y < 2^34
  const double frac = y - static_cast<double>(i);  // exact
  if (std::abs(frac - 0.5) <= 0x1.0p-19) return scaled_exact(m, s, k);
  return i + (frac > 0.5 ? 1 : 0);
}

// "00" ... "99".
constexpr std::array<char, 200> kPairs = [] {
  std::array<char, 200> t{};
  for (std::size_t i = 0; i < 100; ++i) {
    t[2 * i] = static_cast<char>('0' + i / 10);
    t[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return t;
}();

void put_pair(char* d, std::uint32_t v) noexcept {  // v < 100
  std::memcpy(d, &kPairs[2 * v], 2);
}

char* fallback(char* out, double v) noexcept {
  return std::to_chars(out, out + kMaxG9Chars, v, std::chars_format::general, kDigits).ptr;
}

}  // namespace

char* format_g9(char* out, double v) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  if (biased == 0 || biased == 0x7ff) {  // zero, subnormal, infinity, NaN
    if ((bits << 1) != 0) return fallback(out, v);
    if ((bits >> 63) != 0) *out++ = '-';
    *out++ = '0';
    return out;
  }
  // floor(log10 |v|): e10 from the binary exponent (78913 / 2^18 is log10 2 to 6 digits), one
  // more if |v| reaches the next power of ten; the loops below correct what is still off by one
  // (10^e is not exact for e < 0, and n may round up to 10^9).
  const double a = std::abs(v);
  int e10 = ((biased - 1023) * 78913) >> 18;
  if (e10 < kMinExp10 - 1 || e10 > kDigits - 1) return fallback(out, v);
  if (e10 + 1 >= kMinExp10 && a >= kPow10From14[static_cast<std::size_t>(e10 + 1 - kMinExp10)]) {
    ++e10;
  }
  int k = kDigits - 1 - e10;
  if (k < 0 || k > kMaxScale) return fallback(out, v);
  // |v| = m 2^-s with m < 2^53, and s = 23 ... 100 in the fast range.
  const std::uint64_t m = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int s = 1075 - biased;
  std::uint64_t n = scaled(a, m, s, k);
  while (n >= kHigh) {  // ten digits: one scale less
    if (--k < 0) return fallback(out, v);
    n = scaled(a, m, s, k);
  }
  while (n < kLow) {  // eight digits: one scale more
    if (++k > kMaxScale) return fallback(out, v);
    n = scaled(a, m, s, k);
  }
  const int exp10 = kDigits - 1 - k;  // the %g exponent X of the rounded value

  // The nine digits, n = 10^8 d0 + 10^4 b + c, and how many are left without trailing zeros.
  char d[kDigits];
  const auto n32 = static_cast<std::uint32_t>(n);
  const std::uint32_t high = n32 / 10000;
  const std::uint32_t b = high % 10000;
  const std::uint32_t c = n32 % 10000;
  d[0] = static_cast<char>('0' + high / 10000);
  put_pair(d + 1, b / 100);
  put_pair(d + 3, b % 100);
  put_pair(d + 5, c / 100);
  put_pair(d + 7, c % 100);
  int len = kDigits;
  while (len > 1 && d[len - 1] == '0') --len;

  // Fixed-size copies: the bytes past the returned end are scratch within kMaxG9Chars.
  if ((bits >> 63) != 0) *out++ = '-';
  if (exp10 >= 0) {  // fixed, 1 to 9 integer digits (exp10 <= 8 here): ddd.dddddd
    const int int_digits = exp10 + 1;
    for (int i = 0; i < int_digits; ++i) *out++ = d[i];
    if (len > int_digits) {
      *out++ = '.';
      for (int i = int_digits; i < len; ++i) *out++ = d[i];
    }
    return out;
  }
  if (exp10 >= -4) {  // fixed, 0.ddd to 0.000ddd
    std::memcpy(out, "0.000", 5);
    out += 1 - exp10;
    std::memcpy(out, d, kDigits);
    return out + len;
  }
  // Scientific, d.dddddddde-XX (exp10 >= -14 here: two exponent digits).
  out[0] = d[0];
  out[1] = '.';
  std::memcpy(out + 2, d + 1, kDigits - 1);
  out += len > 1 ? len + 1 : 1;
  out[0] = 'e';
  out[1] = '-';
  put_pair(out + 2, static_cast<std::uint32_t>(-exp10));
  return out + 4;
}

}  // namespace adrc::sim
