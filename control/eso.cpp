// The extended state observer of eq (8), discretised exactly under zero-order hold (eso.hpp).
#include "control/eso.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/paper_constants.hpp"

namespace adrc::control {

namespace {
constexpr double kMinInputTauS = 1e-4;
constexpr double kMaxInputTauS = 10.0;
}  // namespace

EsoGains EsoGains::paper() noexcept {
  EsoGains g;
  g.l2_1_s = Vec3::Constant(paper::kEsoL2_1_s);
  g.l1_1_s2 = Vec3::Constant(paper::kEsoL1_1_s2);
  g.l0_1_s3 = Vec3::Constant(paper::kEsoL0_1_s3);
  return g;
}

EsoGains EsoGains::bandwidth(const Vec3& w_o_rad_s) noexcept {
  EsoGains g;
  g.l2_1_s = 3.0 * w_o_rad_s;
  g.l1_1_s2 = 3.0 * w_o_rad_s.cwiseProduct(w_o_rad_s);
  g.l0_1_s3 = w_o_rad_s.cwiseProduct(w_o_rad_s).cwiseProduct(w_o_rad_s);
  return g;
}

std::optional<Violation> EsoGains::first_violation() const noexcept {
  if (auto v = check_positive("l2_1_s", l2_1_s)) return v;
  if (auto v = check_positive("l1_1_s2", l1_1_s2)) return v;
  if (auto v = check_positive("l0_1_s3", l0_1_s3)) return v;
  for (int i = 0; i < 3; ++i) {
    const double l2l1 = l2_1_s(i) * l1_1_s2(i);
    if (!(l0_1_s3(i) < l2l1)) {
      return Violation{"l0_1_s3", i, l0_1_s3(i), "< l2 * l1 (Routh-Hurwitz) =", l2l1};
    }
  }
  return std::nullopt;
}

void EsoParams::validate() const {
  constexpr const char* kOwner = "EsoParams";
  throw_if(kOwner, check_positive("inertia_kg_m2", inertia_kg_m2));
  throw_if("EsoGains", gains.first_violation());
  throw_if(kOwner, check_positive("period_s", period_s));
  throw_if(kOwner, check_in_range("period_s", period_s, 0.0, 1.0, "(0, 1] s"));
  if (!(input_tau_s == 0.0 || (input_tau_s >= kMinInputTauS && input_tau_s <= kMaxInputTauS))) {
    throw_violation(kOwner, Violation{"input_tau_s", -1, input_tau_s, "0 or [1e-4, 10] s"});
  }
  if (discretisation != EsoDiscretisation::zoh_exact &&
      discretisation != EsoDiscretisation::forward_euler) {
    throw_violation(kOwner, Violation{"discretisation", -1, static_cast<double>(discretisation),
                                      "zoh_exact (0) or forward_euler (1)"});
  }
}

Mat3 eso_observer_matrix(double l2, double l1, double l0) noexcept {
  Mat3 f;
  f << -l2, 1.0, 0.0, -l1, 0.0, 1.0, -l0, 0.0, 0.0;
  return f;
}

EsoAxisModel eso_discretise_axis(double l2, double l1, double l0, double period_s,
                                 EsoDiscretisation method, double input_tau_s) {
  const Mat3 f = eso_observer_matrix(l2, l1, l0);
  const Vec3 b(1.0, 0.0, 0.0);
  const Vec3 l(l2, l1, l0);
  EsoAxisModel m;
  if (method == EsoDiscretisation::forward_euler) {
    m.phi = Mat3::Identity() + period_s * f;
    m.gamma_u = period_s * b;
    m.gamma_y = period_s * l;
    if (input_tau_s > 0.0) {  // Euler takes every mode at its value at the period's start
      m.gamma_u1 = m.gamma_u;
      m.gamma_u2 = m.gamma_u;
    }
    return m;
  }
  // Balanced first: with x = D z, D = diag(1, w, w^2), w = L0^(1/3) (the observer's bandwidth),
  // every entry of D^-1 F D and D^-1 (B, L) is of the order of w. Unbalanced, the entries span
  // L0 / 1 and the exponential of this very non-normal matrix loses digits (about 1e-11
  // relative with L0 = 1e6).
  const double w = std::cbrt(l0);
  const Vec3 d(1.0, w, w * w);
  const Vec3 d_inv = d.cwiseInverse();
  Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
  aug.topLeftCorner<3, 3>() = d_inv.asDiagonal() * f * d.asDiagonal() * period_s;
  aug.block<3, 1>(0, 3) = d_inv.cwiseProduct(b) * period_s;
  aug.block<3, 1>(0, 4) = d_inv.cwiseProduct(l) * period_s;
  const Eigen::Matrix<double, 5, 5> e = aug.exp();
  m.phi = d.asDiagonal() * e.topLeftCorner<3, 3>() * d_inv.asDiagonal();
  m.gamma_u = d.cwiseProduct(e.block<3, 1>(0, 3));
  m.gamma_y = d.cwiseProduct(e.block<3, 1>(0, 4));
  if (input_tau_s > 0.0) {
    // The two decaying modes as states of their own, v_j' = -j v_j / tau, each driving B.
    Eigen::Matrix<double, 5, 5> modes = Eigen::Matrix<double, 5, 5>::Zero();
    modes.topLeftCorner<3, 3>() = aug.topLeftCorner<3, 3>();
    modes.block<3, 1>(0, 3) = aug.block<3, 1>(0, 3);
    modes.block<3, 1>(0, 4) = aug.block<3, 1>(0, 3);
    modes(3, 3) = -period_s / input_tau_s;
    modes(4, 4) = -2.0 * period_s / input_tau_s;
    const Eigen::Matrix<double, 5, 5> em = modes.exp();
    m.gamma_u1 = d.cwiseProduct(em.block<3, 1>(0, 3));
    m.gamma_u2 = d.cwiseProduct(em.block<3, 1>(0, 4));
  }
  return m;
}

Eso::Eso(const EsoParams& params)
    : params_((params.validate(), params)), inertia_(params.inertia_kg_m2) {
  for (int i = 0; i < 3; ++i) {
    EsoAxisModel& m = axes_[static_cast<std::size_t>(i)];
    m = eso_discretise_axis(params.gains.l2_1_s(i), params.gains.l1_1_s2(i),
                            params.gains.l0_1_s3(i), params.period_s, params.discretisation,
                            params.input_tau_s);
    const double r = Eigen::EigenSolver<Mat3>(m.phi, false).eigenvalues().cwiseAbs().maxCoeff();
    spectral_radius_ = std::max(spectral_radius_, r);
  }
}

void Eso::reset(const Vec3& w_e_B) noexcept {
  state_.setZero();
  state_.row(0) = w_e_B.transpose();
}

bool Eso::update(const Vec3& w_e_B, const Vec3& torque_applied_B_Nm) noexcept {
  if (!w_e_B.allFinite() || !torque_applied_B_Nm.allFinite()) return false;
  for (int i = 0; i < 3; ++i) {
    const EsoAxisModel& m = axes_[static_cast<std::size_t>(i)];
    const double u = torque_applied_B_Nm(i) / inertia_(i);
    state_.col(i) = m.phi * state_.col(i) + m.gamma_u * u + m.gamma_y * w_e_B(i);
  }
  return true;
}

bool Eso::update(const Vec3& w_e_B, const EsoTorqueModes& torque) noexcept {
  if (!w_e_B.allFinite() || !torque.held_B_Nm.allFinite() || !torque.decay1_B_Nm.allFinite() ||
      !torque.decay2_B_Nm.allFinite()) {
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    const EsoAxisModel& m = axes_[static_cast<std::size_t>(i)];
    const double j_inv = 1.0 / inertia_(i);
    state_.col(i) = m.phi * state_.col(i) + m.gamma_u * (torque.held_B_Nm(i) * j_inv) +
                    m.gamma_u1 * (torque.decay1_B_Nm(i) * j_inv) +
                    m.gamma_u2 * (torque.decay2_B_Nm(i) * j_inv) + m.gamma_y * w_e_B(i);
  }
  return true;
}

}  // namespace adrc::control
