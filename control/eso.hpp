// Extended state observer of the paper, eq (8), one per body axis i, on the angular-velocity error
// y = w_e,i with input u = Gamma_i / J_i:
//   d/dt w_e_hat = u + eta1 + L2 (y - w_e_hat)
//   d/dt eta1    = eta2 + L1 (y - w_e_hat)      eta1 = xi_hat / J  [rad/s^2]
//   d/dt eta2    = L0 (y - w_e_hat)             eta2 ~ d(xi / J)/dt [rad/s^3]
// i.e. x_dot = F x + B u + L y with x = (w_e_hat, eta1, eta2), F = A - L C (A the triple
// integrator, C = (1, 0, 0)), B = (1, 0, 0), L = (L2, L1, L0). The error dynamics are s^3 + L2 s^2
// + L1 s + L0.
//
// DISCRETISATION (exact zero-order hold): u and y are held over each period T, so the continuous
// observer is solved exactly: x(k+1) = Phi x(k) + Gamma_u u(k) + Gamma_y y(k), where
//   exp([[F, B, L], [0, 0, 0]] T) = [[Phi, Gamma_u, Gamma_y], [0, I]]
// (one 5x5 matrix exponential per axis at construction). The eigenvalues of Phi are exp(p T) for
// the continuous poles p: inside the unit circle at any rate, where forward Euler (I + T F) leaves
// it once |1 + p T| > 1. The paper's gains put a pole at -783 rad/s, so Euler needs T < 2.55 ms
// (above 392 Hz). At step k the estimate x(k) is the one available before the law runs (it has seen
// y and u up to k - 1); update(y(k), u(k)) then moves it to k + 1. See docs/control.md.
//
// INPUT THROUGH MOTORS (input_tau_s > 0): the torque the nominal motors deliver over a period is
// not held but Gamma(s) = G0 + G1 e^{-s/tau} + G2 e^{-2 s/tau}, 0 <= s < T (motor_model.hpp: a
// first-order speed lag under a held command, thrust k_f w^2). Its exact response is
//   x(k+1) = Phi x(k) + Gamma_u G0/J + Gamma_u1 G1/J + Gamma_u2 G2/J + Gamma_y y(k),
//   Gamma_uj = integral_0^T exp(F (T - s)) B e^{-j s/tau} ds,
// read off one 7x7 exponential of eq (8) augmented with the two decaying modes. Phi, Gamma_u and
// Gamma_y are the ones above (the same bits as with a held input).
#pragma once

#include <array>
#include <cstdint>

#include "control/param_checks.hpp"
#include "control/quaternion.hpp"

namespace adrc::control {

struct EsoGains {
  Vec3 l2_1_s = Vec3::Zero();   // L2 per axis [1/s]
  Vec3 l1_1_s2 = Vec3::Zero();  // L1 per axis [1/s^2]
  Vec3 l0_1_s3 = Vec3::Zero();  // L0 per axis [1/s^3]

  // The paper's Section 5: L2 = 791, L1 = 6026, L0 = 17160 on every axis.
  static EsoGains paper() noexcept;
  // Gao's bandwidth form, all three observer poles at -w_o: L2 = 3 w_o, L1 = 3 w_o^2, L0 = w_o^3.
  static EsoGains bandwidth(const Vec3& w_o_rad_s) noexcept;

