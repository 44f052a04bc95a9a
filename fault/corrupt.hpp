// Payload corruption of one frame (fault::Corrupt): bit flips in the data, the DroneCAN tail byte
// (start[7] end[6] toggle[5] transfer_id[4:0], the last data byte) and the transfer CRC (bytes 0-1
// of the first frame of a multi-frame transfer: start set, end clear). docs/protocol.md.
// Pure, noexcept, allocation free, RT-safe.
#pragma once

#include "can/frame.hpp"
#include "fault/plan.hpp"
#include "fault/rng.hpp"

namespace adrc::fault {

// Changes `frame` as `c.target` says, drawing from `rng`. Exactly min(c.bits, bits available)
// distinct bits are flipped (toggle: one; transfer_id: the 5-bit field becomes another value).
// Returns false and leaves the frame alone when the target is not in it: a remote frame or no
// data byte (every target), no byte in [first_byte, last_byte] (payload), not the first frame
// of a multi-frame transfer or shorter than 3 bytes (crc).
bool corrupt_frame(can::Frame& frame, const Corrupt& c, Pcg32& rng) noexcept;

// Flips `bits` distinct bits among bits [first_bit, first_bit + nbits) of `data` (bit i is bit
// i % 8 of byte i / 8); bits > nbits flips all of them. nbits <= 512.
void flip_distinct_bits(std::uint8_t* data, std::uint32_t first_bit, std::uint32_t nbits,
                        std::uint32_t bits, Pcg32& rng) noexcept;

}  // namespace adrc::fault
