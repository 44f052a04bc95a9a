// The plant: the multirotor's attitude dynamics of the paper's eq (4),
//   dq/dt = 1/2 q (x) (0, w),   J dw/dt = -w x J w + Gamma + Gamma_g + sum of disturbance torques
// with the actuators (torque or ESC mode), the disturbance models and the IMU, integrated by RK4
// over one fixed-size state vector (body, motors, and the models' own states). The vehicle's CoG
// is held fixed in space (attitude-only bench, hover). Details: docs/plant.md.
//
// Life cycle: construct once from a PlantConfig (allocates, validates, throws
// std::invalid_argument naming the field, value and allowed range). Then every call below is
// noexcept; those marked RT-safe allocate nothing, take no lock and run in bounded time.
//
// Inputs are zero-order held: a command applies from the current time until the next command.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "plant/plant_config.hpp"

namespace adrc::plant {

inline constexpr std::size_t kMaxDisturbances = 16;
inline constexpr int kBodyStates = 11;  // q (4), w (3), motor speeds (4)
inline constexpr int kMaxStates = 64;   // body + every model's own states
using StateVector = Eigen::Matrix<double, kMaxStates, 1>;

struct PlantState {
  double t_s = 0.0;
  Quat q_WB = control::quat_identity();        // unit
  Vec3 w_WB_B = Vec3::Zero();                  // [rad/s]
  Vec3 dw_WB_B = Vec3::Zero();                 // dw/dt of the true dynamics at this state and input
  std::array<double, 4> motor_speed_rad_s{};   // esc mode; zero in torque mode
  std::array<double, 4> motor_target_rad_s{};  // steady-state speed of the held command
  CableLoadState cable_load;                   // present == false without a cable load
  Mat3 J_B_kgm2 = Mat3::Zero();                // current rigid inertia about the CoG
  double rigid_mass_kg = 0.0;                  // body + attached payloads
  double total_mass_kg = 0.0;                  // + suspended loads
  Vec3 cog_B_m = Vec3::Zero();                 // CoG shift by payloads, from the body's centre
  double thrust_N = 0.0;                       // collective thrust T
};

// What the ESCs report (esc.Status), all four at one instant: the motor speeds as the message
// carries them, in whole rpm (int18), converted back to rad/s.
struct EscStatusSample {
  double t_s = 0.0;
  std::array<double, 4> speed_rad_s{};
};

// Torques at the current state [N m, in B]. external = sum of disturbances + gyroscopic.
struct TorqueBreakdown {
  Vec3 commanded_B_Nm = Vec3::Zero();   // Gamma as commanded (esc: steady state of the command)
  Vec3 actuator_B_Nm = Vec3::Zero();    // Gamma as applied by the actuators now
  Vec3 gyroscopic_B_Nm = Vec3::Zero();  // Gamma_g, rotor gyroscopic torque (esc mode)
  std::array<Vec3, kMaxDisturbances> disturbance_B_Nm{};  // per model, config order
  std::size_t num_disturbances = 0;
  Vec3 external_B_Nm = Vec3::Zero();
};

// What the plant rejected or clamped (guards on its inputs); all only ever increase.
struct PlantCounters {
  std::uint64_t rejected_torque_commands = 0;  // a non-finite component: command ignored
  std::uint64_t clamped_torque_commands = 0;   // beyond vehicle.torque_limit_B_Nm
  std::uint64_t clamped_esc_values = 0;        // RawCommand values outside 0..8191
  std::uint64_t rejected_motor_speeds = 0;     // external ESCs: a non-finite speed, ignored
  std::uint64_t clamped_motor_speeds = 0;      // external ESCs: outside [0, w_max], clamped
  std::uint64_t wrong_mode_commands = 0;       // torque command in esc mode or vice versa
  std::uint64_t rejected_steps = 0;            // dt not finite or <= 0
  std::uint64_t clamped_steps = 0;             // dt > kMaxStepS
  std::uint64_t non_finite_steps = 0;          // a sub-step gave a non-finite state: undone
};

// Every counter of PlantCounters once, with the name the summaries give it: v(name, count).
template <class V>
void visit_counters(const PlantCounters& c, V&& v) {
  v("rejected_torque_commands", c.rejected_torque_commands);
  v("clamped_torque_commands", c.clamped_torque_commands);
  v("clamped_esc_values", c.clamped_esc_values);
  v("rejected_motor_speeds", c.rejected_motor_speeds);
  v("clamped_motor_speeds", c.clamped_motor_speeds);
  v("wrong_mode_commands", c.wrong_mode_commands);
  v("rejected_steps", c.rejected_steps);
  v("clamped_steps", c.clamped_steps);
  v("non_finite_steps", c.non_finite_steps);
}

class Plant {
 public:
  static constexpr double kMaxStepS = 1.0;  // longest dt one step() integrates

