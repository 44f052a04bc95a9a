// Payload corruption: exactly the bits asked for, only where the target is, and the DroneCAN
// targets (tail byte, toggle, transfer ID, CRC) touch nothing else.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "fault/corrupt.hpp"
#include "fault_test_support.hpp"

namespace fault = adrc::fault;
namespace can = adrc::can;

namespace {

can::Frame filled(std::uint8_t len, bool fd, std::uint8_t tail) {
  can::Frame f;
  f.id = 0x1801550A;
  f.extended = true;
  f.fd = fd;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * (i + 1));
  if (len > 0) f.data[len - 1u] = tail;
  return f;
}

// Bits that differ in data[first..last].
int flipped(const can::Frame& a, const can::Frame& b, int first, int last) {
  int n = 0;
  for (int i = first; i <= last; ++i) n += std::popcount(static_cast<unsigned>(a.data[i] ^ b.data[i]));
  return n;
}

const std::uint8_t kFdLengths[] = {0, 1, 2, 3, 7, 8, 12, 16, 20, 24, 32, 48, 64};

}  // namespace

TEST(Corrupt, PayloadFlipsExactlyTheBitsAskedWithinTheByteRange) {
  fault::Pcg32 rng(7, 0);
  for (const std::uint8_t len : kFdLengths) {
    for (std::uint32_t bits : {1u, 2u, 5u, 64u}) {
      for (auto [first, last] : {std::pair{0u, 63u}, std::pair{2u, 3u}, std::pair{6u, 6u}}) {
        const can::Frame before = filled(len, len > 8, 0xC5);
        can::Frame after = before;
        const fault::Corrupt c{1.0, fault::CorruptTarget::payload, bits, first, last};
        const bool changed = fault::corrupt_frame(after, c, rng);
        if (first >= len) {
          EXPECT_FALSE(changed) << int(len);
          EXPECT_EQ(flipped(before, after, 0, 63), 0);
          continue;
        }
        ASSERT_TRUE(changed);
        const int span = static_cast<int>(std::min<std::uint32_t>(last, len - 1u) - first + 1);
        EXPECT_EQ(flipped(before, after, 0, 63),
                  static_cast<int>(std::min<std::uint32_t>(bits, span * 8)))
            << "len " << int(len) << " bits " << bits;
        EXPECT_EQ(flipped(before, after, 0, static_cast<int>(first) - 1), 0);
        EXPECT_EQ(flipped(before, after, static_cast<int>(first) + span, 63), 0);
        EXPECT_EQ(after.len, before.len);
        EXPECT_EQ(after.id, before.id);
      }
    }
  }
}

TEST(Corrupt, EveryBitOfAByteRangeGetsHit) {
  // Over many draws every candidate bit is chosen sometimes: the positions are not biased.
  fault::Pcg32 rng(3, 1);
  std::uint64_t hits = 0;
  for (int k = 0; k < 2000; ++k) {
    can::Frame f = filled(8, false, 0);
    const can::Frame before = f;
    ASSERT_TRUE(fault::corrupt_frame(f, {1.0, fault::CorruptTarget::payload, 1}, rng));
    for (int i = 0; i < 8; ++i) {
      hits |= std::uint64_t{static_cast<std::uint8_t>(f.data[i] ^ before.data[i])} << (8 * i);
    }
  }
  EXPECT_EQ(hits, ~std::uint64_t{0});
}

TEST(Corrupt, TailToggleAndTransferIdTouchOnlyTheTailByte) {
  fault::Pcg32 rng(11, 2);
  for (const std::uint8_t len : kFdLengths) {
    if (len == 0) continue;
    for (std::uint8_t tail : {0xC0, 0x80, 0x20, 0x5F, 0xFF}) {
      const can::Frame before = filled(len, len > 8, tail);
      can::Frame toggled = before;
      ASSERT_TRUE(fault::corrupt_frame(toggled, {1.0, fault::CorruptTarget::toggle}, rng));
      EXPECT_EQ(toggled.data[len - 1u], tail ^ 0x20);
      EXPECT_EQ(flipped(before, toggled, 0, len - 2), 0);

      can::Frame tid = before;
      ASSERT_TRUE(fault::corrupt_frame(tid, {1.0, fault::CorruptTarget::transfer_id}, rng));
      EXPECT_EQ(tid.data[len - 1u] & 0xE0, tail & 0xE0) << "start, end, toggle kept";
      EXPECT_NE(tid.data[len - 1u] & 0x1F, tail & 0x1F) << "another transfer ID";
      EXPECT_EQ(flipped(before, tid, 0, len - 2), 0);

      for (std::uint32_t bits = 1; bits <= 8; ++bits) {
        can::Frame t = before;
        ASSERT_TRUE(fault::corrupt_frame(t, {1.0, fault::CorruptTarget::tail_byte, bits}, rng));
        EXPECT_EQ(std::popcount(static_cast<unsigned>(t.data[len - 1u] ^ tail)), static_cast<int>(bits));
        EXPECT_EQ(flipped(before, t, 0, len - 2), 0);
      }
    }
  }
}

TEST(Corrupt, TransferIdTakesEveryOtherValue) {
  fault::Pcg32 rng(5, 5);
  std::uint32_t seen = 0;
  for (int k = 0; k < 3000; ++k) {
    can::Frame f = filled(8, false, 0xC0 | 7);
    ASSERT_TRUE(fault::corrupt_frame(f, {1.0, fault::CorruptTarget::transfer_id}, rng));
    seen |= 1u << (f.data[7] & 0x1F);
  }
  EXPECT_EQ(seen, ~(1u << 7));
}

TEST(Corrupt, CrcOnlyInTheFirstFrameOfAMultiFrameTransfer) {
  fault::Pcg32 rng(13, 3);
  // start 1, end 0: the CRC is in bytes 0-1.
  for (std::uint32_t bits = 1; bits <= 16; ++bits) {
    const can::Frame before = filled(8, false, 0x80 | 3);
    can::Frame f = before;
    ASSERT_TRUE(fault::corrupt_frame(f, {1.0, fault::CorruptTarget::crc, bits}, rng));
    EXPECT_EQ(flipped(before, f, 0, 1), static_cast<int>(bits));
    EXPECT_EQ(flipped(before, f, 2, 63), 0);
  }
  // Single-frame transfer (start and end), middle and last frames, too short, remote, empty.
  for (const can::Frame& g : {filled(8, false, 0xC0), filled(8, false, 0x20), filled(5, false, 0x40),
                             filled(2, false, 0x80), filled(0, false, 0)}) {
    can::Frame f = g;
    EXPECT_FALSE(fault::corrupt_frame(f, {1.0, fault::CorruptTarget::crc, 4}, rng));
    EXPECT_EQ(flipped(g, f, 0, 63), 0);
  }
  can::Frame remote = filled(8, false, 0x80);
  remote.rtr = true;
  for (auto t : {fault::CorruptTarget::payload, fault::CorruptTarget::tail_byte,
                 fault::CorruptTarget::toggle, fault::CorruptTarget::transfer_id,
                 fault::CorruptTarget::crc}) {
    can::Frame f = remote;
    EXPECT_FALSE(fault::corrupt_frame(f, {1.0, t, 1}, rng)) << fault::to_string(t);
  }
}
