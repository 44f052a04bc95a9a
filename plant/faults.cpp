#include "plant/faults.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant/disturbance.hpp"
#include "plant/validate.hpp"

namespace adrc::plant {

const char* to_string(PlantFaultKind kind) noexcept {
  switch (kind) {
    case PlantFaultKind::imu_nan:
      return "imu_nan";
    case PlantFaultKind::imu_stuck:
      return "imu_stuck";
    case PlantFaultKind::imu_spike:
      return "imu_spike";
    case PlantFaultKind::imu_bias:
      return "imu_bias";
    case PlantFaultKind::imu_dropout:
      return "imu_dropout";
    case PlantFaultKind::motor_dead:
      return "motor_dead";
    case PlantFaultKind::motor_weak:
      return "motor_weak";
    case PlantFaultKind::esc_reboot:
      return "esc_reboot";
  }
  return "unknown";
}

bool is_imu_fault(PlantFaultKind kind) noexcept {
  return kind == PlantFaultKind::imu_nan || kind == PlantFaultKind::imu_stuck ||
         kind == PlantFaultKind::imu_spike || kind == PlantFaultKind::imu_bias ||
         kind == PlantFaultKind::imu_dropout;
}

bool is_motor_fault(PlantFaultKind kind) noexcept { return !is_imu_fault(kind); }

bool uses_axis(PlantFaultKind k) noexcept {
  return k == PlantFaultKind::imu_nan || k == PlantFaultKind::imu_spike ||
         k == PlantFaultKind::imu_bias;
}

namespace {

// value added to one axis of v, or to all three for axis -1.
void add_to_axis(Vec3& v, int axis, double value) noexcept {
  if (axis < 0) {
    v.array() += value;
  } else {
    v(axis) += value;
  }
}

bool uses_value(PlantFaultKind k) noexcept {
  return k == PlantFaultKind::imu_spike || k == PlantFaultKind::imu_bias ||
         k == PlantFaultKind::motor_weak;
}

}  // namespace

void validate_plant_faults(const std::vector<PlantFault>& faults, bool esc_mode,
                           bool external_escs) {
  if (faults.size() > kMaxPlantFaults) {
    validate::fail("plant_faults", std::to_string(faults.size()) + " faults",
                   "at most " + std::to_string(kMaxPlantFaults));
  }
  const PlantFault defaults;
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const PlantFault& f = faults[i];
    const std::string at = "plant_faults[" + std::to_string(i) + "].";
    validate::in_range(at + "start_s", f.start_s, 0.0, 1e6);
    if (!(f.end_s > f.start_s)) {
      validate::fail(at + "end_s", validate::to_string(f.end_s),
                     "> start_s = " + validate::to_string(f.start_s) + " (absent: forever)");
    }
    const char* kind = to_string(f.kind);
    if (uses_axis(f.kind)) {
      if (f.axis < -1 || f.axis > 2) {
        validate::fail(at + "axis", std::to_string(f.axis), "0, 1, 2 (x, y, z) or all");
      }
    } else if (f.axis != defaults.axis) {
      validate::fail(at + "axis", std::to_string(f.axis), std::string("absent for ") + kind);
    }
    if (is_motor_fault(f.kind)) {
      if (!esc_mode) {
        validate::fail(at + "kind", kind,
                       "an IMU fault in torque mode (motor faults need actuation.mode esc)");
      }
      if (external_escs && f.kind == PlantFaultKind::esc_reboot) {
        validate::fail(at + "kind", kind,
                       "a fault of the plant's own ESCs (with external ESCs, reboot the real one)");
      }
      if (f.motor < 0 || f.motor > 3) {
        validate::fail(at + "motor", std::to_string(f.motor), "0..3");
      }
    } else if (f.motor != defaults.motor) {
      validate::fail(at + "motor", std::to_string(f.motor), std::string("absent for ") + kind);
    }
    if (f.kind == PlantFaultKind::motor_weak) {
      if (!(f.value > 0.0 && f.value < 1.0)) {
        validate::fail(at + "thrust_share", validate::to_string(f.value),
                       "(0, 1): the share of the thrust left (motor_dead for none)");
      }
    } else if (uses_value(f.kind)) {
      validate::in_range(at + "value_rad_s", f.value, -100.0, 100.0);
    } else if (f.value != defaults.value) {
      validate::fail(at + "value_rad_s", validate::to_string(f.value),
                     std::string("absent for ") + kind);
    }
    if (f.kind == PlantFaultKind::imu_spike) {
      if (!(f.period_s == 0.0 || (f.period_s >= 1e-4 && f.period_s <= 1e6))) {
        validate::fail(at + "period_s", validate::to_string(f.period_s),
                       "0 (one spike) or [1e-4, 1e6] s");
      }
    } else if (f.period_s != defaults.period_s) {
      validate::fail(at + "period_s", validate::to_string(f.period_s),
                     std::string("absent for ") + kind);
    }
  }
}