  explicit Plant(const PlantConfig& config);
  ~Plant();
  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Torque mode: the paper's Gamma [N m, in B], clamped per axis to vehicle.torque_limit_B_Nm.
  // A non-finite command is ignored and counted; in esc mode counted as wrong_mode. RT-safe.
  void set_torque_command(const Vec3& torque_B_Nm) noexcept;
  // Esc mode: RawCommand values per ESC index (control/vehicle.hpp numbering); negatives are
  // clamped to 0 (forward-only ESCs), values above 8191 to 8191. RT-safe.
  void set_esc_command(const std::array<int, 4>& raw) noexcept;
  // Esc mode with external ESCs (actuation.escs): motor i's speed as its ESC measured it [rad/s],
  // held from now until the next one; clamped to [0, w_max] (counted), non-finite ignored
  // (counted); a RawCommand (set_esc_command) is then counted as wrong_mode. The motor's speed
  // change since its last report turns the rotor's reaction torque on for as long as the last
  // report interval (the momentum the rotor exchanged, one report late). RT-safe.
  void set_measured_motor_speed(std::size_t motor, double speed_rad_s) noexcept;

  // Advances by dt_s [s] in RK4 sub-steps of at most config.integrator_step_s, split at every
  // model event (payload, step, gust sample). dt <= 0 or non-finite: ignored (counted);
  // dt > kMaxStepS: clamped (counted). RT-safe.
  void step(double dt_s) noexcept;

  const PlantState& state() const noexcept { return state_; }           // RT-safe
  const TorqueBreakdown& torques() const noexcept { return torques_; }  // RT-safe

  // The lumped disturbance of eq (7) as the ESO of eq (8) sees it, with the plant's truth:
  //   xi = J_nominal dw_e/dt - Gamma,   w_e = w - w_r,   w_r = R(q_DB)^T w_d,   q_DB = q_WD^-1 q_WB
  //   dw_e/dt = dw/dt - R(q_DB)^T dw_d/dt + w_e x w_r     (dw/dt: the true dynamics now)
  // Gamma defaults to torques().commanded_B_Nm (what the controller asked for). RT-safe.
  Vec3 lumped_disturbance_Nm(const Quat& q_WD, const Vec3& w_d_D, const Vec3& dw_d_D,
                             const Mat3& J_nominal) const noexcept;
  Vec3 lumped_disturbance_Nm(const Quat& q_WD, const Vec3& w_d_D, const Vec3& dw_d_D,
                             const Mat3& J_nominal, const Vec3& gamma_B_Nm) const noexcept;

  // An IMU sample if one of its channels is due at the current time (see imu.hpp), with the
  // IMU faults of config.faults applied (none while an imu_dropout is active). RT-safe.
  std::optional<ImuSample> poll_imu() noexcept;
  // Esc mode with actuation.esc_status_rate_hz > 0: the ESCs' report if one is due at the current
  // time (instants k / rate; instants skipped by slow polling are not made up). RT-safe.
  std::optional<EscStatusSample> poll_esc_status() noexcept;
  // A fresh IMU measurement of the current state, whatever the rate. RT-safe.
  ImuSample sample_imu() noexcept;
  const Imu& imu() const noexcept { return imu_; }
  // The sensor and actuator faults (config.faults) and what they did.
  const PlantFaults& faults() const noexcept { return faults_; }

