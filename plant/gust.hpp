// A band-limited random gust torque: per axis, white Gaussian noise held over sample_period_s
// (zero-order hold, drawn by a counter-based generator from the seed) drives a second-order
// Butterworth low-pass with cut-off f_c:
//   d2y/dt2 + 2 zeta w_c dy/dt + w_c^2 y = w_c^2 (mean + sigma_u n_k),   zeta = 1/sqrt(2)
// The gust torque is y (6 own states: y and dy/dt per axis). sigma_u is computed at
// construction from the exact discretisation of the filter so that the stationary standard
// deviation of y at the sample instants equals std_Nm; the filter starts in its stationary
// distribution (drawn from the seed too), so the gust is stationary from t = 0.
// Same seed, same bytes: the noise of sample k is a pure function of (seed, axis, k).
#pragma once

#include <cstdint>
#include <string>

#include "plant/disturbance.hpp"

namespace adrc::plant {

struct GustConfig {
  Vec3 std_Nm = Vec3::Zero();     // stationary standard deviation per body axis [N m]
  Vec3 mean_Nm = Vec3::Zero();    // mean torque per body axis [N m]
  double cutoff_hz = 2.0;         // filter cut-off f_c [Hz], at most 0.1 / sample_period_s
  double sample_period_s = 1e-3;  // noise hold period [s]
  std::uint64_t seed = 1;
};

class GustTorque final : public Disturbance {
 public:
  static constexpr int kStates = 6;
  static constexpr double kZeta = 0.70710678118654752;

  GustTorque(const GustConfig& config, const std::string& field);
  std::string_view name() const noexcept override { return "gust"; }
  int num_states() const noexcept override { return kStates; }
  void initial_state(std::span<double> x) const noexcept override;
  void torque(const DisturbanceContext& ctx, std::span<const double> x, Vec3& torque_B_Nm,
              Mat3& added_inertia_B_kgm2) const noexcept override;
  void state_derivative(const DisturbanceContext& ctx, const Vec3& dw_WB_B,
                        std::span<const double> x, std::span<double> dx) const noexcept override;
  double next_event_s(double t_s) const noexcept override;
  double time_scale_s() const noexcept override { return 1.0 / w_c_rad_s_; }
  bool uses_attitude() const noexcept override { return false; }
  bool has_added_inertia() const noexcept override { return false; }

  // The held filter input of axis a (0..2) over sample k [N m]. RT-safe.
  double input_Nm(int axis, std::int64_t k) const noexcept;
  // Standard deviation of the white input that gives std_Nm at the output [N m].
  const Vec3& input_std_Nm() const noexcept { return input_std_Nm_; }

 private:
  GustConfig config_;
  double w_c_rad_s_ = 0.0;
  Vec3 input_std_Nm_ = Vec3::Zero();
  Eigen::Matrix2d stationary_chol_ = Eigen::Matrix2d::Zero();  // of the per-unit-input covariance
};

}  // namespace adrc::plant
