// The bench's own frames: IMU samples (plant -> controller) and body-torque commands
// (controller -> plant) at 1 kHz, where DroneCAN's multi-frame float16 types would cost too much.
//
// All on 11-bit standard IDs, so they never collide with DroneCAN's 29-bit IDs (DroneCAN nodes
// ignore standard frames). Lower ID wins arbitration, and a standard frame wins over an
// extended frame with the same 11 top bits: IMU (0x080..) beats commands (0x0C0..) beats every
// DroneCAN transfer with priority >= 1 (RawCommand at priority 8 starts with 0x201).
// All multi-byte fields little-endian (DBC "Intel", @1). Described in can/adrc-hil.dbc and
// docs/protocol.md, which give the same layouts.
//
//   ID     name              len  sender -> receiver   content
//   0x080  ImuRate            8   plant -> controller  int16 rate_x/y/z [1e-3 rad/s] (w_WB_B),
//                                                      uint8 sample_counter, flags: valid, clipped
//   0x081  ImuAttitude        8   plant -> controller  q_WB "smallest three": int16 q_small_0..2
//                                                      [(1/sqrt 2)/32767], uint8 sample_counter,
//                                                      flags: valid, q_largest_index (2 bits)
//   0x088  ImuFd             48   plant -> controller  CAN FD: uint32 counter, uint64 timestamp_us,
//                                                      float32 rate xyz, float32 q0..q3, flags
//   0x0C0  TorqueCommand      8   controller -> plant  int16 torque_x/y/z [1e-6 N m] (B frame),
//                                                      uint8 imu_counter, flags: armed, clipped
//   0x0C8  TorqueCommandFd   32   controller -> plant  CAN FD: uint32 imu_counter,
//                                                      uint64 timestamp_us, float32 torque xyz,
//                                                      flags
//
// Quantisation (worst case, classic frames): rate +-0.5e-3 rad/s; torque +-0.5e-6 N m; attitude
// <= kQuatMaxAngleError_rad (rotation angle between sent and decoded attitude). The value -32768
// is never sent in an int16 field and is rejected (symmetric ranges). Values beyond the range are
// clamped by the encoder and flagged `clipped`.
//
// Decoders reject (and BenchDecoder counts): unknown IDs, wrong length or format (extended, RTR,
// classic/FD mismatch), reserved bits set, non-finite or out-of-range values, and quaternions
// that are not unit (after decoding) or not a valid smallest-three encoding. A decoded q_WB is
// unit norm and sign-canonical (q0 >= 0).
//
// All functions are noexcept, allocation free, O(1) and real-time safe.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "can/frame.hpp"

