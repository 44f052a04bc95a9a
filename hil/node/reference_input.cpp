#include "hil/node/reference_input.hpp"

namespace adrc::hil {

namespace {

std::array<double, 3> arr(const control::Vec3& v) noexcept {
  return {v(0), v(1), v(2)};
}
control::Vec3 vec(const std::array<double, 3>& a) noexcept {
  return {a[0], a[1], a[2]};
}

}  // namespace

ReferenceCommand to_command(const control::ReferenceProfile& p, std::uint32_t seq) noexcept {
  ReferenceCommand c;
  c.seq = seq;
  c.kind = static_cast<std::uint8_t>(p.kind);
  c.constant_rate_D_rad_s = arr(p.constant_rate_D_rad_s);
  c.amplitude_rad_s = arr(p.sinusoid.amplitude_rad_s);
  c.omega_rad_s = arr(p.sinusoid.omega_rad_s);
  c.phase_rad = arr(p.sinusoid.phase_rad);
  c.offset_rad_s = arr(p.sinusoid.offset_rad_s);
  c.q_WT = {p.target.q_WT(0), p.target.q_WT(1), p.target.q_WT(2), p.target.q_WT(3)};
  c.rate_limit_rad_s = p.target.rate_limit_rad_s;
  c.accel_limit_rad_s2 = p.target.accel_limit_rad_s2;
  c.gain_1_s = p.target.gain_1_s;
  return c;
}

control::ReferenceProfile to_profile(const ReferenceCommand& c) noexcept {
  control::ReferenceProfile p;
  p.kind = static_cast<control::ReferenceKind>(c.kind);
  p.constant_rate_D_rad_s = vec(c.constant_rate_D_rad_s);
  p.sinusoid.amplitude_rad_s = vec(c.amplitude_rad_s);
  p.sinusoid.omega_rad_s = vec(c.omega_rad_s);
  p.sinusoid.phase_rad = vec(c.phase_rad);
  p.sinusoid.offset_rad_s = vec(c.offset_rad_s);
  p.target.q_WT = control::Quat(c.q_WT[0], c.q_WT[1], c.q_WT[2], c.q_WT[3]);
  p.target.rate_limit_rad_s = c.rate_limit_rad_s;
  p.target.accel_limit_rad_s2 = c.accel_limit_rad_s2;
  p.target.gain_1_s = c.gain_1_s;
  return p;
}

}  // namespace adrc::hil
