// YAML scenario -> ScenarioConfig. The keys are the field names of the structs they fill
// (control/, plant/); their validation is theirs, called here and re-worded with the YAML path.
#include "sim/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/data_files.hpp"
#include "control/param_checks.hpp"
#include "plant/plant.hpp"
#include "plant/random.hpp"
#include "sim/fault_plan_yaml.hpp"

namespace adrc::sim {

namespace {

using control::Vec3;

constexpr std::uint64_t kImuSeedStream = 1;
constexpr std::uint64_t kGustSeedStream = 16;  // + the disturbance's index
constexpr double kMaxDurationS = 86400.0;
constexpr double kMinControlRateHz = 1.0;
constexpr double kMaxControlRateHz = 1e5;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// ---- pieces shared by the plant's vehicle and the controller's nominal mixer ----

void read_geometry(MapReader m, control::QuadXGeometry& g) {
  m.get("arm_length_m", g.arm_length_m);
  m.get("spin", g.spin);
  m.finish();
}

void read_motor(MapReader m, control::MotorParams& p) {
  m.get("k_f_N_per_rad2s2", p.k_f_N_per_rad2s2);
  m.get("k_m_Nm_per_rad2s2", p.k_m_Nm_per_rad2s2);
  m.get("w_max_rad_s", p.w_max_rad_s);
  m.get("tau_motor_s", p.tau_motor_s);
  m.finish();
}

void read_torque_frame(MapReader& m, plant::TorqueFrame& frame) {
  m.get_enum("frame", frame,
             {{"body", plant::TorqueFrame::body}, {"world", plant::TorqueFrame::world}});
}

// ---- plant ----

void read_vehicle(MapReader m, plant::VehicleConfig& v) {
  m.get("J_B_kgm2", v.J_B_kgm2);
  m.get("mass_kg", v.mass_kg);
  read_geometry(m.map("geometry"), v.geometry);
  read_motor(m.map("motor"), v.motor);
  m.get("rotor_inertia_kgm2", v.rotor_inertia_kgm2);
  m.get("torque_limit_B_Nm", v.torque_limit_B_Nm);
  m.get("gravity_m_s2", v.gravity_m_s2);
  m.finish();
}

void read_initial(MapReader m, plant::InitialState& s) {
  m.get("q_WB", s.q_WB);
  m.get("w_WB_B", s.w_WB_B);
  m.get("motor_speed_rad_s", s.motor_speed_rad_s);
  m.get("esc_command_raw", s.esc_command_raw);
  m.finish();
}

void read_imu_channel(MapReader m, plant::ImuChannelConfig& c, bool gyro) {
  m.get("noise_density", c.noise_density);
  m.get("bias", c.bias);
  m.get("bias_random_walk", c.bias_random_walk);
  m.get("quantum", c.quantum);
  if (gyro) m.get("full_scale", c.full_scale);
  m.finish();
}

enum class ImuPreset { mems, ideal };

void read_imu(MapReader m, plant::ImuConfig& imu, std::uint64_t seed) {
  ImuPreset preset = ImuPreset::mems;
  m.get_enum("preset", preset, {{"mems", ImuPreset::mems}, {"ideal", ImuPreset::ideal}});
  imu = preset == ImuPreset::ideal ? plant::ideal_imu() : plant::ImuConfig{};
  imu.seed = plant::derive_seed(seed, kImuSeedStream);
  m.get("seed", imu.seed);
  read_imu_channel(m.map("gyro"), imu.gyro, true);
  read_imu_channel(m.map("attitude"), imu.attitude, false);
  m.finish();
}

constexpr const char* kModels =
    "eq12, step_torque, constant_torque, cog_offset, payload, cable_load, gust";

plant::DisturbanceConfig read_model(MapReader& m, const std::string& model, std::uint64_t seed,
                                    std::size_t index) {
  if (model == "eq12") {
    plant::Eq12TorqueConfig c;
    m.get("scale", c.scale);
    m.get("start_s", c.start_s);
    return c;
  }
  if (model == "step_torque") {
    plant::StepTorqueConfig c;
    m.require({"torque_Nm"});
    m.get("torque_Nm", c.torque_Nm);
    read_torque_frame(m, c.frame);
    m.get("start_s", c.start_s);
    m.get("end_s", c.end_s);
    return c;
  }
  if (model == "constant_torque") {
    plant::ConstantTorqueConfig c;
    m.require({"torque_Nm"});
    m.get("torque_Nm", c.torque_Nm);
    read_torque_frame(m, c.frame);
    return c;
  }
  if (model == "cog_offset") {
    plant::CogOffsetConfig c;
    m.require({"r_c_B_m"});
    m.get("r_c_B_m", c.r_c_B_m);
    return c;
  }
  if (model == "payload") {
    plant::PayloadConfig c;
    m.require({"mass_kg"});
    m.get("mass_kg", c.mass_kg);
    m.get("position_B_m", c.position_B_m);
    m.get("inertia_B_kgm2", c.inertia_B_kgm2);
    m.get("attach_s", c.attach_s);
    m.get("release_s", c.release_s);
    return c;
  }
  if (model == "cable_load") {
    plant::CableLoadConfig c;
    m.require({"mass_kg", "length_m"});
    m.get("mass_kg", c.mass_kg);
    m.get("length_m", c.length_m);
    m.get("hook_B_m", c.hook_B_m);
    m.get("initial_direction_W", c.initial_direction_W);
    m.get("initial_rate_W_rad_s", c.initial_rate_W_rad_s);
    m.get("damping_1_s", c.damping_1_s);
    return c;
  }
  // gust (the caller checked the name)
  plant::GustConfig c;
  m.require({"std_Nm"});
  m.get("std_Nm", c.std_Nm);
  m.get("mean_Nm", c.mean_Nm);
  m.get("cutoff_hz", c.cutoff_hz);
  m.get("sample_period_s", c.sample_period_s);
  c.seed = plant::derive_seed(seed, kGustSeedStream + index);
  m.get("seed", c.seed);
  return c;
}

plant::DisturbanceConfig read_disturbance(YamlSource& src, const YAML::Node& n,
                                          const std::string& path, std::uint64_t seed,
                                          std::size_t index) {
  if (!n.IsMap() || n.size() != 1) {
    src.fail(n, path,
             std::string("expected a map with one key naming the model (") + kModels + "), got " +
                 (n.IsMap() ? std::to_string(n.size()) + " keys" : describe_node(n)));
  }
  const YAML::Node key = n.begin()->first;
  const std::string model = key.IsScalar() ? key.Scalar() : std::string();
  const std::string known = std::string(", ") + kModels + ",";
  if (model.empty() || known.find(", " + model + ",") == std::string::npos) {
    src.fail(key, path,
             "unknown disturbance model " + describe_node(key) + " (allowed: " + kModels + ")");
  }
  MapReader entry(src, n, path);
  MapReader m = entry.map(model.c_str());
  plant::DisturbanceConfig c = read_model(m, model, seed, index);
  m.finish();
  entry.finish();
  return c;
}

// One entry of plant_faults: (plant/faults.hpp). Only the keys of its kind are known, so that
// finish() names any other as an unknown key; the plant validates the values.
plant::PlantFault read_plant_fault(YamlSource& src, const YAML::Node& n, const std::string& path) {
  using K = plant::PlantFaultKind;
  if (!n.IsMap()) src.fail(n, path, "expected a map (kind, start_s, ...), got " + describe_node(n));
  MapReader m(src, n, path);
  m.require({"kind", "start_s"});
  plant::PlantFault f;
  m.get_enum("kind", f.kind,
             {{"imu_nan", K::imu_nan},
              {"imu_stuck", K::imu_stuck},
              {"imu_spike", K::imu_spike},
              {"imu_bias", K::imu_bias},
              {"imu_dropout", K::imu_dropout},
              {"motor_dead", K::motor_dead},
              {"motor_weak", K::motor_weak},
              {"esc_reboot", K::esc_reboot}});
  m.get("start_s", f.start_s);
  m.get("end_s", f.end_s);
  if (plant::uses_axis(f.kind)) {
    m.get_enum("axis", f.axis, {{"x", 0}, {"y", 1}, {"z", 2}, {"all", -1}});
  }
  if (plant::is_motor_fault(f.kind)) {
    std::uint64_t motor = 0;
    m.get("motor", motor);
    f.motor = motor > 3 ? 4 : static_cast<int>(motor);  // 4: out of range, named by the plant
  }
  if (f.kind == K::imu_spike || f.kind == K::imu_bias) {
    m.require({"value_rad_s"});
    m.get("value_rad_s", f.value);
  }
  if (f.kind == K::motor_weak) {
    m.require({"thrust_share"});
    m.get("thrust_share", f.value);
  }
  if (f.kind == K::imu_spike) m.get("period_s", f.period_s);
  m.finish();
  return f;
}

// ---- controller ----

void read_law(MapReader m, control::BoundedLawParams& law) {
  m.require({"lambda_Nm_s_rad", "rho_1_s", "m1_Nm", "m2_Nm", "gamma_bar_Nm", "k0_Nm"});
  m.get("lambda_Nm_s_rad", law.lambda_Nm_s_rad);
  m.get("rho_1_s", law.rho_1_s);
  m.get("m1_Nm", law.m1_Nm);
  m.get("m2_Nm", law.m2_Nm);
  m.get("gamma_bar_Nm", law.gamma_bar_Nm);
  m.get("k0_Nm", law.k0_Nm);
  m.finish();
}

void read_eso(MapReader m, control::AttitudeControllerParams& c) {
  const bool gains = m.has("l2_1_s") || m.has("l1_1_s2") || m.has("l0_1_s3");
  const bool bandwidth = m.has("bandwidth_rad_s");
  if (gains && bandwidth) {
    m.source().fail(
        m.node(), m.path_of("bandwidth_rad_s"),
        "give either the gains (l2_1_s, l1_1_s2, l0_1_s3) or bandwidth_rad_s, not both");
  }
  if (gains) {
    m.require({"l2_1_s", "l1_1_s2", "l0_1_s3"});
    m.get("l2_1_s", c.eso_gains.l2_1_s);
    m.get("l1_1_s2", c.eso_gains.l1_1_s2);
    m.get("l0_1_s3", c.eso_gains.l0_1_s3);
  }
  if (bandwidth) {
    Vec3 w_o = Vec3::Zero();
    m.get("bandwidth_rad_s", w_o);
    if (const auto v = control::check_positive("bandwidth_rad_s", w_o)) {
      ConfigIssue issue = control::to_issue("", *v);
      issue.field = m.path_of(issue.field.c_str());
      m.source().fail(m.at("bandwidth_rad_s"), std::move(issue));
    }
    c.eso_gains = control::EsoGains::bandwidth(w_o);
  }
  m.get_enum("discretisation", c.eso_discretisation,
             {{"zoh_exact", control::EsoDiscretisation::zoh_exact},
              {"forward_euler", control::EsoDiscretisation::forward_euler}});
  m.finish();
}

enum class RefKind { paper, hold, constant_rate, sinusoid, attitude_target };

void read_reference(MapReader m, control::AttitudeControllerParams& c) {
  m.get("q_WD_initial", c.q_WD_initial);
  m.require({"kind"});
  RefKind kind = RefKind::paper;
  m.get_enum("kind", kind,
             {{"paper", RefKind::paper},
              {"hold", RefKind::hold},
              {"constant_rate", RefKind::constant_rate},
              {"sinusoid", RefKind::sinusoid},
              {"attitude_target", RefKind::attitude_target}});
  switch (kind) {
    case RefKind::paper:
      c.reference = control::ReferenceProfile::paper_sinusoid();
      break;
    case RefKind::hold:
      c.reference = control::ReferenceProfile::hold();
      break;
    case RefKind::constant_rate: {
      Vec3 w = Vec3::Zero();
      m.require({"constant_rate_D_rad_s"});
      m.get("constant_rate_D_rad_s", w);
      c.reference = control::ReferenceProfile::constant_rate(w);
      break;
    }
    case RefKind::sinusoid: {
      control::SinusoidProfile s;
      m.require({"amplitude_rad_s", "omega_rad_s"});
      m.get("amplitude_rad_s", s.amplitude_rad_s);
      m.get("omega_rad_s", s.omega_rad_s);
      m.get("phase_rad", s.phase_rad);
      m.get("offset_rad_s", s.offset_rad_s);
      c.reference = control::ReferenceProfile::sine(s);
      break;
    }
    case RefKind::attitude_target: {
      control::AttitudeTargetProfile t;
      m.require({"q_WT"});
      m.get("q_WT", t.q_WT);
      m.get("rate_limit_rad_s", t.rate_limit_rad_s);
      m.get("accel_limit_rad_s2", t.accel_limit_rad_s2);
      m.get("gain_1_s", t.gain_1_s);
      c.reference =
          control::ReferenceProfile::attitude(t.q_WT, t.rate_limit_rad_s, t.accel_limit_rad_s2);
      c.reference.target.gain_1_s = t.gain_1_s;
      break;
    }
  }
  m.finish();
}

void read_controller(MapReader m, control::AttitudeControllerParams& c) {
  m.get("inertia_kg_m2", c.inertia_kg_m2);
  if (m.has("law")) read_law(m.map("law"), c.law);
  read_eso(m.map("eso"), c);
  if (m.has("reference")) read_reference(m.map("reference"), c);
  MapReader mixer = m.map("mixer");
  read_geometry(mixer.map("geometry"), c.mixer.geometry);
  read_motor(mixer.map("motor"), c.mixer.motor);
  mixer.finish();
  m.get("motor_speed_report_weight", c.motor_speed_report_weight);
  std::uint64_t catch_up = c.max_catch_up_periods;
  m.get("max_catch_up_periods", catch_up);
  if (catch_up > std::numeric_limits<std::uint32_t>::max()) {
    m.source().fail(m.at("max_catch_up_periods"), m.path_of("max_catch_up_periods"),
                    std::to_string(catch_up) + " is out of range (allowed: [1, 4294967295])");
  }
  c.max_catch_up_periods = static_cast<std::uint32_t>(catch_up);
  m.finish();
}

// ---- the document ----

struct Parsed {
  ScenarioConfig config;
  std::optional<double> thrust_N;  // actuation.thrust_N as given
};

Parsed read_document(YamlSource& src, const YAML::Node& root) {
  Parsed p;
  ScenarioConfig& s = p.config;
  MapReader doc(src, root, "");
  doc.require({"name", "duration_s"});
  doc.get("name", s.name);
  doc.get("description", s.description);
  doc.get("seed", s.seed);
  doc.get("duration_s", s.duration_s);
  doc.get("settle_time_s", s.settle_time_s);

  MapReader rates = doc.map("rates");
  rates.get("control_rate_hz", s.rates.control_rate_hz);
  s.rates.imu_rate_hz = s.rates.control_rate_hz;
  rates.get("imu_rate_hz", s.rates.imu_rate_hz);
  rates.get("integrator_step_s", s.rates.integrator_step_s);
  rates.finish();

  plant::ActuationMode mode = plant::ActuationMode::torque;
  MapReader actuation = doc.map("actuation");
  actuation.get_enum(
      "mode", mode, {{"torque", plant::ActuationMode::torque}, {"esc", plant::ActuationMode::esc}});
  actuation.get_enum("escs", s.plant.actuation.escs,
                     {{"emulated", plant::EscSource::emulated},
                      {"external", plant::EscSource::external}});
  actuation.get("thrust_N", p.thrust_N);
  actuation.get("esc_status_rate_hz", s.plant.actuation.esc_status_rate_hz);
  actuation.finish();
  s.plant.actuation.mode = mode;
  s.plant.actuation.thrust_N = p.thrust_N;
  s.controller.actuation = mode == plant::ActuationMode::esc ? control::ActuationKind::esc
                                                             : control::ActuationKind::torque;

  read_vehicle(doc.map("vehicle"), s.plant.vehicle);
  read_controller(doc.map("controller"), s.controller);
  read_initial(doc.map("initial"), s.plant.initial);
  read_imu(doc.map("imu"), s.plant.imu, s.seed);
  const std::vector<YAML::Node> entries = doc.sequence("disturbances");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    s.plant.disturbances.push_back(
        read_disturbance(src, entries[i], "disturbances[" + std::to_string(i) + "]", s.seed, i));
  }
  const std::vector<YAML::Node> plant_faults = doc.sequence("plant_faults");
  for (std::size_t i = 0; i < plant_faults.size(); ++i) {
    s.plant.faults.push_back(
        read_plant_fault(src, plant_faults[i], "plant_faults[" + std::to_string(i) + "]"));
  }
  s.expect = read_criteria(doc);
  if (doc.has("faults")) s.faults = read_fault_plan(doc.map("faults"));
  doc.finish();
  return p;
}

// "lo <= value <= hi" for the simulator's own fields.
void check_range(const YamlSource& src, const std::string& path, double value, double lo, double hi,
                 bool lo_open, const std::string& unit) {
  const bool ok = (lo_open ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  src.fail_at_path(
      {"", path, -1, number_text(value),
       std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + "]", unit});
}

// The plant names a PlantConfig field; the file names a YAML path. They are the same except for
// what `rates` sets.
std::string yaml_path_of_plant_field(const std::string& field) {
  if (field == "integrator_step_s") return "rates.integrator_step_s";
  if (field == "imu.gyro.rate_hz" || field == "imu.attitude.rate_hz") return "rates.imu_rate_hz";
  if (field == "disturbances.size()") return "disturbances";
  return field;
}

// Runs a validation of control/ or plant/; its ConfigError becomes a ScenarioError naming the
// file, the YAML path of the field (yaml_path_of(field)) and its line if the file has it (else the
// line of the section).
template <class F, class P>
void checked(const YamlSource& src, P&& yaml_path_of, F&& validate) {
  try {
    validate();
  } catch (const ConfigError& e) {
    ConfigIssue issue = e.issue();
    issue.field = yaml_path_of(issue.field);
    src.fail_at_path(std::move(issue));
  }
}

// The YAML path of a field below `section`.
auto below(const std::string& section) {
  return [section](const std::string& field) { return section + "." + field; };
}

void validate(YamlSource& src, Parsed& p) {
  ScenarioConfig& s = p.config;
  if (s.name.empty()) src.fail_at_path({"", "name", -1, "", "", "", "must not be empty"});
  check_range(src, "duration_s", s.duration_s, 0.0, kMaxDurationS, true, "s");
  if (!(s.settle_time_s >= 0.0 && s.settle_time_s < s.duration_s)) {
    src.fail_at_path({"", "settle_time_s", -1, number_text(s.settle_time_s),
                      "[0, duration_s = " + number_text(s.duration_s) + ")", "s"});
  }
  check_range(src, "rates.control_rate_hz", s.rates.control_rate_hz, kMinControlRateHz,
              kMaxControlRateHz, false, "Hz");

  // Plant: its constructor validates every field.
  apply_rates(s);
  double thrust_at_start_N = 0.0;
  checked(src, yaml_path_of_plant_field, [&] {
    const plant::Plant plant(s.plant);
    thrust_at_start_N = plant.state().thrust_N;
  });

  // Controller: each part by its own validation, under its YAML section.
  control::AttitudeControllerParams& c = s.controller;
  // The mixer's collective thrust (esc mode only; in torque mode thrust_N is the plant's).
  if (c.actuation == control::ActuationKind::esc) {
    c.thrust_N = p.thrust_N.value_or(thrust_at_start_N);  // default: hover at t = 0
  }
  checked(src, below("controller"), [&] {
    control::throw_if("AttitudeControllerParams",
                      control::check_positive("inertia_kg_m2", c.inertia_kg_m2));
  });
  checked(src, below("controller.law"), [&] { c.law.validate(); });
  checked(src, below("controller.eso"),
          [&] { control::throw_if("EsoGains", c.eso_gains.first_violation()); });
  checked(src, below("controller.mixer"), [&] { c.mixer.validate(); });
  checked(src, below("controller.reference"), [&] {
    control::ReferenceGeneratorParams r;
    r.period_s = c.period_s;
    r.q_WD_initial = c.q_WD_initial;
    r.profile = c.reference;
    r.validate();
  });
  // The controller's own fields; its thrust_N is the file's actuation.thrust_N (esc actuation).
  const bool esc_thrust = p.thrust_N && c.actuation == control::ActuationKind::esc;
  checked(
      src,
      [esc_thrust](const std::string& field) {
        return esc_thrust && field == "thrust_N" ? std::string("actuation.thrust_N")
                                                 : "controller." + field;
      },
      [&] { c.validate(); });
}

// Applies one "path=value" override to the document.
void apply_override(YAML::Node& root, const std::string& text, const std::string& source) {
  const auto bad = [&](const std::string& why) {
    throw ScenarioError(source, "--set '" + text + "': " + why);
  };
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) bad("expected PATH=VALUE");
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    bad(std::string("the value is not YAML: ") + e.what());
  }
  // Tokens: names separated by '.', each optionally followed by [index] parts.
  struct Step {
    std::string key;
    long index = -1;  // -1: a map key
  };
  std::vector<Step> steps;
  std::string path = text.substr(0, eq);
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!key.empty()) steps.push_back({key, -1});
    i = end == std::string::npos ? path.size() : end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) bad("unclosed '['");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos) {
        bad("bad index '" + path.substr(i, close - i + 1) +
            "': an index is a number from 0 (the first entry is [0]; no negative indices)");
      }
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
    }
    if (i < path.size() && path[i] == '.') ++i;
  }
  if (steps.empty() || steps.front().index >= 0) bad("the path must start with a key");
  YAML::Node node;
  node.reset(root);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    const bool last = k + 1 == steps.size();
    if (st.index < 0) {
      if (!node.IsMap() && !node.IsNull()) bad("'" + st.key + "' is inside something not a map");
      if (last) {
        node[st.key] = value;
        return;
      }
      if (!node[st.key].IsDefined() || node[st.key].IsNull()) {
        node[st.key] = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node child = node[st.key];
      node.reset(child);
    } else {
      const std::string where = k > 0 && !steps[k - 1].key.empty() ? "'" + steps[k - 1].key + "'"
                                                                    : "the value";
      if (!node.IsSequence()) {
        bad("index [" + std::to_string(st.index) + "]: " + where + " is not a sequence");
      }
      if (static_cast<std::size_t>(st.index) >= node.size()) {
        bad("index [" + std::to_string(st.index) + "] is past the end: " + where + " has " +
            std::to_string(node.size()) + " entries" +
            (node.size() > 0 ? " ([0] to [" + std::to_string(node.size() - 1) + "])" : ""));
      }
      if (last) {
        node[static_cast<std::size_t>(st.index)] = value;
        return;
      }
      YAML::Node child = node[static_cast<std::size_t>(st.index)];
      node.reset(child);
    }
  }
}

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out;
}

}  // namespace