  // First gain that is not positive and finite, or an axis whose polynomial is not Hurwitz
  // (Routh: L2 L1 > L0). RT-safe.
  std::optional<Violation> first_violation() const noexcept;
};

// The torque over one period [0, T] as three modes (what the nominal motors deliver, see above):
// Gamma(s) = held + decay1 e^{-s/tau} + decay2 e^{-2 s/tau}, tau = EsoParams::input_tau_s [N m].
struct EsoTorqueModes {
  Vec3 held_B_Nm = Vec3::Zero();
  Vec3 decay1_B_Nm = Vec3::Zero();
  Vec3 decay2_B_Nm = Vec3::Zero();
};

enum class EsoDiscretisation : std::uint8_t {
  zoh_exact,      // the default: exact solution of eq (8) under ZOH inputs
  forward_euler,  // x(k+1) = x(k) + T (F x + B u + L y); for comparison only
};

struct EsoParams {
  Vec3 inertia_kg_m2 = Vec3::Zero();  // nominal J (diagonal) [kg m^2]
  EsoGains gains = EsoGains::paper();
  double period_s = 1e-3;  // T, (0, 1] [s]
  EsoDiscretisation discretisation = EsoDiscretisation::zoh_exact;
  // Time constant of the input's decaying modes (the nominal motor lag) [s]: 0, the input is held
  // over the period (eq 8 as the paper has it), or [1e-4, 10] for update(w_e, EsoTorqueModes).
  double input_tau_s = 0.0;

  // Throws std::invalid_argument naming the field, its value and the allowed range.
  void validate() const;
};

// One axis of the discrete observer: x(k+1) = phi x(k) + gamma_u u(k) + gamma_y y(k), u = Gamma/J.
struct EsoAxisModel {
  Mat3 phi = Mat3::Identity();
  Vec3 gamma_u = Vec3::Zero();
  Vec3 gamma_y = Vec3::Zero();
  // Responses to the decaying modes e^{-s/tau}, e^{-2 s/tau} of the input (zero if tau = 0).
  Vec3 gamma_u1 = Vec3::Zero();
  Vec3 gamma_u2 = Vec3::Zero();
};

// F = A - L C of one axis (the continuous observer matrix). RT-safe.
Mat3 eso_observer_matrix(double l2, double l1, double l0) noexcept;

// Discretises one axis (matrix exponential for zoh_exact); input_tau_s > 0 adds gamma_u1 and
// gamma_u2. Not RT-safe (construction time).
EsoAxisModel eso_discretise_axis(double l2, double l1, double l0, double period_s,
                                 EsoDiscretisation method, double input_tau_s = 0.0);

class Eso {
 public:
  // Validates (throws std::invalid_argument) and discretises. Not RT-safe.
  explicit Eso(const EsoParams& params);

  // Sets w_e_hat = w_e_B and eta1 = eta2 = 0. RT-safe.
  void reset(const Vec3& w_e_B) noexcept;

  // One period: from x(k) to x(k+1) with the measured w_e(k) and the torque applied over the
  // period. Returns false, leaving the state unchanged, if an input is not finite. RT-safe.
  bool update(const Vec3& w_e_B, const Vec3& torque_applied_B_Nm) noexcept;
  // The same with the torque over the period given as its three modes (input_tau_s > 0; with
  // input_tau_s = 0 the decaying modes are ignored). RT-safe.
  bool update(const Vec3& w_e_B, const EsoTorqueModes& torque) noexcept;

  Vec3 w_e_hat_B() const noexcept { return state_col(0); }    // [rad/s]
  Vec3 eta1_rad_s2() const noexcept { return state_col(1); }  // xi_hat / J
  Vec3 eta2_rad_s3() const noexcept { return state_col(2); }
  // xi_hat = J eta1, the total-disturbance estimate [N m]. RT-safe.
  Vec3 xi_hat_Nm() const noexcept { return inertia_.cwiseProduct(eta1_rad_s2()); }

  const EsoAxisModel& axis_model(int axis) const noexcept {
    return axes_[static_cast<std::size_t>(axis)];
  }
  // Largest |eigenvalue| of phi over the three axes (< 1: the discrete observer is stable).
  double spectral_radius() const noexcept { return spectral_radius_; }
  const EsoParams& params() const noexcept { return params_; }

 private:
  Vec3 state_col(int j) const noexcept { return state_.row(j).transpose(); }

  EsoParams params_;
  Vec3 inertia_;
  std::array<EsoAxisModel, 3> axes_;
  double spectral_radius_ = 0.0;
  Mat3 state_ = Mat3::Zero();  // column i = (w_e_hat, eta1, eta2) of axis i
};

}  // namespace adrc::control
