// Rigid-body attitude dynamics of the paper's eq (4), the lumped disturbance of eq (7), RK4.
#include "plant/plant.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "control/attitude_error.hpp"
#include "plant/motor.hpp"
#include "plant/time_grid.hpp"
#include "plant/validate.hpp"

namespace adrc::plant {

namespace {

constexpr int kQ = 0;      // q_WB, 4 states
constexpr int kW = 4;      // w_WB_B, 3 states
constexpr int kMotor = 7;  // motor speeds, 4 states
constexpr long kMaxSubSteps = 4'000'000;
constexpr double kTimeScaleFactor = 0.2;  // integrator step <= 0.2 * shortest time constant

void validate_vehicle(const VehicleConfig& v, bool esc) {
  validate::symmetric_positive("vehicle.J_B_kgm2", v.J_B_kgm2, false);
  validate::in_range("vehicle.mass_kg", v.mass_kg, 1e-6, 1e3);
  validate::in_range("vehicle.gravity_m_s2", v.gravity_m_s2, 0.0, 100.0);
  validate::non_negative("vehicle.torque_limit_B_Nm", v.torque_limit_B_Nm);
  validate::in_range("vehicle.geometry.arm_length_m", v.geometry.arm_length_m, 1e-4, 10.0);
  for (std::size_t i = 0; i < 4; ++i) {
    const int s = v.geometry.spin[i];
    if (s != 1 && s != -1) {
      validate::fail("vehicle.geometry.spin[" + std::to_string(i) + "]", std::to_string(s),
                     "+1 (CCW) or -1 (CW)");
    }
  }
  if (!esc) return;
  validate::positive("vehicle.motor.k_f_N_per_rad2s2", v.motor.k_f_N_per_rad2s2);
  validate::non_negative("vehicle.motor.k_m_Nm_per_rad2s2", v.motor.k_m_Nm_per_rad2s2);
  validate::positive("vehicle.motor.w_max_rad_s", v.motor.w_max_rad_s);
  validate::in_range("vehicle.motor.tau_motor_s", v.motor.tau_motor_s, 1e-4, 10.0);
  validate::non_negative("vehicle.rotor_inertia_kgm2", v.rotor_inertia_kgm2);
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::unique_ptr<Disturbance> make_disturbance(const DisturbanceConfig& config,
                                              const std::string& field) {
  return std::visit(Overloaded{
                        [&](const Eq12TorqueConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<Eq12Torque>(c, field + ".eq12");
                        },
                        [&](const StepTorqueConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<StepTorque>(c, field + ".step_torque");
                        },
                        [&](const ConstantTorqueConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<StepTorque>(c, field + ".constant_torque");
                        },
                        [&](const CogOffsetConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<CogOffsetTorque>(c, field + ".cog_offset");
                        },
                        [&](const PayloadConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<Payload>(c, field + ".payload");
                        },
                        [&](const CableLoadConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<CableLoad>(c, field + ".cable_load");
                        },
                        [&](const GustConfig& c) -> std::unique_ptr<Disturbance> {
                          return std::make_unique<GustTorque>(c, field + ".gust");
                        },
                    },
                    config);
}

}  // namespace

Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

Plant::Plant(const PlantConfig& config) : config_(config), imu_(config.imu) {
  const bool esc = config.actuation.mode == ActuationMode::esc;
  const VehicleConfig& v = config.vehicle;
  validate_vehicle(v, esc);
  validate::in_range("integrator_step_s", config.integrator_step_s, 1e-6, 1e-2);
  if (config.actuation.thrust_N) {
    validate::in_range("actuation.thrust_N", *config.actuation.thrust_N, 0.0, 1e4);
  }
  external_escs_ = esc && config.actuation.escs == EscSource::external;
  if (!esc && config.actuation.escs != EscSource::emulated) {
    validate::fail("actuation.escs", "external", "emulated in torque mode: only ESCs report a speed");
  }
  const double status_hz = config.actuation.esc_status_rate_hz;
  if (!esc && status_hz != 0.0) {
    validate::fail("actuation.esc_status_rate_hz", validate::to_string(status_hz),
                   "0 in torque mode: only ESCs report a speed");
  }
  if (esc && !(status_hz == 0.0 || (status_hz >= 1.0 && status_hz <= 1e4))) {
    validate::fail("actuation.esc_status_rate_hz", validate::to_string(status_hz),
                   "0 (no reports) or [1, 10000] Hz");
  }

  validate_plant_faults(config.faults, esc, external_escs_);
  faults_ = PlantFaults(config.faults);

  if (config.disturbances.size() > kMaxDisturbances) {
    validate::fail("disturbances.size()", std::to_string(config.disturbances.size()),
                   "<= " + std::to_string(kMaxDisturbances));
  }
  double shortest_s = esc ? v.motor.tau_motor_s : kNever;
  for (std::size_t i = 0; i < config.disturbances.size(); ++i) {
    const std::string field = "disturbances[" + std::to_string(i) + "]";
    models_.push_back(make_disturbance(config.disturbances[i], field));
    const Disturbance& m = *models_.back();
    offset_[i] = n_states_;
    count_[i] = m.num_states();
    n_states_ += count_[i];
    if (n_states_ > kMaxStates) {
      validate::fail(field, "a model needing " + std::to_string(count_[i]) + " states",
                     "at most " + std::to_string(kMaxStates - kBodyStates) + " states in all");
    }
    shortest_s = std::min(shortest_s, m.time_scale_s());
    uses_attitude_ = uses_attitude_ || m.uses_attitude();
    added_inertia_ = added_inertia_ || m.has_added_inertia();
    time_only_[i] = m.torque_depends_on_time_only();
    if (const auto* cable = dynamic_cast<const CableLoad*>(&m)) {
      if (cable_ != nullptr) validate::fail(field, "a second cable_load", "at most one cable_load");
      cable_ = cable;
      cable_index_ = i;
    }
  }
  if (config.integrator_step_s > kTimeScaleFactor * shortest_s) {
    validate::fail("integrator_step_s", validate::to_string(config.integrator_step_s),
                   "<= 0.2 x the shortest time constant of the model = " +
                       validate::to_string(kTimeScaleFactor * shortest_s) + " s");
  }

  const InitialState& init = config.initial;
  if (!init.q_WB.allFinite() || !(init.q_WB.norm() > 1e-9)) {
    validate::fail("initial.q_WB", "(" + validate::to_string(init.q_WB(0)) + ", ...)",
                   "a finite non-zero quaternion");
  }
  validate::finite("initial.w_WB_B", init.w_WB_B);
  ctx_.gravity_m_s2 = v.gravity_m_s2;
  x_.segment<4>(kQ) = init.q_WB.normalized();
  x_.segment<3>(kW) = init.w_WB_B;
  for (std::size_t i = 0; i < models_.size(); ++i) models_[i]->initial_state(own(x_, i));
  update_mass(0.0, false);

  allocation_ = control::allocation_matrix(v.geometry, v.motor);
  if (esc) {
    const double hover = hover_motor_speed_rad_s(v, mass_.total_mass_kg() * v.gravity_m_s2);
    if (!init.motor_speed_rad_s && hover > v.motor.w_max_rad_s) {
      validate::fail("vehicle.mass_kg (plus payloads and loads)",
                     validate::to_string(mass_.total_mass_kg()),
                     "a total weight the four motors can carry at w_max");
    }
    const std::array<double, 4> speeds =
        init.motor_speed_rad_s.value_or(std::array<double, 4>{hover, hover, hover, hover});
    const int hover_raw = control::esc_raw_from_motor_speed(hover, v.motor);
    const std::array<int, 4> raw = init.esc_command_raw.value_or(
        std::array<int, 4>{hover_raw, hover_raw, hover_raw, hover_raw});
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string idx = "[" + std::to_string(i) + "]";
      validate::in_range("initial.motor_speed_rad_s" + idx, speeds[i], 0.0, v.motor.w_max_rad_s);
      validate::in_range("initial.esc_command_raw" + idx, raw[i], 0.0, control::kEscRawMax);
      x_(kMotor + static_cast<int>(i)) = speeds[i];
    }
    if (external_escs_) {
      // Until the ESCs report, the motors hold the initial speeds (and the torque they give).
      for (std::size_t i = 0; i < 4; ++i) motor_target_rad_s_[i] = speeds[i];
      commanded_B_Nm_ = held_motor_torque();
      refresh();
    } else {
      set_esc_command(raw);
    }
  } else {
    set_torque_command(Vec3::Zero());
  }
  counters_ = PlantCounters{};
}

std::span<const double> Plant::own(const StateVector& x, std::size_t i) const noexcept {
  return {x.data() + offset_[i], static_cast<std::size_t>(count_[i])};
}

std::span<double> Plant::own(StateVector& x, std::size_t i) const noexcept {
  return {x.data() + offset_[i], static_cast<std::size_t>(count_[i])};
}

std::string_view Plant::disturbance_name(std::size_t i) const noexcept {
  return i < models_.size() ? models_[i]->name() : std::string_view{};
}

std::span<const double> Plant::disturbance_state(std::size_t i) const noexcept {
  return i < models_.size() ? own(x_, i) : std::span<const double>{};
}

void Plant::set_torque_command(const Vec3& torque_B_Nm) noexcept {
  if (config_.actuation.mode != ActuationMode::torque) {
    ++counters_.wrong_mode_commands;
    return;
  }
  if (!torque_B_Nm.allFinite()) {
    ++counters_.rejected_torque_commands;
    return;
  }
  const Vec3& limit = config_.vehicle.torque_limit_B_Nm;
  const Vec3 clamped = torque_B_Nm.cwiseMax(-limit).cwiseMin(limit);
  if (clamped != torque_B_Nm) ++counters_.clamped_torque_commands;
  commanded_B_Nm_ = clamped;
  refresh();
}

Vec3 Plant::held_motor_torque() const noexcept {
  Eigen::Vector4d f;
  for (int i = 0; i < 4; ++i) {
    f(i) = control::motor_thrust_from_speed(motor_target_rad_s_[static_cast<std::size_t>(i)],
                                            config_.vehicle.motor);
  }
  return allocation_.topRows<3>() * f;
}

void Plant::set_measured_motor_speed(std::size_t motor, double speed_rad_s) noexcept {
  if (!external_escs_ || motor >= 4) {
    ++counters_.wrong_mode_commands;
    return;
  }
  if (!std::isfinite(speed_rad_s)) {
    ++counters_.rejected_motor_speeds;
    return;
  }
  const double w_max = config_.vehicle.motor.w_max_rad_s;
  const double w = std::clamp(speed_rad_s, 0.0, w_max);
  if (w != speed_rad_s) ++counters_.clamped_motor_speeds;
  const int k = kMotor + static_cast<int>(motor);
  if (measured_[motor] && t_s_ > measured_t_s_[motor]) {
    const double interval_s = t_s_ - measured_t_s_[motor];
    reaction_accel_rad_s2_[motor] = (w - x_(k)) / interval_s;
    reaction_until_s_[motor] = t_s_ + interval_s;
  }
  measured_[motor] = true;
  measured_t_s_[motor] = t_s_;
  x_(k) = w;
  motor_target_rad_s_[motor] = w;
  commanded_B_Nm_ = held_motor_torque();  // Gamma the measured speeds give
  refresh();
}

void Plant::set_esc_command(const std::array<int, 4>& raw) noexcept {
  if (config_.actuation.mode != ActuationMode::esc || external_escs_) {
    ++counters_.wrong_mode_commands;
    return;
  }
  const VehicleConfig& v = config_.vehicle;
  Eigen::Vector4d f_cmd;
  for (std::size_t i = 0; i < 4; ++i) {
    if (std::clamp(raw[i], 0, control::kEscRawMax) != raw[i]) ++counters_.clamped_esc_values;
    motor_target_rad_s_[i] = control::motor_speed_from_esc_raw(raw[i], v.motor);
    f_cmd(static_cast<int>(i)) = control::motor_thrust_from_speed(motor_target_rad_s_[i], v.motor);
  }
  commanded_B_Nm_ =
      allocation_.topRows<3>() * f_cmd;  // the torque the command holds at steady state
  refresh();
}

namespace {

// Bitwise equality (a == b would take -0 for +0, and NaN never for itself).
bool same_bits(double a, double b) noexcept {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_bits(const Mat3& a, const Mat3& b) noexcept {
  bool same = true;
  for (int i = 0; i < 9; ++i) same = same && same_bits(a.data()[i], b.data()[i]);
  return same;
}

}  // namespace

void Plant::model_torque(std::size_t i, const StateVector& x) noexcept {
  const Disturbance& model = *models_[i];
  if (time_only_[i]) {
    // A function of the stage time and the held inputs: the last result holds if the time is
    // the same and no event of the model lies between the two hold times.
    TorqueMemo& m = memo_[i];
    const double a = std::min(m.t_hold_s, ctx_.t_hold_s);
    const double b = std::max(m.t_hold_s, ctx_.t_hold_s);
    if (m.valid && same_bits(m.t_s, ctx_.t_s) && (same_bits(a, b) || model.next_event_s(a) > b)) {
      return;
    }
    m = TorqueMemo{true, ctx_.t_s, ctx_.t_hold_s};
  }
  model.torque(ctx_, own(x, i), torque_[i], added_[i]);
}

// flatten (here and on rk4): Eigen's small products and solves and the quaternion helpers inlined;
// the same operations in the same order, a tenth fewer instructions than with their calls.
[[gnu::flatten]] Vec3 Plant::evaluate(double t_s, const StateVector& x, StateVector& dx,
                                      TorqueBreakdown* out) noexcept {
  const VehicleConfig& v = config_.vehicle;
  DisturbanceContext& ctx = ctx_;  // gravity and mass: set where they change
  const Quat q = x.segment<4>(kQ);
  const Vec3 w = x.segment<3>(kW);
  ctx.t_s = t_s;
  ctx.t_hold_s = t_hold_s_;
  if (uses_attitude_) {
    ctx.q_WB = q.normalized();
    ctx.R_WB = control::rotation_matrix(ctx.q_WB);
  }
  ctx.w_WB_B = w;

  Vec3 actuator = commanded_B_Nm_;
  Vec3 gyroscopic = Vec3::Zero();
  if (config_.actuation.mode == ActuationMode::esc) {
    Eigen::Vector4d f;
    double rotor_momentum = 0.0;      // sum of spin_i J_r W_i about +z_B
    double rotor_momentum_dot = 0.0;  // its rate: the motors' reaction on the body is minus it
    for (int i = 0; i < 4; ++i) {
      const double spin = v.geometry.spin[static_cast<std::size_t>(i)];
      const double speed = std::max(x(kMotor + i), 0.0);
      const std::size_t m = static_cast<std::size_t>(i);
      double accel = 0.0;
      if (external_escs_) {
        // Held between reports; the reaction of the last measured change, for its interval.
        dx(kMotor + i) = 0.0;
        if (t_s < reaction_until_s_[m]) accel = reaction_accel_rad_s2_[m];
      } else {
        const double target =
            faults_.has_motor_faults() && faults_.esc_off(m, t_s) ? 0.0 : motor_target_rad_s_[m];
        accel = motor_acceleration_rad_s2(x(kMotor + i), target, v.motor);
        dx(kMotor + i) = accel;
      }
      f(i) = control::motor_thrust_from_speed(speed, v.motor);
      if (faults_.has_motor_faults()) f(i) *= faults_.motor_effectiveness(m, t_s);  // thrust, drag
      rotor_momentum += spin * v.rotor_inertia_kgm2 * speed;
      rotor_momentum_dot += spin * v.rotor_inertia_kgm2 * accel;
    }
    actuator = allocation_.topRows<3>() * f + Vec3(0.0, 0.0, -rotor_momentum_dot);
    gyroscopic = -w.cross(Vec3(0.0, 0.0, rotor_momentum));  // Gamma_g of eq (4)
    ctx.thrust_N = f.sum();
  } else {
    dx.segment<4>(kMotor).setZero();
    ctx.thrust_N = config_.actuation.thrust_N.value_or(mass_.total_mass_kg() * v.gravity_m_s2);
  }

  Vec3 tau_sum = Vec3::Zero();
  Mat3 added_sum = Mat3::Zero();
  for (std::size_t i = 0; i < models_.size(); ++i) {
    model_torque(i, x);
    tau_sum += torque_[i];
    if (added_inertia_) added_sum += added_[i];
  }

  // eq (4): J dw/dt = -w x J w + Gamma + Gamma_g + disturbances (those reacting to dw moved left).
  // Without added inertia, J + 0 is factorised by update_mass(); with it, the factorisation is
  // kept while J + added inertia keeps its bits.
  const Mat3& J = mass_.J_B_kgm2;
  const Vec3 rhs = -w.cross(J * w) + actuator + gyroscopic + tau_sum;
  if (added_inertia_) factorise(J + added_sum);
  const Vec3 dw = llt_.solve(rhs);
  dx.segment<4>(kQ) = control::quat_derivative(q, w);
  dx.segment<3>(kW) = dw;
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const std::span<double> dx_own = own(dx, i);
    for (double& d : dx_own) d = 0.0;  // for a model that leaves some out
    models_[i]->state_derivative(ctx, dw, own(x, i), dx_own);
  }

