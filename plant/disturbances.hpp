// The stateless disturbance models (docs/plant.md gives each one's equation):
//   Eq12Torque       the paper's eq (12) disturbance, a function of time
//   StepTorque       a constant torque, switched on and off at given times (constant = always on)
//   CogOffsetTorque  thrust applied away from the CoG: r_c x (T e3), the R_c T e3 term of eq (4)
//   Payload          a rigid payload picked up and dropped at given times (mass, CoG, inertia)
// Constructors validate and throw std::invalid_argument naming `field`; everything else is
// noexcept, allocation free and real-time safe.
#pragma once

#include <string>

#include "plant/disturbance.hpp"

namespace adrc::plant {

enum class TorqueFrame { body, world };

// scale * control::paper::disturbance_eq12_Nm(t - start_s) for t >= start_s.
struct Eq12TorqueConfig {
  double scale = 1.0;    // multiplies eq (12) (1 = the paper's amplitude)
  double start_s = 0.0;  // zero before this time, eq (12) of (t - start_s) after it [s]
};

struct StepTorqueConfig {
  Vec3 torque_Nm = Vec3::Zero();
  TorqueFrame frame = TorqueFrame::body;  // world: a torque fixed in W, seen rotating in B
  double start_s = 0.0;                   // on at start_s ...
  double end_s = kNever;                  // ... off at end_s (kNever: stays on) [s]
};

struct ConstantTorqueConfig {
  Vec3 torque_Nm = Vec3::Zero();
  TorqueFrame frame = TorqueFrame::body;
};

struct CogOffsetConfig {
  // Position of the thrust application point (the rotor-plane centre) relative to the centre of
  // gravity, in B. A payload that moves the CoG forward by d gives r_c = (-d, 0, 0).
  Vec3 r_c_B_m = Vec3::Zero();
};

struct PayloadConfig {
  double mass_kg = 0.0;
  Vec3 position_B_m = Vec3::Zero();    // payload CoG relative to the body's reference centre
  Mat3 inertia_B_kgm2 = Mat3::Zero();  // own inertia about its CoG
  double attach_s = 0.0;               // picked up at ...
  double release_s = kNever;           // ... dropped at [s]
};

class Eq12Torque final : public Disturbance {
 public:
  Eq12Torque(const Eq12TorqueConfig& config, const std::string& field);
  std::string_view name() const noexcept override { return "eq12"; }
  void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
              Mat3& added_inertia_B_kgm2) const noexcept override;
  double next_event_s(double t_s) const noexcept override;
  bool uses_attitude() const noexcept override { return false; }
  bool torque_depends_on_time_only() const noexcept override { return true; }
  bool has_added_inertia() const noexcept override { return false; }

 private:
  Eq12TorqueConfig config_;
};

class StepTorque final : public Disturbance {
 public:
  StepTorque(const StepTorqueConfig& config, const std::string& field);
  StepTorque(const ConstantTorqueConfig& config, const std::string& field);
  std::string_view name() const noexcept override { return name_; }
  void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
              Mat3& added_inertia_B_kgm2) const noexcept override;
  double next_event_s(double t_s) const noexcept override;
  bool uses_attitude() const noexcept override { return config_.frame == TorqueFrame::world; }
  bool torque_depends_on_time_only() const noexcept override {
    return config_.frame == TorqueFrame::body;
  }
  bool has_added_inertia() const noexcept override { return false; }

 private:
  StepTorqueConfig config_;
  std::string_view name_;
};

class CogOffsetTorque final : public Disturbance {
 public:
  CogOffsetTorque(const CogOffsetConfig& config, const std::string& field);
  std::string_view name() const noexcept override { return "cog_offset"; }
  void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
              Mat3& added_inertia_B_kgm2) const noexcept override;
  bool uses_attitude() const noexcept override { return false; }
  bool has_added_inertia() const noexcept override { return false; }

 private:
  CogOffsetConfig config_;
};

// While attached: adds its mass and inertia (the plant moves J to the common CoG) and the torque
// of the CoG shift it causes, r_c x (T e3) with r_c = -(m_p / M) p (M: rigid mass).
class Payload final : public Disturbance {
 public:
  Payload(const PayloadConfig& config, const std::string& field);
  std::string_view name() const noexcept override { return "payload"; }
  void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
              Mat3& added_inertia_B_kgm2) const noexcept override;
  void add_mass(double t_s, MassBudget& budget) const noexcept override;
  double next_event_s(double t_s) const noexcept override;
  bool uses_attitude() const noexcept override { return false; }
  bool has_added_inertia() const noexcept override { return false; }
  bool attached(double t_s) const noexcept {
    return t_s >= config_.attach_s && t_s < config_.release_s;
  }

 private:
  PayloadConfig config_;
};

// Next of a set of switching times strictly after t_s (kNever if none). RT-safe.
double next_switch_time(double t_s, double a_s, double b_s) noexcept;

}  // namespace adrc::plant
