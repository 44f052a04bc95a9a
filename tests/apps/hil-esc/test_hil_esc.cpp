// hil-esc's parts without a bus: its motor model is the plant's (the same speeds for the same
// commands), the unique IDs of a bench, the parameter table's state file (bad lines reported).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "can/param_server.hpp"
#include "hil/esc/esc_node.hpp"
#include "plant/motor.hpp"
#include "plant/plant.hpp"
#include "sim/scenario.hpp"

namespace dc = adrc::can::dronecan;
using Value = dc::param::Value;

namespace {

std::string scenario_path() {
  return std::string(ADRC_SOURCE_DIR) + "/scenarios/paper-esc.yaml";
}

}  // namespace

TEST(HilEscMotor, ExactStepOfTheLagMatchesThePlantsIntegratedMotors) {
  // Given paper-esc's plant, its motors held at zero, then a step command on each
  adrc::sim::ScenarioConfig s = adrc::sim::load_scenario(scenario_path());
  s.plant.initial.motor_speed_rad_s = std::array<double, 4>{0.0, 0.0, 0.0, 0.0};
  s.plant.initial.esc_command_raw = std::array<int, 4>{0, 0, 0, 0};
  adrc::plant::Plant plant(s.plant);
  const std::array<int, 4> raw = {1000, 3000, 5000, 8191};
  plant.set_esc_command(raw);
  const adrc::control::MotorParams& m = s.plant.vehicle.motor;
  // When both run 100 ms (5 tau), compared every 1 ms
  double worst_rad_s = 0.0;
  for (int k = 1; k <= 100; ++k) {
    plant.step(1e-3);
    for (std::size_t i = 0; i < 4; ++i) {
      const double target = adrc::control::motor_speed_from_esc_raw(raw[i], m);
      const double exact = adrc::plant::motor_speed_after(0.0, target, k * 1e-3, m);
      worst_rad_s = std::max(worst_rad_s, std::abs(plant.state().motor_speed_rad_s[i] - exact));
    }
  }
  // Then they agree far below esc.Status's resolution (1 rpm = 0.105 rad/s)
  EXPECT_LT(worst_rad_s, 1e-3);
  EXPECT_NEAR(adrc::plant::rad_s_from_rpm(1), 0.10472, 1e-5);
  EXPECT_EQ(adrc::plant::rpm_from_rad_s(2500.0), 23873);
  EXPECT_EQ(adrc::plant::rpm_from_rad_s(1e9), 131071);  // int18
}

TEST(HilEscBench, UniqueIdsCountUpFromTheBase) {
  dc::UniqueId base{};
  base[15] = 0xff;
  const dc::UniqueId id = adrc::hil::esc_unique_id(base, 2);
  EXPECT_EQ(id[15], 0x01);
  EXPECT_EQ(id[14], 0x01);
  EXPECT_EQ(adrc::hil::esc_unique_id(base, 0), base);
}

TEST(HilEscParams, StateFileRoundTripsAndBadLinesAreReportedNotUsed) {
  const std::string file =
      std::filesystem::temp_directory_path() / ("hil_esc_params_" + std::to_string(::getpid()));
  auto table = [&] {
    return std::vector<adrc::can::ParamEntry>{
        {"ESC_INDEX", Value::integer(0), Value::integer(0), 0, 19},
        {"MOTOR_W_MAX", Value::real(2500.0f), Value::real(2500.0f), 1, 1e5},
        {"LABEL", *Value::string("x"), *Value::string("x"), {}, {}},
    };
  };
  {
    adrc::can::ParamServer p(table(), file);
    dc::GetSet::Request req;
    req.name.assign("ESC_INDEX");
    req.value = Value::integer(7);
    dc::GetSet::Response resp;
    p.get_set(req, resp);
    EXPECT_EQ(resp.value.integer_value, 7);
    req.value = Value::integer(25);  // out of range: refused, the value kept
    p.get_set(req, resp);
    EXPECT_EQ(resp.value.integer_value, 7);
    EXPECT_EQ(p.counters().refused_sets, 1u);
    ASSERT_TRUE(p.execute_opcode(dc::ExecuteOpcode::kOpcodeSave));
  }
  {
    adrc::can::ParamServer p(table(), file);
    EXPECT_TRUE(p.load().empty());
    EXPECT_EQ(p.integer("ESC_INDEX"), 7);
  }
  {
    std::ofstream f(file);
    f << "ESC_INDEX 99\nMOTOR_W_MAX abc\nNO_SUCH 1\nLABEL front left\n";
  }
  adrc::can::ParamServer p(table(), file);
  const auto problems = p.load();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("ESC_INDEX = '99'"), std::string::npos) << problems[0];
  EXPECT_NE(problems[2].find("no parameter NO_SUCH"), std::string::npos) << problems[2];
  EXPECT_EQ(p.integer("ESC_INDEX"), 0);
  EXPECT_EQ(p.real("MOTOR_W_MAX"), 2500.0);
  EXPECT_EQ(p.find("LABEL")->value.string_value.str(), "front left");
  std::filesystem::remove(file);
}