PlantFaults::PlantFaults(std::vector<PlantFault> faults)
    : faults_(std::move(faults)), hits_(faults_.size(), 0), next_spike_s_(faults_.size(), 0.0) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    next_spike_s_[i] = faults_[i].start_s;
    motor_faults_ = motor_faults_ || is_motor_fault(faults_[i].kind);
  }
}

bool PlantFaults::apply_imu(ImuSample& s) noexcept {
  bool faulted = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const PlantFault& f = faults_[i];
    if (!is_imu_fault(f.kind) || !f.active(s.t_s)) continue;
    faulted = true;
    switch (f.kind) {
      case PlantFaultKind::imu_dropout:
        ++hits_[i];
        ++counters_.imu_dropout;
        return false;
      case PlantFaultKind::imu_stuck:
        if (have_healthy_) {
          s.w_WB_B_rad_s = last_healthy_.w_WB_B_rad_s;
          s.q_WB = last_healthy_.q_WB;
        }
        ++hits_[i];
        ++counters_.imu_stuck;
        break;
      case PlantFaultKind::imu_nan: {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        if (f.axis < 0) {
          s.w_WB_B_rad_s.setConstant(nan);
          s.q_WB.setConstant(nan);
        } else {
          s.w_WB_B_rad_s(f.axis) = nan;
        }
        ++hits_[i];
        ++counters_.imu_nan;
        break;
      }
      case PlantFaultKind::imu_bias:
        add_to_axis(s.w_WB_B_rad_s, f.axis, f.value);
        ++hits_[i];
        ++counters_.imu_bias;
        break;
      case PlantFaultKind::imu_spike:
        if (s.t_s >= next_spike_s_[i]) {
          add_to_axis(s.w_WB_B_rad_s, f.axis, f.value);
          ++hits_[i];
          ++counters_.imu_spike;
          if (f.period_s > 0.0) {
            // The next instant of the grid start + k period after this sample.
            const double k = std::floor((s.t_s - f.start_s) / f.period_s) + 1.0;
            next_spike_s_[i] = f.start_s + k * f.period_s;
          } else {
            next_spike_s_[i] = kNever;
          }
        }
        break;
      default:
        break;
    }
  }
  if (!faulted) {
    last_healthy_ = s;
    have_healthy_ = true;
  }
  return true;
}

double PlantFaults::motor_effectiveness(std::size_t motor, double t_s) const noexcept {
  double share = 1.0;
  for (const PlantFault& f : faults_) {
    if (static_cast<std::size_t>(f.motor) != motor || !f.active(t_s)) continue;
    if (f.kind == PlantFaultKind::motor_dead) return 0.0;
    if (f.kind == PlantFaultKind::motor_weak) share *= f.value;
  }
  return share;
}

bool PlantFaults::esc_off(std::size_t motor, double t_s) const noexcept {
  for (const PlantFault& f : faults_) {
    if (f.kind == PlantFaultKind::esc_reboot && static_cast<std::size_t>(f.motor) == motor &&
        f.active(t_s)) {
      return true;
    }
  }
  return false;
}

double PlantFaults::next_motor_event_s(double t_s) const noexcept {
  double next = kNever;
  for (const PlantFault& f : faults_) {
    if (!is_motor_fault(f.kind)) continue;
    if (f.start_s > t_s) next = std::min(next, f.start_s);
    if (f.end_s > t_s) next = std::min(next, f.end_s);
  }
  return next;
}

}  // namespace adrc::plant
