// One step of the paper's ADRC: reference, eq (3)/(5) errors, eq (8) ESO, eq (10) law, mixer.
#include "control/attitude_controller.hpp"

#include <algorithm>
#include <cmath>

#include "control/attitude_error.hpp"

namespace adrc::control {
namespace {

constexpr const char* kOwner = "AttitudeControllerParams";

// The ESO gets the motors' lag when the controller drives motors whose nominal lag is not 0.
bool uses_motor_model(const AttitudeControllerParams& p) {
  return p.actuation == ActuationKind::esc && p.mixer.motor.tau_motor_s > 0.0;
}

EsoParams eso_params(const AttitudeControllerParams& p) {
  EsoParams e;
  e.inertia_kg_m2 = p.inertia_kg_m2;
  e.gains = p.eso_gains;
  e.period_s = p.period_s;
  e.discretisation = p.eso_discretisation;
  e.input_tau_s = uses_motor_model(p) ? p.mixer.motor.tau_motor_s : 0.0;
  return e;
}

ReferenceGeneratorParams reference_params(const AttitudeControllerParams& p) {
  ReferenceGeneratorParams r;
  r.period_s = p.period_s;
  r.q_WD_initial = p.q_WD_initial;
  r.profile = p.reference;
  return r;
}

const AttitudeControllerParams& validated(const AttitudeControllerParams& p) {
  p.validate();
  return p;
}

}  // namespace

void AttitudeControllerParams::validate() const {
  throw_if(kOwner, check_positive("period_s", period_s));
  throw_if(kOwner, check_in_range("period_s", period_s, 0.0, 1.0, "(0, 1] s"));
  eso_params(*this).validate();
  law.validate();
  mixer.validate();
  reference_params(*this).validate();
  if (actuation != ActuationKind::torque && actuation != ActuationKind::esc) {
    throw_violation(kOwner, Violation{"actuation", -1, static_cast<double>(actuation),
                                      "torque (0) or esc (1)"});
  }
  const double thrust_max = 4.0 * motor_thrust_from_u(1.0, mixer.motor);
  if (!(thrust_N >= 0.0 && thrust_N <= thrust_max)) {
    throw_violation(kOwner,
                    Violation{"thrust_N", -1, thrust_N, "[0, 4 f_max] N; 4 f_max =", thrust_max});
  }
  if (!(motor_speed_report_weight > 0.0 && motor_speed_report_weight <= 1.0)) {
    throw_violation(kOwner, Violation{"motor_speed_report_weight", -1, motor_speed_report_weight,
                                      "(0, 1]"});
  }
  if (max_catch_up_periods < 1) {
    throw_violation(kOwner, Violation{"max_catch_up_periods", -1, 0.0, ">= 1"});
  }
}

AttitudeController::AttitudeController(const AttitudeControllerParams& params)
    : params_(validated(params)),
      reference_(reference_params(params)),
      eso_(eso_params(params)),
      law_(params.law),
      mixer_(params.mixer),
      thrust_N_(params.thrust_N) {
  if (uses_motor_model(params_)) {
    motors_.emplace(params_.mixer, params_.period_s);
    lead_s_ = params_.mixer.motor.tau_motor_s * params_.inertia_kg_m2;
    l1_ = params_.eso_gains.l1_1_s2;
  }
  reset();
}

void AttitudeController::reset() noexcept {
  reference_.reset();
  eso_.reset(Vec3::Zero());
  thrust_N_ = params_.thrust_N;
  started_ = false;
  last_index_ = 0;
  last_w_e_B_.setZero();
  measured_.fill(false);
  if (motors_) motors_->reset();
  last_ = ControllerOutput{};
  fill_reference(last_);
  counters_ = ControllerCounters{};
}

ProfileStatus AttitudeController::set_reference_profile(const ReferenceProfile& profile) noexcept {
  return reference_.set_profile(profile);
}

MotorSpeedStatus AttitudeController::correct_motor_speed(std::size_t esc_index,
                                                         double speed_rad_s) noexcept {
  MotorSpeedStatus status = MotorSpeedStatus::accepted;
  if (!motors_) {
    status = MotorSpeedStatus::no_motor_model;
  } else if (esc_index >= measured_.size()) {
    status = MotorSpeedStatus::bad_index;
  } else if (!std::isfinite(speed_rad_s)) {
    status = MotorSpeedStatus::not_finite;
  }
  if (status != MotorSpeedStatus::accepted) {
    ++counters_.rejected_motor_speeds;
    return status;
  }
  const double w_max = params_.mixer.motor.w_max_rad_s;
  ++counters_.motor_speed_corrections;
  if (speed_rad_s < 0.0 || speed_rad_s > w_max) {
    ++counters_.clamped_motor_speeds;
    status = MotorSpeedStatus::clamped;
  }
  measured_speed_rad_s_[esc_index] = std::clamp(speed_rad_s, 0.0, w_max);
  measured_[esc_index] = true;
  return status;
}

void AttitudeController::apply_measured_speeds() noexcept {
  for (std::size_t i = 0; i < measured_.size(); ++i) {
    if (measured_[i]) {
      motors_->correct_gain(i, measured_speed_rad_s_[i], params_.motor_speed_report_weight);
    }
    measured_[i] = false;
  }
}

bool AttitudeController::set_thrust_N(double thrust_N) noexcept {
  if (!(thrust_N >= 0.0 && thrust_N <= 4.0 * mixer_.motor_thrust_max_N())) return false;
  thrust_N_ = thrust_N;
  return true;
}

void AttitudeController::fill_reference(ControllerOutput& out) const noexcept {
  const ReferenceSample& r = reference_.sample();
  out.t_s = reference_.time_s();
  out.q_WD = r.q_WD;
  out.w_d_D = r.w_d_D;
  out.dw_d_D = r.dw_d_D;
}

StepStatus AttitudeController::catch_up(std::uint64_t step_index) noexcept {
  // The ESO and the reference move on to now; u and w_e were held (ZOH) since the last step.
  const std::uint64_t gap = step_index - last_index_;
  const std::uint64_t n = std::min<std::uint64_t>(gap, params_.max_catch_up_periods);
  if (motors_) {
    for (std::uint64_t i = 0; i < n; ++i) {
      eso_.update(last_w_e_B_, motors_->period_torque());
      motors_->advance();
    }
    apply_measured_speeds();
  } else {
    for (std::uint64_t i = 0; i < n; ++i) eso_.update(last_w_e_B_, last_.torque_applied_B_Nm);
  }
  reference_.advance(n);
  last_index_ = step_index;
  if (n == gap) return StepStatus::ok;
  ++counters_.clamped_gaps;
  return StepStatus::gap_clamped;
}

ControllerOutput AttitudeController::hold(std::uint64_t step_index) noexcept {
  ++counters_.rejected_measurements;
  ControllerOutput out = last_;  // commands held; the ESO keeps the last w_e (ZOH)
  out.step_index = step_index;
  out.status = StepStatus::measurement_rejected;
  fill_reference(out);
  if (motors_ && started_) {
    out.motor_speed_est_rad_s = motors_->speed_rad_s();
    out.motor_speed_gain = motors_->speed_gain();
    out.torque_delivered_B_Nm = motors_->torque_B_Nm();
  }
  if (started_) last_ = out;
  return out;
}

void AttitudeController::actuate(ControllerOutput& out, bool starting) noexcept {
  if (params_.actuation != ActuationKind::esc) {
    out.torque_applied_B_Nm = out.torque_cmd_B_Nm;
    out.torque_delivered_B_Nm = out.torque_applied_B_Nm;
    out.thrust_applied_N = thrust_N_;
    return;
  }
  const MixerOutput m = motors_ ? mixer_.mix(out.torque_cmd_B_Nm, thrust_N_, motors_->speed_gain())
                                : mixer_.mix(out.torque_cmd_B_Nm, thrust_N_);
  out.torque_applied_B_Nm = m.torque_achieved_B_Nm;
  out.thrust_applied_N = m.thrust_achieved_N;
  out.motor_thrust_N = m.motor_thrust_N;
  out.motor_u = m.motor_u;
  out.esc_raw = m.esc_raw;
  out.saturation = m.saturation;
  if (m.saturation.any()) ++counters_.mixer_saturated_steps;
  out.torque_delivered_B_Nm = out.torque_applied_B_Nm;
  if (!motors_) return;
  if (starting) {
    motors_->start(m.esc_raw);  // at the steady state of the first command
    apply_measured_speeds();
  } else {
    motors_->set_command(m.esc_raw);
  }
  out.motor_speed_est_rad_s = motors_->speed_rad_s();
  out.motor_speed_gain = motors_->speed_gain();
  out.torque_delivered_B_Nm = motors_->torque_B_Nm();
}

ControllerOutput AttitudeController::step(std::uint64_t step_index, const Quat& q_WB_measured,
                                          const Vec3& w_WB_B) noexcept {
  StepStatus status = StepStatus::ok;
  if (started_) {
    if (step_index <= last_index_) {
      ++counters_.non_increasing_step_indices;
      ControllerOutput out = last_;
      out.status = StepStatus::step_index_not_increasing;
      return out;
    }
    status = catch_up(step_index);
  }
  const double norm = q_WB_measured.norm();
  if (!q_WB_measured.allFinite() || !w_WB_B.allFinite() ||
      !(std::abs(norm - 1.0) <= kQuatNormTolerance)) {
    return hold(step_index);
  }
  const Quat q_WB = q_WB_measured / norm;

  ControllerOutput out;
  out.step_index = step_index;
  out.status = status;
  fill_reference(out);
  const AttitudeError e = attitude_error(out.q_WD, out.w_d_D, q_WB, w_WB_B);  // eqs (3), (5)
  const bool starting = !started_;
  if (starting) {
    started_ = true;
    last_index_ = step_index;
    eso_.reset(e.w_e_B);
  }
  out.q_DB = e.q_DB;
  out.w_r_B = e.w_r_B;
  out.w_e_B = e.w_e_B;
  out.w_e_hat_B = eso_.w_e_hat_B();  // eq (8)
  out.xi_hat_Nm = eso_.xi_hat_Nm();
  out.eta2_rad_s3 = eso_.eta2_rad_s3();
  out.feedforward_B_Nm = out.xi_hat_Nm;
  if (motors_) {
    // The motors deliver lag(Gamma): command xi_hat + tau d(xi_hat)/dt so that they deliver
    // xi_hat. d(eta1)/dt = eta2 + L1 (w_e - w_e_hat) is eq (8)'s second row.
    const Vec3 d_eta1 = out.eta2_rad_s3 + l1_.cwiseProduct(e.w_e_B - out.w_e_hat_B);
    out.feedforward_B_Nm += lead_s_.cwiseProduct(d_eta1);
  }
  // The bounded nested-saturation law, eq (10), within the bounds of eq (11).
  out.torque_cmd_B_Nm = law_.torque_B_Nm(out.feedforward_B_Nm, e.w_e_B, quat_vec(e.q_DB));
  out.thrust_cmd_N = thrust_N_;
  actuate(out, starting);

  last_w_e_B_ = e.w_e_B;
  last_ = out;
  ++counters_.steps;
  return out;
}

}  // namespace adrc::control
