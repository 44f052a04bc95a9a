#include "dds/reference_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::dds {

static_assert(static_cast<int>(RejectReason::kFrequencyLimit) == adrc_msg_REJECT_FREQUENCY_LIMIT);
static_assert(adrc_msg_REJECT_FREQUENCY_LIMIT < 10, "ReferenceGate::kReasons too small");

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr const char* kAxisRate[3] = {"peak rate axis x", "peak rate axis y", "peak rate axis z"};
constexpr const char* kAxisAccel[3] = {"peak accel axis x", "peak accel axis y",
                                       "peak accel axis z"};
constexpr const char* kOmega[3] = {"omega_rad_s[0]", "omega_rad_s[1]", "omega_rad_s[2]"};

void require_in(const char* field, double value, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    throw ConfigError({"ReferenceLimits", field, -1, value_text(value),
                       (lo_open ? "(" : "[") + value_text(lo) + ", " + value_text(hi) + "]", ""});
  }
}

Rejection reject(RejectReason reason, const char* field, double value, double limit) noexcept {
  return Rejection{reason, field, value, limit};
}

// The first non-finite numeric field, or nullptr.
const char* first_non_finite(const adrc_msg_AttitudeReference& r) noexcept {
  struct Field {
    const char* name;
    const double* data;
    int n;
  };
  const Field fields[] = {
      {"q_WD_target", r.q_WD_target, 4},
      {"slew_rate_rad_s", &r.slew_rate_rad_s, 1},
      {"slew_accel_rad_s2", &r.slew_accel_rad_s2, 1},
      {"amplitude_rad_s", r.amplitude_rad_s, 3},
      {"omega_rad_s", r.omega_rad_s, 3},
      {"phase_rad", r.phase_rad, 3},
      {"offset_rad_s", r.offset_rad_s, 3},
  };
  for (const Field& f : fields) {
    for (int i = 0; i < f.n; ++i) {
      if (!std::isfinite(f.data[i])) return f.name;
    }
  }
  return nullptr;
}

std::optional<Rejection> check_attitude(const adrc_msg_AttitudeReference& r,
                                        const ReferenceLimits& limits) noexcept {
  const double* q = r.q_WD_target;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(norm - 1.0) <= limits.unit_tolerance)) {
    return reject(RejectReason::kNotUnitQuaternion, "|q_WD_target|", norm, limits.unit_tolerance);
  }
  // z of D expressed in W, third component: 1 - 2 (q1^2 + q2^2) for a unit quaternion.
  const double n2 = norm * norm;
  const double cos_tilt = std::clamp(1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]) / n2, -1.0, 1.0);
  const double tilt = std::acos(cos_tilt);
  if (tilt > limits.max_tilt_rad) {
    return reject(RejectReason::kTiltLimit, "target tilt", tilt, limits.max_tilt_rad);
  }
  if (!(r.slew_rate_rad_s > 0.0 && r.slew_rate_rad_s <= limits.max_slew_rate_rad_s)) {
    return reject(RejectReason::kSlewRateLimit, "slew_rate_rad_s", r.slew_rate_rad_s,
                  limits.max_slew_rate_rad_s);
  }
  if (!(r.slew_accel_rad_s2 > 0.0 && r.slew_accel_rad_s2 <= limits.max_accel_rad_s2)) {
    return reject(RejectReason::kAccelLimit, "slew_accel_rad_s2", r.slew_accel_rad_s2,
                  limits.max_accel_rad_s2);
  }
  return std::nullopt;
}

std::optional<Rejection> check_profile(const adrc_msg_AttitudeReference& r,
                                       const ReferenceLimits& limits) noexcept {
  for (int i = 0; i < 3; ++i) {
    const double omega = r.omega_rad_s[i];
    if (!(omega >= 0.0 && omega <= limits.max_omega_rad_s)) {
      return reject(RejectReason::kFrequencyLimit, kOmega[i], omega, limits.max_omega_rad_s);
    }
    const double peak_rate = std::abs(r.offset_rad_s[i]) + std::abs(r.amplitude_rad_s[i]);
    if (peak_rate > limits.max_rate_rad_s) {
      return reject(RejectReason::kRateLimit, kAxisRate[i], peak_rate, limits.max_rate_rad_s);
    }
    const double peak_accel = std::abs(r.amplitude_rad_s[i]) * omega;
    if (peak_accel > limits.max_accel_rad_s2) {
      return reject(RejectReason::kAccelLimit, kAxisAccel[i], peak_accel, limits.max_accel_rad_s2);
    }
  }
  return std::nullopt;
}

struct ReasonInfo {
  const char* text;
  const char* unit;  // of value and limit as printed
  double scale;      // SI -> printed unit
};

ReasonInfo reason_info(RejectReason reason) noexcept {
  switch (reason) {
    case RejectReason::kNone:
      return {"accepted", "", 1.0};
    case RejectReason::kWrongVehicle:
      return {"wrong vehicle", "", 1.0};
    case RejectReason::kUnknownMode:
      return {"unknown mode", "", 1.0};
    case RejectReason::kNotFinite:
      return {"not finite", "", 1.0};
    case RejectReason::kNotUnitQuaternion:
      return {"quaternion not unit", "", 1.0};
    case RejectReason::kTiltLimit:
      return {"tilt above limit", " deg", kRadToDeg};
    case RejectReason::kSlewRateLimit:
      return {"slew rate out of range", " rad/s", 1.0};
    case RejectReason::kAccelLimit:
      return {"acceleration above limit", " rad/s^2", 1.0};
    case RejectReason::kRateLimit:
      return {"rate above limit", " rad/s", 1.0};
    case RejectReason::kFrequencyLimit:
      return {"frequency out of range", " rad/s", 1.0};
  }
  return {"unknown reason", "", 1.0};
}

}  // namespace

