#include "can/bench_frames.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace adrc::can::bench {
namespace {

constexpr std::int16_t kInt16Max = 32767;
constexpr std::int16_t kInt16Reserved = -32768;

// Flag bits.
constexpr std::uint8_t kFlagValid = 0x01;    // ImuRate, ImuAttitude, ImuFd
constexpr std::uint8_t kFlagClipped = 0x02;  // ImuRate, ImuFd, TorqueCommand(Fd)
constexpr std::uint8_t kFlagArmed = 0x01;    // TorqueCommand(Fd)
constexpr unsigned kLargestShift = 1;        // ImuAttitude: bits 1..2
constexpr std::uint8_t kRateFlags = kFlagValid | kFlagClipped;
constexpr std::uint8_t kAttitudeFlags = kFlagValid | (0x3u << kLargestShift);
constexpr std::uint8_t kTorqueFlags = kFlagArmed | kFlagClipped;

// Little-endian field access.
void put_u16(Frame& f, std::size_t at, std::uint16_t v) noexcept {
  f.data[at] = static_cast<std::uint8_t>(v);
  f.data[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(Frame& f, std::size_t at, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(Frame& f, std::size_t at, std::uint64_t v) noexcept {
  for (std::size_t i = 0; i < 8; ++i) f.data[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_f32(Frame& f, std::size_t at, float v) noexcept {
  put_u32(f, at, std::bit_cast<std::uint32_t>(v));
}
std::int16_t get_i16(const Frame& f, std::size_t at) noexcept {
  return static_cast<std::int16_t>(f.data[at] | (f.data[at + 1] << 8));
}
std::uint32_t get_u32(const Frame& f, std::size_t at) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{f.data[at + i]} << (8 * i);
  return v;
}
std::uint64_t get_u64(const Frame& f, std::size_t at) noexcept {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= std::uint64_t{f.data[at + i]} << (8 * i);
  return v;
}
double get_f32(const Frame& f, std::size_t at) noexcept {
  return static_cast<double>(std::bit_cast<float>(get_u32(f, at)));
}

bool all_finite(const double* v, std::size_t n) noexcept {
  return std::all_of(v, v + n, [](double x) { return std::isfinite(x); });
}

// round(v / lsb) clamped to +-32767; sets clipped when v was beyond the range.
std::int16_t quantise(double v, double lsb, bool& clipped) noexcept {
  const double counts = std::round(v / lsb);
  if (counts > kInt16Max || counts < -kInt16Max) {
    clipped = true;
    return counts > 0 ? kInt16Max : static_cast<std::int16_t>(-kInt16Max);
  }
  return static_cast<std::int16_t>(counts);
}

// Encodes a Vec3 into three int16 at bytes 0..5.
bool put_vec3_i16(Frame& f, const Vec3& v, double lsb) noexcept {
  bool clipped = false;
  for (std::size_t i = 0; i < 3; ++i) {
    put_u16(f, 2 * i, static_cast<std::uint16_t>(quantise(v[i], lsb, clipped)));
  }
  return clipped;
}

// Decodes three int16 at bytes 0..5; false if one holds the reserved value.
bool get_vec3_i16(const Frame& f, double lsb, Vec3& v) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    const std::int16_t raw = get_i16(f, 2 * i);
    if (raw == kInt16Reserved) return false;
    v[i] = raw * lsb;
  }
  return true;
}

// Clamps each component to +-max; true if one was clamped.
bool clamp_vec3(Vec3& v, double max) noexcept {
  bool clipped = false;
  for (double& x : v) {
    if (std::abs(x) > max) {
      clipped = true;
      x = std::clamp(x, -max, max);
    }
  }
  return clipped;
}

bool in_range(const Vec3& v, double max) noexcept {
  return std::all_of(v.begin(), v.end(), [max](double x) { return std::abs(x) <= max; });
}

// The float32 nearest to v (already clamped to +-max) that does not exceed the range: the
// rounding of +-max itself could (float(0.032767) > 0.032767).
float to_f32_within(double v, double max) noexcept {
  float f = static_cast<float>(v);
  if (std::abs(static_cast<double>(f)) > max) f = std::nextafter(f, 0.0f);
  return f;
}

double norm(const Quat& q) noexcept {
  return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

// Normalised q, or nullopt if not finite or its norm is far from 1.
std::optional<Quat> unit(const Quat& q) noexcept {
  if (!all_finite(q.data(), 4)) return std::nullopt;
  const double n = norm(q);
  if (!(std::abs(n - 1.0) <= kQuatNormTolerance)) return std::nullopt;
  return Quat{q[0] / n, q[1] / n, q[2] / n, q[3] / n};
}

// Sign-canonical form, as control::quat_canonical: q0 >= 0; for q0 == 0 the first non-zero
// component positive.
Quat canonical(const Quat& q) noexcept {
  for (double c : q) {
    if (c > 0.0) return q;
    if (c < 0.0) return Quat{-q[0], -q[1], -q[2], -q[3]};
  }
  return q;
}

Frame classic_frame(std::uint32_t id) noexcept {
  Frame f;
  f.id = id;
  f.len = kClassicLen;
  return f;
}

Frame fd_frame(std::uint32_t id, std::uint8_t len, bool brs) noexcept {
  Frame f;
  f.id = id;
  f.len = len;
  f.fd = true;
  f.brs = brs;
  return f;
}

// Checks ID, format and length; a mismatching format (extended, RTR, classic/FD) is
// wrong_format, a mismatching length wrong_length.
BenchStatus check_frame(const Frame& f, std::uint32_t id, bool fd, std::uint8_t len) noexcept {
  if (f.extended || f.id != id) return BenchStatus::unknown_id;
  if (f.rtr || f.fd != fd) return BenchStatus::wrong_format;
  if (f.len != len) return BenchStatus::wrong_length;
  return BenchStatus::ok;
}

bool reserved_zero(const Frame& f, std::size_t from, std::size_t to) noexcept {
  return std::all_of(f.data.begin() + static_cast<std::ptrdiff_t>(from),
                     f.data.begin() + static_cast<std::ptrdiff_t>(to),
                     [](std::uint8_t b) { return b == 0; });
}

}  // namespace

const char* to_string(BenchStatus status) noexcept {
  switch (status) {
    case BenchStatus::ok:
      return "ok";
    case BenchStatus::unknown_id:
      return "unknown_id";
    case BenchStatus::wrong_length:
      return "wrong_length";
    case BenchStatus::wrong_format:
      return "wrong_format";
    case BenchStatus::reserved_bits:
      return "reserved_bits";
    case BenchStatus::non_finite:
      return "non_finite";
    case BenchStatus::out_of_range:
      return "out_of_range";
    case BenchStatus::invalid_quaternion:
      return "invalid_quaternion";
  }
  return "unknown";
}

// ---- ImuRate ------------------------------------------------------------------------------

BenchStatus encode(const ImuRate& msg, Frame& out) noexcept {
  if (!all_finite(msg.w_WB_B_rad_s.data(), 3)) return BenchStatus::non_finite;
  Frame f = classic_frame(kImuRateId);
  const bool clipped = put_vec3_i16(f, msg.w_WB_B_rad_s, kRateLsb_rad_s) || msg.clipped;
  f.data[6] = msg.sample_counter;
  f.data[7] =
      static_cast<std::uint8_t>((msg.valid ? kFlagValid : 0) | (clipped ? kFlagClipped : 0));
  out = f;
  return BenchStatus::ok;
}

BenchStatus decode(const Frame& f, ImuRate& out) noexcept {
  if (const BenchStatus s = check_frame(f, kImuRateId, false, kClassicLen); s != BenchStatus::ok) {
    return s;
  }
  if ((f.data[7] & ~kRateFlags) != 0) return BenchStatus::reserved_bits;
  ImuRate m;
  if (!get_vec3_i16(f, kRateLsb_rad_s, m.w_WB_B_rad_s)) return BenchStatus::out_of_range;
  m.sample_counter = f.data[6];
  m.valid = (f.data[7] & kFlagValid) != 0;
  m.clipped = (f.data[7] & kFlagClipped) != 0;
  out = m;
  return BenchStatus::ok;
}

// ---- ImuAttitude (smallest three) ---------------------------------------------------------

BenchStatus encode(const ImuAttitude& msg, Frame& out) noexcept {
  const std::optional<Quat> q = unit(msg.q_WB);
  if (!q) {
    return all_finite(msg.q_WB.data(), 4) ? BenchStatus::invalid_quaternion
                                          : BenchStatus::non_finite;
  }
  std::size_t largest = 0;
  for (std::size_t i = 1; i < 4; ++i) {
    if (std::abs((*q)[i]) > std::abs((*q)[largest])) largest = i;
  }
  // Send the attitude with the largest component positive (q and -q are the same attitude).
  const double sign = (*q)[largest] < 0.0 ? -1.0 : 1.0;
  Frame f = classic_frame(kImuAttitudeId);
  bool clipped = false;  // only by rounding at exactly 1/sqrt(2): harmless
  std::size_t slot = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (i == largest) continue;
    put_u16(f, 2 * slot++, static_cast<std::uint16_t>(quantise(sign * (*q)[i], kQuatLsb, clipped)));
  }
  f.data[6] = msg.sample_counter;
  f.data[7] = static_cast<std::uint8_t>((msg.valid ? kFlagValid : 0) | (largest << kLargestShift));
  out = f;
  return BenchStatus::ok;
}

SmallestThree raw_smallest_three(const Frame& f) noexcept {
  SmallestThree s;
  s.largest_index = static_cast<std::uint8_t>((f.data[7] >> kLargestShift) & 0x3u);
  for (std::size_t i = 0; i < 3; ++i) s.raw[i] = get_i16(f, 2 * i);
  return s;
}

BenchStatus decode(const Frame& f, ImuAttitude& out) noexcept {
  if (const BenchStatus s = check_frame(f, kImuAttitudeId, false, kClassicLen);
      s != BenchStatus::ok) {
    return s;
  }
  if ((f.data[7] & ~kAttitudeFlags) != 0) return BenchStatus::reserved_bits;
  const SmallestThree s = raw_smallest_three(f);
  Quat q{};
  double sum_sq = 0.0;
  double max_small = 0.0;
  std::size_t slot = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (i == s.largest_index) continue;
    const std::int16_t raw = s.raw[slot++];
    if (raw == kInt16Reserved) return BenchStatus::out_of_range;
    q[i] = raw * kQuatLsb;
    sum_sq += q[i] * q[i];
    max_small = std::max(max_small, std::abs(q[i]));
  }
  // A unit quaternion's three smallest components have a squared sum of at most 3/4, and none
  // exceeds the largest one (allowing for quantisation).
  if (sum_sq > 1.0 + kQuatNormTolerance) return BenchStatus::invalid_quaternion;
  const double largest = std::sqrt(std::max(0.0, 1.0 - sum_sq));
  if (max_small > largest + kQuatNormTolerance) return BenchStatus::invalid_quaternion;
  q[s.largest_index] = largest;
  const double n = norm(q);
  ImuAttitude m;
  m.q_WB = canonical(Quat{q[0] / n, q[1] / n, q[2] / n, q[3] / n});
  m.sample_counter = f.data[6];
  m.valid = (f.data[7] & kFlagValid) != 0;
  out = m;
  return BenchStatus::ok;
}

// ---- ImuFd --------------------------------------------------------------------------------
// 0 counter u32 | 4 timestamp_us u64 | 12 rate xyz f32 | 24 q0..q3 f32 | 40 flags | 41..47 zero

BenchStatus encode(const ImuFd& msg, Frame& out, bool brs) noexcept {
  if (!all_finite(msg.w_WB_B_rad_s.data(), 3) || !all_finite(msg.q_WB.data(), 4)) {
    return BenchStatus::non_finite;
  }
  const std::optional<Quat> q = unit(msg.q_WB);
  if (!q) return BenchStatus::invalid_quaternion;
  Vec3 w = msg.w_WB_B_rad_s;
  const bool clipped = clamp_vec3(w, kRateMax_rad_s) || msg.clipped;
  Frame f = fd_frame(kImuFdId, kImuFdLen, brs);
  put_u32(f, 0, msg.sample_counter);
  put_u64(f, 4, msg.timestamp_us);
  for (std::size_t i = 0; i < 3; ++i) put_f32(f, 12 + 4 * i, to_f32_within(w[i], kRateMax_rad_s));
  const Quat qc = canonical(*q);
  for (std::size_t i = 0; i < 4; ++i) put_f32(f, 24 + 4 * i, static_cast<float>(qc[i]));
  f.data[40] =
      static_cast<std::uint8_t>((msg.valid ? kFlagValid : 0) | (clipped ? kFlagClipped : 0));
  out = f;
  return BenchStatus::ok;
}

BenchStatus decode(const Frame& f, ImuFd& out) noexcept {
  if (const BenchStatus s = check_frame(f, kImuFdId, true, kImuFdLen); s != BenchStatus::ok) {
    return s;
  }
  if ((f.data[40] & ~kRateFlags) != 0 || !reserved_zero(f, 41, kImuFdLen)) {
    return BenchStatus::reserved_bits;
  }
  ImuFd m;
  m.sample_counter = get_u32(f, 0);
  m.timestamp_us = get_u64(f, 4);
  for (std::size_t i = 0; i < 3; ++i) m.w_WB_B_rad_s[i] = get_f32(f, 12 + 4 * i);
  Quat q{};
  for (std::size_t i = 0; i < 4; ++i) q[i] = get_f32(f, 24 + 4 * i);
  if (!all_finite(m.w_WB_B_rad_s.data(), 3) || !all_finite(q.data(), 4)) {
    return BenchStatus::non_finite;
  }
  if (!in_range(m.w_WB_B_rad_s, kRateMax_rad_s)) return BenchStatus::out_of_range;
  const std::optional<Quat> qu = unit(q);
  if (!qu) return BenchStatus::invalid_quaternion;
  m.q_WB = canonical(*qu);
  m.valid = (f.data[40] & kFlagValid) != 0;
  m.clipped = (f.data[40] & kFlagClipped) != 0;
  out = m;
  return BenchStatus::ok;
}

// ---- TorqueCommand ------------------------------------------------------------------------

BenchStatus encode(const TorqueCommand& msg, Frame& out) noexcept {
  if (!all_finite(msg.torque_B_Nm.data(), 3)) return BenchStatus::non_finite;
  Frame f = classic_frame(kTorqueCommandId);
  const bool clipped = put_vec3_i16(f, msg.torque_B_Nm, kTorqueLsb_Nm) || msg.clipped;
  f.data[6] = msg.imu_counter;
  f.data[7] =
      static_cast<std::uint8_t>((msg.armed ? kFlagArmed : 0) | (clipped ? kFlagClipped : 0));
  out = f;
  return BenchStatus::ok;
}

BenchStatus decode(const Frame& f, TorqueCommand& out) noexcept {
  if (const BenchStatus s = check_frame(f, kTorqueCommandId, false, kClassicLen);
      s != BenchStatus::ok) {
    return s;
  }
  if ((f.data[7] & ~kTorqueFlags) != 0) return BenchStatus::reserved_bits;
  TorqueCommand m;
  if (!get_vec3_i16(f, kTorqueLsb_Nm, m.torque_B_Nm)) return BenchStatus::out_of_range;
  m.imu_counter = f.data[6];
  m.armed = (f.data[7] & kFlagArmed) != 0;
  m.clipped = (f.data[7] & kFlagClipped) != 0;
  out = m;
  return BenchStatus::ok;
}

// ---- TorqueCommandFd ----------------------------------------------------------------------
// 0 imu_counter u32 | 4 timestamp_us u64 | 12 torque xyz f32 | 24 flags | 25..31 zero

BenchStatus encode(const TorqueCommandFd& msg, Frame& out, bool brs) noexcept {
  if (!all_finite(msg.torque_B_Nm.data(), 3)) return BenchStatus::non_finite;
  Vec3 t = msg.torque_B_Nm;
  const bool clipped = clamp_vec3(t, kTorqueMax_Nm) || msg.clipped;
  Frame f = fd_frame(kTorqueCommandFdId, kTorqueCommandFdLen, brs);
  put_u32(f, 0, msg.imu_counter);
  put_u64(f, 4, msg.timestamp_us);
  for (std::size_t i = 0; i < 3; ++i) put_f32(f, 12 + 4 * i, to_f32_within(t[i], kTorqueMax_Nm));
  f.data[24] =
      static_cast<std::uint8_t>((msg.armed ? kFlagArmed : 0) | (clipped ? kFlagClipped : 0));
  out = f;
  return BenchStatus::ok;
}

BenchStatus decode(const Frame& f, TorqueCommandFd& out) noexcept {
  if (const BenchStatus s = check_frame(f, kTorqueCommandFdId, true, kTorqueCommandFdLen);
      s != BenchStatus::ok) {
    return s;
  }
  if ((f.data[24] & ~kTorqueFlags) != 0 || !reserved_zero(f, 25, kTorqueCommandFdLen)) {
    return BenchStatus::reserved_bits;
  }
  TorqueCommandFd m;
  m.imu_counter = get_u32(f, 0);
  m.timestamp_us = get_u64(f, 4);
  for (std::size_t i = 0; i < 3; ++i) m.torque_B_Nm[i] = get_f32(f, 12 + 4 * i);
  if (!all_finite(m.torque_B_Nm.data(), 3)) return BenchStatus::non_finite;
  if (!in_range(m.torque_B_Nm, kTorqueMax_Nm)) return BenchStatus::out_of_range;
  m.armed = (f.data[24] & kFlagArmed) != 0;
  m.clipped = (f.data[24] & kFlagClipped) != 0;
  out = m;
  return BenchStatus::ok;
}

// ---- dispatch, counters, pairing ----------------------------------------------------------

namespace {
template <class M>
BenchStatus decode_as(const Frame& f, Message& out) noexcept {
  M m;
  const BenchStatus s = decode(f, m);
  if (s == BenchStatus::ok) out = m;
  return s;
}
}  // namespace

BenchStatus decode_frame(const Frame& f, Message& out) noexcept {
  if (f.extended) return BenchStatus::unknown_id;
  switch (f.id) {
    case kImuRateId:
      return decode_as<ImuRate>(f, out);
    case kImuAttitudeId:
      return decode_as<ImuAttitude>(f, out);
    case kImuFdId:
      return decode_as<ImuFd>(f, out);
    case kTorqueCommandId:
      return decode_as<TorqueCommand>(f, out);
    case kTorqueCommandFdId:
      return decode_as<TorqueCommandFd>(f, out);
    default:
      return BenchStatus::unknown_id;
  }
}

std::string_view frame_name(std::uint32_t id) noexcept {
  switch (id) {
    case kImuRateId:
      return "ImuRate";
    case kImuAttitudeId:
      return "ImuAttitude";
    case kImuFdId:
      return "ImuFd";
    case kTorqueCommandId:
      return "TorqueCommand";
    case kTorqueCommandFdId:
      return "TorqueCommandFd";
    default:
      return {};
  }
}

void BenchCounters::count(BenchStatus s) noexcept {
  switch (s) {
    case BenchStatus::ok:
      ++decoded;
      break;
    case BenchStatus::unknown_id:
      ++unknown_id;
      break;
    case BenchStatus::wrong_length:
      ++wrong_length;
      break;
    case BenchStatus::wrong_format:
      ++wrong_format;
      break;
    case BenchStatus::reserved_bits:
      ++reserved_bits;
      break;
    case BenchStatus::non_finite:
      ++non_finite;
      break;
    case BenchStatus::out_of_range:
      ++out_of_range;
      break;
    case BenchStatus::invalid_quaternion:
      ++invalid_quaternion;
      break;
  }
}

std::uint64_t BenchCounters::rejected() const noexcept {
  std::uint64_t sum = 0;
  visit_rejections(*this, [&sum](const char*, std::uint64_t n) noexcept { sum += n; });
  return sum;
}

std::optional<ImuSample> ImuPairer::add(const ImuRate& rate) noexcept {
  if (rate_) ++counters_.unpaired;  // its attitude half never came
  rate_ = rate;
  return try_pair();
}

std::optional<ImuSample> ImuPairer::add(const ImuAttitude& attitude) noexcept {
  if (attitude_) ++counters_.unpaired;
  attitude_ = attitude;
  return try_pair();
}

std::optional<ImuSample> ImuPairer::try_pair() noexcept {
  if (!rate_ || !attitude_) return std::nullopt;
  if (rate_->sample_counter != attitude_->sample_counter) {
    // Keep the newer half (the one just added is newer unless the counter wrapped backwards:
    // by the 8-bit distance, whichever is ahead).
    const auto ahead = static_cast<std::uint8_t>(rate_->sample_counter - attitude_->sample_counter);
    if (ahead < 128) {
      attitude_.reset();
    } else {
      rate_.reset();
    }
    ++counters_.unpaired;
    return std::nullopt;
  }
  ImuSample s;
  s.sample_counter = rate_->sample_counter;
  s.w_WB_B_rad_s = rate_->w_WB_B_rad_s;
  s.q_WB = attitude_->q_WB;
  s.valid = rate_->valid && attitude_->valid;
  s.clipped = rate_->clipped;
  if (last_counter_) {
    counters_.lost += static_cast<std::uint8_t>(s.sample_counter - *last_counter_ - 1);
  }
  last_counter_ = static_cast<std::uint8_t>(s.sample_counter);
  ++counters_.paired;
  rate_.reset();
  attitude_.reset();
  return s;
}

ImuFrames encode_imu_sample(const ImuSample& sample, bool fd, std::uint64_t timestamp_us) noexcept {
  ImuFrames out;
  if (fd) {
    const ImuFd m{sample.sample_counter, timestamp_us, sample.w_WB_B_rad_s,
                  sample.q_WB,           sample.valid, sample.clipped};
    out.status = encode(m, out.frames[0]);
    out.count = out.status == BenchStatus::ok ? 1 : 0;
    return out;
  }
  const auto counter = static_cast<std::uint8_t>(sample.sample_counter);
  out.status =
      encode(ImuRate{sample.w_WB_B_rad_s, counter, sample.valid, sample.clipped}, out.frames[0]);
  if (out.status == BenchStatus::ok) {
    out.status = encode(ImuAttitude{sample.q_WB, counter, sample.valid}, out.frames[1]);
  }
  out.count = out.status == BenchStatus::ok ? 2 : 0;
  return out;
}

}  // namespace adrc::can::bench
