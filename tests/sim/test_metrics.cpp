// The metrics accumulator: max and RMS against closed forms, the settling window, NaN kept,
// constructor errors, no allocation per sample, the JSON key order.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "alloc_counter.hpp"
#include "sim/metrics.hpp"

namespace adrc::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Vec3 kBar(9.6e-3, 9.6e-3, 4.6e-3);

// Sinusoids a_i sin(w t) over whole periods, sampled 400 times per period (peaks on samples).
struct Sines {
  Vec3 amplitude;
  double omega;
  double t_s(int k) const { return k * (2.0 * std::numbers::pi / omega) / 400.0; }
  Vec3 at(int k) const { return amplitude * std::sin(omega * t_s(k)); }
};

TEST(Metrics, MaxAndRmsOfSinusoidsAreTheirClosedForms) {
  for (const Vec3& a : {Vec3(0.01, 0.02, 0.04), Vec3(1.0, 1e-3, 0.5)}) {
    for (double omega : {0.5, 2.0, 7.0}) {
      // Given q~_v, w_e and the estimation error as sinusoids over 5 whole periods
      const Sines s{a, omega};
      MetricsAccumulator acc(kBar, 0.0);
      for (int k = 0; k < 5 * 400; ++k) {
        MetricsSample m;
        m.t_s = s.t_s(k);
        m.q_DB_v = s.at(k);
        m.w_e_B_rad_s = 2.0 * s.at(k);
        m.xi_B_Nm = Vec3::Constant(1e-3);
        m.xi_hat_B_Nm = m.xi_B_Nm + 1e-4 * s.at(k);
        acc.add(m);
      }
      // Then max = a and RMS = a / sqrt(2) per axis, and the norms follow
      const Metrics r = acc.result();
      EXPECT_TRUE(r.q_err_v.max_abs.isApprox(a, 1e-12)) << r.q_err_v.max_abs.transpose();
      EXPECT_TRUE(r.q_err_v.rms.isApprox(a / std::sqrt(2.0), 1e-12)) << r.q_err_v.rms.transpose();
      EXPECT_NEAR(r.q_err_v.norm_max, a.norm(), 1e-12 * a.norm());
      EXPECT_NEAR(r.q_err_v.norm_rms, a.norm() / std::sqrt(2.0), 1e-12 * a.norm());
      EXPECT_TRUE(r.w_e_rad_s.rms.isApprox(2.0 * a / std::sqrt(2.0), 1e-12));
      EXPECT_TRUE(r.xi_err_Nm.max_abs.isApprox(1e-4 * a, 1e-9));
      EXPECT_TRUE(r.xi_max_Nm.isApprox(Vec3::Constant(1e-3), 1e-15));
      EXPECT_TRUE(r.xi_err_max_over_xi_max.isApprox(0.1 * a, 1e-9));
      EXPECT_EQ(r.samples, 2000u);
      EXPECT_EQ(r.samples_after_settle, 2000u);
    }
  }
}

TEST(Metrics, OnlySamplesAfterTheSettlingTimeCountExceptTheTorqueBound) {
  // Given a large transient before t = 5 s and a small steady error after it
  MetricsAccumulator acc(kBar, 5.0);
  for (int k = 0; k < 10000; ++k) {
    MetricsSample m;
    m.t_s = k * 1e-3;
    const bool transient = m.t_s < 5.0;
    m.q_DB_v = Vec3::Constant(transient ? 0.5 : 0.01);
    m.w_e_B_rad_s = Vec3::Constant(transient ? 3.0 : -0.02);
    m.gamma_B_Nm = transient ? Vec3(9.6e-3, -4.8e-3, 0.0) : Vec3(1e-3, 1e-3, -2.3e-3);
    acc.add(m);
  }
  const Metrics r = acc.result();
  EXPECT_EQ(r.samples, 10000u);
  EXPECT_EQ(r.samples_after_settle, 5000u);
  EXPECT_TRUE(r.q_err_v.max_abs.isApprox(Vec3::Constant(0.01), 1e-15));
  EXPECT_TRUE(r.q_err_v.rms.isApprox(Vec3::Constant(0.01), 1e-12));
  EXPECT_TRUE(r.w_e_rad_s.max_abs.isApprox(Vec3::Constant(0.02), 1e-15));
  // The bound on Gamma: whole run and settled separately.
  EXPECT_TRUE(r.gamma_over_bar_max.isApprox(Vec3(1.0, 0.5, 0.5), 1e-15));
  EXPECT_TRUE(
      r.gamma_over_bar_max_settled.isApprox(Vec3(1e-3 / 9.6e-3, 1e-3 / 9.6e-3, 0.5), 1e-15));
}