void ReferenceLimits::validate() const {
  require_in("unit_tolerance", unit_tolerance, 0.0, 0.5, true);
  require_in("max_tilt_rad", max_tilt_rad, 0.0, std::numbers::pi, true);
  require_in("max_slew_rate_rad_s", max_slew_rate_rad_s, 0.0, 1e3, true);
  require_in("max_accel_rad_s2", max_accel_rad_s2, 0.0, 1e5, true);
  require_in("max_rate_rad_s", max_rate_rad_s, 0.0, 1e3, true);
  require_in("max_omega_rad_s", max_omega_rad_s, 0.0, 1e4, true);
}

std::optional<Rejection> validate_reference(const adrc_msg_AttitudeReference& r,
                                            const ReferenceLimits& limits) noexcept {
  if (r.vehicle_id != limits.vehicle_id) {
    return reject(RejectReason::kWrongVehicle, "vehicle_id", r.vehicle_id, limits.vehicle_id);
  }
  // Read as raw bytes: the value may be outside the enum (sent by a buggy C program).
  int mode = 0;
  static_assert(sizeof(mode) == sizeof(r.mode));
  std::memcpy(&mode, &r.mode, sizeof(mode));
  if (mode != adrc_msg_REF_HOLD && mode != adrc_msg_REF_ATTITUDE &&
      mode != adrc_msg_REF_RATE_PROFILE) {
    return reject(RejectReason::kUnknownMode, "mode", mode, adrc_msg_REF_RATE_PROFILE);
  }
  if (const char* field = first_non_finite(r); field != nullptr) {
    return reject(RejectReason::kNotFinite, field, std::nan(""), 0.0);
  }
  switch (mode) {
    case adrc_msg_REF_ATTITUDE:
      return check_attitude(r, limits);
    case adrc_msg_REF_RATE_PROFILE:
      return check_profile(r, limits);
    default:
      return std::nullopt;  // hold
  }
}

const char* reject_reason_text(RejectReason reason) noexcept {
  return reason_info(reason).text;
}

std::size_t describe_rejection(const Rejection& rejection, std::span<char> out) noexcept {
  if (out.empty()) return 0;
  const ReasonInfo info = reason_info(rejection.reason);
  int n = 0;
  switch (rejection.reason) {
    case RejectReason::kNone:
    case RejectReason::kNotFinite:
      n = std::snprintf(out.data(), out.size(), "%s: %s", info.text, rejection.field);
      break;
    case RejectReason::kWrongVehicle:
    case RejectReason::kUnknownMode:
      n = std::snprintf(out.data(), out.size(), "%s: %s %.0f (expected %s%.0f)", info.text,
                        rejection.field, rejection.value,
                        rejection.reason == RejectReason::kUnknownMode ? "0.." : "",
                        rejection.limit);
      break;
    default:
      n = std::snprintf(out.data(), out.size(), "%s: %s %.6g%s (limit %.6g%s)", info.text,
                        rejection.field, rejection.value * info.scale, info.unit,
                        rejection.limit * info.scale, info.unit);
      break;
  }
  if (n < 0) {
    out[0] = '\0';
    return 0;
  }
  return std::min(static_cast<std::size_t>(n), out.size() - 1);
}

adrc_msg_RejectReason to_wire(RejectReason reason) noexcept {
  return static_cast<adrc_msg_RejectReason>(static_cast<int>(reason));
}

bool same_request(const adrc_msg_AttitudeReference& a,
                  const adrc_msg_AttitudeReference& b) noexcept {
  auto eq = [](const double* x, const double* y, int n) { return std::equal(x, x + n, y); };
  // The modes as raw bytes: a sample off the wire may hold any value, and loading one outside
  // the enum's range is undefined behaviour (found by fuzz_reference_gate under UBSan).
  return a.vehicle_id == b.vehicle_id && std::memcmp(&a.mode, &b.mode, sizeof a.mode) == 0 &&
         eq(a.q_WD_target, b.q_WD_target, 4) &&
         a.slew_rate_rad_s == b.slew_rate_rad_s && a.slew_accel_rad_s2 == b.slew_accel_rad_s2 &&
         eq(a.amplitude_rad_s, b.amplitude_rad_s, 3) && eq(a.omega_rad_s, b.omega_rad_s, 3) &&
         eq(a.phase_rad, b.phase_rad, 3) && eq(a.offset_rad_s, b.offset_rad_s, 3);
}

ReferenceGate::ReferenceGate(const ReferenceLimits& limits) : limits_(limits) {
  limits_.validate();
}

std::optional<Rejection> ReferenceGate::check(
    const adrc_msg_AttitudeReference& reference) noexcept {
  std::optional<Rejection> r = validate_reference(reference, limits_);
  if (r) {
    ++rejected_;
    ++per_reason_[static_cast<std::size_t>(r->reason)];
    last_ = r;
  } else {
    ++accepted_;
  }
  return r;
}

std::uint32_t ReferenceGate::rejected(RejectReason reason) const noexcept {
  const auto i = static_cast<std::size_t>(reason);
  return i < kReasons ? per_reason_[i] : 0u;
}

void ReferenceGate::fill_status(adrc_msg_BenchStatus& status) const noexcept {
  status.references_accepted = accepted_;
  status.references_rejected = rejected_;
  if (last_) {
    status.last_reject_reason = to_wire(last_->reason);
    describe_rejection(*last_, std::span<char>(status.last_reject_text));
  } else {
    status.last_reject_reason = adrc_msg_REJECT_NONE;
    status.last_reject_text[0] = '\0';
  }
}

}  // namespace adrc::dds
