// Scenario files: the paper's Section 5 mapped onto the structs, every kind of bad file rejected
// with a message naming the file, the line and the YAML path, --set overrides.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <variant>

#include "control/paper_constants.hpp"
#include "plant/random.hpp"
#include "sim/scenario.hpp"
#include "sim_test_support.hpp"

namespace adrc::sim {
namespace {

using control::Vec3;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(Scenario, PaperFileIsSectionFiveExactly) {
  const ScenarioConfig s = load_scenario(test::scenario_file("paper"));
  // J, Gamma_bar (eq 11) for the plant and the controller.
  EXPECT_EQ(s.plant.vehicle.J_B_kgm2, control::paper::inertia_matrix_kg_m2());
  EXPECT_EQ(s.controller.inertia_kg_m2, control::paper::inertia_kg_m2());
  EXPECT_EQ(s.plant.vehicle.torque_limit_B_Nm, control::paper::gamma_bar_Nm());
  EXPECT_EQ(s.controller.law.gamma_bar_Nm, control::paper::gamma_bar_Nm());
  EXPECT_EQ(s.controller.law.m2_Nm, control::paper::gamma_bar_Nm());
  EXPECT_EQ(s.controller.law.k0_Nm, control::paper::k0_Nm());
  // The law's conditions with K0 = (0.004, 0.004, 0.002): M1 >= 3 lambda rho, K0 + M1 < M2.
  const control::BoundedLawParams& law = s.controller.law;
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(law.m1_Nm(i), 3.0 * law.lambda_Nm_s_rad(i) * law.rho_1_s(i)) << i;
    EXPECT_LT(law.k0_Nm(i) + law.m1_Nm(i), law.m2_Nm(i)) << i;
  }
  // ESO gains L = (791, 6026, 17160) on every axis, exact discretisation.
  EXPECT_EQ(s.controller.eso_gains.l2_1_s, Vec3::Constant(control::paper::kEsoL2_1_s));
  EXPECT_EQ(s.controller.eso_gains.l1_1_s2, Vec3::Constant(control::paper::kEsoL1_1_s2));
  EXPECT_EQ(s.controller.eso_gains.l0_1_s3, Vec3::Constant(control::paper::kEsoL0_1_s3));
  EXPECT_EQ(s.controller.eso_discretisation, control::EsoDiscretisation::zoh_exact);
  // w_d = (0.1 sin 0.5t, 0.1 sin t, 0.1 sin 2t).
  const control::ReferenceProfile wd = control::ReferenceProfile::paper_sinusoid();
  EXPECT_EQ(s.controller.reference.kind, control::ReferenceKind::sinusoid);
  EXPECT_EQ(s.controller.reference.sinusoid.amplitude_rad_s, wd.sinusoid.amplitude_rad_s);
  EXPECT_EQ(s.controller.reference.sinusoid.omega_rad_s, wd.sinusoid.omega_rad_s);
  EXPECT_EQ(s.controller.reference.sinusoid.phase_rad, Vec3::Zero());
  EXPECT_EQ(s.controller.reference.sinusoid.offset_rad_s, Vec3::Zero());
  // Eq (12) alone, at its amplitude, from t = 0.
  ASSERT_EQ(s.plant.disturbances.size(), 1u);
  const auto* eq12 = std::get_if<plant::Eq12TorqueConfig>(&s.plant.disturbances[0]);
  ASSERT_NE(eq12, nullptr);
  EXPECT_EQ(eq12->scale, 1.0);
  EXPECT_EQ(eq12->start_s, 0.0);
  // Torque actuation, 1 kHz control, an ideal IMU at 1 kHz.
  EXPECT_EQ(s.plant.actuation.mode, plant::ActuationMode::torque);
  EXPECT_EQ(s.controller.actuation, control::ActuationKind::torque);
  EXPECT_EQ(s.controller.period_s, 1e-3);
  EXPECT_EQ(s.num_steps(), 30000u);
  EXPECT_EQ(s.settle_time_s, 5.0);
  for (const plant::ImuChannelConfig* c : {&s.plant.imu.gyro, &s.plant.imu.attitude}) {
    EXPECT_EQ(c->rate_hz, 1000.0);
    EXPECT_EQ(c->noise_density, 0.0);
    EXPECT_EQ(c->bias, Vec3::Zero());
    EXPECT_EQ(c->bias_random_walk, 0.0);
    EXPECT_EQ(c->quantum, 0.0);
  }
}

TEST(Scenario, BandwidthFileDiffersFromThePaperOnlyInTheEso) {
  const ScenarioConfig a = load_scenario(test::scenario_file("paper"));
  ScenarioConfig b = load_scenario(test::scenario_file("paper-bandwidth"));
  const control::EsoGains w60 = control::EsoGains::bandwidth(Vec3::Constant(60.0));
  EXPECT_EQ(b.controller.eso_gains.l2_1_s, w60.l2_1_s);
  EXPECT_EQ(b.controller.eso_gains.l1_1_s2, w60.l1_1_s2);
  EXPECT_EQ(b.controller.eso_gains.l0_1_s3, w60.l0_1_s3);
  // Everything else the same: compare the effective YAML with the ESO section and names put back.
  b.controller.eso_gains = a.controller.eso_gains;
  EXPECT_EQ(b.controller.law.lambda_Nm_s_rad, a.controller.law.lambda_Nm_s_rad);
  EXPECT_EQ(b.controller.law.m1_Nm, a.controller.law.m1_Nm);
  EXPECT_EQ(b.plant.vehicle.J_B_kgm2, a.plant.vehicle.J_B_kgm2);
  EXPECT_EQ(b.plant.disturbances.size(), a.plant.disturbances.size());
  EXPECT_EQ(b.num_steps(), a.num_steps());
  EXPECT_EQ(b.settle_time_s, a.settle_time_s);
  EXPECT_EQ(b.plant.imu.gyro.noise_density, a.plant.imu.gyro.noise_density);
  const auto strip = [](std::string y) {
    for (const char* k : {"name:", "description:"}) {
      const auto at = y.find(k);
      y.erase(at, y.find('\n', at) - at);
    }
    const auto eso = y.find("  eso:");
    y.erase(eso, y.find("  reference:") - eso);
    y.erase(y.find("expect:"));  // each file's own claims
    return y;
  };
  EXPECT_EQ(strip(a.effective_yaml), strip(b.effective_yaml));
}

TEST(Scenario, DefaultsAreThePapersControllerAndTheDefaultVehicle) {
  // Given a file with only the required keys
  const ScenarioConfig s = parse_scenario("name: minimal\nduration_s: 2\n", "minimal.yaml");
  // Then the controller is the paper's (recommended law, paper ESO, paper w_d), the plant the
  // default vehicle with a MEMS IMU, 1 kHz, torque mode, no disturbance
  const control::AttitudeControllerParams d;
  EXPECT_EQ(s.controller.law.m1_Nm, d.law.m1_Nm);
  EXPECT_EQ(s.controller.eso_gains.l0_1_s3, d.eso_gains.l0_1_s3);
  EXPECT_EQ(s.controller.reference.sinusoid.omega_rad_s, d.reference.sinusoid.omega_rad_s);
  EXPECT_EQ(s.plant.vehicle.mass_kg, plant::default_vehicle().mass_kg);
  EXPECT_EQ(s.plant.imu.gyro.noise_density, plant::ImuConfig{}.gyro.noise_density);
  EXPECT_EQ(s.controller.period_s, 1e-3);
  EXPECT_TRUE(s.plant.disturbances.empty());
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.settle_time_s, 0.0);
  // Seeds of the random models derive from the scenario seed.
  EXPECT_EQ(s.plant.imu.seed, plant::derive_seed(1, 1));
  // Esc mode: the controller asks for the hover thrust of the plant's mass at t = 0.
  const ScenarioConfig e = parse_scenario(
      "name: e\nduration_s: 1\nactuation: {mode: esc}\n"
      "disturbances:\n  - payload: {mass_kg: 0.01, attach_s: 0}\n",
      "e.yaml");
  EXPECT_NEAR(e.controller.thrust_N, (plant::default_vehicle().mass_kg + 0.01) * 9.81, 1e-12);
  EXPECT_EQ(e.controller.actuation, control::ActuationKind::esc);
  // Torque mode: thrust_N is the plant's alone, so a vehicle heavier than the mixer's motors
  // could lift is fine (the mixer is not used).
  const ScenarioConfig t = parse_scenario(
      "name: t\nduration_s: 1\nvehicle: {mass_kg: 0.5}\nactuation: {thrust_N: 4.9}\n", "t.yaml");
  EXPECT_EQ(t.plant.actuation.thrust_N, 4.9);
  EXPECT_EQ(t.controller.thrust_N, control::AttitudeControllerParams{}.thrust_N);
}