TEST(Metrics, ANonFiniteSampleMakesItsFiguresNaNAndJsonNull) {
  MetricsAccumulator acc(kBar, 0.0);
  MetricsSample good;
  good.q_DB_v = Vec3(0.1, 0.1, 0.1);
  MetricsSample bad = good;
  bad.q_DB_v.y() = kNaN;
  acc.add(good);
  acc.add(bad);
  acc.add(good);  // a later finite sample must not hide it
  const Metrics r = acc.result();
  EXPECT_EQ(r.q_err_v.max_abs.x(), 0.1);
  EXPECT_TRUE(std::isnan(r.q_err_v.max_abs.y()));
  EXPECT_TRUE(std::isnan(r.q_err_v.rms.y()));
  EXPECT_TRUE(std::isnan(r.q_err_v.norm_max));
  EXPECT_EQ(r.q_err_v.max_abs.z(), 0.1);
  const nlohmann::ordered_json j = metrics_json(r);
  EXPECT_EQ(j["q_err_v"]["max"].dump(), "[0.1,null,0.1]");
}

TEST(Metrics, ConstructionRejectsBadBoundsAndSettlingTimes) {
  for (const Vec3& bar : {Vec3(0, 1, 1), Vec3(1, -1, 1), Vec3(1, 1, kNaN)}) {
    EXPECT_THROW(MetricsAccumulator(bar, 0.0), std::invalid_argument) << bar.transpose();
  }
  for (double settle : {-1.0, kNaN, std::numeric_limits<double>::infinity()}) {
    try {
      MetricsAccumulator acc(kBar, settle);
      ADD_FAILURE() << settle;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("settle_time_s"));
      EXPECT_THAT(e.what(), ::testing::HasSubstr("allowed: >= 0"));
    }
  }
  try {
    MetricsAccumulator acc(Vec3(1, 0, 1), 0.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("gamma_bar_Nm.y = 0"));
  }
}

TEST(Metrics, AddingSamplesAllocatesNothing) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  MetricsAccumulator acc(kBar, 1.0);
  MetricsSample m;
  adrc::test::AllocationCounter counter;
  for (int k = 0; k < 5000; ++k) {
    m.t_s = k * 1e-3;
    m.q_DB_v = Vec3::Constant(std::sin(k * 1e-2));
    acc.add(m);
  }
  const Metrics r = acc.result();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(r.q_err_v.rms.x(), 0.0);
}

TEST(Metrics, JsonHasAFixedKeyOrder) {
  MetricsAccumulator acc(kBar, 0.0);
  acc.add(MetricsSample{});
  const nlohmann::ordered_json j = metrics_json(acc.result());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_THAT(keys, ::testing::ElementsAre("samples", "settle_time_s", "samples_after_settle",
                                           "gamma_bar_Nm", "gamma_over_bar_max",
                                           "gamma_over_bar_max_settled", "q_err_v", "w_e_rad_s",
                                           "xi_err_Nm", "xi_max_Nm", "xi_err_max_over_xi_max",
                                           "whole_run"));
  EXPECT_EQ(j["q_err_v"].dump(),
            R"({"max":[0.0,0.0,0.0],"rms":[0.0,0.0,0.0],"norm_max":0.0,"norm_rms":0.0})");
}

}  // namespace
}  // namespace adrc::sim
