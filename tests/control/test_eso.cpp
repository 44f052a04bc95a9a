// Extended state observer eq (8): gains, exact ZOH discretisation, convergence, stability.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "control/eso.hpp"
#include "control/paper_constants.hpp"
#include "control_test_support.hpp"

namespace adrc::control {
namespace {

EsoParams params_with(const EsoGains& gains, double period_s,
                      EsoDiscretisation d = EsoDiscretisation::zoh_exact) {
  EsoParams p;
  p.inertia_kg_m2 = paper::inertia_kg_m2();
  p.gains = gains;
  p.period_s = period_s;
  p.discretisation = d;
  return p;
}

// Per-axis plant of eq (6), w_e_dot = (u + xi(t)) / J, with a stabilising feedback that cancels
// the estimate: u = -J eta1 - J k w_e. The plant is integrated exactly (Simpson on xi).
struct ClosedLoop {
  Eso eso;
  Vec3 w_e = Vec3(0.5, -0.3, 0.2);
  double k_1_s = 20.0;
  long steps = 0;

  double time_s() const { return static_cast<double>(steps) * eso.params().period_s; }

  // Runs for `duration` seconds more; xi_of_t takes the absolute time.
  template <class Xi>
  void run(double duration, const Xi& xi_of_t) {
    const double T = eso.params().period_s;
    const Vec3 J = eso.params().inertia_kg_m2;
    const long n = std::lround(duration / T);
    for (long k = 0; k < n; ++k, ++steps) {
      const double t = time_s();
      const Vec3 u = -J.cwiseProduct(eso.eta1_rad_s2()) - k_1_s * J.cwiseProduct(w_e);
      eso.update(w_e, u);
      Vec3 xi_integral = Vec3::Zero();
      constexpr int kSub = 20;  // Simpson, kSub even
      for (int s = 0; s <= kSub; ++s) {
        const double c = (s == 0 || s == kSub) ? 1.0 : (s % 2 ? 4.0 : 2.0);
        xi_integral += c * xi_of_t(t + s * T / kSub);
      }
      xi_integral *= T / (3.0 * kSub);
      w_e += (u * T + xi_integral).cwiseQuotient(J);
    }
  }
};

TEST(EsoGains, BandwidthFormPutsAllThreePolesAtMinusOmega) {
  for (double w_o : {5.0, 40.0, 300.0}) {
    const EsoGains g = EsoGains::bandwidth(Vec3(w_o, 2 * w_o, 3 * w_o));
    for (int i = 0; i < 3; ++i) {
      const double w = w_o * (i + 1);
      EXPECT_DOUBLE_EQ(g.l2_1_s(i), 3 * w);
      EXPECT_DOUBLE_EQ(g.l1_1_s2(i), 3 * w * w);
      EXPECT_DOUBLE_EQ(g.l0_1_s3(i), w * w * w);
      // A triple pole at -w: (F + w I)^3 = 0 (eigenvalues of a triple root are ill-conditioned).
      const Mat3 f = eso_observer_matrix(g.l2_1_s(i), g.l1_1_s2(i), g.l0_1_s3(i));
      const Mat3 m = f + w * Mat3::Identity();
      EXPECT_LT((m * m * m).norm(), 1e-9 * w * w * w * f.norm());
      EXPECT_FALSE(g.first_violation().has_value());
    }
  }
}

TEST(EsoGains, PaperGainsHaveAFastPoleNearMinus783) {
  const EsoGains g = EsoGains::paper();
  const Eigen::Vector3cd poles =
      Eigen::EigenSolver<Mat3>(eso_observer_matrix(g.l2_1_s(0), g.l1_1_s2(0), g.l0_1_s3(0)))
          .eigenvalues();
  double fastest = 0.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(poles(i).real(), 0.0);
    fastest = std::min(fastest, poles(i).real());
  }
  EXPECT_NEAR(fastest, -783.335, 0.01);
  // The slow pair, -3.83 +- 2.69 j, sets how fast the disturbance estimate converges.
  for (int i = 0; i < 3; ++i) {
    if (poles(i).real() > -100.0) {
      EXPECT_NEAR(poles(i).real(), -3.8324, 1e-3);
      EXPECT_NEAR(std::abs(poles(i).imag()), 2.6868, 1e-3);
    }
  }
}

// One period of a fine RK4 of axis i of the continuous eq (8), x' = F x + (Gamma(t) / J, 0, 0) +
// L y, with y held and Gamma(t) given over the period (t from 0).
template <class GammaOfT>
void rk4_axis(Vec3& x, const EsoGains& g, int i, double y, double period, int substeps,
              const GammaOfT& gamma_of_t) {
  const Mat3 f = eso_observer_matrix(g.l2_1_s(i), g.l1_1_s2(i), g.l0_1_s3(i));
  const Vec3 l(g.l2_1_s(i), g.l1_1_s2(i), g.l0_1_s3(i));
  const double J = paper::inertia_kg_m2()(i);
  const auto rhs = [&](const Vec3& s, double t) -> Vec3 {
    return f * s + Vec3(gamma_of_t(t) / J, 0.0, 0.0) + l * y;
  };
  const double h = period / substeps;
  for (int n = 0; n < substeps; ++n) {
    const double t = n * h;
    const Vec3 k1 = rhs(x, t), k2 = rhs(x + 0.5 * h * k1, t + 0.5 * h),
               k3 = rhs(x + 0.5 * h * k2, t + 0.5 * h), k4 = rhs(x + h * k3, t + h);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

// Largest difference between axis i of the discrete observer and x, relative (at least 1).
double relative_difference(const Eso& eso, int i, const Vec3& x) {
  const Vec3 discrete(eso.w_e_hat_B()(i), eso.eta1_rad_s2()(i), eso.eta2_rad_s3()(i));
  double out = 0.0;
  for (int c = 0; c < 3; ++c) {
    out = std::max(out, std::abs(discrete(c) - x(c)) / std::max(1.0, std::abs(x(c))));
  }
  return out;
}

TEST(Eso, ExactDiscretisationAgreesWithAFineRk4UnderTheSameZohInputs) {
  // Given different gains on each axis and random held inputs, when the discrete observer and a
  // fine RK4 of the continuous eq (8) see the same u, y held over each period, then they agree.
  EsoGains g;
  g.l2_1_s = Vec3(791.0, 60.0, 300.0);
  g.l1_1_s2 = Vec3(6026.0, 1200.0, 30000.0);
  g.l0_1_s3 = Vec3(17160.0, 8000.0, 1.0e6);
  for (double period : {1e-3, 5e-3}) {
    Eso eso(params_with(g, period));
    eso.reset(Vec3(0.1, -0.2, 0.05));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> torque(-0.01, 0.01), rate(-1.0, 1.0);
    std::array<Vec3, 3> x;
    for (int i = 0; i < 3; ++i) x[i] = Vec3(eso.w_e_hat_B()(i), 0.0, 0.0);
    double max_rel_error = 0.0;
    for (int k = 0; k < 200; ++k) {
      const Vec3 u(torque(rng), torque(rng), torque(rng));
      const Vec3 y(rate(rng), rate(rng), rate(rng));
      eso.update(y, u);
      for (int i = 0; i < 3; ++i) {
        rk4_axis(x[i], g, i, y(i), period, 1000, [&](double) { return u(i); });
        max_rel_error = std::max(max_rel_error, relative_difference(eso, i, x[i]));
      }
    }
    std::printf("exact ZOH vs RK4, %g Hz: max relative difference %.3g\n", 1.0 / period,
                max_rel_error);
    EXPECT_LT(max_rel_error, 1e-9) << "period " << period;
  }
}

TEST(Eso, DecayingModesOfTheInputAgreeWithAFineRk4OfTheContinuousTorque) {
  // Given the nominal motors' torque over each period, Gamma(s) = G0 + G1 e^{-s/tau} +
  // G2 e^{-2 s/tau}, with random modes and held outputs y, when the discrete observer with
  // input_tau_s = tau and a fine RK4 of the continuous eq (8) driven by that Gamma(s) see the same
  // inputs, then they agree (the modes are integrated exactly, at any rate).
  EsoGains g;
  g.l2_1_s = Vec3(791.0, 180.0, 360.0);
  g.l1_1_s2 = Vec3(6026.0, 10800.0, 43200.0);
  g.l0_1_s3 = Vec3(17160.0, 216000.0, 1728000.0);
  for (double period : {1e-3, 5e-3}) {
    for (double tau : {0.005, 0.02, 0.1}) {
      EsoParams p = params_with(g, period);
      p.input_tau_s = tau;
      Eso eso(p);
      eso.reset(Vec3(0.1, -0.2, 0.05));
      std::mt19937 rng(11);
      std::uniform_real_distribution<double> torque(-0.01, 0.01), rate(-1.0, 1.0);
      std::array<Vec3, 3> x;
      for (int i = 0; i < 3; ++i) x[i] = Vec3(eso.w_e_hat_B()(i), 0.0, 0.0);
      double max_rel_error = 0.0;
      for (int k = 0; k < 100; ++k) {
        EsoTorqueModes u;
        u.held_B_Nm = Vec3(torque(rng), torque(rng), torque(rng));
        u.decay1_B_Nm = Vec3(torque(rng), torque(rng), torque(rng));
        u.decay2_B_Nm = Vec3(torque(rng), torque(rng), torque(rng));
        const Vec3 y(rate(rng), rate(rng), rate(rng));
        ASSERT_TRUE(eso.update(y, u));
        for (int i = 0; i < 3; ++i) {
          rk4_axis(x[i], g, i, y(i), period, 2000, [&](double t) {
            return u.held_B_Nm(i) + u.decay1_B_Nm(i) * std::exp(-t / tau) +
                   u.decay2_B_Nm(i) * std::exp(-2.0 * t / tau);
          });
          max_rel_error = std::max(max_rel_error, relative_difference(eso, i, x[i]));
        }
      }
      std::printf("modes vs RK4, %g Hz, tau %g s: max relative difference %.3g\n", 1.0 / period,
                  tau, max_rel_error);
      EXPECT_LT(max_rel_error, 1e-9) << "period " << period << " tau " << tau;
    }
  }
}

TEST(Eso, ModesWithOnlyTheHeldPartAreTheHeldUpdateBitForBit) {
  // The same Phi and Gamma_u serve both updates, so a torque without decaying modes gives the
  // held update exactly (the torque-mode path of the controller is untouched by the modes).
  EsoParams p = params_with(EsoGains::bandwidth(Vec3::Constant(60.0)), 1e-3);
  Eso held(p);
  p.input_tau_s = 0.02;
  Eso modes(p);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(held.axis_model(i).phi, modes.axis_model(i).phi);
    EXPECT_EQ(held.axis_model(i).gamma_u, modes.axis_model(i).gamma_u);
    EXPECT_EQ(held.axis_model(i).gamma_y, modes.axis_model(i).gamma_y);
    EXPECT_EQ(held.axis_model(i).gamma_u1, Vec3::Zero());
    // A mode decaying at 20 ms acts over a 1 ms period a little less than a held input.
    EXPECT_LT(modes.axis_model(i).gamma_u1(0), modes.axis_model(i).gamma_u(0));
    EXPECT_GT(modes.axis_model(i).gamma_u1(0), 0.9 * modes.axis_model(i).gamma_u(0));
    EXPECT_LT(modes.axis_model(i).gamma_u2(0), modes.axis_model(i).gamma_u1(0));
  }
}

TEST(Eso, ConvergesOnAConstantDisturbance) {
  const Vec3 xi(0.004, -0.003, 0.002);  // N m, K0 of the paper in size
  for (const EsoGains& g : {EsoGains::paper(), EsoGains::bandwidth(Vec3::Constant(20.0)),
                            EsoGains::bandwidth(Vec3::Constant(60.0))}) {
    for (double period : {1e-3, 5e-3}) {
      ClosedLoop loop{Eso(params_with(g, period))};
      loop.eso.reset(loop.w_e);
      loop.run(8.0, [&](double) { return xi; });
      EXPECT_LT((loop.eso.xi_hat_Nm() - xi).cwiseAbs().maxCoeff(), 1e-9)
          << "L2 " << g.l2_1_s(0) << " period " << period;
      EXPECT_LT(loop.eso.eta2_rad_s3().norm(), 1e-3);
      EXPECT_LT(loop.w_e.norm(), 1e-9);
    }
  }
}

TEST(Eso, TracksTheSinusoidalDisturbanceOfEquation12) {
  // The paper's Fig. 4/5: after the transient, xi_hat follows eq (12). The error shrinks with the
  // observer bandwidth.
  struct Case {
    EsoGains gains;
    double max_error_Nm;
  };
  for (const Case& c :
       {Case{EsoGains::paper(), 6e-5}, Case{EsoGains::bandwidth(Vec3::Constant(60.0)), 1e-6}}) {
    for (double period : {1e-3, 5e-3}) {
      ClosedLoop loop{Eso(params_with(c.gains, period))};
      loop.eso.reset(loop.w_e);
      loop.run(5.0, paper::disturbance_eq12_Nm);
      double max_error = 0.0;
      for (long k = 0; k < std::lround(25.0 / period); ++k) {
        loop.run(period, paper::disturbance_eq12_Nm);
        const Vec3 error = loop.eso.xi_hat_Nm() - paper::disturbance_eq12_Nm(loop.time_s());
        max_error = std::max(max_error, error.cwiseAbs().maxCoeff());
      }
      std::printf("eq (12): L2 %g, %g Hz: max |xi_hat - xi| = %.3g N m\n", c.gains.l2_1_s(0),
                  1.0 / period, max_error);
      EXPECT_LT(max_error, c.max_error_Nm) << "L2 " << c.gains.l2_1_s(0) << " period " << period;
    }
  }
}

TEST(Eso, ExactDiscretisationIsStableAt200HzWherePaperGainsMakeEulerDiverge) {
  const double period = 1.0 / 200.0;
  Eso exact(params_with(EsoGains::paper(), period, EsoDiscretisation::zoh_exact));
  Eso euler(params_with(EsoGains::paper(), period, EsoDiscretisation::forward_euler));
  // Spectral radius: exp(-3.83 T) for the exact one; |1 - 783.3 T| = 2.92 for Euler.
  EXPECT_NEAR(exact.spectral_radius(), std::exp(-3.8324 * period), 1e-4);
  EXPECT_NEAR(euler.spectral_radius(), 783.335 * period - 1.0, 1e-3);

  // The same closed loop with a constant disturbance: the exact observer converges, Euler's blows
  // up.
  const Vec3 xi(0.004, 0.004, 0.002);
  ClosedLoop good{std::move(exact)}, bad{std::move(euler)};
  good.eso.reset(good.w_e);
  bad.eso.reset(bad.w_e);
  good.run(8.0, [&](double) { return xi; });
  bad.run(0.5, [&](double) { return xi; });
  EXPECT_LT((good.eso.xi_hat_Nm() - xi).norm(), 1e-9);
  const double blown = bad.eso.xi_hat_Nm().norm();
  EXPECT_TRUE(!std::isfinite(blown) || blown > 1e6) << blown;
}

TEST(Eso, EulerNeedsAbout400HzWithPaperGainsWhileTheExactFormIsStableAtAnyRate) {
  // Euler's limit is T < 2 / 783.3 s = 2.553 ms, i.e. 392 Hz.
  EXPECT_LT(Eso(params_with(EsoGains::paper(), 1.0 / 400, EsoDiscretisation::forward_euler))
                .spectral_radius(),
            1.0);
  EXPECT_GT(Eso(params_with(EsoGains::paper(), 1.0 / 385, EsoDiscretisation::forward_euler))
                .spectral_radius(),
            1.0);
  for (double hz : {10.0, 50.0, 100.0, 200.0, 385.0, 1000.0, 10000.0}) {
    const Eso e(params_with(EsoGains::paper(), 1.0 / hz));
    EXPECT_LT(e.spectral_radius(), 1.0) << hz << " Hz";
    EXPECT_NEAR(e.spectral_radius(), std::exp(-3.8324 / hz), 1e-4) << hz << " Hz";
  }
}

TEST(Eso, UpdateRejectsNonFiniteInputsAndDoesNotAllocate) {
  Eso eso(params_with(EsoGains::paper(), 1e-3));
  eso.reset(Vec3(0.1, 0.2, 0.3));
  ASSERT_TRUE(eso.update(Vec3(0.1, 0.2, 0.3), Vec3(1e-3, 0.0, 0.0)));
  const Vec3 w = eso.w_e_hat_B(), eta1 = eso.eta1_rad_s2(), eta2 = eso.eta2_rad_s3();
  adrc::test::AllocationCounter counter;
  EXPECT_FALSE(eso.update(Vec3(test::kNaN, 0.0, 0.0), Vec3::Zero()));
  EXPECT_FALSE(eso.update(Vec3::Zero(), Vec3(0.0, 0.0, test::kInf)));
  EXPECT_EQ(eso.w_e_hat_B(), w);
  EXPECT_EQ(eso.eta1_rad_s2(), eta1);
  EXPECT_EQ(eso.eta2_rad_s3(), eta2);
  EsoTorqueModes bad_modes;
  bad_modes.decay2_B_Nm.y() = test::kNaN;
  EXPECT_FALSE(eso.update(Vec3::Zero(), bad_modes));
  EXPECT_EQ(eso.w_e_hat_B(), w);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(eso.update(Vec3(0.1, 0.2, 0.3), Vec3::Zero()));
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(eso.update(Vec3(0.1, 0.2, 0.3), EsoTorqueModes{}));
  if (adrc::test::AllocationCounter::supported()) {
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_NE(eso.w_e_hat_B(), w);
}

TEST(Eso, XiHatIsInertiaTimesEta1) {
  Eso eso(params_with(EsoGains::paper(), 1e-3));
  eso.reset(Vec3::Zero());
  for (int k = 0; k < 100; ++k) eso.update(Vec3(0.01 * k, -0.02, 0.0), Vec3(1e-3, 0.0, -2e-3));
  EXPECT_TRUE(
      eso.xi_hat_Nm().isApprox(paper::inertia_kg_m2().cwiseProduct(eso.eta1_rad_s2()), 1e-15));
}

TEST(Eso, ConstructionRejectsEachBadParameterNamingIt) {
  struct Bad {
    const char* what;
    EsoParams params;
    const char* message;
  };
  std::vector<Bad> cases;
  {
    EsoParams p = params_with(EsoGains::paper(), 1e-3);
    p.inertia_kg_m2.z() = 0.0;
    cases.push_back({"inertia", p, "EsoParams: inertia_kg_m2.z = 0 is out of range; allowed: > 0"});
  }
  for (int field = 0; field < 3; ++field) {
    EsoParams p = params_with(EsoGains::paper(), 1e-3);
    Vec3* fields[] = {&p.gains.l2_1_s, &p.gains.l1_1_s2, &p.gains.l0_1_s3};
    (*fields[field])(1) = -5.0;
    const char* messages[] = {"EsoGains: l2_1_s.y = -5 is out of range; allowed: > 0",
                              "EsoGains: l1_1_s2.y = -5 is out of range; allowed: > 0",
                              "EsoGains: l0_1_s3.y = -5 is out of range; allowed: > 0"};
    cases.push_back({"gain", p, messages[field]});
  }
  {
    EsoParams p = params_with(EsoGains::paper(), 1e-3);
    p.gains.l0_1_s3.x() = 791.0 * 6026.0;  // on the stability boundary: not Hurwitz
    cases.push_back({"hurwitz", p,
                     "EsoGains: l0_1_s3.x = 4.76657e+06 is out of range; allowed: < l2 * l1 "
                     "(Routh-Hurwitz) = 4.76657e+06"});
  }
  {
    EsoParams p = params_with(EsoGains::paper(), -1e-3);
    cases.push_back({"period", p, "EsoParams: period_s = -0.001 is out of range; allowed: > 0"});
  }
  {
    EsoParams p = params_with(EsoGains::paper(), 1e-3);
    p.discretisation = static_cast<EsoDiscretisation>(7);
    cases.push_back({"method", p, "EsoParams: discretisation = 7 is out of range"});
  }
  for (double tau : {-0.01, 5e-5, 11.0, test::kNaN}) {
    EsoParams p = params_with(EsoGains::paper(), 1e-3);
    p.input_tau_s = tau;
    cases.push_back({"input tau", p, "EsoParams: input_tau_s = "});
  }
  for (const Bad& c : cases) {
    const std::string error = test::construction_error<Eso>(c.params);
    EXPECT_TRUE(test::contains(error, c.message)) << c.what << ": " << error;
  }
}

}  // namespace
}  // namespace adrc::control
