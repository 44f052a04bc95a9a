// What each disturbance model declares about itself (disturbance.hpp), checked against what it
// does: the plant skips work on the strength of these declarations (no attitude for a model that
// does not use it, one torque() per stage time for a model of time only, no added-inertia sum,
// the mass recomputed only at events), so a false declaration would change results. Over grids
// of contexts and own states: results compared bit for bit. Fixed seeds.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plant/cable_load.hpp"
#include "plant/disturbances.hpp"
#include "plant/gust.hpp"

namespace adrc::plant {
namespace {

struct Named {
  std::string name;
  std::unique_ptr<Disturbance> model;
};

std::vector<Named> every_model() {
  std::vector<Named> m;
  m.push_back({"eq12", std::make_unique<Eq12Torque>(Eq12TorqueConfig{0.7, 0.3}, "eq12")});
  m.push_back({"step body",
               std::make_unique<StepTorque>(
                   StepTorqueConfig{Vec3(1e-3, -2e-3, 5e-4), TorqueFrame::body, 0.2, 0.6}, "s")});
  m.push_back({"step world",
               std::make_unique<StepTorque>(
                   StepTorqueConfig{Vec3(1e-3, -2e-3, 5e-4), TorqueFrame::world, 0.2, 0.6}, "s")});
  m.push_back(
      {"constant body", std::make_unique<StepTorque>(
                            ConstantTorqueConfig{Vec3(3e-4, 0, 1e-4), TorqueFrame::body}, "c")});
  m.push_back({"cog offset",
               std::make_unique<CogOffsetTorque>(CogOffsetConfig{Vec3(-4e-3, 3e-3, 0)}, "o")});
  PayloadConfig payload;
  payload.mass_kg = 0.008;
  payload.position_B_m = Vec3(0.005, 0.0, -0.03);
  payload.inertia_B_kgm2 = Mat3::Identity() * 1e-7;
  payload.attach_s = 0.25;
  payload.release_s = 0.75;
  m.push_back({"payload", std::make_unique<Payload>(payload, "p")});
  GustConfig gust;
  gust.std_Nm = Vec3(3e-4, 3e-4, 1.5e-4);
  gust.sample_period_s = 0.01;
  gust.seed = 5;
  m.push_back({"gust", std::make_unique<GustTorque>(gust, "g")});
  CableLoadConfig cable;
  cable.mass_kg = 0.006;
  cable.length_m = 0.25;
  cable.hook_B_m = Vec3(0.01, 0.0, -0.03);
  m.push_back({"cable load", std::make_unique<CableLoad>(cable, "cl")});
  return m;
}

bool same_bits(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

// A context with everything a model might read drawn at random (times given).
DisturbanceContext random_context(std::mt19937_64& rng, double t_s, double t_hold_s) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DisturbanceContext c;
  c.t_s = t_s;
  c.t_hold_s = t_hold_s;
  c.q_WB = Quat(u(rng), u(rng), u(rng), u(rng)).normalized();
  c.R_WB = control::rotation_matrix(c.q_WB);
  c.w_WB_B = Vec3(u(rng), u(rng), u(rng)) * 5.0;
  c.thrust_N = 0.3 + 0.1 * u(rng);
  c.gravity_m_s2 = 9.81;
  c.mass.rigid_mass_kg = 0.03 + 0.01 * u(rng);
  c.mass.J_B_kgm2 = Mat3::Identity() * (1e-5 * (1.5 + u(rng)));
  return c;
}

struct Result {
  Vec3 torque = Vec3::Constant(-1);
  Mat3 added = Mat3::Constant(-1);
  std::vector<double> dx;
};

Result apply(const Disturbance& m, const DisturbanceContext& c, const std::vector<double>& x,
             const Vec3& dw) {
  Result r;
  m.torque(c, x, r.torque, r.added);
  r.dx.assign(x.size(), 0.0);
  m.state_derivative(c, dw, x, r.dx);
  return r;
}

std::vector<double> own_states(const Disturbance& m, std::mt19937_64& rng) {
  std::vector<double> x(static_cast<std::size_t>(m.num_states()));
  m.initial_state(x);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (double& v : x) v += u(rng);
  m.normalize_state(x);
  return x;
}

const std::vector<double> kTimes = {0.0, 0.1, 0.2, 0.2 + 1e-12, 0.25, 0.3, 0.45, 0.6, 0.75, 0.9};

TEST(ModelDeclarations, AModelThatDoesNotUseTheAttitudeIgnoresQAndR) {
  std::mt19937_64 rng(1);
  for (const Named& n : every_model()) {
    if (n.model->uses_attitude()) continue;
    for (const double t : kTimes) {
      for (int trial = 0; trial < 20; ++trial) {
        DisturbanceContext a = random_context(rng, t, t);
        DisturbanceContext b = a;
        b.q_WB = Quat(0.1, -0.7, 0.3, 0.2).normalized();  // any other attitude, and garbage R
        b.R_WB = Mat3::Constant(std::nan(""));
        const std::vector<double> x = own_states(*n.model, rng);
        const Vec3 dw(0.3, -1.0, 2.0);
        const Result ra = apply(*n.model, a, x, dw);
        const Result rb = apply(*n.model, b, x, dw);
        EXPECT_TRUE(same_bits(ra.torque.data(), rb.torque.data(), 3)) << n.name << " t " << t;
        EXPECT_TRUE(same_bits(ra.added.data(), rb.added.data(), 9)) << n.name;
        EXPECT_EQ(ra.dx, rb.dx) << n.name;
      }
    }
  }
}

TEST(ModelDeclarations, AModelOfTimeOnlyIgnoresStateRateThrustAndMass) {
  std::mt19937_64 rng(2);
  int models = 0;
  for (const Named& n : every_model()) {
    if (!n.model->torque_depends_on_time_only()) continue;
    ++models;
    for (const double t : kTimes) {
      const DisturbanceContext first = random_context(rng, t, t);
      Result r0;
      n.model->torque(first, own_states(*n.model, rng), r0.torque, r0.added);
      for (int trial = 0; trial < 20; ++trial) {
        Result r;
        n.model->torque(random_context(rng, t, t), own_states(*n.model, rng), r.torque, r.added);
        EXPECT_TRUE(same_bits(r0.torque.data(), r.torque.data(), 3)) << n.name << " t " << t;
        EXPECT_TRUE(same_bits(r0.added.data(), r.added.data(), 9)) << n.name;
      }
    }
  }
  EXPECT_GE(models, 3);  // eq12, step and constant torque in B
}

TEST(ModelDeclarations, HeldInputsChangeOnlyAtTheReportedEvents) {
  // Between a hold time a and the model's next event after it, the torque at a stage time and
  // the mass it adds are what they are at a (the plant reuses them there).
  std::mt19937_64 rng(3);
  for (const Named& n : every_model()) {
    for (const double a : kTimes) {
      const double event = n.model->next_event_s(a);
      for (const double f : {1e-9, 0.3, 0.999}) {
        const double b = std::isinf(event) ? a + f : a + f * (event - a);
        if (!(b < event)) continue;
        const double t = b + 1e-4;  // a stage time after both
        DisturbanceContext ca = random_context(rng, t, a);
        DisturbanceContext cb = ca;
        cb.t_hold_s = b;
        const std::vector<double> x = own_states(*n.model, rng);
        if (n.model->torque_depends_on_time_only()) {
          const Result ra = apply(*n.model, ca, x, Vec3::Zero());
          const Result rb = apply(*n.model, cb, x, Vec3::Zero());
          EXPECT_TRUE(same_bits(ra.torque.data(), rb.torque.data(), 3))
              << n.name << " hold " << a << " vs " << b;
        }
        MassBudget ma, mb;
        n.model->add_mass(a, ma);
        n.model->add_mass(b, mb);
        const MassProperties pa = ma.properties(), pb = mb.properties();
        EXPECT_EQ(pa.rigid_mass_kg, pb.rigid_mass_kg) << n.name << " " << a << " vs " << b;
        EXPECT_EQ(pa.suspended_mass_kg, pb.suspended_mass_kg) << n.name;
        EXPECT_TRUE(same_bits(pa.J_B_kgm2.data(), pb.J_B_kgm2.data(), 9)) << n.name;
      }
    }
  }
}

TEST(ModelDeclarations, AModelWithoutAddedInertiaReportsZero) {
  std::mt19937_64 rng(4);
  int with = 0;
  for (const Named& n : every_model()) {
    if (n.model->has_added_inertia()) {
      ++with;
      continue;
    }
    for (const double t : kTimes) {
      for (int trial = 0; trial < 10; ++trial) {
        const Result r =
            apply(*n.model, random_context(rng, t, t), own_states(*n.model, rng), Vec3::Zero());
        EXPECT_TRUE(r.added.isZero(0.0)) << n.name;
      }
    }
  }
  EXPECT_EQ(with, 1);  // the cable load
}

TEST(ModelDeclarations, TheCableLoadReallyUsesTheAttitudeAndHasAddedInertia) {
  // The conservative defaults are right where they are kept: a declaration test that could pass
  // with every model declaring nothing would prove little.
  std::mt19937_64 rng(5);
  const auto models = every_model();
  const Disturbance& cable = *models.back().model;
  ASSERT_EQ(cable.name(), "cable_load");
  EXPECT_TRUE(cable.uses_attitude());
  EXPECT_FALSE(cable.torque_depends_on_time_only());
  DisturbanceContext a = random_context(rng, 0.1, 0.1);
  DisturbanceContext b = a;
  b.q_WB = Quat(0.1, -0.7, 0.3, 0.2).normalized();
  b.R_WB = control::rotation_matrix(b.q_WB);
  const std::vector<double> x = own_states(cable, rng);
  const Result ra = apply(cable, a, x, Vec3::Zero());
  const Result rb = apply(cable, b, x, Vec3::Zero());
  EXPECT_FALSE(same_bits(ra.torque.data(), rb.torque.data(), 3));
  EXPECT_FALSE(ra.added.isZero(0.0));
}

}  // namespace
}  // namespace adrc::plant