TEST(Scenario, EveryModelAndReferenceKindMapsOntoItsStruct) {
  const ScenarioConfig s = parse_scenario(R"(
name: all
duration_s: 1
seed: 42
controller:
  reference:
    kind: attitude_target
    q_WT: [0, 1, 0, 0]
    rate_limit_rad_s: 2
    accel_limit_rad_s2: 3
    gain_1_s: 10
disturbances:
  - eq12: {scale: 0.5, start_s: 1}
  - step_torque: {torque_Nm: [1e-4, 0, 0], frame: world, start_s: 0.5, end_s: 0.7}
  - constant_torque: {torque_Nm: [0, 2e-4, 0]}
  - cog_offset: {r_c_B_m: [-0.001, 0, 0]}
  - payload: {mass_kg: 0.005, position_B_m: [0, 0, -0.01], inertia_B_kgm2: [[1e-8, 0, 0], [0, 2e-8, 0], [0, 0, 3e-8]], attach_s: 0.2, release_s: 0.4}
  - cable_load: {mass_kg: 0.004, length_m: 0.2, hook_B_m: [0, 0, -0.02], damping_1_s: 0.1}
  - gust: {std_Nm: [1e-4, 1e-4, 1e-4], cutoff_hz: 3}
)",
                                          "all.yaml");
  EXPECT_EQ(s.controller.reference.kind, control::ReferenceKind::attitude_target);
  EXPECT_EQ(s.controller.reference.target.q_WT, control::Quat(0, 1, 0, 0));
  EXPECT_EQ(s.controller.reference.target.rate_limit_rad_s, 2.0);
  EXPECT_EQ(s.controller.reference.target.accel_limit_rad_s2, 3.0);
  EXPECT_EQ(s.controller.reference.target.gain_1_s, 10.0);
  ASSERT_EQ(s.plant.disturbances.size(), 7u);
  const auto& d = s.plant.disturbances;
  EXPECT_EQ(std::get<plant::Eq12TorqueConfig>(d[0]).scale, 0.5);
  EXPECT_EQ(std::get<plant::StepTorqueConfig>(d[1]).frame, plant::TorqueFrame::world);
  EXPECT_EQ(std::get<plant::StepTorqueConfig>(d[1]).end_s, 0.7);
  EXPECT_EQ(std::get<plant::ConstantTorqueConfig>(d[2]).torque_Nm, Vec3(0, 2e-4, 0));
  EXPECT_EQ(std::get<plant::CogOffsetConfig>(d[3]).r_c_B_m, Vec3(-0.001, 0, 0));
  EXPECT_EQ(std::get<plant::PayloadConfig>(d[4]).inertia_B_kgm2(1, 1), 2e-8);
  EXPECT_EQ(std::get<plant::PayloadConfig>(d[4]).release_s, 0.4);
  EXPECT_EQ(std::get<plant::CableLoadConfig>(d[5]).length_m, 0.2);
  EXPECT_EQ(std::get<plant::GustConfig>(d[6]).cutoff_hz, 3.0);
  EXPECT_EQ(std::get<plant::GustConfig>(d[6]).seed, plant::derive_seed(42, 16 + 6));
}