  const PlantCounters& counters() const noexcept { return counters_; }
  const PlantConfig& config() const noexcept { return config_; }
  std::size_t num_disturbances() const noexcept { return models_.size(); }
  std::string_view disturbance_name(std::size_t i) const noexcept;          // "" if out of range
  std::span<const double> disturbance_state(std::size_t i) const noexcept;  // own states

 private:
  // When the torque of a model that depends on time only was last computed.
  struct TorqueMemo {
    bool valid = false;
    double t_s = 0.0;
    double t_hold_s = 0.0;
  };
  // dx = f(t, x) over the first n_states_ entries; fills ctx_ and returns dw/dt.
  Vec3 evaluate(double t_s, const StateVector& x, StateVector& dx, TorqueBreakdown* out) noexcept;
  // Model i's torque() at the current ctx_ into torque_[i], added_[i] (or what is there).
  void model_torque(std::size_t i, const StateVector& x) noexcept;
  void rk4(double h_s) noexcept;
  void update_mass(double t_s, bool conserve_momentum) noexcept;
  void factorise(const Mat3& J_total) noexcept;  // llt_ of J_total, unless it has it already
  double next_event_s(double t_s) const noexcept;
  void refresh() noexcept;
  Vec3 held_motor_torque() const noexcept;  // Gamma of the held motor speeds at steady state
  std::span<const double> own(const StateVector& x, std::size_t i) const noexcept;
  std::span<double> own(StateVector& x, std::size_t i) const noexcept;

  PlantConfig config_;
  std::vector<std::unique_ptr<Disturbance>> models_;
  std::array<int, kMaxDisturbances> offset_{};
  std::array<int, kMaxDisturbances> count_{};
  int n_states_ = kBodyStates;
  const CableLoad* cable_ = nullptr;
  std::size_t cable_index_ = 0;
  Eigen::Matrix4d allocation_ = Eigen::Matrix4d::Zero();
  // Work that gives the same bits when repeated, done once (see evaluate()):
  bool uses_attitude_ = false;                       // some model reads q_WB / R_WB
  bool added_inertia_ = false;                       // some model has_added_inertia()
  std::array<bool, kMaxDisturbances> time_only_{};   // torque_depends_on_time_only()
  std::array<TorqueMemo, kMaxDisturbances> memo_{};  // for them: when torque_, added_ were set
  std::array<Vec3, kMaxDisturbances> torque_{};      // torque() of each model, last stage
  std::array<Mat3, kMaxDisturbances> added_{};       // its added inertia
  Eigen::LLT<Mat3> llt_;                             // of llt_matrix_ (J + added inertia)
  Mat3 llt_matrix_ = Mat3::Zero();
  bool llt_valid_ = false;
  DisturbanceContext ctx_;  // of the last stage evaluated
  StateVector x_ = StateVector::Zero();
  double t_s_ = 0.0;
  double t_hold_s_ = 0.0;
  MassProperties mass_;
  Vec3 commanded_B_Nm_ = Vec3::Zero();
  std::array<double, 4> motor_target_rad_s_{};
  // External ESCs: the rotor acceleration estimated from the last two reports, applied until.
  bool external_escs_ = false;
  std::array<double, 4> measured_t_s_{};
  std::array<bool, 4> measured_{};
  std::array<double, 4> reaction_accel_rad_s2_{};
  std::array<double, 4> reaction_until_s_{};
  PlantState state_;
  TorqueBreakdown torques_;
  PlantFaults faults_;
  PlantCounters counters_;
  Imu imu_;
  std::int64_t next_esc_status_k_ = 0;
};

}  // namespace adrc::plant
