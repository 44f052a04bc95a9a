// Fuzzes the reference gate (dds/reference_validation): any AttitudeReference as DDS would
// deliver it (every field, the mode and the sender's bytes arbitrary), under default limits or
// limits from the input (kept only when ReferenceLimits::validate accepts them). An accepted
// reference is for this vehicle, of a known mode, finite everywhere and within the limits; every
// check has exactly one outcome in the counters; a rejection's text always fits its buffer.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "dds/reference_validation.hpp"
#include "fuzz_input.hpp"

namespace dds = adrc::dds;

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  // The next sizeof(T) bytes as a T (zeros past the end).
  template <class T>
  T take() {
    T v{};
    const std::size_t n = std::min(sizeof(T), size_ - std::min(pos_, size_));
    if (n > 0) std::memcpy(&v, data_ + pos_, n);
    pos_ += sizeof(T);
    return v;
  }
  void fill(void* out, std::size_t n) {
    std::memset(out, 0, n);
    const std::size_t k = std::min(n, size_ - std::min(pos_, size_));
    if (k > 0) std::memcpy(out, data_ + pos_, k);
    pos_ += n;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

adrc_msg_AttitudeReference take_reference(Bytes& in) {
  adrc_msg_AttitudeReference r;
  in.fill(&r, sizeof r);  // every byte, padding and mode included, as it could arrive
  return r;
}

bool all_finite(const adrc_msg_AttitudeReference& r) {
  const double* fields[] = {r.q_WD_target, &r.slew_rate_rad_s, &r.slew_accel_rad_s2,
                            r.amplitude_rad_s, r.omega_rad_s, r.phase_rad, r.offset_rad_s};
  const int counts[] = {4, 1, 1, 3, 3, 3, 3};
  for (int f = 0; f < 7; ++f) {
    for (int i = 0; i < counts[f]; ++i) {
      if (!std::isfinite(fields[f][i])) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  dds::ReferenceLimits limits;
  if (in.take<std::uint8_t>() & 1) {
    dds::ReferenceLimits l;
    l.vehicle_id = in.take<std::uint16_t>();
    l.unit_tolerance = in.take<double>();
    l.max_tilt_rad = in.take<double>();
    l.max_slew_rate_rad_s = in.take<double>();
    l.max_accel_rad_s2 = in.take<double>();
    l.max_rate_rad_s = in.take<double>();
    l.max_omega_rad_s = in.take<double>();
    try {
      l.validate();
      limits = l;
    } catch (const std::invalid_argument&) {
    }
  }
  dds::ReferenceGate gate(limits);
  const adrc_msg_AttitudeReference a = take_reference(in);
  const adrc_msg_AttitudeReference b = take_reference(in);
  std::uint32_t checks = 0;
  for (const adrc_msg_AttitudeReference* r : {&a, &b, &a}) {
    const auto rejection = gate.check(*r);
    ++checks;
    ADRC_FUZZ_CHECK(rejection.has_value() == dds::validate_reference(*r, limits).has_value());
    if (!rejection) {
      ADRC_FUZZ_CHECK(r->vehicle_id == limits.vehicle_id);
      ADRC_FUZZ_CHECK(all_finite(*r));
      double n2 = 0;
      for (double c : r->q_WD_target) n2 += c * c;
      if (r->mode == adrc_msg_REF_ATTITUDE) {
        ADRC_FUZZ_CHECK(std::abs(std::sqrt(n2) - 1.0) <= limits.unit_tolerance + 1e-12);
      }
    } else {
      ADRC_FUZZ_CHECK(rejection->reason != dds::RejectReason::kNone);
      ADRC_FUZZ_CHECK(rejection->field != nullptr);
      ADRC_FUZZ_CHECK(dds::reject_reason_text(rejection->reason) != nullptr);
      for (std::size_t cap : {std::size_t{1}, std::size_t{7}, std::size_t{40}, std::size_t{200}}) {
        char buf[200];
        std::memset(buf, 'x', sizeof buf);
        const std::size_t n = dds::describe_rejection(*rejection, std::span<char>(buf, cap));
        ADRC_FUZZ_CHECK(n < cap);
        ADRC_FUZZ_CHECK(buf[n] == '\0');
        ADRC_FUZZ_CHECK(std::strlen(buf) == n);
      }
    }
  }
  ADRC_FUZZ_CHECK(gate.accepted() + gate.rejected() == checks);
  std::uint32_t by_reason = 0;
  for (int k = 1; k < 10; ++k) by_reason += gate.rejected(static_cast<dds::RejectReason>(k));
  ADRC_FUZZ_CHECK(by_reason == gate.rejected());
  ADRC_FUZZ_CHECK(dds::same_request(a, b) == dds::same_request(b, a));
  if (all_finite(a)) ADRC_FUZZ_CHECK(dds::same_request(a, a));
  adrc_msg_BenchStatus status;
  std::memset(&status, 0, sizeof status);
  gate.fill_status(status);
  return 0;
}
