// Controller and plant nodes in one thread with frames passed in memory (hil/node/loopback.hpp):
// every sample answered once, the same run twice gives the same records, the paper's scenario
// converges in both actuations, and the wire's quantisation alone moves the paper's run by less
// than the stated bound against the offline simulation (hil-sim's loop, no wire).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hil/node/loopback.hpp"
#include "hil/node/wire_bound.hpp"
#include "hil/process/scenario_nodes.hpp"
#include "hil_test_support.hpp"
#include "sim/simulation.hpp"

namespace adrc::hil {
namespace {

TEST(Loopback, EverySampleIsAnsweredOnceAndTheRunIsRepeatable) {
  for (bool esc : {false, true}) {
    for (bool fd : {false, true}) {
      const LoopbackRun a =
          run_loopback(test::controller_config(esc, fd), test::plant_config(esc, fd), 2000);
      const LoopbackRun b =
          run_loopback(test::controller_config(esc, fd), test::plant_config(esc, fd), 2000);
      EXPECT_EQ(a.unanswered, 0u);
      EXPECT_EQ(a.lockstep.matched, 2000u);
      EXPECT_EQ(a.lockstep.stale, 0u);
      ASSERT_EQ(a.plant.size(), 2000u);
      ASSERT_EQ(a.controller.size(), 2000u);
      for (std::size_t i = 0; i < a.plant.size(); ++i) {
        ASSERT_EQ(std::memcmp(&a.plant[i], &b.plant[i], sizeof(PlantRecord)), 0) << i;
        ASSERT_EQ(a.controller[i].step_index, i);
        ASSERT_EQ(a.controller[i].torque_cmd_B, b.controller[i].torque_cmd_B);
      }
    }
  }
}

TEST(Loopback, PaperScenarioConvergesInBothActuations) {
  for (bool esc : {false, true}) {
    const LoopbackRun r =
        run_loopback(test::controller_config(esc), test::plant_config(esc), 10000);
    double max_qv = 0.0;
    for (const ControllerRecord& c : r.controller) {
      if (c.t_s < 5.0) continue;
      for (int i = 1; i < 4; ++i) max_qv = std::max(max_qv, std::abs(c.q_DB[i]));
    }
    EXPECT_LT(max_qv, 0.05) << (esc ? "esc" : "torque");
    RecordProperty(esc ? "esc_max_q_err_v" : "torque_max_q_err_v", std::to_string(max_qv));
  }
}

// The bound stated in docs/hil.md ("Lockstep and hil-sim") and checked over vcan by
// tests/apps/hil-run: the in-memory loopback is what the bus computes, sim::Simulation what
// hil-sim computes, on scenarios/paper.yaml.
TEST(Loopback, WireQuantisationAloneMovesThePaperRunByLessThanTheStatedBound) {
  for (bool fd : {false, true}) {
    const sim::ScenarioConfig s = sim::load_scenario(ADRC_SOURCE_DIR "/scenarios/paper.yaml");
    ControllerOptions co;
    co.fd = fd;
    co.mode = RunMode::lockstep;
    PlantOptions po;
    po.fd = fd;
    po.mode = RunMode::lockstep;
    const LoopbackRun wire =
        run_loopback(controller_node_config(s, co), plant_node_config(s, po), s.num_steps());
    sim::Simulation offline(s);
    double max_angle = 0.0, max_dw = 0.0, max_dgamma = 0.0;
    for (std::size_t k = 0; k < wire.plant.size(); ++k) {
      const sim::LogRow& row = offline.step();
      control::Quat q;
      for (int i = 0; i < 4; ++i) q(i) = wire.plant[k].q_WB[static_cast<std::size_t>(i)];
      max_angle = std::max(max_angle, 2.0 * std::acos(std::min(1.0, std::abs(q.dot(row.q_WB)))));
      for (int i = 0; i < 3; ++i) {
        const auto u = static_cast<std::size_t>(i);
        max_dw = std::max(max_dw, std::abs(wire.plant[k].w_WB_B[u] - row.w_WB_B(i)));
        max_dgamma =
            std::max(max_dgamma, std::abs(wire.controller[k].torque_cmd_B[u] - row.gamma_B_Nm(i)));
      }
    }
    std::printf(
        "%s wire vs hil-sim, paper.yaml 30 s: max attitude %.3g rad, rate %.3g rad/s, "
        "Gamma %.3g N m\n",
        fd ? "CAN FD" : "classic", max_angle, max_dw, max_dgamma);
    RecordProperty(fd ? "fd_attitude_rad" : "classic_attitude_rad", std::to_string(max_angle));
    RecordProperty(fd ? "fd_rate_rad_s" : "classic_rate_rad_s", std::to_string(max_dw));
    EXPECT_GT(max_angle, 0.0);  // the wire does change the run
    EXPECT_LE(max_angle, fd ? kFdAttitudeBound_rad : kClassicAttitudeBound_rad);
    EXPECT_LE(max_dw, fd ? kFdRateBound_rad_s : kClassicRateBound_rad_s);
  }
}

}  // namespace
}  // namespace adrc::hil