// ---- bad files ----

struct BadFile {
  const char* what;    // the kind of mistake
  const char* yaml;    // the whole file
  const char* path;    // the YAML path the message must name
  const char* detail;  // and this
  int line;            // the line it must name (0: no check)
};

// What gtest prints for a parameter (and ctest shows in the test's name).
void PrintTo(const BadFile& bad, std::ostream* os) {
  *os << bad.what;
}

constexpr const char* kLaw =
    "    lambda_Nm_s_rad: [1.75e-4, 1.76e-4, 1.69e-4]\n    rho_1_s: [8, 8, 4]\n"
    "    m2_Nm: [9.6e-3, 9.6e-3, 4.6e-3]\n    gamma_bar_Nm: [9.6e-3, 9.6e-3, 4.6e-3]\n"
    "    k0_Nm: [4e-3, 4e-3, 2e-3]\n";

std::string with_law(const std::string& head, const std::string& m1_line) {
  return head + "controller:\n  law:\n" + m1_line + kLaw;
}

class BadScenario : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadScenario, IsRejectedNamingFileLineAndField) {
  const BadFile& bad = GetParam();
  // Given the bad file on disk
  const test::ScratchDir dir("bad");
  const std::string file = (dir / "bad.yaml").string();
  test::write_file(file, bad.yaml);
  // When it is loaded, then it throws, naming the file, the field and the problem
  try {
    load_scenario(file);
    ADD_FAILURE() << bad.what << ": accepted";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, StartsWith(file + ":")) << bad.what;
    EXPECT_THAT(msg, HasSubstr(bad.path)) << bad.what;
    EXPECT_THAT(msg, HasSubstr(bad.detail)) << bad.what;
    if (bad.line > 0) {
      EXPECT_THAT(msg, StartsWith(file + ":" + std::to_string(bad.line) + ": ")) << bad.what;
    }
  }
}