  if (out != nullptr) {
    out->commanded_B_Nm = commanded_B_Nm_;
    out->actuator_B_Nm = actuator;
    out->gyroscopic_B_Nm = gyroscopic;
    out->num_disturbances = models_.size();
    out->external_B_Nm = gyroscopic;
    for (std::size_t i = 0; i < models_.size(); ++i) {
      out->disturbance_B_Nm[i] = torque_[i] - added_[i] * dw;
      out->external_B_Nm += out->disturbance_B_Nm[i];
    }
  }
  return dw;
}

// RK4 over the first n_states_ entries (the rest of x_ stays zero), element by element in the
// order the Eigen expressions x + (h / 2) k and x + (h / 6) (((k1 + 2 k2) + 2 k3) + k4) take.
[[gnu::flatten]] void Plant::rk4(double h) noexcept {
  const int n = n_states_;
  StateVector k1, k2, k3, k4, xs, next;
  const double t = t_s_;
  const double half_h = 0.5 * h;
  evaluate(t, x_, k1, nullptr);
  for (int i = 0; i < n; ++i) xs(i) = x_(i) + half_h * k1(i);
  evaluate(t + 0.5 * h, xs, k2, nullptr);
  for (int i = 0; i < n; ++i) xs(i) = x_(i) + half_h * k2(i);
  evaluate(t + 0.5 * h, xs, k3, nullptr);
  for (int i = 0; i < n; ++i) xs(i) = x_(i) + h * k3(i);
  evaluate(t + h, xs, k4, nullptr);
  const double sixth_h = h / 6.0;
  bool finite = true;
  for (int i = 0; i < n; ++i) {
    next(i) = x_(i) + sixth_h * (k1(i) + 2.0 * k2(i) + 2.0 * k3(i) + k4(i));
  }
  next.segment<4>(kQ).normalize();
  for (std::size_t i = 0; i < models_.size(); ++i) models_[i]->normalize_state(own(next, i));
  for (int i = 0; i < n; ++i) finite = finite && std::isfinite(next(i));
  if (!finite) {
    ++counters_.non_finite_steps;
    return;  // keep the last finite state
  }
  for (int i = 0; i < n; ++i) x_(i) = next(i);
}

void Plant::update_mass(double t_s, bool conserve_momentum) noexcept {
  MassBudget budget;
  budget.add_rigid(config_.vehicle.mass_kg, Vec3::Zero(), config_.vehicle.J_B_kgm2);
  for (const auto& m : models_) m->add_mass(t_s, budget);
  const MassProperties p = budget.properties();
  // A payload picked up from rest shares the body's angular momentum: J- w- = J+ w+.
  // A payload dropped leaves with its own momentum: w is continuous.
  if (conserve_momentum && p.rigid_mass_kg > mass_.rigid_mass_kg) {
    x_.segment<3>(kW) = p.J_B_kgm2.llt().solve(mass_.J_B_kgm2 * Vec3(x_.segment<3>(kW)));
  }
  mass_ = p;
  ctx_.mass = p;
  if (!added_inertia_) factorise(p.J_B_kgm2 + Mat3::Zero());  // the bits of J + a sum of zeros
}

void Plant::factorise(const Mat3& J_total) noexcept {
  if (llt_valid_ && same_bits(J_total, llt_matrix_)) return;
  llt_matrix_ = J_total;
  llt_.compute(J_total);
  llt_valid_ = true;
}

double Plant::next_event_s(double t_s) const noexcept {
  double next = kNever;
  for (const auto& m : models_) next = std::min(next, m->next_event_s(t_s));
  if (faults_.has_motor_faults()) next = std::min(next, faults_.next_motor_event_s(t_s));
  return next;
}

void Plant::step(double dt_s) noexcept {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    ++counters_.rejected_steps;
    return;
  }
  if (dt_s > kMaxStepS) {
    ++counters_.clamped_steps;
    dt_s = kMaxStepS;
  }
  const double t_end = t_s_ + dt_s;
  for (long n = 0; t_s_ < t_end && n < kMaxSubSteps; ++n) {
    const double h = config_.integrator_step_s;
    const double event = next_event_s(t_s_);
    double next = std::min({t_end, t_s_ + h, event});
    if (t_end - next < 1e-9 * h) next = t_end;  // no sliver sub-step from rounding of t + h
    t_hold_s_ = t_s_;
    rk4(next - t_s_);
    t_s_ = next;
    // The mass changes only at events (disturbance.hpp): before one, update_mass() would give
    // the same bits.
    if (t_s_ >= event) update_mass(t_s_, true);
  }
  t_s_ = t_end;
  refresh();
}

