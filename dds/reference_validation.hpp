// Validation of a received AttitudeReference, before the controller uses it.
//
// A reference comes off the wire: it is checked to be for this vehicle, of a known mode, finite
// in every field, and within the configured limits (unit quaternion within a tolerance, target
// tilt, slew rate and acceleration, profile peak rate, frequency and acceleration). Rejected
// references are counted, and the last reason is published in BenchStatus
// (ReferenceGate::fill_status).
//
// Pure and RT-safe: no allocation, no locks, no I/O (validate_reference, describe_rejection,
// ReferenceGate::check may run in the controller's real-time thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>

#include "dds/idl/adrc_hil.h"

namespace adrc::dds {

// Same values as adrc_msg_RejectReason on the wire (checked by static_assert).
enum class RejectReason : std::uint8_t {
  kNone = adrc_msg_REJECT_NONE,
  kWrongVehicle = adrc_msg_REJECT_WRONG_VEHICLE,
  kUnknownMode = adrc_msg_REJECT_UNKNOWN_MODE,
  kNotFinite = adrc_msg_REJECT_NOT_FINITE,
  kNotUnitQuaternion = adrc_msg_REJECT_NOT_UNIT_QUATERNION,
  kTiltLimit = adrc_msg_REJECT_TILT_LIMIT,
  kSlewRateLimit = adrc_msg_REJECT_SLEW_RATE_LIMIT,
  kAccelLimit = adrc_msg_REJECT_ACCEL_LIMIT,
  kRateLimit = adrc_msg_REJECT_RATE_LIMIT,
  kFrequencyLimit = adrc_msg_REJECT_FREQUENCY_LIMIT,
};

struct ReferenceLimits {
  std::uint16_t vehicle_id = 1;                           // the only vehicle accepted
  double unit_tolerance = 1e-3;                           // | |q| - 1 | allowed, in (0, 0.5]
  double max_tilt_rad = 60.0 * std::numbers::pi / 180.0;  // angle z_D to z_W, in (0, pi]
  double max_slew_rate_rad_s = 3.0;                       // attitude mode, > 0
  double max_accel_rad_s2 = 20.0;                         // slew and profile peak, > 0
  double max_rate_rad_s = 3.0;                            // profile |offset_i|+|amplitude_i|, > 0
  double max_omega_rad_s = 50.0;                          // profile omega_i, > 0

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

struct Rejection {
  RejectReason reason = RejectReason::kNone;
  const char* field = "";  // the offending field, e.g. "omega_rad_s[2]" (static string)
  double value = 0.0;      // its value (SI; vehicle id or mode as a number)
  double limit = 0.0;      // the limit it broke (or the expected value)
};

// std::nullopt when the reference is acceptable; otherwise the first problem found, in this
// order: vehicle, mode (read as raw bytes, any value is safe), finiteness, then the mode's limits.
// Every numeric field must be finite, also those the mode does not use. RT-safe.
std::optional<Rejection> validate_reference(const adrc_msg_AttitudeReference& reference,
                                            const ReferenceLimits& limits) noexcept;

// Short static text of a reason, e.g. "quaternion not unit". RT-safe.
const char* reject_reason_text(RejectReason reason) noexcept;

// Writes "<reason text>: <value> (limit <limit>)" with units into `out` (always terminated,
// truncated to fit) and returns the length written. RT-safe (snprintf, no allocation).
std::size_t describe_rejection(const Rejection& rejection, std::span<char> out) noexcept;

adrc_msg_RejectReason to_wire(RejectReason reason) noexcept;

// True when a and b ask for the same thing: equal vehicle, mode and every parameter; seq,
// stamp_ns and sender are ignored. A controller restarts a profile's time only when the
// request changes, so a sender may repeat a reference (hil-reference --rate) safely. Safe on
// any sample (the mode is compared as bytes, whatever value it holds). RT-safe.
bool same_request(const adrc_msg_AttitudeReference& a,
                  const adrc_msg_AttitudeReference& b) noexcept;

// Validates and counts. One per controller; check() from the thread that consumes references.
class ReferenceGate {
 public:
  explicit ReferenceGate(const ReferenceLimits& limits);  // throws like limits.validate()

  // Validates, counts, remembers the last rejection. RT-safe.
  std::optional<Rejection> check(const adrc_msg_AttitudeReference& reference) noexcept;

  const ReferenceLimits& limits() const noexcept { return limits_; }
  std::uint32_t accepted() const noexcept { return accepted_; }
  std::uint32_t rejected() const noexcept { return rejected_; }
  // Per reason (index: the enum's value).
  std::uint32_t rejected(RejectReason reason) const noexcept;
  const std::optional<Rejection>& last_rejection() const noexcept { return last_; }

  // Copies the counters, the last reason and its description into a BenchStatus. RT-safe.
  void fill_status(adrc_msg_BenchStatus& status) const noexcept;

 private:
  static constexpr std::size_t kReasons = 10;
  ReferenceLimits limits_;
  std::uint32_t accepted_ = 0;
  std::uint32_t rejected_ = 0;
  std::uint32_t per_reason_[kReasons] = {};
  std::optional<Rejection> last_;
};

}  // namespace adrc::dds
