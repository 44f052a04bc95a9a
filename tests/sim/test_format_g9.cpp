// format_g9 against the two definitions it must equal: std::to_chars(general, 9), which the CSV
// log used before (so a log keeps its bytes), and the C format %.9g. Over random bit patterns of
// every exponent, values of every magnitude the log sees, exact ties of the ninth digit (rounded
// half to even), the neighbours of powers of ten and of the rounding boundaries, subnormals,
// signed zeros, infinities and NaNs. Fixed seeds.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "sim/format_g9.hpp"

namespace adrc::sim {
namespace {

std::string fast(double v) {
  char buf[kMaxG9Chars + 8];
  char* end = format_g9(buf, v);
  EXPECT_LE(static_cast<std::size_t>(end - buf), kMaxG9Chars) << std::string(buf, end);
  return {buf, end};
}

std::string reference_to_chars(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  return {buf, r.ptr};
}

std::string reference_printf(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Compares every value; reports the first few mismatches with their bits.
void expect_all_equal(const std::vector<double>& values, const char* what) {
  int failures = 0;
  for (const double v : values) {
    const std::string got = fast(v);
    const std::string want = reference_to_chars(v);
    if (got != want || got != reference_printf(v)) {
      if (++failures <= 10) {
        ADD_FAILURE() << what << ": bits 0x" << std::hex << std::bit_cast<std::uint64_t>(v)
                      << " got '" << got << "' to_chars '" << want << "' printf '"
                      << reference_printf(v) << "'";
      }
    }
  }
  EXPECT_EQ(failures, 0) << what << ", " << values.size() << " values";
}

double from_bits(std::uint64_t b) {
  return std::bit_cast<double>(b);
}

TEST(FormatG9, SpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> v = {0.0,
                                 -0.0,
                                 inf,
                                 -inf,
                                 nan,
                                 -nan,
                                 std::numeric_limits<double>::signaling_NaN(),
                                 from_bits(0x7ff0000000000001),  // NaN with a payload
                                 from_bits(0xfff8000000000123),
                                 std::numeric_limits<double>::denorm_min(),
                                 -std::numeric_limits<double>::denorm_min(),
                                 from_bits(0x000fffffffffffff),  // largest subnormal
                                 std::numeric_limits<double>::min(),
                                 -std::numeric_limits<double>::min(),
                                 std::numeric_limits<double>::max(),
                                 -std::numeric_limits<double>::max(),
                                 std::numeric_limits<double>::epsilon(),
                                 1.0,
                                 -1.0,
                                 0.1,
                                 1.0 / 3.0,
                                 12.345,
                                 123456789.0,
                                 123456789.123,
                                 999999999.0,
                                 999999999.5,  // a tie that rounds to 10^9: "1e+09"
                                 1e9,
                                 1e-5,
                                 1e-14,
                                 1e-15,
                                 9.6e-3,
                                 -4.6e-3};
  expect_all_equal(v, "special values");
  EXPECT_EQ(fast(-0.0), "-0");
  EXPECT_EQ(fast(0.0), "0");
  EXPECT_EQ(fast(1e-5), "1e-05");
  EXPECT_EQ(fast(999999999.5), "1e+09");
  EXPECT_EQ(fast(1.0 / 3.0), "0.333333333");
}

TEST(FormatG9, RandomBitPatternsOfEveryExponent) {
  std::mt19937_64 rng(20261218);
  std::vector<double> v;
  for (int i = 0; i < 200'000; ++i) v.push_back(from_bits(rng()));
  expect_all_equal(v, "random bit patterns");
}

TEST(FormatG9, EveryMagnitudeTheLogSees) {
  // Log-uniform over 1e-20 .. 1e12 (the fast range is about 1e-14 .. 1e9), both signs.
  std::mt19937_64 rng(7);
  std::vector<double> v;
  for (int i = 0; i < 300'000; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double x = std::pow(10.0, -20.0 + 32.0 * u);
    v.push_back((rng() & 1) != 0 ? -x : x);
  }
  expect_all_equal(v, "log-uniform magnitudes");
}

TEST(FormatG9, ExactTiesRoundHalfToEvenAndTheirNeighbours) {
  // v = c / 2^t with c odd is c 5^t / 10^t exactly: with c 5^t of ten digits, the tenth is 5 and
  // nothing follows, an exact tie of the ninth. Its neighbours are just above and below the tie.
  std::mt19937_64 rng(11);
  std::vector<double> v;
  for (int t = 1; t <= 30; ++t) {
    const double p5 = std::pow(5.0, t);  // exact up to 5^22
    if (p5 > 1e10) break;
    const auto lo = static_cast<std::uint64_t>(std::ceil(1e9 / p5));
    const auto hi = static_cast<std::uint64_t>(std::floor((1e10 - 1) / p5));
    for (int i = 0; i < 2000 && lo <= hi; ++i) {
      const std::uint64_t c = (lo + rng() % (hi - lo + 1)) | 1;
      const double x = std::ldexp(static_cast<double>(c), -t);
      for (const double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 1e300)}) {
        v.push_back(y);
        v.push_back(-y);
      }
    }
  }
  ASSERT_GT(v.size(), 50'000u);
  expect_all_equal(v, "ties");
}

TEST(FormatG9, PowersOfTenAndRoundingBoundariesWithTheirNeighbours) {
  std::vector<double> v;
  for (int e = -24; e <= 24; ++e) {
    const double p = std::pow(10.0, e);
    // p itself, 0.999999999 5 p (rounds up to p at nine digits), and 9.999999995 p.
    for (const double x : {p, 0.9999999995 * p, 9.999999995 * p, 1.000000005 * p}) {
      double y = x;
      for (int i = 0; i < 8; ++i) y = std::nextafter(y, 0.0);
      for (int i = 0; i < 17; ++i, y = std::nextafter(y, 1e300)) {
        v.push_back(y);
        v.push_back(-y);
      }
    }
  }
  expect_all_equal(v, "powers of ten");
}

TEST(FormatG9, Subnormals) {
  std::mt19937_64 rng(3);
  std::vector<double> v;
  for (int i = 0; i < 20'000; ++i) {
    const std::uint64_t mantissa = rng() & ((std::uint64_t{1} << 52) - 1);
    v.push_back(from_bits(mantissa >> (rng() % 52)));
  }
  expect_all_equal(v, "subnormals");
}

}  // namespace
}  // namespace adrc::sim
