// Bounded law eq (10) with the saturation eq (9): bound, linear region, the paper's conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "control/bounded_law.hpp"
#include "control/paper_constants.hpp"
#include "control_test_support.hpp"

namespace adrc::control {
namespace {

TEST(Saturation, IsEquationNine) {
  for (double m : {1e-6, 0.5, 3.0}) {
    for (double s : {-1e9, -3.0, -0.5, -1e-7, 0.0, 1e-7, 0.5, 2.999, 3.0, 7.0, 1e9}) {
      const double expected = std::abs(s) < m ? s : std::copysign(m, s);
      EXPECT_EQ(saturate(s, m), expected) << "s " << s << " M " << m;
    }
    EXPECT_EQ(saturate(test::kInf, m), m);
    EXPECT_EQ(saturate(-test::kInf, m), -m);
    EXPECT_EQ(saturate(test::kNaN, m), 0.0);  // never outside [-M, M]
  }
}

TEST(BoundedLaw, NeverExceedsGammaBarOverRandomStatesAndDisturbances) {
  // Given the recommended gains, when the law sees random errors and estimates spanning twelve
  // decades (and some non-finite values), then |Gamma_i| <= M2_i <= Gamma_bar_i every time.
  const BoundedLaw law(BoundedLawParams::recommended());
  const Vec3 gamma_bar = paper::gamma_bar_Nm();
  std::mt19937_64 rng(20240613);
  std::uniform_real_distribution<double> exponent(-6.0, 6.0), sign(-1.0, 1.0), unit(0.0, 1.0);
  const auto draw = [&] {
    const double u = unit(rng);
    if (u < 0.005) return test::kNaN;
    if (u < 0.01) return sign(rng) > 0 ? test::kInf : -test::kInf;
    return std::copysign(std::pow(10.0, exponent(rng)), sign(rng));
  };
  Vec3 peak = Vec3::Zero();
  for (int n = 0; n < 200000; ++n) {
    const Vec3 xi_hat(draw(), draw(), draw());
    const Vec3 w_e(draw(), draw(), draw());
    const Quat q = Quat(sign(rng), sign(rng), sign(rng), sign(rng)).normalized();
    const Vec3 torque = law.torque_B_Nm(xi_hat, w_e, quat_vec(q));
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(torque(i)));
      ASSERT_LE(std::abs(torque(i)), law.params().m2_Nm(i));
      ASSERT_LE(std::abs(torque(i)), gamma_bar(i));
      peak(i) = std::max(peak(i), std::abs(torque(i)));
    }
  }
  EXPECT_TRUE(peak.isApprox(gamma_bar, 1e-12)) << peak.transpose();  // the bound is reached
}

TEST(BoundedLaw, IsLinearFeedbackPlusCancellationForSmallErrors) {
  const BoundedLawParams p = BoundedLawParams::recommended();
  const BoundedLaw law(p);
  for (double scale : {1e-4, 1e-2, 0.3}) {
    const Vec3 xi_hat = Vec3(1e-3, -2e-3, 5e-4) * scale;
    const Vec3 w_e = Vec3(0.5, -0.2, 0.4) * scale;
    const Vec3 q_v = Vec3(0.1, 0.05, -0.2) * scale;
    const Vec3 expected =
        -(xi_hat + p.lambda_Nm_s_rad.cwiseProduct(w_e + p.rho_1_s.cwiseProduct(q_v)));
    EXPECT_TRUE(law.torque_B_Nm(xi_hat, w_e, q_v).isApprox(expected, 1e-14)) << scale;
  }
}

TEST(BoundedLaw, FeedbackIsBoundedByM1AndTheSumByM2) {
  const BoundedLawParams p = BoundedLawParams::recommended();
  const BoundedLaw law(p);
  // A large rate error alone: the inner saturation M1 limits it.
  EXPECT_TRUE(law.torque_B_Nm(Vec3::Zero(), Vec3(1e3, -1e3, 1e3), Vec3::Zero())
                  .isApprox(Vec3(-p.m1_Nm.x(), p.m1_Nm.y(), -p.m1_Nm.z()), 1e-15));
  // A disturbance estimate as large as K0 on top of a saturated feedback still fits in M2.
  const Vec3 t = law.torque_B_Nm(p.k0_Nm, Vec3::Constant(1e3), Vec3::Zero());
  EXPECT_TRUE(t.isApprox(-(p.k0_Nm + p.m1_Nm), 1e-15)) << t.transpose();
  EXPECT_TRUE(((p.k0_Nm + p.m1_Nm).array() < p.m2_Nm.array()).all());
}

