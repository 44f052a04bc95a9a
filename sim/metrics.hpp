// Run metrics, the figures the paper's claims are checked against (docs/results.md):
//   max |Gamma_i| / Gamma_bar_i (over the whole run, and after the settling time);
//   after the settling time: RMS and max of |q~_v,i| and |w_e,i|, of the norms |q~_v| and |w_e|,
//   and of the disturbance-estimation error |xi_hat_i - xi_i|, with max |xi_i| for scale;
//   the same figures over the whole run (`whole_run`), for criteria with `over: run`.
// A small accumulator fed one sample at a time, so that the HIL processes can feed it from their
// own logs. A non-finite sample makes the affected figures NaN (a diverged run is not hidden).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace adrc::sim {

using Vec3 = Eigen::Vector3d;

struct MetricsSample {
  double t_s = 0.0;
  Vec3 gamma_B_Nm = Vec3::Zero();   // the control torque Gamma (law output, eq 10)
  Vec3 q_DB_v = Vec3::Zero();       // q~_v, vector part of the attitude error (eq 3)
  Vec3 w_e_B_rad_s = Vec3::Zero();  // w_e (eq 5)
  Vec3 xi_B_Nm = Vec3::Zero();      // the true lumped disturbance (eq 7)
  Vec3 xi_hat_B_Nm = Vec3::Zero();  // the ESO's estimate J eta1 (eq 8)
};

// Max and RMS per axis, and of the Euclidean norm.
struct AxisFigures {
  Vec3 max_abs = Vec3::Zero();
  Vec3 rms = Vec3::Zero();
  double norm_max = 0.0;
  double norm_rms = 0.0;
};

// The error figures over one window of samples (after the settling time, or the whole run).
struct WindowFigures {
  AxisFigures q_err_v;                         // |q~_v|  [1]
  AxisFigures w_e_rad_s;                       // |w_e|   [rad/s]
  AxisFigures xi_err_Nm;                       // |xi_hat - xi| [N m]
  Vec3 xi_max_Nm = Vec3::Zero();               // max |xi_i| [N m]
  Vec3 xi_err_max_over_xi_max = Vec3::Zero();  // xi_err max / xi max, per axis
};

struct Metrics {
  Vec3 gamma_bar_Nm = Vec3::Zero();
  double settle_time_s = 0.0;
  std::uint64_t samples = 0;               // all samples fed
  std::uint64_t samples_after_settle = 0;  // t >= settle_time_s
  Vec3 gamma_over_bar_max = Vec3::Zero();  // max |Gamma_i| / Gamma_bar_i, whole run
  // After the settling time:
  Vec3 gamma_over_bar_max_settled = Vec3::Zero();
  AxisFigures q_err_v;                         // |q~_v|  [1]
  AxisFigures w_e_rad_s;                       // |w_e|   [rad/s]
  AxisFigures xi_err_Nm;                       // |xi_hat - xi| [N m]
  Vec3 xi_max_Nm = Vec3::Zero();               // max |xi_i| [N m]
  Vec3 xi_err_max_over_xi_max = Vec3::Zero();  // xi_err max / xi max, per axis
  WindowFigures whole_run;                     // the same over every sample
};

class MetricsAccumulator {
 public:
  // gamma_bar_Nm > 0 and finite, settle_time_s >= 0 and finite; throws std::invalid_argument
  // otherwise. Not RT-safe.
  MetricsAccumulator(const Vec3& gamma_bar_Nm, double settle_time_s);

  // One sample. RT-safe (noexcept, no allocation).
  void add(const MetricsSample& s) noexcept;

  // The figures so far. RT-safe.
  Metrics result() const noexcept;

 private:
  struct Axis {
    Vec3 max_abs = Vec3::Zero();
    Vec3 sum_sq = Vec3::Zero();
    double norm_max = 0.0;
    void add(const Vec3& v) noexcept;
    AxisFigures figures(std::uint64_t n) const noexcept;
  };
  Vec3 gamma_bar_Nm_;
  double settle_time_s_;
  std::uint64_t samples_ = 0;
  std::uint64_t settled_ = 0;
  Vec3 gamma_ratio_max_ = Vec3::Zero();
  Vec3 gamma_ratio_max_settled_ = Vec3::Zero();
  struct Window {
    Axis q_err_v;
    Axis w_e;
    Axis xi_err;
    Vec3 xi_max = Vec3::Zero();
    void add(const MetricsSample& s) noexcept;
    WindowFigures figures(std::uint64_t n) const noexcept;
  };
  Window settled_window_;
  Window run_window_;
};

// The metrics as JSON, keys in a fixed order (numbers in SI, NaN as null). Not RT-safe.
nlohmann::ordered_json metrics_json(const Metrics& m);

// A few lines for a terminal: the paper's figures, per axis. Not RT-safe.
std::string metrics_summary(const Metrics& m);

}  // namespace adrc::sim
