// Stateless disturbance models; eq (12) and the R_c T e3 term of eq (4) of the paper.
#include "plant/disturbances.hpp"

#include <cmath>

#include "control/paper_constants.hpp"
#include "plant/validate.hpp"

namespace adrc::plant {

double next_switch_time(double t_s, double a_s, double b_s) noexcept {
  if (a_s > t_s) return a_s;  // a_s < b_s (validated)
  if (b_s > t_s) return b_s;
  return kNever;
}

Eq12Torque::Eq12Torque(const Eq12TorqueConfig& config, const std::string& field) : config_(config) {
  validate::in_range(field + ".scale", config.scale, -1e3, 1e3);
  validate::in_range(field + ".start_s", config.start_s, 0.0, 1e9);
}

void Eq12Torque::torque(const DisturbanceContext& ctx, std::span<const double>, Vec3& torque_B_Nm,
                        Mat3& added_inertia_B_kgm2) const noexcept {
  added_inertia_B_kgm2.setZero();
  // On/off is held over a sub-step; the waveform itself is smooth and evaluated at the stage.
  torque_B_Nm =
      ctx.t_hold_s >= config_.start_s
          ? Vec3(config_.scale * control::paper::disturbance_eq12_Nm(ctx.t_s - config_.start_s))
          : Vec3::Zero();
}

double Eq12Torque::next_event_s(double t_s) const noexcept {
  return config_.start_s > t_s ? config_.start_s : kNever;
}

StepTorque::StepTorque(const StepTorqueConfig& config, const std::string& field)
    : config_(config), name_("step_torque") {
  validate::finite(field + ".torque_Nm", config.torque_Nm);
  validate::in_range(field + ".start_s", config.start_s, 0.0, 1e9);
  if (!(config.end_s > config.start_s)) {
    validate::fail(field + ".end_s", validate::to_string(config.end_s),
                   "> start_s = " + validate::to_string(config.start_s));
  }
}

StepTorque::StepTorque(const ConstantTorqueConfig& config, const std::string& field)
    : StepTorque(StepTorqueConfig{config.torque_Nm, config.frame, 0.0, kNever}, field) {
  name_ = "constant_torque";
}

void StepTorque::torque(const DisturbanceContext& ctx, std::span<const double>, Vec3& torque_B_Nm,
                        Mat3& added_inertia_B_kgm2) const noexcept {
  added_inertia_B_kgm2.setZero();
  if (ctx.t_hold_s < config_.start_s || ctx.t_hold_s >= config_.end_s) {
    torque_B_Nm.setZero();
  } else if (config_.frame == TorqueFrame::world) {
    torque_B_Nm = ctx.R_WB.transpose() * config_.torque_Nm;
  } else {
    torque_B_Nm = config_.torque_Nm;
  }
}

double StepTorque::next_event_s(double t_s) const noexcept {
  return next_switch_time(t_s, config_.start_s, config_.end_s);
}

CogOffsetTorque::CogOffsetTorque(const CogOffsetConfig& config, const std::string& field)
    : config_(config) {
  validate::finite(field + ".r_c_B_m", config.r_c_B_m);
  if (config.r_c_B_m.norm() > 1.0) {
    validate::fail(field + ".r_c_B_m", validate::to_string(config.r_c_B_m), "|r_c| <= 1 m");
  }
}

// eq (4): R_c T e3 = r_c x (T e3).
void CogOffsetTorque::torque(const DisturbanceContext& ctx, std::span<const double>,
                             Vec3& torque_B_Nm, Mat3& added_inertia_B_kgm2) const noexcept {
  added_inertia_B_kgm2.setZero();
  torque_B_Nm = config_.r_c_B_m.cross(Vec3(0.0, 0.0, ctx.thrust_N));
}

Payload::Payload(const PayloadConfig& config, const std::string& field) : config_(config) {
  validate::positive(field + ".mass_kg", config.mass_kg);
  validate::finite(field + ".position_B_m", config.position_B_m);
  if (config.position_B_m.norm() > 1.0) {
    validate::fail(field + ".position_B_m", validate::to_string(config.position_B_m),
                   "|position| <= 1 m");
  }
  validate::symmetric_positive(field + ".inertia_B_kgm2", config.inertia_B_kgm2, true);
  validate::in_range(field + ".attach_s", config.attach_s, 0.0, 1e9);
  if (!(config.release_s > config.attach_s)) {
    validate::fail(field + ".release_s", validate::to_string(config.release_s),
                   "> attach_s = " + validate::to_string(config.attach_s));
  }
}

void Payload::torque(const DisturbanceContext& ctx, std::span<const double>, Vec3& torque_B_Nm,
                     Mat3& added_inertia_B_kgm2) const noexcept {
  added_inertia_B_kgm2.setZero();
  if (!attached(ctx.t_hold_s) || !(ctx.mass.rigid_mass_kg > 0.0)) {
    torque_B_Nm.setZero();
    return;
  }
  // This payload's share of the CoG shift; the thrust point is at -shift from the CoG.
  const Vec3 r_c = -(config_.mass_kg / ctx.mass.rigid_mass_kg) * config_.position_B_m;
  torque_B_Nm = r_c.cross(Vec3(0.0, 0.0, ctx.thrust_N));
}

void Payload::add_mass(double t_s, MassBudget& budget) const noexcept {
  if (attached(t_s))
    budget.add_rigid(config_.mass_kg, config_.position_B_m, config_.inertia_B_kgm2);
}

double Payload::next_event_s(double t_s) const noexcept {
  return next_switch_time(t_s, config_.attach_s, config_.release_s);
}

}  // namespace adrc::plant
