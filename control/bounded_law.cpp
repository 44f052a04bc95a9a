// The bounded law of eq (10) with the saturation of eq (9) (bounded_law.hpp).
#include "control/bounded_law.hpp"

#include <string>

#include "control/paper_constants.hpp"
#include "control/param_checks.hpp"

namespace adrc::control {
namespace {

constexpr const char* kOwner = "BoundedLawParams";
// A condition of eq (10) that `field` breaks on `axis`: `allowed` says what it must satisfy, with
// the condition's name and the other values it involves.
[[noreturn]] void throw_condition(const char* field, int axis, double value,
                                  const std::string& allowed) {
  throw ConfigError({kOwner, field, axis, value_text(value), allowed, ""});
}

}  // namespace

BoundedLawParams BoundedLawParams::recommended() noexcept {
  BoundedLawParams p;
  p.lambda_Nm_s_rad = Vec3(1.75e-4, 1.76e-4, 1.69e-4);  // 2 zeta w_n J, zeta = 1
  p.rho_1_s = Vec3(8.0, 8.0, 4.0);                      // w_n / zeta
  p.m1_Nm = Vec3(5.0e-3, 5.0e-3, 2.4e-3);
  p.gamma_bar_Nm = paper::gamma_bar_Nm();
  p.m2_Nm = p.gamma_bar_Nm;
  p.k0_Nm = paper::k0_Nm();
  return p;
}

void BoundedLawParams::validate() const {
  throw_if(kOwner, check_positive("lambda_Nm_s_rad", lambda_Nm_s_rad));
  throw_if(kOwner, check_positive("rho_1_s", rho_1_s));
  throw_if(kOwner, check_positive("m1_Nm", m1_Nm));
  throw_if(kOwner, check_positive("m2_Nm", m2_Nm));
  throw_if(kOwner, check_positive("gamma_bar_Nm", gamma_bar_Nm));
  throw_if(kOwner, check_non_negative("k0_Nm", k0_Nm));
  for (int i = 0; i < 3; ++i) {
    const double m1 = m1_Nm(i), m2 = m2_Nm(i), gb = gamma_bar_Nm(i), k0 = k0_Nm(i);
    const double lr3 = 3.0 * lambda_Nm_s_rad(i) * rho_1_s(i);
    if (!(m2 <= gb)) {
      throw_condition(
          "m2_Nm", i, m2,
          "<= gamma_bar_Nm = " + value_text(gb) + " (condition M2 <= Gamma_bar of eq (10))");
    }
    if (!(k0 + m1 < m2)) {
      throw_condition("m1_Nm", i, m1,
                      "< m2_Nm - k0_Nm = " + value_text(m2 - k0) +
                          " (condition K0 + M1 < M2 of eq (10); K0 = " + value_text(k0) +
                          ", M2 = " + value_text(m2) + ")");
    }
    if (!(m1 >= lr3)) {
      throw_condition("m1_Nm", i, m1,
                      ">= 3 lambda rho = " + value_text(lr3) +
                          " (condition M1 >= 3 lambda rho of eq (10); lambda = " +
                          value_text(lambda_Nm_s_rad(i)) + ", rho = " + value_text(rho_1_s(i)) +
                          ")");
    }
  }
}

BoundedLaw::BoundedLaw(const BoundedLawParams& params) : params_((params.validate(), params)) {}

Vec3 BoundedLaw::torque_B_Nm(const Vec3& xi_hat_Nm, const Vec3& w_e_B,
                             const Vec3& q_DB_v) const noexcept {
  Vec3 torque;
  for (int i = 0; i < 3; ++i) {
    const double feedback = saturate(
        params_.lambda_Nm_s_rad(i) * (w_e_B(i) + params_.rho_1_s(i) * q_DB_v(i)), params_.m1_Nm(i));
    torque(i) = -saturate(xi_hat_Nm(i) + feedback, params_.m2_Nm(i));
  }
  return torque;
}

}  // namespace adrc::control