void Plant::refresh() noexcept {
  StateVector dx;
  t_hold_s_ = t_s_;
  const Vec3 dw = evaluate(t_s_, x_, dx, &torques_);
  state_.t_s = t_s_;
  state_.q_WB = x_.segment<4>(kQ);
  state_.w_WB_B = x_.segment<3>(kW);
  state_.dw_WB_B = dw;
  for (std::size_t i = 0; i < 4; ++i) {
    state_.motor_speed_rad_s[i] = x_(kMotor + static_cast<int>(i));
    state_.motor_target_rad_s[i] = motor_target_rad_s_[i];
  }
  if (cable_ != nullptr) state_.cable_load = cable_->describe(ctx_, dw, own(x_, cable_index_));
  state_.J_B_kgm2 = mass_.J_B_kgm2;
  state_.rigid_mass_kg = mass_.rigid_mass_kg;
  state_.total_mass_kg = mass_.total_mass_kg();
  state_.cog_B_m = mass_.cog_B_m;
  state_.thrust_N = ctx_.thrust_N;
}

// eq (7) through eq (6): xi = J dw_e/dt - Gamma, with the derivative of w_r = R(q_DB)^T w_d:
//   d/dt R^T = -[w_e x] R^T (since dR(q_DB)/dt = R(q_DB) [w_DB_B x], w_DB_B = w_e), so
//   dw_r/dt = R^T dw_d - w_e x w_r  and  dw_e/dt = dw - R^T dw_d + w_e x w_r.
Vec3 Plant::lumped_disturbance_Nm(const Quat& q_WD, const Vec3& w_d_D, const Vec3& dw_d_D,
                                  const Mat3& J_nominal, const Vec3& gamma_B_Nm) const noexcept {
  // eq (3) and (5) as the controller computes them (R(q) = R(-q): the sign choice does not matter).
  const control::AttitudeError e =
      control::attitude_error(q_WD.normalized(), w_d_D, state_.q_WB, state_.w_WB_B);
  const Mat3 R_DB = control::rotation_matrix(e.q_DB);
  const Vec3 dw_e = state_.dw_WB_B - R_DB.transpose() * dw_d_D + e.w_e_B.cross(e.w_r_B);
  return J_nominal * dw_e - gamma_B_Nm;
}

