// No heap allocation in the real-time calls of a fully loaded plant.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "plant_test_util.hpp"

namespace adrc::plant {
namespace {

std::vector<DisturbanceConfig> every_model() {
  CableLoadConfig load;
  load.mass_kg = 0.005;
  load.length_m = 0.2;
  load.hook_B_m = Vec3(0.0, 0.0, -0.02);
  load.initial_direction_W = Vec3(0.1, 0.0, -1.0);
  GustConfig gust;
  gust.std_Nm = Vec3::Constant(1e-4);
  return {Eq12TorqueConfig{},
          StepTorqueConfig{Vec3(1e-4, 0, 0), TorqueFrame::world, 0.1, 0.3},
          ConstantTorqueConfig{Vec3(0, 1e-5, 0), TorqueFrame::body},
          CogOffsetConfig{Vec3(-0.003, 0.0, 0.0)},
          PayloadConfig{0.005, Vec3(0.01, 0.0, -0.01), Mat3::Zero(), 0.2, 0.4},
          load,
          gust};
}

TEST(Allocation, PlantStepsAllocateNothing) {
  for (ActuationMode mode : {ActuationMode::torque, ActuationMode::esc}) {
    PlantConfig c = mode == ActuationMode::esc ? test::esc_config() : test::torque_config();
    c.imu = ImuConfig{};  // noisy, biased, quantised
    c.imu.gyro.bias_random_walk = 1e-4;
    c.disturbances = every_model();
    Plant p(c);
    std::size_t samples = 0;
    double xi_sum = 0.0;
    {
      adrc::test::AllocationCounter counter;
      for (int k = 0; k < 1000; ++k) {  // 1 s: every event of the models above
        if (mode == ActuationMode::esc) {
          p.set_esc_command({4000 + k, 4000, 4000 - k, 4000});
        } else {
          p.set_torque_command(Vec3(1e-4, -1e-4, 0.0));
        }
        p.step(1e-3);
        if (p.poll_imu()) ++samples;
        xi_sum += p.lumped_disturbance_Nm(control::quat_identity(), Vec3(0.1, 0, 0), Vec3::Zero(),
                                          control::paper::inertia_matrix_kg_m2())
                      .norm();
      }
      EXPECT_EQ(counter.count(), 0u);
    }
    EXPECT_EQ(samples, 1000u);
    EXPECT_GT(xi_sum, 0.0);
    EXPECT_NEAR(p.state().t_s, 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace adrc::plant
