// Faults of the plant's sensor and actuators at set plant times (issue 12): what a scenario's
// `plant_faults:` list asks for (docs/faults.md, "Faults in the plant"). Each fault acts in its
// window [start_s, end_s) of plant time, the same offline (hil-sim) and on the bus (hil-plant):
//
//   imu_nan      the gyro axis (or all three axes and the attitude: axis -1) reads NaN
//   imu_stuck    both channels repeat the values of the last sample before start_s
//   imu_spike    value [rad/s] added to the gyro axis (-1: all) for one sample, at start_s and
//                then every period_s (0: once)
//   imu_bias     value [rad/s] added to the gyro axis (-1: all): a bias step
//   imu_dropout  no IMU sample at all
//   motor_dead   motor `motor` gives no thrust and no drag (a lost propeller); esc mode
//   motor_weak   motor `motor` gives `value` (0, 1) of its thrust and drag; esc mode
//   esc_reboot   the ESC of motor `motor` is off: its motor spins down; esc mode. hil-plant's
//                emulated ESC is also silent then, and comes back disarmed (as after a power
//                cycle) until the controller's next ArmingStatus.
// Pure: no I/O. Validation throws ConfigError naming "plant_faults[i].<key>" (the scenario's
// YAML path). Nothing here allocates after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "plant/imu.hpp"

namespace adrc::plant {

enum class PlantFaultKind : std::uint8_t {
  imu_nan,
  imu_stuck,
  imu_spike,
  imu_bias,
  imu_dropout,
  motor_dead,
  motor_weak,
  esc_reboot,
};
inline constexpr std::size_t kPlantFaultKinds = 8;
// "imu_nan", ...: the scenario's names. RT-safe.
const char* to_string(PlantFaultKind kind) noexcept;
bool is_imu_fault(PlantFaultKind kind) noexcept;
bool is_motor_fault(PlantFaultKind kind) noexcept;  // motor_dead, motor_weak, esc_reboot
// imu_nan, imu_spike, imu_bias: the kinds with an `axis`. RT-safe.
bool uses_axis(PlantFaultKind kind) noexcept;

inline constexpr std::size_t kMaxPlantFaults = 32;

struct PlantFault {
  PlantFaultKind kind = PlantFaultKind::imu_dropout;
  double start_s = 0.0;                                     // plant time, >= 0 [s]
  double end_s = std::numeric_limits<double>::infinity();  // > start_s [s]
  int axis = -1;          // imu_nan, imu_spike, imu_bias: gyro axis 0..2 (x, y, z of B), -1 all
  int motor = 0;          // motor_*, esc_reboot: 0..3 (control/vehicle.hpp numbering)
  double value = 0.0;  // imu_spike, imu_bias: value_rad_s, |value| <= 100 [rad/s]; motor_weak:
                       // thrust_share (0, 1) (the names the scenario and the errors give it)
  double period_s = 0.0;  // imu_spike: 0 (once) or >= 1e-4 [s]

  bool active(double t_s) const noexcept { return t_s >= start_s && t_s < end_s; }  // RT-safe
};

// Throws ConfigError (owner "PlantConfig", field "plant_faults[i].<key>") for a fault out of its
// range, a key that does not belong to its kind left at a non-default value, a motor fault in
// torque mode (`esc_mode` false), an esc_reboot with external ESCs (`external_escs`: the plant
// has no ESC of its own to reboot), or more than kMaxPlantFaults.
void validate_plant_faults(const std::vector<PlantFault>& faults, bool esc_mode,
                           bool external_escs);

// What the faults did, per kind (samples or steps affected).
struct PlantFaultCounters {
  std::uint64_t imu_nan = 0;      // samples with a NaN
  std::uint64_t imu_stuck = 0;    // samples that repeated old values
  std::uint64_t imu_spike = 0;    // samples with a spike
  std::uint64_t imu_bias = 0;     // samples with a bias step added
  std::uint64_t imu_dropout = 0;  // samples not given out
};

template <class V>
void visit_counters(const PlantFaultCounters& c, V&& v) {
  v("imu_nan_samples", c.imu_nan);
  v("imu_stuck_samples", c.imu_stuck);
  v("imu_spike_samples", c.imu_spike);
  v("imu_bias_samples", c.imu_bias);
  v("imu_dropped_samples", c.imu_dropout);
}

// The faults of one plant at run time (validated). RT-safe after construction.
class PlantFaults {
 public:
  PlantFaults() = default;
  explicit PlantFaults(std::vector<PlantFault> faults);

  bool empty() const noexcept { return faults_.empty(); }
  bool has_motor_faults() const noexcept { return motor_faults_; }
  std::size_t size() const noexcept { return faults_.size(); }
  const PlantFault& fault(std::size_t i) const noexcept { return faults_[i]; }

  // The IMU faults active at the sample's time applied to it (in the list's order); false: the
  // sample is dropped. Remembers the last sample with no fault for imu_stuck. RT-safe.
  bool apply_imu(ImuSample& sample) noexcept;

  // The share of motor i's thrust and drag at t_s: 0 (motor_dead), the product of the active
  // motor_weak values, 1 without a fault. RT-safe.
  double motor_effectiveness(std::size_t motor, double t_s) const noexcept;
  // True while an esc_reboot of motor i is active at t_s. RT-safe.
  bool esc_off(std::size_t motor, double t_s) const noexcept;
  // The first start or end of a motor fault after t_s (kNever: none), so that the integrator
  // steps to it exactly. RT-safe.
  double next_motor_event_s(double t_s) const noexcept;

  const PlantFaultCounters& counters() const noexcept { return counters_; }
  // Per fault: the samples it changed (IMU faults) or 0 (motor faults: see the plant's state).
  std::uint64_t hits(std::size_t i) const noexcept { return hits_[i]; }

 private:
  std::vector<PlantFault> faults_;
  std::vector<std::uint64_t> hits_;
  std::vector<double> next_spike_s_;
  bool motor_faults_ = false;
  bool have_healthy_ = false;
  ImuSample last_healthy_;
  PlantFaultCounters counters_;
};

}  // namespace adrc::plant