TEST(BoundedLaw, RecommendedGainsSatisfyTheConditionsAndAreWellDamped) {
  // Linear region with the disturbance cancelled: J w_e_dot = -lambda (w_e + rho q~_v) and
  // q~_v_dot = w_e / 2, i.e. s^2 + (lambda / J) s + lambda rho / (2 J).
  const BoundedLawParams p = BoundedLawParams::recommended();
  ASSERT_NO_THROW(p.validate());
  const Vec3 J = paper::inertia_kg_m2();
  const Vec3 expected_wn(8.0, 8.0, 4.0);
  for (int i = 0; i < 3; ++i) {
    const double a1 = p.lambda_Nm_s_rad(i) / J(i);
    const double a0 = p.lambda_Nm_s_rad(i) * p.rho_1_s(i) / (2.0 * J(i));
    const double wn = std::sqrt(a0), zeta = a1 / (2.0 * wn);
    EXPECT_NEAR(wn, expected_wn(i), 0.01 * expected_wn(i)) << i;
    EXPECT_GT(zeta, 0.99) << i;
    // At 1 kHz the sampled loop is far from its limits: poles exp(s T) well inside the circle.
    EXPECT_LT(std::exp(-zeta * wn * 1e-3), 1.0);
    EXPECT_GE(p.m1_Nm(i), 3.0 * p.lambda_Nm_s_rad(i) * p.rho_1_s(i));
    EXPECT_LT(p.k0_Nm(i) + p.m1_Nm(i), p.m2_Nm(i));
  }
}

std::string message_of(const BoundedLawParams& p) {
  return test::construction_error<BoundedLaw>(p);
}

TEST(BoundedLawConditions, EveryGainMustBePositive) {
  struct Field {
    const char* name;
    Vec3 BoundedLawParams::*member;
  };
  const Field fields[] = {{"lambda_Nm_s_rad", &BoundedLawParams::lambda_Nm_s_rad},
                          {"rho_1_s", &BoundedLawParams::rho_1_s},
                          {"m1_Nm", &BoundedLawParams::m1_Nm},
                          {"m2_Nm", &BoundedLawParams::m2_Nm},
                          {"gamma_bar_Nm", &BoundedLawParams::gamma_bar_Nm}};
  const char* axes[] = {"x", "y", "z"};
  for (const Field& f : fields) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double bad : {0.0, -1.0, test::kNaN}) {
        BoundedLawParams p = BoundedLawParams::recommended();
        (p.*f.member)(axis) = bad;
        const std::string expected = std::string("BoundedLawParams: ") + f.name + "." + axes[axis] +
                                     " = " +
                                     (std::isnan(bad) ? "nan"
                                      : bad == 0      ? "0"
                                                      : "-1") +
                                     " is out of range; allowed: > 0 and finite";
        EXPECT_EQ(message_of(p), expected);
      }
    }
  }
  BoundedLawParams p = BoundedLawParams::recommended();
  p.k0_Nm.y() = -1e-3;  // K0 is a bound: zero is fine, negative is not
  EXPECT_EQ(message_of(p),
            "BoundedLawParams: k0_Nm.y = -0.001 is out of range; allowed: >= 0 and finite");
  p.k0_Nm.y() = 0.0;
  EXPECT_NO_THROW(BoundedLaw{p});
}

TEST(BoundedLawConditions, M2MustNotExceedGammaBar) {
  BoundedLawParams p = BoundedLawParams::recommended();
  p.m2_Nm.z() = 5e-3;  // Gamma_bar_3 = 4.6e-3
  EXPECT_EQ(message_of(p),
            "BoundedLawParams: m2_Nm.z = 0.005 is out of range; allowed: <= gamma_bar_Nm = "
            "0.0046 (condition M2 <= Gamma_bar of eq (10))");
  p.m2_Nm.z() = 4.6e-3;  // equality is allowed
  EXPECT_NO_THROW(BoundedLaw{p});
}

TEST(BoundedLawConditions, K0PlusM1MustStayBelowM2) {
  BoundedLawParams p = BoundedLawParams::recommended();
  p.m1_Nm.x() = 5.6e-3;  // K0 + M1 = 9.6e-3 = M2: the inequality is strict
  EXPECT_EQ(message_of(p),
            "BoundedLawParams: m1_Nm.x = 0.0056 is out of range; allowed: < m2_Nm - k0_Nm = "
            "0.0056 (condition K0 + M1 < M2 of eq (10); K0 = 0.004, M2 = 0.0096)");
  p.m1_Nm.x() = 5.59e-3;
  EXPECT_NO_THROW(BoundedLaw{p});
}

TEST(BoundedLawConditions, M1MustCoverThreeLambdaRho) {
  BoundedLawParams p = BoundedLawParams::recommended();
  p.rho_1_s.y() = 10.0;  // 3 * 1.76e-4 * 10 = 5.28e-3 > M1 = 5e-3
  EXPECT_EQ(message_of(p),
            "BoundedLawParams: m1_Nm.y = 0.005 is out of range; allowed: >= 3 lambda rho = 0.00528 "
            "(condition M1 >= 3 lambda rho of eq (10); lambda = 0.000176, rho = 10)");
  p.m1_Nm.y() = 3.0 * 1.76e-4 * 10.0;  // equality is allowed
  p.m2_Nm.y() = 9.6e-3;
  EXPECT_NO_THROW(BoundedLaw{p});
}

}  // namespace
}  // namespace adrc::control