const std::string kHead = "name: bad\nduration_s: 2\n";
const std::string kLawWrongType = with_law(kHead, "    m1_Nm: [5e-3, five, 2.4e-3]\n");
const std::string kLawNegative = with_law(kHead, "    m1_Nm: [-5e-3, 5e-3, 2.4e-3]\n");
const std::string kLawTooSmall = with_law(kHead, "    m1_Nm: [5e-3, 4e-3, 2.4e-3]\n");
const std::string kLawTooBig = with_law(kHead, "    m1_Nm: [5e-3, 5e-3, 2.7e-3]\n");
const std::string kLawMissing = kHead + "controller:\n  law:\n    m1_Nm: [5e-3, 5e-3, 2.4e-3]\n";
const std::string kLawTypo = with_law(kHead, "    m1_Nm: [5e-3, 5e-3, 2.4e-3]\n    lamda: 1\n");

INSTANTIATE_TEST_SUITE_P(
    Table, BadScenario,
    ::testing::Values(
        // wrong type
        BadFile{"number is text", "name: bad\nduration_s: abc\n", "duration_s",
                "expected a number, got 'abc'", 2},
        BadFile{"number is quoted", "name: bad\nduration_s: \"2\"\n", "duration_s",
                "quoted string '2'", 2},
        BadFile{"vector entry is text", kLawWrongType.c_str(), "controller.law.m1_Nm[1]",
                "expected a number, got 'five'", 5},
        BadFile{"vector too short",
                "name: bad\nduration_s: 2\nvehicle:\n  torque_limit_B_Nm: [1, 2]\n",
                "vehicle.torque_limit_B_Nm", "expected a sequence of 3 numbers, got 2 entries", 4},
        BadFile{"vector is a number", "name: bad\nduration_s: 2\ninitial: {w_WB_B: 3}\n",
                "initial.w_WB_B", "expected a sequence of 3 numbers, got '3'", 3},
        BadFile{"integer is fractional", "name: bad\nduration_s: 2\nseed: 1.5\n", "seed",
                "expected an integer, got '1.5'", 3},
        BadFile{"integer is negative", "name: bad\nduration_s: 2\nseed: -3\n", "seed",
                "seed = -3 is out of range; allowed: >= 0", 3},
        BadFile{"raw commands of the wrong length",
                "name: bad\nduration_s: 2\ninitial: {esc_command_raw: [1, 2, 3]}\n",
                "initial.esc_command_raw", "expected a sequence of 4 integers, got 3", 3},
        BadFile{"unknown enum value", "name: bad\nduration_s: 2\nactuation: {mode: thrust}\n",
                "actuation.mode", "'thrust' is not one of: torque, esc", 3},
        BadFile{"not YAML", "name: bad\nduration_s: [2\n", "not valid YAML", "", 0},
        // out of range: the simulator's own fields
        BadFile{"negative duration", "name: bad\nduration_s: -1\n", "duration_s = -1",
                "allowed: (0, 86400] s", 2},
        BadFile{"settle after the end", "name: bad\nduration_s: 2\nsettle_time_s: 3\n",
                "settle_time_s = 3", "allowed: [0, duration_s = 2) s", 3},
        BadFile{"control rate 0", "name: bad\nduration_s: 2\nrates:\n  control_rate_hz: 0\n",
                "rates.control_rate_hz = 0", "allowed: [1, 100000] Hz", 4},
        BadFile{"empty name", "name: ''\nduration_s: 2\n", "name", "must not be empty", 1},
        // out of range: control/'s validation, under its YAML section
        BadFile{"negative M1", kLawNegative.c_str(), "controller.law",
                "m1_Nm.x = -0.005 is out of range; allowed: > 0", 5},
        // a condition of eq (10): at the line of the field it constrains
        BadFile{"M1 < 3 lambda rho", kLawTooSmall.c_str(), "controller.law.m1_Nm.y = 0.004",
                "M1 >= 3 lambda rho", 5},
        BadFile{"K0 + M1 >= M2", kLawTooBig.c_str(), "controller.law.m1_Nm.z = 0.0027",
                "K0 + M1 < M2", 5},
        BadFile{"ESO not Hurwitz",
                "name: bad\nduration_s: 2\ncontroller:\n  eso: {l2_1_s: [1, 1, 1], l1_1_s2: [1, "
                "1, 1], l0_1_s3: [0.5, 0.5, 5]}\n",
                "controller.eso", "l0_1_s3.z = 5", 4},
        BadFile{"negative bandwidth",
                "name: bad\nduration_s: 2\ncontroller:\n  eso: {bandwidth_rad_s: [60, -1, 60]}\n",
                "controller.eso.bandwidth_rad_s.y = -1", "allowed: > 0", 4},
        BadFile{"nominal inertia zero",
                "name: bad\nduration_s: 2\ncontroller:\n  inertia_kg_m2: [1e-5, 0, 1e-5]\n",
                "controller.inertia_kg_m2", "inertia_kg_m2.y = 0", 4},
        BadFile{"mixer motor",
                "name: bad\nduration_s: 2\ncontroller:\n  mixer:\n    motor: {w_max_rad_s: 0}\n",
                "controller.mixer", "motor.w_max_rad_s = 0", 5},
        BadFile{"zero initial reference",
                "name: bad\nduration_s: 2\ncontroller:\n  reference: {kind: hold, q_WD_initial: "
                "[0, 0, 0, 0]}\n",
                "controller.reference", "q_WD_initial", 4},
        BadFile{"nominal motor time constant too long",
                "name: bad\nduration_s: 2\ncontroller:\n  mixer:\n    motor:\n      tau_motor_s: "
                "20\n",
                "controller.mixer", "motor.tau_motor_s = 20 is out of range; allowed: 0 (no lag "
                "modelled) or [1e-4, 10] s", 6},
        BadFile{"speed report weight 0",
                "name: bad\nduration_s: 2\ncontroller:\n  motor_speed_report_weight: 0\n",
                "controller.motor_speed_report_weight = 0 is out of range", "allowed: (0, 1]", 4},
        BadFile{"esc status in torque mode",
                "name: bad\nduration_s: 2\nactuation: {esc_status_rate_hz: 50}\n",
                "actuation.esc_status_rate_hz = 50", "0 in torque mode", 3},
        BadFile{"esc status too slow",
                "name: bad\nduration_s: 2\nactuation: {mode: esc, esc_status_rate_hz: 0.5}\n",
                "actuation.esc_status_rate_hz = 0.5", "0 (no reports) or [1, 10000] Hz", 3},
        BadFile{"esc thrust above 4 f_max",
                "name: bad\nduration_s: 2\nactuation: {mode: esc, thrust_N: 5}\n",
                "actuation.thrust_N", "thrust_N = 5", 3},
        // out of range: plant/'s validation, at the YAML path
        BadFile{"negative mass", "name: bad\nduration_s: 2\nvehicle:\n  mass_kg: -1\n",
                "vehicle.mass_kg = -1", "allowed: [1e-06, 1000]", 4},
        BadFile{"cable of length 0",
                "name: bad\nduration_s: 2\ndisturbances:\n  - eq12: {}\n  - cable_load: {mass_kg: "
                "0.01, length_m: 0}\n",
                "disturbances[1].cable_load.length_m = 0", "allowed", 5},
        BadFile{"integrator step too long",
                "name: bad\nduration_s: 2\nrates: {integrator_step_s: 0.1}\n",
                "rates.integrator_step_s = 0.1", "allowed", 3},
        BadFile{"imu rate 0", "name: bad\nduration_s: 2\nrates: {imu_rate_hz: 0}\n",
                "rates.imu_rate_hz = 0", "allowed", 3},
        BadFile{"gyro noise negative",
                "name: bad\nduration_s: 2\nimu:\n  gyro: {noise_density: -1}\n",
                "imu.gyro.noise_density = -1", "allowed", 4},
        BadFile{
            "inertia not symmetric",
            "name: bad\nduration_s: 2\nvehicle:\n  J_B_kgm2: [[1, 0, 0], [1, 1, 0], [0, 0, 1]]\n",
            "vehicle.J_B_kgm2", "symmetric", 4},
        // unknown keys
        BadFile{"typo at the top", "name: bad\nduration_s: 2\ndurration_s: 3\n",
                "unknown key 'durration_s'", "allowed here: name, duration_s", 3},
        BadFile{"typo in a section", kLawTypo.c_str(), "controller.law: unknown key 'lamda'",
                "lambda_Nm_s_rad", 0},
        BadFile{"key of another reference kind",
                "name: bad\nduration_s: 2\ncontroller:\n  reference:\n    kind: hold\n    "
                "amplitude_rad_s: [1, 1, 1]\n",
                "controller.reference: unknown key 'amplitude_rad_s'", "allowed here", 6},
        BadFile{"unknown disturbance model",
                "name: bad\nduration_s: 2\ndisturbances:\n  - wind: {}\n", "disturbances[0]",
                "unknown disturbance model 'wind'", 4},
        BadFile{"unknown key in a model",
                "name: bad\nduration_s: 2\ndisturbances:\n  - eq12: {scale: 1, amplitude: 2}\n",
                "disturbances[0].eq12: unknown key 'amplitude'", "scale, start_s", 4},
        BadFile{"duplicate key", "name: bad\nduration_s: 2\nduration_s: 3\n",
                "duplicate key 'duration_s'", "", 3},
        BadFile{
            "gains and bandwidth",
            "name: bad\nduration_s: 2\ncontroller:\n  eso: {l2_1_s: [1, 1, 1], l1_1_s2: [1, 1, 1], "
            "l0_1_s3: [0.5, 0.5, 0.5], bandwidth_rad_s: [60, 60, 60]}\n",
            "controller.eso.bandwidth_rad_s", "not both", 4},
        // missing required
        BadFile{"no duration", "name: bad\n", "missing required key 'duration_s'", "", 1},
        // issue 12, 7: a typo of a required key is named beside the missing one
        BadFile{"typo of a required key", "name: bad\nduraton_s: 2\n",
                "missing required key 'duration_s'",
                "unknown key 'duraton_s' (did you mean 'duration_s'?)", 2},
        BadFile{"typo of an optional key", "name: bad\nduration_s: 2\nsettle_tme_s: 1\n",
                "unknown key 'settle_tme_s' (did you mean 'settle_time_s'?)", "allowed here", 3},
        BadFile{"incomplete law", kLawMissing.c_str(), "controller.law",
                "missing required key 'lambda_Nm_s_rad'", 4},
        BadFile{"cable without length",
                "name: bad\nduration_s: 2\ndisturbances:\n  - cable_load: {mass_kg: 0.01}\n",
                "disturbances[0].cable_load", "missing required key 'length_m'", 4},
        BadFile{
            "reference without kind",
            "name: bad\nduration_s: 2\ncontroller:\n  reference: {q_WD_initial: [1, 0, 0, 0]}\n",
            "controller.reference", "missing required key 'kind'", 4},
        BadFile{"incomplete ESO gains",
                "name: bad\nduration_s: 2\ncontroller:\n  eso: {l2_1_s: [1, 1, 1]}\n",
                "controller.eso", "missing required key 'l1_1_s2'", 4},
        // bad nesting
        BadFile{"section is a number", "name: bad\nduration_s: 2\ncontroller: 5\n", "controller",
                "expected a map of keys, got '5'", 3},
        BadFile{"section is a list", "name: bad\nduration_s: 2\ncontroller:\n  law: [1, 2]\n",
                "controller.law", "expected a map of keys, got a sequence", 4},
        BadFile{"disturbances as a map", "name: bad\nduration_s: 2\ndisturbances: {eq12: {}}\n",
                "disturbances", "expected a sequence", 3},
        BadFile{"two models in one entry",
                "name: bad\nduration_s: 2\ndisturbances:\n  - {eq12: {}, gust: {}}\n",
                "disturbances[0]", "expected a map with one key naming the model", 4},
        BadFile{"model parameters not a map",
                "name: bad\nduration_s: 2\ndisturbances:\n  - eq12: 1\n", "disturbances[0].eq12",
                "expected a map of keys, got '1'", 4},
        BadFile{"section key at the top level",
                "name: bad\nduration_s: 2\nlambda_Nm_s_rad: [1, 1, 1]\n",
                "unknown key 'lambda_Nm_s_rad'", "controller", 3},
        BadFile{"a value where a name is expected", "name: [a, b]\nduration_s: 2\n", "name",
                "expected a single value, got a sequence", 1},
        BadFile{"the document is a list", "- name: bad\n", "expected a map of keys", "", 1},
        // plant_faults: (plant/faults.hpp)
        BadFile{"a plant fault of an unknown kind",
                "name: bad\nduration_s: 2\nplant_faults:\n  - {kind: imu_melt, start_s: 1}\n",
                "plant_faults[0].kind", "'imu_melt' is not one of: imu_nan", 4},
        BadFile{"a key that does not belong to the fault's kind",
                "name: bad\nduration_s: 2\nplant_faults:\n  - {kind: imu_dropout, start_s: 1, axis: x}\n",
                "plant_faults[0]", "axis", 4},
        BadFile{"a motor fault in torque mode",
                "name: bad\nduration_s: 2\nplant_faults:\n  - {kind: motor_dead, start_s: 1, motor: 0}\n",
                "plant_faults[0].kind", "motor faults need actuation.mode esc", 0},
        BadFile{"a window that ends before it starts",
                "name: bad\nduration_s: 2\nplant_faults:\n  - kind: imu_stuck\n    start_s: 1\n    end_s: 0.5\n",
                "plant_faults[0].end_s", "> start_s", 0},
        BadFile{"a bias without its value",
                "name: bad\nduration_s: 2\nplant_faults:\n  - {kind: imu_bias, start_s: 1}\n",
                "plant_faults[0]", "value_rad_s", 4}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.what;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// Issue 12, 7: a folder or a device as the scenario: bounded reading, a message that says why.
TEST(Scenario, AFolderADeviceOrAHugeFileIsRejectedWithoutReadingItAll) {
  const auto message = [](const std::string& path) {
    try {
      load_scenario(path);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("/tmp"), HasSubstr("/tmp: is a folder, not a scenario file"));
  EXPECT_THAT(message("/dev/zero"), HasSubstr("/dev/zero: is larger than 1 MiB"));
  const std::string nul = ::testing::TempDir() + "/nul.yaml";
  {
    std::ofstream out(nul, std::ios::binary);
    out << "name: x\nduration_s: 2\n" << '\0';
  }
  EXPECT_THAT(message(nul), HasSubstr("contains NUL bytes"));
}

TEST(Scenario, MissingFileIsAnError) {
  try {
    load_scenario("/nonexistent/dir/x.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/x.yaml: cannot open"));
  }
}

// ---- overrides ----

TEST(Scenario, OverridesReplaceValuesSectionsAndSequenceEntries) {
  const std::string file = test::scenario_file("paper");
  const ScenarioConfig s = load_scenario(
      file, {"duration_s=2", "settle_time_s=1", "controller.eso={bandwidth_rad_s: [30, 40, 50]}",
             "controller.law.rho_1_s[2]=3.5", "disturbances[0].eq12.scale=0.5",
             "imu.gyro.noise_density=1e-4", "vehicle.motor.tau_motor_s=0.03",
             "initial.w_WB_B=[0.1, 0, 0]"});
  EXPECT_EQ(s.num_steps(), 2000u);
  EXPECT_EQ(s.controller.eso_gains.l2_1_s, Vec3(90, 120, 150));
  EXPECT_EQ(s.controller.law.rho_1_s, Vec3(8, 8, 3.5));
  EXPECT_EQ(std::get<plant::Eq12TorqueConfig>(s.plant.disturbances[0]).scale, 0.5);
  EXPECT_EQ(s.plant.imu.gyro.noise_density, 1e-4);
  // Missing sections on the way are created (paper.yaml has no vehicle.motor).
  EXPECT_EQ(s.plant.vehicle.motor.tau_motor_s, 0.03);
  EXPECT_EQ(s.plant.initial.w_WB_B, Vec3(0.1, 0, 0));
  // The effective YAML has them, and loads to the same.
  EXPECT_THAT(s.effective_yaml, HasSubstr("bandwidth_rad_s"));
  const ScenarioConfig again = parse_scenario(s.effective_yaml, "effective.yaml");
  EXPECT_EQ(again.controller.eso_gains.l2_1_s, s.controller.eso_gains.l2_1_s);
  EXPECT_EQ(again.num_steps(), s.num_steps());
}

TEST(Scenario, PlantFaultsMapOntoThePlantsFaultsAndTheEffectiveYamlKeepsThem) {
  const ScenarioConfig s = parse_scenario(R"(
name: faults
duration_s: 4
actuation: {mode: esc}
plant_faults:
  - {kind: imu_dropout, start_s: 1.0, end_s: 1.5}
  - {kind: imu_bias, start_s: 2, axis: z, value_rad_s: 0.05}
  - {kind: imu_spike, start_s: 2, end_s: 3, axis: all, value_rad_s: 1, period_s: 0.1}
  - {kind: motor_weak, start_s: 3, motor: 2, thrust_share: 0.7}
  - {kind: esc_reboot, start_s: 3.5, end_s: 3.8, motor: 1}
)",
                                          "faults.yaml");
  ASSERT_EQ(s.plant.faults.size(), 5u);
  EXPECT_EQ(s.plant.faults[0].kind, plant::PlantFaultKind::imu_dropout);
  EXPECT_EQ(s.plant.faults[0].end_s, 1.5);
  EXPECT_EQ(s.plant.faults[1].axis, 2);
  EXPECT_TRUE(std::isinf(s.plant.faults[1].end_s));
  EXPECT_EQ(s.plant.faults[1].value, 0.05);
  EXPECT_EQ(s.plant.faults[2].axis, -1);
  EXPECT_EQ(s.plant.faults[2].period_s, 0.1);
  EXPECT_EQ(s.plant.faults[3].motor, 2);
  EXPECT_EQ(s.plant.faults[3].value, 0.7);
  EXPECT_EQ(s.plant.faults[4].kind, plant::PlantFaultKind::esc_reboot);
  const ScenarioConfig again = parse_scenario(s.effective_yaml, "effective.yaml");
  ASSERT_EQ(again.plant.faults.size(), 5u);
  EXPECT_EQ(again.plant.faults[4].end_s, 3.8);
}

TEST(Scenario, BadOverridesAreRejectedWithTheirText) {
  const std::string file = test::scenario_file("paper");
  for (const char* o :
       {"duration_s", "=3", "controller.law.rho_1_s[7]=1", "name[0]=x", "duration_s=[1"}) {
    try {
      load_scenario(file, {o});
      ADD_FAILURE() << o << ": accepted";
    } catch (const ScenarioError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("--set '") + o + "'")) << o;
    }
  }
  // Issue 12, 7: a negative index, an index past the end, an index into a map: what is wrong.
  const auto message = [&file](const std::string& o) {
    try {
      load_scenario(file, {o});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("disturbances[-1].eq12.scale=2"),
              HasSubstr("bad index '[-1]': an index is a number from 0"));
  EXPECT_THAT(message("disturbances[x].eq12.scale=2"), HasSubstr("bad index '[x]'"));
  EXPECT_THAT(message("disturbances[9].eq12.scale=2"),
              HasSubstr("index [9] is past the end: 'disturbances' has "));
  EXPECT_THAT(message("controller[0]=1"), HasSubstr("'controller' is not a sequence"));
  // A well-formed override with a bad value is reported like a bad file, with the override named.
  try {
    load_scenario(file, {"duration_s=-2"});
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("with --set duration_s=-2"));
    EXPECT_THAT(e.what(), HasSubstr("duration_s = -2 s is out of range"));
  }
}

}  // namespace
}  // namespace adrc::sim