namespace adrc::can::bench {

inline constexpr std::uint32_t kImuRateId = 0x080;
inline constexpr std::uint32_t kImuAttitudeId = 0x081;
inline constexpr std::uint32_t kImuFdId = 0x088;
inline constexpr std::uint32_t kTorqueCommandId = 0x0C0;
inline constexpr std::uint32_t kTorqueCommandFdId = 0x0C8;

inline constexpr std::uint8_t kClassicLen = 8;
inline constexpr std::uint8_t kImuFdLen = 48;
inline constexpr std::uint8_t kTorqueCommandFdLen = 32;

inline constexpr double kRateLsb_rad_s = 1e-3;
inline constexpr double kRateMax_rad_s = 32767 * kRateLsb_rad_s;  // 32.767 rad/s
inline constexpr double kTorqueLsb_Nm = 1e-6;
inline constexpr double kTorqueMax_Nm = 32767 * kTorqueLsb_Nm;  // 0.032767 N m
// Smallest three: the three components other than the largest lie in [-1/sqrt 2, 1/sqrt 2].
inline constexpr double kQuatSmallMax = 0.70710678118654752440;
inline constexpr double kQuatLsb = kQuatSmallMax / 32767;
// First-order bound: each sent component within e = kQuatLsb/2, the rebuilt largest one within
// 3e (it is >= 1/2), so |dq| <= sqrt(12) e and the angle 2|dq|. See docs/protocol.md.
inline constexpr double kQuatMaxAngleError_rad = 2.0 * 3.4641016151377544 * kQuatLsb / 2.0;
// Unit-norm tolerance: for encoder inputs, for FD decoding, and for a smallest-three encoding.
inline constexpr double kQuatNormTolerance = 1e-3;

// DroneCAN on the bench: default node IDs and priorities (the processes may override them).
// ESC i (RawCommand index i) is node kEscNodeIdBase + i.
inline constexpr std::uint8_t kControllerNodeId = 10;
inline constexpr std::uint8_t kPlantNodeId = 11;
inline constexpr std::uint8_t kEscNodeIdBase = 20;
inline constexpr std::uint8_t kRawCommandPriority = 8;
inline constexpr std::uint8_t kArmingStatusPriority = 16;
inline constexpr std::uint8_t kEscStatusPriority = 16;
inline constexpr std::uint8_t kNodeStatusPriority = 24;

using Vec3 = std::array<double, 3>;
using Quat =
    std::array<double, 4>;  // (q0, q1, q2, q3), scalar first, Hamilton (control/quaternion.hpp)

struct ImuRate {
  Vec3 w_WB_B_rad_s{};  // body angular velocity in B (FLU) [rad/s]
  std::uint8_t sample_counter = 0;
  bool valid = false;
  bool clipped = false;  // a component was beyond +-kRateMax_rad_s and clamped
};

struct ImuAttitude {
  Quat q_WB{1.0, 0.0, 0.0, 0.0};  // attitude of B in W (ENU)
  std::uint8_t sample_counter = 0;
  bool valid = false;
};

struct ImuFd {
  std::uint32_t sample_counter = 0;
  std::uint64_t timestamp_us = 0;  // sample time on the sender's clock [us]
  Vec3 w_WB_B_rad_s{};
  Quat q_WB{1.0, 0.0, 0.0, 0.0};
  bool valid = false;
  bool clipped = false;
};

struct TorqueCommand {
  Vec3 torque_B_Nm{};            // body torque in B [N m]
  std::uint8_t imu_counter = 0;  // sample_counter of the IMU sample this command answers
  bool armed = false;
  bool clipped = false;  // a component was beyond +-kTorqueMax_Nm and clamped
};

struct TorqueCommandFd {
  std::uint32_t imu_counter = 0;
  std::uint64_t timestamp_us = 0;  // when the command was computed, sender's clock [us]
  Vec3 torque_B_Nm{};
  bool armed = false;
  bool clipped = false;
};

enum class BenchStatus : std::int8_t {
  ok = 0,
  unknown_id = -1,
  wrong_length = -2,
  wrong_format = -3,  // extended / RTR / classic-vs-FD mismatch
  reserved_bits = -4,
  non_finite = -5,
  out_of_range = -6,
  invalid_quaternion = -7,
};
const char* to_string(BenchStatus status) noexcept;

// Encoders fill `out` (id, len, data, fd/brs) and return ok, or non_finite / invalid_quaternion
// (|q| - 1 beyond kQuatNormTolerance) without touching `out`. A valid q is normalised first.
// FD frames are sent with bit-rate switch unless brs is false.
BenchStatus encode(const ImuRate& msg, Frame& out) noexcept;
BenchStatus encode(const ImuAttitude& msg, Frame& out) noexcept;
BenchStatus encode(const ImuFd& msg, Frame& out, bool brs = true) noexcept;
BenchStatus encode(const TorqueCommand& msg, Frame& out) noexcept;
BenchStatus encode(const TorqueCommandFd& msg, Frame& out, bool brs = true) noexcept;

BenchStatus decode(const Frame& frame, ImuRate& out) noexcept;
BenchStatus decode(const Frame& frame, ImuAttitude& out) noexcept;
BenchStatus decode(const Frame& frame, ImuFd& out) noexcept;
BenchStatus decode(const Frame& frame, TorqueCommand& out) noexcept;
BenchStatus decode(const Frame& frame, TorqueCommandFd& out) noexcept;

using Message = std::variant<ImuRate, ImuAttitude, ImuFd, TorqueCommand, TorqueCommandFd>;

// Decodes any bench frame by its ID.
BenchStatus decode_frame(const Frame& frame, Message& out) noexcept;

// Name of a bench frame ID ("ImuRate", ...), or empty. JSON `type` is "bench." + name.
std::string_view frame_name(std::uint32_t id) noexcept;

// The smallest-three fields of an ImuAttitude frame as sent (for tools that show DBC signals).
struct SmallestThree {
  std::uint8_t largest_index = 0;
  std::array<std::int16_t, 3> raw{};
};
SmallestThree raw_smallest_three(const Frame& frame) noexcept;

struct BenchCounters {
  std::uint64_t decoded = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t wrong_length = 0;
  std::uint64_t wrong_format = 0;
  std::uint64_t reserved_bits = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t invalid_quaternion = 0;
  void count(BenchStatus status) noexcept;
  std::uint64_t rejected() const noexcept;
};

// Every rejection kind of BenchCounters once (not `decoded`), with the name the summaries give
// it: v(name, count). rejected() is their sum. RT-safe if v is.
template <class V>
void visit_rejections(const BenchCounters& c, V&& v) {
  v("unknown_id", c.unknown_id);
  v("wrong_length", c.wrong_length);
  v("wrong_format", c.wrong_format);
  v("reserved_bits", c.reserved_bits);
  v("non_finite", c.non_finite);
  v("out_of_range", c.out_of_range);
  v("invalid_quaternion", c.invalid_quaternion);
}

// decode_frame plus counters.
class BenchDecoder {
 public:
  BenchStatus decode(const Frame& frame, Message& out) noexcept {
    const BenchStatus s = decode_frame(frame, out);
    counters_.count(s);
    return s;
  }
  const BenchCounters& counters() const noexcept { return counters_; }