void apply_rates(ScenarioConfig& s) noexcept {
  s.controller.period_s = s.control_period_s();
  s.plant.integrator_step_s = s.rates.integrator_step_s;
  s.plant.imu.gyro.rate_hz = s.rates.imu_rate_hz;
  s.plant.imu.attitude.rate_hz = s.rates.imu_rate_hz;
}

std::uint64_t ScenarioConfig::num_steps() const noexcept {
  return static_cast<std::uint64_t>(std::llround(duration_s * rates.control_rate_hz));
}

ScenarioConfig parse_scenario(const std::string& yaml_text, const std::string& source_name,
                              const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source_name + ":" + std::to_string(e.mark.line + 1),
                        "not valid YAML: " + e.msg);
  }
  for (const auto& o : overrides) apply_override(root, o, source_name);
  YamlSource src(overrides.empty() ? source_name
                                   : source_name + " (with --set " + join(overrides) + ")");
  Parsed p = read_document(src, root);
  validate(src, p);
  p.config.source = source_name;
  YAML::Emitter out;
  out << root;
  p.config.effective_yaml = std::string(out.c_str()) + "\n";
  return std::move(p.config);
}

ScenarioConfig load_scenario(const std::string& given, const std::vector<std::string>& overrides) {
  // "paper", "paper.yaml" or "scenarios/paper.yaml" from any folder: the data files' scenarios/.
  const std::string path = find_data_file(given, "scenarios", ".yaml");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path, "is a folder, not a scenario file (a YAML file, e.g. "
                              "scenarios/paper.yaml)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "cannot open the scenario file");
  // Bounded: a device (/dev/zero) or a huge file is not read to its end.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ScenarioError(path, "cannot read the scenario file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes) {
    throw ScenarioError(path, "is larger than " + std::to_string(kMaxScenarioBytes >> 20) +
                                  " MiB: not a scenario file");
  }
  if (text.find('\0') != std::string::npos) {
    throw ScenarioError(path, "contains NUL bytes: not a text (YAML) scenario file");
  }
  return parse_scenario(text, path, overrides);
}

}  // namespace adrc::sim
