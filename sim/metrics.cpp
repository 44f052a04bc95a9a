#include "sim/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "control/param_checks.hpp"

namespace adrc::sim {

namespace {

// m = max(m, v), but a NaN, once seen, stays.
void keep_max(double& m, double v) noexcept {
  if (std::isnan(m)) return;
  if (!(v <= m)) m = v;
}

void keep_max(Vec3& m, const Vec3& v) noexcept {
  for (int i = 0; i < 3; ++i) keep_max(m(i), v(i));
}

nlohmann::ordered_json vec(const Vec3& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) a.push_back(v(i));  // NaN is written as null
  return a;
}

nlohmann::ordered_json figures(const AxisFigures& f) {
  nlohmann::ordered_json j;
  j["max"] = vec(f.max_abs);
  j["rms"] = vec(f.rms);
  j["norm_max"] = f.norm_max;
  j["norm_rms"] = f.norm_rms;
  return j;
}

}  // namespace

void MetricsAccumulator::Axis::add(const Vec3& v) noexcept {
  keep_max(max_abs, v.cwiseAbs());
  sum_sq += v.cwiseAbs2();
  keep_max(norm_max, v.norm());
}

AxisFigures MetricsAccumulator::Axis::figures(std::uint64_t n) const noexcept {
  AxisFigures f;
  if (n == 0) return f;
  const double inv = 1.0 / static_cast<double>(n);
  f.max_abs = max_abs;
  f.rms = (sum_sq * inv).cwiseSqrt();
  f.norm_max = norm_max;
  f.norm_rms = std::sqrt(sum_sq.sum() * inv);
  return f;
}

void MetricsAccumulator::Window::add(const MetricsSample& s) noexcept {
  q_err_v.add(s.q_DB_v);
  w_e.add(s.w_e_B_rad_s);
  xi_err.add(s.xi_hat_B_Nm - s.xi_B_Nm);
  keep_max(xi_max, s.xi_B_Nm.cwiseAbs());
}

WindowFigures MetricsAccumulator::Window::figures(std::uint64_t n) const noexcept {
  WindowFigures f;
  f.q_err_v = q_err_v.figures(n);
  f.w_e_rad_s = w_e.figures(n);
  f.xi_err_Nm = xi_err.figures(n);
  f.xi_max_Nm = xi_max;
  f.xi_err_max_over_xi_max = f.xi_err_Nm.max_abs.cwiseQuotient(xi_max);
  return f;
}

MetricsAccumulator::MetricsAccumulator(const Vec3& gamma_bar_Nm, double settle_time_s)
    : gamma_bar_Nm_(gamma_bar_Nm), settle_time_s_(settle_time_s) {
  control::throw_if("MetricsAccumulator", control::check_positive("gamma_bar_Nm", gamma_bar_Nm));
  control::throw_if("MetricsAccumulator",
                    control::check_non_negative("settle_time_s", settle_time_s));
}

void MetricsAccumulator::add(const MetricsSample& s) noexcept {
  ++samples_;
  const Vec3 ratio = s.gamma_B_Nm.cwiseAbs().cwiseQuotient(gamma_bar_Nm_);
  keep_max(gamma_ratio_max_, ratio);
  run_window_.add(s);
  if (!(s.t_s >= settle_time_s_)) return;
  ++settled_;
  keep_max(gamma_ratio_max_settled_, ratio);
  settled_window_.add(s);
}

Metrics MetricsAccumulator::result() const noexcept {
  Metrics m;
  m.gamma_bar_Nm = gamma_bar_Nm_;
  m.settle_time_s = settle_time_s_;
  m.samples = samples_;
  m.samples_after_settle = settled_;
  m.gamma_over_bar_max = gamma_ratio_max_;
  m.gamma_over_bar_max_settled = gamma_ratio_max_settled_;
  const WindowFigures settled = settled_window_.figures(settled_);
  m.q_err_v = settled.q_err_v;
  m.w_e_rad_s = settled.w_e_rad_s;
  m.xi_err_Nm = settled.xi_err_Nm;
  m.xi_max_Nm = settled.xi_max_Nm;
  m.xi_err_max_over_xi_max = settled.xi_err_max_over_xi_max;
  m.whole_run = run_window_.figures(samples_);
  return m;
}

nlohmann::ordered_json metrics_json(const Metrics& m) {
  nlohmann::ordered_json j;
  j["samples"] = m.samples;
  j["settle_time_s"] = m.settle_time_s;
  j["samples_after_settle"] = m.samples_after_settle;
  j["gamma_bar_Nm"] = vec(m.gamma_bar_Nm);
  j["gamma_over_bar_max"] = vec(m.gamma_over_bar_max);
  j["gamma_over_bar_max_settled"] = vec(m.gamma_over_bar_max_settled);
  j["q_err_v"] = figures(m.q_err_v);
  j["w_e_rad_s"] = figures(m.w_e_rad_s);
  j["xi_err_Nm"] = figures(m.xi_err_Nm);
  j["xi_max_Nm"] = vec(m.xi_max_Nm);
  j["xi_err_max_over_xi_max"] = vec(m.xi_err_max_over_xi_max);
  nlohmann::ordered_json w;
  w["q_err_v"] = figures(m.whole_run.q_err_v);
  w["w_e_rad_s"] = figures(m.whole_run.w_e_rad_s);
  w["xi_err_Nm"] = figures(m.whole_run.xi_err_Nm);
  w["xi_max_Nm"] = vec(m.whole_run.xi_max_Nm);
  w["xi_err_max_over_xi_max"] = vec(m.whole_run.xi_err_max_over_xi_max);
  j["whole_run"] = w;
  return j;
}

std::string metrics_summary(const Metrics& m) {
  std::string out;
  char line[256];
  const auto row = [&](const char* what, const Vec3& v, const char* unit) {
    std::snprintf(line, sizeof line, "  %-34s %11.4g %11.4g %11.4g  %s\n", what, v.x(), v.y(),
                  v.z(), unit);
    out += line;
  };
  std::snprintf(line, sizeof line, "metrics after t >= %g s (%llu of %llu samples)%28s\n",
                m.settle_time_s, static_cast<unsigned long long>(m.samples_after_settle),
                static_cast<unsigned long long>(m.samples), "x / y / z");
  out += line;
  row("max |Gamma| / Gamma_bar (whole run)", m.gamma_over_bar_max, "");
  row("max |q~_v|", m.q_err_v.max_abs, "");
  row("RMS |q~_v|", m.q_err_v.rms, "");
  row("max |w_e|", m.w_e_rad_s.max_abs, "rad/s");
  row("RMS |w_e|", m.w_e_rad_s.rms, "rad/s");
  row("max |xi_hat - xi|", m.xi_err_Nm.max_abs, "N m");
  row("RMS |xi_hat - xi|", m.xi_err_Nm.rms, "N m");
  row("max |xi|", m.xi_max_Nm, "N m");
  row("max |xi_hat - xi| / max |xi|", m.xi_err_max_over_xi_max, "");
  return out;
}

}  // namespace adrc::sim