 private:
  BenchCounters counters_;
};

// One IMU sample, however it travelled.
struct ImuSample {
  std::uint32_t sample_counter = 0;  // 8-bit on classic frames, 32-bit on FD
  Vec3 w_WB_B_rad_s{};
  Quat q_WB{1.0, 0.0, 0.0, 0.0};
  bool valid = false;
  bool clipped = false;
};

// Pairs the classic ImuRate and ImuAttitude halves of a sample by their counter, in either
// order, and counts samples lost (gaps in the counter between consecutive paired samples; a gap
// of 256 or more samples cannot be seen with an 8-bit counter) and halves left unpaired.
class ImuPairer {
 public:
  struct Counters {
    std::uint64_t paired = 0;
    std::uint64_t lost = 0;      // samples missing between paired samples
    std::uint64_t unpaired = 0;  // halves dropped because the other half never came
  };
  // Returns the sample once both halves with the same counter are in.
  std::optional<ImuSample> add(const ImuRate& rate) noexcept;
  std::optional<ImuSample> add(const ImuAttitude& attitude) noexcept;
  const Counters& counters() const noexcept { return counters_; }

 private:
  std::optional<ImuSample> try_pair() noexcept;
  std::optional<ImuRate> rate_;
  std::optional<ImuAttitude> attitude_;
  std::optional<std::uint8_t> last_counter_;
  Counters counters_;
};

// The frames of one sample: ImuFd (1 frame, 32-bit counter) or ImuRate + ImuAttitude (2 frames,
// counter mod 256). count = 0 when the encoder refused the sample (see encode).
struct ImuFrames {
  std::array<Frame, 2> frames{};
  std::size_t count = 0;
  BenchStatus status = BenchStatus::ok;
};
ImuFrames encode_imu_sample(const ImuSample& sample, bool fd, std::uint64_t timestamp_us) noexcept;

}  // namespace adrc::can::bench
