// Disturbance models: the interface the plant integrates (Gamma_d, Gamma_g-like terms and the
// R_c T e3 coupling of eq (4); see docs/plant.md).
//
// A model is built at configuration time (it may allocate and throw then) and is afterwards used
// only through the noexcept, allocation-free virtual calls below, from the plant's RK4 stages.
//
// Contract for one RK4 stage at time t, state x:
//   1. torque(): the model's torque is affine in the body's angular acceleration dw:
//        torque = torque_B_Nm - added_inertia_B_kgm2 * dw_WB_B
//      (added inertia is non-zero only for models that react to dw, e.g. a hanging load; it
//      lets the plant solve the coupled dynamics exactly instead of lagging dw by a stage).
//   2. state_derivative(): once dw is known, the model's own states (if any) are advanced.
// Piecewise-constant inputs (a step's on/off, a payload being attached, a gust's noise sample)
// are evaluated at ctx.t_hold_s, the start of the sub-step; the plant splits sub-steps at every
// next_event_s(), so they are constant inside one.
//
// What a model declares lets the plant skip work that would give the same bits (plant.cpp):
//   uses_attitude() false: ctx.q_WB and ctx.R_WB are not computed for it;
//   torque_depends_on_time_only() true: torque() runs once per distinct stage time and held
//     inputs (RK4's two mid-point stages share one; a sub-step's last stage time is mostly the
//     next one's first) and its result is reused;
//   has_added_inertia() false: its added inertia is taken as zero without being summed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(): control/quaternion.hpp uses it but includes only Core
#include <limits>
#include <span>
#include <string_view>

#include "control/quaternion.hpp"

namespace adrc::plant {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using control::Quat;

inline constexpr double kNever = std::numeric_limits<double>::infinity();

// Mass properties of the rigid vehicle (body plus attached payloads) at one time.
struct MassProperties {
  double rigid_mass_kg = 0.0;      // body + attached payloads [kg]
  double suspended_mass_kg = 0.0;  // loads hanging on cables (carried by thrust, not rigid) [kg]
  Vec3 cog_B_m = Vec3::Zero();     // centre of gravity relative to the body's reference centre
  Mat3 J_B_kgm2 = Mat3::Zero();    // rigid inertia about cog_B_m [kg m^2]
  double total_mass_kg() const noexcept { return rigid_mass_kg + suspended_mass_kg; }
};

// Sums point-like rigid parts about the body's reference centre, then moves to the common CoG.
class MassBudget {
 public:
  // A part of mass m [kg] with its own CoG at p_B [m] and inertia J_own about that CoG. RT-safe.
  void add_rigid(double mass_kg, const Vec3& p_B_m, const Mat3& J_own_kgm2) noexcept;
  // A load that hangs (its weight counts, its inertia is dynamic, not rigid). RT-safe.
  void add_suspended(double mass_kg) noexcept { suspended_kg_ += mass_kg; }
  // Parallel-axis theorem to the common CoG. RT-safe.
  MassProperties properties() const noexcept;

 private:
  double mass_kg_ = 0.0;
  double suspended_kg_ = 0.0;
  Vec3 first_moment_ = Vec3::Zero();
  Mat3 inertia_ref_ = Mat3::Zero();  // about the reference centre
};

// What a model may read in one RK4 stage.
struct DisturbanceContext {
  double t_s = 0.0;       // stage time [s]
  double t_hold_s = 0.0;  // start of the current sub-step: where held inputs are sampled [s]
  Quat q_WB = control::quat_identity();  // normalised; filled only if a model uses_attitude()
  Mat3 R_WB = Mat3::Identity();          // rotation_matrix(q_WB), once per stage, with q_WB
  Vec3 w_WB_B = Vec3::Zero();            // [rad/s]
  double thrust_N = 0.0;                 // collective thrust T along +z_B [N]
  double gravity_m_s2 = 9.81;
  MassProperties mass;
};

class Disturbance {
 public:
  virtual ~Disturbance() = default;

  // Short model name for logs and plots ("eq12", "cable_load", ...). RT-safe.
  virtual std::string_view name() const noexcept = 0;

  // Number of own states (fixed at construction). RT-safe.
  virtual int num_states() const noexcept { return 0; }
  // Initial values of the own states; x.size() == num_states(). Not called in the RT path.
  virtual void initial_state(std::span<double> x) const noexcept { (void)x; }

  // Step 1 of the contract above. x: own states. RT-safe.
  virtual void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
                      Mat3& added_inertia_B_kgm2) const noexcept = 0;

  // Step 2: derivative of the own states given the body's angular acceleration. RT-safe.
  virtual void state_derivative(const DisturbanceContext& ctx, const Vec3& dw_WB_B,
                                std::span<const double> x, std::span<double> dx) const noexcept {
    (void)ctx;
    (void)dw_WB_B;
    (void)x;
    (void)dx;
  }

  // Projects the own states back onto their manifold after an RK4 step (unit vectors...). RT-safe.
  virtual void normalize_state(std::span<double> x) const noexcept { (void)x; }

  // Adds this model's mass at time t_s (payloads, suspended loads). The mass may change only at
  // the times next_event_s() reports: the plant recomputes the mass only there. RT-safe.
  virtual void add_mass(double t_s, MassBudget& budget) const noexcept {
    (void)t_s;
    (void)budget;
  }

  // Shortest time constant of the model's own dynamics [s]; the plant requires its integrator
  // step to be at most 0.2 of it. kNever for models without dynamics. Not RT.
  virtual double time_scale_s() const noexcept { return kNever; }

  // First time strictly after t_s at which a held input of this model changes, or kNever. RT-safe.
  virtual double next_event_s(double t_s) const noexcept {
    (void)t_s;
    return kNever;
  }

  // Whether any call reads ctx.q_WB or ctx.R_WB (when no model does, the plant leaves them
  // out). Fixed at construction. RT-safe.
  virtual bool uses_attitude() const noexcept { return true; }

  // Whether torque() depends on nothing but ctx.t_s and the inputs held at ctx.t_hold_s (not on
  // the own states, attitude, rate, thrust or mass). Fixed at construction. RT-safe.
  virtual bool torque_depends_on_time_only() const noexcept { return false; }

  // Whether torque() may give a non-zero added inertia (when no model does, the plant factorises
  // J only when the mass changes). Fixed at construction. RT-safe.
  virtual bool has_added_inertia() const noexcept { return true; }
};

}  // namespace adrc::plant