Vec3 Plant::lumped_disturbance_Nm(const Quat& q_WD, const Vec3& w_d_D, const Vec3& dw_d_D,
                                  const Mat3& J_nominal) const noexcept {
  return lumped_disturbance_Nm(q_WD, w_d_D, dw_d_D, J_nominal, torques_.commanded_B_Nm);
}

std::optional<ImuSample> Plant::poll_imu() noexcept {
  std::optional<ImuSample> s = imu_.poll(state_.t_s, state_.q_WB, state_.w_WB_B);
  if (s && !faults_.empty() && !faults_.apply_imu(*s)) return std::nullopt;
  return s;
}

std::optional<EscStatusSample> Plant::poll_esc_status() noexcept {
  const double rate_hz = config_.actuation.esc_status_rate_hz;
  if (!(rate_hz > 0.0)) return std::nullopt;
  const std::int64_t k = grid_index(state_.t_s, 1.0 / rate_hz);
  if (k < next_esc_status_k_) return std::nullopt;
  next_esc_status_k_ = k + 1;
  EscStatusSample s;
  s.t_s = state_.t_s;
  for (std::size_t i = 0; i < 4; ++i) {
    s.speed_rad_s[i] = rad_s_from_rpm(rpm_from_rad_s(state_.motor_speed_rad_s[i]));
  }
  return s;
}

ImuSample Plant::sample_imu() noexcept {
  return imu_.sample(state_.t_s, state_.q_WB, state_.w_WB_B);
}

}  // namespace adrc::plant
