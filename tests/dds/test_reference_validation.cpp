// Validation of received references: a table of invalid references (NaN, non-unit, out of
// limits, wrong vehicle, unknown mode) is rejected with the right reason and counted; valid
// ones, at and inside the limits, are accepted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "control/quaternion.hpp"
#include "dds/names.hpp"
#include "dds/reference_builders.hpp"
#include "dds/reference_validation.hpp"

namespace adrc::dds {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint16_t kVehicle = 7;

ReferenceLimits limits() {
  ReferenceLimits l;
  l.vehicle_id = kVehicle;
  return l;
}

adrc_msg_AttitudeReference attitude_rpy_deg(double r, double p, double y) {
  const control::Quat q = control::quat_from_euler_rpy(r * kDeg, p * kDeg, y * kDeg);
  return make_attitude_reference(kVehicle, {q(0), q(1), q(2), q(3)});
}

// Every double of the sample, by name, to put a NaN / Inf in each in turn.
std::vector<std::pair<std::string, double*>> numeric_fields(adrc_msg_AttitudeReference& r) {
  std::vector<std::pair<std::string, double*>> f;
  for (int i = 0; i < 4; ++i) f.push_back({"q_WD_target", &r.q_WD_target[i]});
  f.push_back({"slew_rate_rad_s", &r.slew_rate_rad_s});
  f.push_back({"slew_accel_rad_s2", &r.slew_accel_rad_s2});
  for (int i = 0; i < 3; ++i) {
    f.push_back({"amplitude_rad_s", &r.amplitude_rad_s[i]});
    f.push_back({"omega_rad_s", &r.omega_rad_s[i]});
    f.push_back({"phase_rad", &r.phase_rad[i]});
    f.push_back({"offset_rad_s", &r.offset_rad_s[i]});
  }
  return f;
}

std::vector<adrc_msg_AttitudeReference> valid_bases() {
  return {make_hold_reference(kVehicle), attitude_rpy_deg(10, -5, 45),
          make_paper_reference(kVehicle)};
}

TEST(ValidateReference, AcceptsEveryModesValidReference) {
  for (const auto& r : valid_bases()) {
    EXPECT_FALSE(validate_reference(r, limits()).has_value()) << mode_name(r.mode);
  }
}

TEST(ValidateReference, RejectsNonFiniteInEveryFieldOfEveryMode) {
  const double bad_values[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  int cases = 0;
  for (const auto& base : valid_bases()) {
    adrc_msg_AttitudeReference r = base;
    for (auto& [name, field] : numeric_fields(r)) {
      for (const double bad : bad_values) {
        const double saved = *field;
        *field = bad;
        const auto rej = validate_reference(r, limits());
        ASSERT_TRUE(rej.has_value()) << name << " = " << bad;
        EXPECT_EQ(rej->reason, RejectReason::kNotFinite) << name;
        EXPECT_EQ(std::string(rej->field), name);
        *field = saved;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 3 * 18 * 3);
}

TEST(ValidateReference, RejectsWrongVehicleBeforeAnythingElse) {
  for (auto r : valid_bases()) {
    for (const std::uint16_t v :
         {std::uint16_t{0}, std::uint16_t{6}, std::uint16_t{8}, std::uint16_t{65535}}) {
      r.vehicle_id = v;
      r.slew_rate_rad_s = std::nan("");  // also broken, but the vehicle is checked first
      const auto rej = validate_reference(r, limits());
      ASSERT_TRUE(rej.has_value());
      EXPECT_EQ(rej->reason, RejectReason::kWrongVehicle);
      EXPECT_EQ(rej->value, v);
      EXPECT_EQ(rej->limit, kVehicle);
    }
  }
}

TEST(ValidateReference, RejectsUnknownMode) {
  for (const int mode : {3, 4, 100, -1}) {
    auto r = make_hold_reference(kVehicle);
    std::memcpy(&r.mode, &mode, sizeof(mode));  // a value outside the enum, as raw bytes
    const auto rej = validate_reference(r, limits());
    ASSERT_TRUE(rej.has_value()) << mode;
    EXPECT_EQ(rej->reason, RejectReason::kUnknownMode);
    EXPECT_EQ(rej->value, mode);
  }
}

TEST(ValidateReference, UnitToleranceOverAGridOfScales) {
  const double tol = limits().unit_tolerance;
  for (const double scale : {0.0, 0.5, 0.99, 1.0 - 2 * tol, 1.0 + 2 * tol, 1.01, 2.0}) {
    auto r = attitude_rpy_deg(20, 10, -30);
    for (double& c : r.q_WD_target) c *= scale;
    const auto rej = validate_reference(r, limits());
    ASSERT_TRUE(rej.has_value()) << scale;
    EXPECT_EQ(rej->reason, RejectReason::kNotUnitQuaternion) << scale;
    EXPECT_NEAR(rej->value, scale, 1e-12);
  }
  for (const double scale : {1.0 - 0.5 * tol, 1.0, 1.0 + 0.5 * tol}) {
    auto r = attitude_rpy_deg(20, 10, -30);
    for (double& c : r.q_WD_target) c *= scale;
    EXPECT_FALSE(validate_reference(r, limits()).has_value()) << scale;
  }
}

TEST(ValidateReference, TiltLimitOverAGridOfAttitudesIncludingAntipodal) {
  const double max_tilt_deg = limits().max_tilt_rad / kDeg;
  for (double roll = -180; roll <= 180; roll += 15) {
    for (double pitch = -85; pitch <= 85; pitch += 17) {
      for (const double yaw : {-170.0, 0.0, 90.0}) {
        for (const double sign : {1.0, -1.0}) {  // q and -q: the same attitude
          auto r = attitude_rpy_deg(roll, pitch, yaw);
          for (double& c : r.q_WD_target) c *= sign;
          const double tilt_deg = std::acos(std::cos(roll * kDeg) * std::cos(pitch * kDeg)) / kDeg;
          const auto rej = validate_reference(r, limits());
          if (tilt_deg > max_tilt_deg + 1e-9) {
            ASSERT_TRUE(rej.has_value()) << roll << " " << pitch << " " << yaw;
            EXPECT_EQ(rej->reason, RejectReason::kTiltLimit);
            EXPECT_NEAR(rej->value / kDeg, tilt_deg, 1e-6);
          } else if (tilt_deg < max_tilt_deg - 1e-9) {
            EXPECT_FALSE(rej.has_value()) << roll << " " << pitch << " " << yaw;
          }
        }
      }
    }
  }
}

struct Case {
  const char* name;
  std::function<void(adrc_msg_AttitudeReference&)> mutate;
  std::optional<RejectReason> expected;
};

std::vector<Case> limit_cases() {
  const ReferenceLimits l = limits();
  using R = RejectReason;
  return {
      {"slew rate zero", [](auto& r) { r.slew_rate_rad_s = 0.0; }, R::kSlewRateLimit},
      {"slew rate negative", [](auto& r) { r.slew_rate_rad_s = -0.1; }, R::kSlewRateLimit},
      {"slew rate above max", [l](auto& r) { r.slew_rate_rad_s = l.max_slew_rate_rad_s * 1.01; },
       R::kSlewRateLimit},
      {"slew rate at max", [l](auto& r) { r.slew_rate_rad_s = l.max_slew_rate_rad_s; }, {}},
      {"slew accel zero", [](auto& r) { r.slew_accel_rad_s2 = 0.0; }, R::kAccelLimit},
      {"slew accel above max", [l](auto& r) { r.slew_accel_rad_s2 = l.max_accel_rad_s2 + 1; },
       R::kAccelLimit},
      {"slew accel at max", [l](auto& r) { r.slew_accel_rad_s2 = l.max_accel_rad_s2; }, {}},
  };
}

TEST(ValidateReference, AttitudeSlewLimitsTable) {
  for (const Case& c : limit_cases()) {
    auto r = attitude_rpy_deg(5, 5, 5);
    c.mutate(r);
    const auto rej = validate_reference(r, limits());
    ASSERT_EQ(rej.has_value(), c.expected.has_value()) << c.name;
    if (rej) {
      EXPECT_EQ(rej->reason, *c.expected) << c.name;
    }
  }
  // Hold ignores the slew fields (as long as they are finite).
  auto hold = make_hold_reference(kVehicle);
  hold.slew_rate_rad_s = -1.0;
  EXPECT_FALSE(validate_reference(hold, limits()).has_value());
}

TEST(ValidateReference, ProfileLimitsOnEveryAxis) {
  const ReferenceLimits l = limits();
  for (int axis = 0; axis < 3; ++axis) {
    auto base = make_paper_reference(kVehicle);
    auto r = base;
    r.omega_rad_s[axis] = -0.1;
    ASSERT_TRUE(validate_reference(r, l));
    EXPECT_EQ(validate_reference(r, l)->reason, RejectReason::kFrequencyLimit) << axis;

    r = base;
    r.omega_rad_s[axis] = l.max_omega_rad_s * 1.001;
    r.amplitude_rad_s[axis] = 0.0;  // no acceleration: only the frequency is wrong
    EXPECT_EQ(validate_reference(r, l)->reason, RejectReason::kFrequencyLimit) << axis;

    r = base;
    r.offset_rad_s[axis] = -(l.max_rate_rad_s - r.amplitude_rad_s[axis]) - 0.01;
    EXPECT_EQ(validate_reference(r, l)->reason, RejectReason::kRateLimit) << axis;
    r.offset_rad_s[axis] += 0.02;  // peak now just inside
    EXPECT_FALSE(validate_reference(r, l).has_value()) << axis;

    r = base;
    r.amplitude_rad_s[axis] = 1.0;
    r.omega_rad_s[axis] = l.max_accel_rad_s2 * 1.01;  // peak accel = a * omega
    EXPECT_EQ(validate_reference(r, l)->reason, RejectReason::kAccelLimit) << axis;
    r.omega_rad_s[axis] = l.max_accel_rad_s2 * 0.99;
    EXPECT_FALSE(validate_reference(r, l).has_value()) << axis;
  }
}

TEST(ValidateReference, ThePapersProfileAndConstantRatesAreAccepted) {
  EXPECT_FALSE(validate_reference(make_paper_reference(kVehicle), limits()).has_value());
  for (double w = -2.9; w <= 2.9; w += 0.58) {
    EXPECT_FALSE(validate_reference(make_constant_rate_reference(kVehicle, {w, -w, w}), limits()))
        << w;
  }
  EXPECT_EQ(
      validate_reference(make_constant_rate_reference(kVehicle, {0, 3.5, 0}), limits())->reason,
      RejectReason::kRateLimit);
}

TEST(ReferenceLimits, EachFieldOutOfRangeIsNamed) {
  struct Bad {
    const char* field;
    std::function<void(ReferenceLimits&)> set;
  };
  const Bad bad[] = {
      {"unit_tolerance", [](auto& l) { l.unit_tolerance = 0.0; }},
      {"unit_tolerance", [](auto& l) { l.unit_tolerance = 0.6; }},
      {"max_tilt_rad", [](auto& l) { l.max_tilt_rad = -0.1; }},
      {"max_tilt_rad", [](auto& l) { l.max_tilt_rad = 4.0; }},
      {"max_slew_rate_rad_s", [](auto& l) { l.max_slew_rate_rad_s = std::nan(""); }},
      {"max_accel_rad_s2", [](auto& l) { l.max_accel_rad_s2 = 0.0; }},
      {"max_rate_rad_s", [](auto& l) { l.max_rate_rad_s = -1.0; }},
      {"max_omega_rad_s", [](auto& l) { l.max_omega_rad_s = 1e9; }},
  };
  for (const Bad& b : bad) {
    ReferenceLimits l;
    b.set(l);
    try {
      ReferenceGate gate(l);
      ADD_FAILURE() << b.field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(b.field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(ReferenceLimits{}.validate());
}

TEST(ReferenceGate, CountsATableOfReferencesAndPublishesTheLastReason) {
  ReferenceGate gate(limits());
  std::vector<adrc_msg_AttitudeReference> table = valid_bases();
  auto non_unit = attitude_rpy_deg(0, 0, 0);
  non_unit.q_WD_target[0] = 1.2;
  auto nan = make_paper_reference(kVehicle);
  nan.omega_rad_s[1] = std::nan("");
  auto other_vehicle = make_hold_reference(kVehicle + 1);
  auto tilted = attitude_rpy_deg(75, 0, 0);
  table.insert(table.end(), {non_unit, nan, other_vehicle, tilted, nan});

  {
    test::AllocationCounter allocations;
    for (const auto& r : table) (void)gate.check(r);
    if (test::AllocationCounter::supported()) {
      EXPECT_EQ(allocations.count(), 0u);
    }
  }

  EXPECT_EQ(gate.accepted(), 3u);
  EXPECT_EQ(gate.rejected(), 5u);
  EXPECT_EQ(gate.rejected(RejectReason::kNotFinite), 2u);
  EXPECT_EQ(gate.rejected(RejectReason::kNotUnitQuaternion), 1u);
  EXPECT_EQ(gate.rejected(RejectReason::kWrongVehicle), 1u);
  EXPECT_EQ(gate.rejected(RejectReason::kTiltLimit), 1u);
  EXPECT_EQ(gate.rejected(RejectReason::kRateLimit), 0u);
  ASSERT_TRUE(gate.last_rejection().has_value());
  EXPECT_EQ(gate.last_rejection()->reason, RejectReason::kNotFinite);

  adrc_msg_BenchStatus status{};
  gate.fill_status(status);
  EXPECT_EQ(status.references_accepted, 3u);
  EXPECT_EQ(status.references_rejected, 5u);
  EXPECT_EQ(status.last_reject_reason, adrc_msg_REJECT_NOT_FINITE);
  EXPECT_EQ(std::string(status.last_reject_text), "not finite: omega_rad_s");

  (void)gate.check(tilted);
  gate.fill_status(status);
  EXPECT_EQ(status.last_reject_reason, adrc_msg_REJECT_TILT_LIMIT);
  EXPECT_NE(std::string(status.last_reject_text).find("75"), std::string::npos)
      << status.last_reject_text;
  EXPECT_NE(std::string(status.last_reject_text).find("deg"), std::string::npos);
}

TEST(ReferenceGate, FreshGateReportsNoRejection) {
  ReferenceGate gate(limits());
  adrc_msg_BenchStatus status{};
  std::strcpy(status.last_reject_text, "stale");
  gate.fill_status(status);
  EXPECT_EQ(status.last_reject_reason, adrc_msg_REJECT_NONE);
  EXPECT_STREQ(status.last_reject_text, "");
}

TEST(DescribeRejection, FormatsEveryReasonAndTruncatesSafely) {
  const Rejection tilt{RejectReason::kTiltLimit, "target tilt", 75.0 * kDeg, 60.0 * kDeg};
  char buf[128];
  const std::size_t n = describe_rejection(tilt, buf);
  EXPECT_EQ(std::string(buf), "tilt above limit: target tilt 75 deg (limit 60 deg)");
  EXPECT_EQ(n, std::strlen(buf));

  char small[8];
  EXPECT_EQ(describe_rejection(tilt, small), 7u);
  EXPECT_EQ(std::string(small), "tilt ab");
  EXPECT_EQ(describe_rejection(tilt, std::span<char>()), 0u);

  const Rejection vehicle{RejectReason::kWrongVehicle, "vehicle_id", 3, 7};
  describe_rejection(vehicle, buf);
  EXPECT_EQ(std::string(buf), "wrong vehicle: vehicle_id 3 (expected 7)");
  for (int r = 0; r <= static_cast<int>(RejectReason::kFrequencyLimit); ++r) {
    const auto reason = static_cast<RejectReason>(r);
    EXPECT_GT(describe_rejection({reason, "f", 1.0, 2.0}, buf), 0u);
    EXPECT_EQ(std::string(buf).rfind(reject_reason_text(reason), 0), 0u) << buf;
    EXPECT_EQ(to_wire(reason), static_cast<adrc_msg_RejectReason>(r));
  }
}

TEST(SameRequest, IgnoresSeqStampAndSenderOnly) {
  const auto a = make_paper_reference(kVehicle);
  auto b = a;
  b.seq = 99;
  b.stamp_ns = 12345;
  set_sender(b, "someone else");
  EXPECT_TRUE(same_request(a, b));
  auto c = a;
  for (auto& [name, field] : numeric_fields(c)) {
    const double saved = *field;
    *field = saved + 0.5;
    EXPECT_FALSE(same_request(a, c)) << name;
    *field = saved;
  }
  c.mode = adrc_msg_REF_HOLD;
  EXPECT_FALSE(same_request(a, c));
  c = a;
  c.vehicle_id = kVehicle + 1;
  EXPECT_FALSE(same_request(a, c));
}

TEST(SameRequest, IsSafeOnAnyModeBytes) {
  // A sample off the wire may carry a mode outside the enum: comparing it must not load it as
  // the enum (undefined behaviour; UBSan stops here without the fix). fuzz/regression/
  // reference_gate keeps the fuzzer's two inputs that found it.
  auto a = make_paper_reference(kVehicle);
  auto b = a;
  for (const std::uint32_t raw : {65536u, 1072533611u, 3u, 0xFFFFFFFFu}) {
    std::memcpy(&b.mode, &raw, sizeof raw);
    EXPECT_FALSE(same_request(a, b)) << raw;
    EXPECT_TRUE(same_request(b, b)) << raw;
  }
}

TEST(ReferenceBuilders, SenderIsTruncatedAndTerminated) {
  auto r = make_hold_reference(1);
  set_sender(r, std::string(100, 'x'));
  EXPECT_EQ(std::strlen(r.sender), sizeof(r.sender) - 1);
  set_sender(r, "hil-reference");
  EXPECT_STREQ(r.sender, "hil-reference");
}

}  // namespace
}  // namespace adrc::dds
