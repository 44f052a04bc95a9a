// AttitudeController: the whole chain in closed loop with a rigid body (RK4 of eq 4), the
// paper's Section 5 scenario, the error paths and the real-time properties of step().
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "control/attitude_controller.hpp"
#include "control_test_support.hpp"

namespace adrc::control {
namespace {

using test::RigidBody;

struct RunStats {
  double max_angle_rad = 0.0;             // of q_DB, after the settling time
  double max_w_e = 0.0;                   // |w_e|_inf after settling [rad/s]
  double max_xi_error_Nm = 0.0;           // |xi_hat - xi_external|_inf after settling
  Vec3 max_torque_cmd_Nm = Vec3::Zero();  // over the whole run
  bool finite = true;
};

Vec3 no_disturbance(double) {
  return Vec3::Zero();
}

// Closed loop: the controller's applied torque (or, in `esc` mode, the steady-state wrench of
// its RawCommand values) plus xi(t) drive the rigid body between steps.
template <class Xi>
RunStats run(AttitudeController& c, RigidBody& body, double t_end, double settle_s, const Xi& xi,
             int substeps = 5) {
  const AttitudeControllerParams& p = c.params();
  const double dt = p.period_s;
  RunStats s;
  const long n = std::lround(t_end / dt);
  for (long k = 0; k < n; ++k) {
    const double t = k * dt;
    const ControllerOutput out = c.step(static_cast<std::uint64_t>(k), body.q_WB, body.w_WB_B);
    Vec3 torque = out.torque_applied_B_Nm;
    if (p.actuation == ActuationKind::esc) {
      torque = wrench_from_esc_raw(p.mixer.geometry, p.mixer.motor, out.esc_raw).torque_B_Nm;
    }
    s.max_torque_cmd_Nm = s.max_torque_cmd_Nm.cwiseMax(out.torque_cmd_B_Nm.cwiseAbs());
    s.finite = s.finite && out.xi_hat_Nm.allFinite() && out.torque_cmd_B_Nm.allFinite();
    if (t >= settle_s) {
      s.max_angle_rad = std::max(s.max_angle_rad, quat_angle_rad(out.q_DB));
      s.max_w_e = std::max(s.max_w_e, out.w_e_B.cwiseAbs().maxCoeff());
      s.max_xi_error_Nm =
          std::max(s.max_xi_error_Nm, (out.xi_hat_Nm - xi(t)).cwiseAbs().maxCoeff());
    }
    test::rk4_rigid_body(body, p.inertia_kg_m2, t, dt, substeps,
                         [&](double tau) -> Vec3 { return torque + xi(tau); });
  }
  return s;
}

AttitudeControllerParams paper_params(double period_s = 1e-3,
                                      ActuationKind actuation = ActuationKind::torque) {
  AttitudeControllerParams p;  // defaults: the paper's J, ESO gains, sinusoid, eq (11) bounds
  p.period_s = period_s;
  p.actuation = actuation;
  return p;
}

TEST(AttitudeController, PaperScenarioTracksWithTorqueWithinGammaBar) {
  // Section 5: w_d = (0.1 sin 0.5t, 0.1 sin t, 0.1 sin 2t), disturbance eq (12), J and Gamma_bar
  // of the paper; at 1 kHz and 200 Hz, torque and esc actuation; the paper's ESO gains and the
  // bandwidth form. With the paper's gains the disturbance estimate lags eq (12) by about
  // (L2 / L0) xi'' = 4e-5 N m, which the law's stiffness lambda rho = 1.4e-3 N m turns into an
  // attitude error of about 0.06 rad (docs/control.md); a faster observer removes most of it.
  struct Case {
    double period_s;
    ActuationKind actuation;
    EsoGains gains;
    double max_angle_rad, max_w_e_rad_s, max_xi_error_Nm;
  };
  const EsoGains paper_gains = EsoGains::paper();
  const EsoGains fast = EsoGains::bandwidth(Vec3::Constant(60.0));
  for (const Case& c : {Case{1e-3, ActuationKind::torque, paper_gains, 0.1, 0.07, 6e-5},
                        Case{5e-3, ActuationKind::torque, paper_gains, 0.1, 0.07, 6e-5},
                        Case{1e-3, ActuationKind::esc, paper_gains, 0.1, 0.07, 6e-5},
                        Case{1e-3, ActuationKind::torque, fast, 3e-3, 3e-3, 7e-6},
                        Case{5e-3, ActuationKind::torque, fast, 1e-2, 6e-3, 7e-6},
                        Case{1e-3, ActuationKind::esc, fast, 3e-3, 3e-3, 7e-6}}) {
    AttitudeControllerParams p = paper_params(c.period_s, c.actuation);
    p.eso_gains = c.gains;
    AttitudeController controller(p);
    RigidBody body;
    body.q_WB = quat_from_euler_rpy(0.2, -0.15, 0.3);  // start off the reference
    const RunStats s = run(controller, body, 30.0, 10.0, paper::disturbance_eq12_Nm);
    std::printf(
        "paper scenario, L2 %3.0f, %4.0f Hz, %s: after 10 s max angle %.3g rad, "
        "max |w_e| %.3g rad/s, max |xi_hat - xi| %.3g N m; peak torque %.3g %.3g %.3g N m\n",
        c.gains.l2_1_s.x(), 1.0 / c.period_s,
        c.actuation == ActuationKind::esc ? "esc   " : "torque", s.max_angle_rad, s.max_w_e,
        s.max_xi_error_Nm, s.max_torque_cmd_Nm.x(), s.max_torque_cmd_Nm.y(),
        s.max_torque_cmd_Nm.z());
    EXPECT_TRUE(s.finite);
    EXPECT_LT(s.max_angle_rad, c.max_angle_rad);
    EXPECT_LT(s.max_w_e, c.max_w_e_rad_s);
    EXPECT_LT(s.max_xi_error_Nm, c.max_xi_error_Nm);
    EXPECT_TRUE((s.max_torque_cmd_Nm.array() <= paper::gamma_bar_Nm().array()).all());
    EXPECT_EQ(controller.counters().steps,
              static_cast<std::uint64_t>(std::lround(30.0 / c.period_s)));
  }
}

TEST(AttitudeController, EulerDiscretisedObserverFailsAt200HzWhereTheExactOneWorks) {
  AttitudeControllerParams p = paper_params(5e-3);
  p.eso_discretisation = EsoDiscretisation::forward_euler;
  AttitudeController euler(p);
  RigidBody body;
  const RunStats s = run(euler, body, 2.0, 1.0, paper::disturbance_eq12_Nm);
  const double blown = euler.last_output().xi_hat_Nm.cwiseAbs().maxCoeff();
  EXPECT_TRUE(!s.finite || blown > 1.0) << blown;  // the exact one: see the scenario test above
  EXPECT_TRUE(
      (s.max_torque_cmd_Nm.array() <= paper::gamma_bar_Nm().array()).all());  // still bounded
}

TEST(AttitudeController, ConvergesFromEveryStartAttitude) {
  // Hold a reference attitude; start the body anywhere on the grid (antipodal and half-turn
  // errors included); with the canonical sign every start converges (no unwinding).
  const Quat q_WD = quat_from_euler_rpy(0.1, 0.2, -0.3);
  const auto grid = test::attitude_grid();
  double worst = 0.0;
  for (std::size_t i = 0; i < grid.size(); i += 4) {
    for (const Quat& start : {grid[i], quat_multiply(q_WD, grid[i])}) {
      AttitudeControllerParams p = paper_params();
      p.reference = ReferenceProfile::hold();
      p.q_WD_initial = q_WD;
      AttitudeController c(p);
      RigidBody body;
      body.q_WB = start;
      const RunStats s = run(c, body, 8.0, 7.0, no_disturbance, 2);
      worst = std::max(worst, s.max_angle_rad);
      EXPECT_LT(s.max_angle_rad, 1e-3) << start.transpose();
    }
  }
  std::printf("every start attitude: worst angle error after 7 s = %.3g rad\n", worst);
}

TEST(AttitudeController, DoesNotUnwind) {
  // The canonical sign at work: a body at -q_WD is at the reference and must stay put (without it,
  // q~ = -1 would drive a full turn); a body 170 degrees away turns the short way, so its error
  // never grows beyond where it started.
  const Quat q_WD = quat_from_euler_rpy(0.3, -0.2, 0.5);
  AttitudeControllerParams p = paper_params();
  p.reference = ReferenceProfile::hold();
  p.q_WD_initial = q_WD;
  for (const double start_rad : {0.0, 170.0 * 3.14159265358979323846 / 180.0}) {
    AttitudeController c(p);
    RigidBody body;
    body.q_WB = -quat_multiply(q_WD, quat_from_rotation_vector(start_rad * Vec3(0.6, 0.0, 0.8)));
    double max_angle = 0.0;
    for (std::uint64_t k = 0; k < 4000; ++k) {
      const ControllerOutput out = c.step(k, body.q_WB, body.w_WB_B);
      max_angle = std::max(max_angle, quat_angle_rad(out.q_DB));
      const Vec3 torque = out.torque_applied_B_Nm;
      test::rk4_rigid_body(body, p.inertia_kg_m2, 0.0, p.period_s, 2,
                           [&](double) { return torque; });
    }
    EXPECT_LE(max_angle, start_rad + 1e-9) << start_rad;
    EXPECT_LT(test::attitude_distance_rad(body.q_WB, q_WD), 1e-3) << start_rad;
  }
}

TEST(AttitudeController, EscModeFeedsTheObserverTheAllocatedTorque) {
  // Given a disturbance the bench motors cannot fully counter on all axes at once, the mixer
  // reduces the torque; the ESO inside must be fed what was allocated, not what the law asked
  // for, as an ESO fed the same sequence shows.
  AttitudeControllerParams p = paper_params(1e-3, ActuationKind::esc);
  p.reference = ReferenceProfile::hold();
  AttitudeController c(p);
  EsoParams ep;
  ep.inertia_kg_m2 = p.inertia_kg_m2;
  ep.gains = p.eso_gains;
  ep.period_s = p.period_s;
  Eso shadow(ep);
  const Vec3 disturbance(0.006, -0.006, 0.003);
  RigidBody body;
  body.q_WB = quat_from_euler_rpy(0.5, -0.3, 0.2);
  int reduced = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const ControllerOutput out = c.step(k, body.q_WB, body.w_WB_B);
    if (k == 0) shadow.reset(out.w_e_B);
    ASSERT_EQ(out.xi_hat_Nm, shadow.xi_hat_Nm()) << k;
    shadow.update(out.w_e_B, out.torque_applied_B_Nm);
    if ((out.torque_applied_B_Nm - out.torque_cmd_B_Nm).norm() > 1e-4) ++reduced;
    const Vec3 torque = out.torque_applied_B_Nm + disturbance;
    test::rk4_rigid_body(body, p.inertia_kg_m2, 0.0, p.period_s, 2, [&](double) { return torque; });
  }
  EXPECT_GT(reduced, 100);
  EXPECT_GT(c.counters().mixer_saturated_steps, 100u);
}

TEST(AttitudeController, TorqueModeSendsTheLawOutputAndNoMotorCommands) {
  AttitudeController c(paper_params());
  const ControllerOutput out = c.step(0, quat_from_euler_rpy(0.3, 0.0, 0.0), Vec3(0.1, 0.0, 0.0));
  EXPECT_EQ(out.torque_applied_B_Nm, out.torque_cmd_B_Nm);
  EXPECT_LT(out.torque_cmd_B_Nm.x(), 0.0);  // pushes back against the roll error
  EXPECT_EQ(out.esc_raw, (std::array<int, 4>{0, 0, 0, 0}));
  EXPECT_EQ(out.thrust_applied_N, bench::kHoverThrust_N);
}

TEST(AttitudeController, RejectedMeasurementHoldsTheCommandsAndIsCounted) {
  AttitudeController c(paper_params());
  const ControllerOutput first = c.step(0, quat_from_euler_rpy(0.3, 0.1, 0.0), Vec3::Zero());
  const Quat bad[] = {Quat(test::kNaN, 0, 0, 0), Quat(1.5, 0, 0, 0), Quat(0, 0, 0, 0)};
  std::uint64_t k = 1;
  for (const Quat& q : bad) {
    const ControllerOutput out = c.step(k, q, Vec3::Zero());
    EXPECT_EQ(out.status, StepStatus::measurement_rejected);
    EXPECT_EQ(out.torque_cmd_B_Nm, first.torque_cmd_B_Nm);
    EXPECT_EQ(out.step_index, k);
    EXPECT_DOUBLE_EQ(out.t_s, static_cast<double>(k) * 1e-3);  // the reference moved on
    ++k;
  }
  const ControllerOutput nan_rate = c.step(k++, quat_identity(), Vec3(0, test::kInf, 0));
  EXPECT_EQ(nan_rate.status, StepStatus::measurement_rejected);
  EXPECT_EQ(c.counters().rejected_measurements, 4u);
  // A slightly off-norm quaternion is accepted (normalised).
  const ControllerOutput ok = c.step(k++, 1.05 * quat_identity(), Vec3::Zero());
  EXPECT_EQ(ok.status, StepStatus::ok);
  EXPECT_NEAR(ok.q_DB.norm(), 1.0, 1e-12);
  EXPECT_EQ(c.counters().steps, 2u);
}

TEST(AttitudeController, RejectsAFirstMeasurementWithoutStarting) {
  AttitudeController c(paper_params());
  EXPECT_EQ(c.step(5, Quat(test::kNaN, 0, 0, 0), Vec3::Zero()).status,
            StepStatus::measurement_rejected);
  const ControllerOutput out = c.step(6, quat_identity(), Vec3::Zero());
  EXPECT_EQ(out.status, StepStatus::ok);
  EXPECT_EQ(out.t_s, 0.0);  // time starts at the first accepted step
}

TEST(AttitudeController, NonIncreasingStepIndexChangesNothing) {
  AttitudeController c(paper_params());
  c.step(10, quat_identity(), Vec3::Zero());
  const ControllerOutput at_11 = c.step(11, quat_from_euler_rpy(0.1, 0, 0), Vec3::Zero());
  for (std::uint64_t k : {11u, 3u}) {
    const ControllerOutput out = c.step(k, quat_from_euler_rpy(-1.0, 0, 0), Vec3::Zero());
    EXPECT_EQ(out.status, StepStatus::step_index_not_increasing);
    EXPECT_EQ(out.step_index, 11u);
    EXPECT_EQ(out.torque_cmd_B_Nm, at_11.torque_cmd_B_Nm);
  }
  EXPECT_EQ(c.counters().non_increasing_step_indices, 2u);
  EXPECT_EQ(c.step(12, quat_identity(), Vec3::Zero()).status, StepStatus::ok);
}

TEST(AttitudeController, GapsPropagateTheObserverAndTheReferenceUpToTheCap) {
  AttitudeControllerParams p = paper_params();
  p.max_catch_up_periods = 100;
  AttitudeController c(p);
  ReferenceGeneratorParams rp;
  rp.profile = p.reference;
  ReferenceGenerator reference(rp);
  c.step(0, quat_identity(), Vec3::Zero());
  const ControllerOutput after_gap = c.step(40, quat_identity(), Vec3::Zero());
  EXPECT_EQ(after_gap.status, StepStatus::ok);
  reference.advance(40);
  EXPECT_EQ(after_gap.q_WD, reference.sample().q_WD);
  EXPECT_DOUBLE_EQ(after_gap.t_s, 0.040);
  const ControllerOutput clamped = c.step(40 + 5000, quat_identity(), Vec3::Zero());
  EXPECT_EQ(clamped.status, StepStatus::gap_clamped);
  EXPECT_DOUBLE_EQ(clamped.t_s, 0.140);  // only 100 periods were propagated
  EXPECT_EQ(c.counters().clamped_gaps, 1u);
}

TEST(AttitudeController, ResetReplaysTheSameRun) {
  AttitudeController c(paper_params(1e-3, ActuationKind::esc));
  std::vector<ControllerOutput> first;
  for (int pass = 0; pass < 2; ++pass) {
    RigidBody body;
    body.q_WB = quat_from_euler_rpy(0.5, 0.2, -0.4);
    for (std::uint64_t k = 0; k < 300; ++k) {
      const ControllerOutput out = c.step(k, body.q_WB, body.w_WB_B);
      if (pass == 0) {
        first.push_back(out);
      } else {
        ASSERT_EQ(out.torque_cmd_B_Nm, first[k].torque_cmd_B_Nm) << k;
        ASSERT_EQ(out.esc_raw, first[k].esc_raw) << k;
        ASSERT_EQ(out.q_WD, first[k].q_WD) << k;
      }
      const Vec3 torque = out.torque_applied_B_Nm;
      test::rk4_rigid_body(body, paper::inertia_kg_m2(), 0.0, 1e-3, 1,
                           [&](double) { return torque; });
    }
    c.set_reference_profile(ReferenceProfile::hold());
    ASSERT_TRUE(c.set_thrust_N(0.1));
    c.reset();
    EXPECT_EQ(c.counters().steps, 0u);
  }
}

TEST(AttitudeController, StepDoesNotAllocateInAnyPath) {
  ADRC_SKIP_WITHOUT_ALLOC_COUNTING();
  for (ActuationKind a : {ActuationKind::torque, ActuationKind::esc}) {
    AttitudeController c(paper_params(1e-3, a));
    const ReferenceProfile target =
        ReferenceProfile::attitude(quat_from_euler_rpy(0.5, 0.0, 1.0), 1.0, 4.0);
    RigidBody body;
    double sink = 0.0;
    adrc::test::AllocationCounter counter;
    for (std::uint64_t k = 0; k < 2000; ++k) {
      if (k == 700) c.set_reference_profile(target);
      if (k == 900) c.set_thrust_N(0.2);
      const std::uint64_t index = k < 1500 ? k : k + 3;                    // gaps too
      const Quat q = k % 97 == 0 ? Quat(test::kNaN, 0, 0, 0) : body.q_WB;  // and rejections
      const ControllerOutput out = c.step(index, q, body.w_WB_B);
      sink += out.torque_applied_B_Nm.x();
      body.q_WB = quat_integrate_body_rate(body.q_WB, Vec3(0.01, 0.02, -0.01), 1e-3);
    }
    c.reset();
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(AttitudeController, SetThrustAcceptsOnlyTheMotorRange) {
  AttitudeController c(paper_params(1e-3, ActuationKind::esc));
  EXPECT_TRUE(c.set_thrust_N(0.0));
  EXPECT_TRUE(c.set_thrust_N(0.64));  // 4 f_max of the bench motors
  EXPECT_FALSE(c.set_thrust_N(0.65));
  EXPECT_FALSE(c.set_thrust_N(-0.1));
  EXPECT_FALSE(c.set_thrust_N(test::kNaN));
  EXPECT_EQ(c.step(0, quat_identity(), Vec3::Zero()).thrust_cmd_N, 0.64);
}

TEST(AttitudeController, ConstructionRejectsBadParametersNamingThem) {
  struct Bad {
    AttitudeControllerParams params;
    const char* message;
  };
  std::vector<Bad> cases;
  AttitudeControllerParams p;
  p.period_s = 0.0;
  cases.push_back({p, "AttitudeControllerParams: period_s = 0 is out of range; allowed: > 0"});
  p = AttitudeControllerParams{};
  p.thrust_N = 1.0;
  cases.push_back({p,
                   "AttitudeControllerParams: thrust_N = 1 is out of range; allowed: [0, 4 f_max] "
                   "N; 4 f_max = 0.64"});
  p = AttitudeControllerParams{};
  p.max_catch_up_periods = 0;
  cases.push_back(
      {p, "AttitudeControllerParams: max_catch_up_periods = 0 is out of range; allowed: >= 1"});
  p = AttitudeControllerParams{};
  p.inertia_kg_m2.y() = -1.0;
  cases.push_back({p, "EsoParams: inertia_kg_m2.y = -1 is out of range"});
  p = AttitudeControllerParams{};
  p.law.m2_Nm.x() = 0.02;
  cases.push_back({p, "BoundedLawParams: m2_Nm.x = 0.02 is out of range; allowed: <= gamma_bar_Nm"});
  p = AttitudeControllerParams{};
  p.mixer.motor.k_m_Nm_per_rad2s2 = 0.0;
  cases.push_back({p, "MixerParams: motor.k_m_Nm_per_rad2s2 = 0 is out of range"});
  p = AttitudeControllerParams{};
  p.reference = ReferenceProfile::attitude(quat_identity(), 1.0, 1.0);
  p.reference.target.gain_1_s = 5000.0;
  cases.push_back({p, "ReferenceGeneratorParams: target.gain_1_s = 5000 is out of range"});
  p = AttitudeControllerParams{};
  p.actuation = static_cast<ActuationKind>(9);
  cases.push_back({p, "AttitudeControllerParams: actuation = 9 is out of range"});
  for (const Bad& c : cases) {
    const std::string error = test::construction_error<AttitudeController>(c.params);
    EXPECT_TRUE(test::contains(error, c.message)) << error;
  }
}

}  // namespace
}  // namespace adrc::control
