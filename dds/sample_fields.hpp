// Field-by-field access to Telemetry, PlantTruth and EscStatus samples, in IDL order, and CSV rows built
// from it: the single list of fields that hil-telemetry's CSV header, rows and tests share.
//
// visit_fields(sample, visitor) calls visitor(name, value) for every field; arrays come as
// `const T (&)[N]`, enums as their name (const char*). CSV columns: scalars by name, array
// elements as name_0..name_{N-1}, enums by name ("NONE"), booleans 0/1, doubles in the
// shortest form that reads back exactly. Not RT-safe (the CSV helpers build strings).
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>

#include "dds/names.hpp"
#include "dds/topics.hpp"

namespace adrc::dds {

// The leading fields that Telemetry and PlantTruth share.
template <class Sample, class V>
void visit_common_fields(const Sample& t, V& v) {
  v("vehicle_id", t.vehicle_id);
  v("sample_seq", t.sample_seq);
  v("step_index", t.step_index);
  v("stamp_ns", t.stamp_ns);
  v("t_s", t.t_s);
  v("q_WB", t.q_WB);
}

template <class V>
void visit_fields(const Telemetry& t, V& v) {
  visit_common_fields(t, v);
  v("q_WD", t.q_WD);
  v("q_DB", t.q_DB);
  v("w_WB_B_rad_s", t.w_WB_B_rad_s);
  v("w_d_D_rad_s", t.w_d_D_rad_s);
  v("w_e_B_rad_s", t.w_e_B_rad_s);
  v("w_e_hat_B_rad_s", t.w_e_hat_B_rad_s);
  v("xi_hat_B_Nm", t.xi_hat_B_Nm);
  v("eta2_B_rad_s3", t.eta2_B_rad_s3);
  v("torque_cmd_B_Nm", t.torque_cmd_B_Nm);
  v("torque_applied_B_Nm", t.torque_applied_B_Nm);
  v("thrust_N", t.thrust_N);
  v("motor_thrust_N", t.motor_thrust_N);
  v("motor_u", t.motor_u);
  v("esc_raw", t.esc_raw);
  v("period_ns", t.timing.period_ns);
  v("last_period_ns", t.timing.last_period_ns);
  v("wake_latency_ns", t.timing.wake_latency_ns);
  v("wake_latency_max_ns", t.timing.wake_latency_max_ns);
  v("exec_ns", t.timing.exec_ns);
  v("exec_max_ns", t.timing.exec_max_ns);
  v("overruns", t.timing.overruns);
  v("armed", t.armed);
  v("failsafe", failsafe_name(t.failsafe));
}

template <class V>
void visit_fields(const PlantTruth& t, V& v) {
  visit_common_fields(t, v);
  v("w_WB_B_rad_s", t.w_WB_B_rad_s);
  v("xi_B_Nm", t.xi_B_Nm);
  v("torque_ext_B_Nm", t.torque_ext_B_Nm);
  v("torque_applied_B_Nm", t.torque_applied_B_Nm);
  v("motor_speed_rad_s", t.motor_speed_rad_s);
}

template <class V>
void visit_fields(const EscStatus& e, V& v) {
  v("vehicle_id", e.vehicle_id);
  v("esc_index", e.esc_index);
  v("seq", e.seq);
  v("stamp_ns", e.stamp_ns);
  v("interval_ns", e.interval_ns);
  v("node_id", e.node_id);
  v("voltage_V", e.voltage_V);
  v("current_A", e.current_A);
  v("temperature_K", e.temperature_K);
  v("rpm", e.rpm);
  v("power_rating_pct", e.power_rating_pct);
  v("error_count", e.error_count);
  v("armed", e.armed);
}

namespace detail {

inline void append_number(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  out.append(buf, r.ptr);
}

template <class I>
requires std::is_integral_v<I>
void append_number(std::string& out, I x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);
  out.append(buf, r.ptr);
}

inline void append_number(std::string& out, float x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), x);  // the shortest that reads back
  out.append(buf, r.ptr);
}

inline void append_number(std::string& out, bool x) {
  out.push_back(x ? '1' : '0');
}

class CsvHeader {
 public:
  CsvHeader(std::string& out, std::string_view prefix) : out_(out), prefix_(prefix) {}
  template <class T>
  void operator()(const char* name, const T&) {
    cell(name, -1);
  }
  template <class T, std::size_t N>
  void operator()(const char* name, const T (&)[N]) {
    for (std::size_t i = 0; i < N; ++i) cell(name, static_cast<int>(i));
  }
  std::size_t columns() const noexcept { return columns_; }

 private:
  void cell(const char* name, int index) {
    if (columns_++ > 0) out_.push_back(',');
    out_.append(prefix_).append(name);
    if (index >= 0) out_.append("_").append(std::to_string(index));
  }
  std::string& out_;
  std::string_view prefix_;
  std::size_t columns_ = 0;
};

class CsvRow {
 public:
  explicit CsvRow(std::string& out) : out_(out) {}
  void operator()(const char*, const char* text) {
    sep();
    out_.append(text);
  }
  template <class T>
  void operator()(const char*, const T& x) {
    sep();
    append_number(out_, x);
  }
  template <class T, std::size_t N>
  void operator()(const char*, const T (&a)[N]) {
    for (std::size_t i = 0; i < N; ++i) {
      sep();
      append_number(out_, a[i]);
    }
  }

 private:
  void sep() {
    if (first_) {
      first_ = false;
    } else {
      out_.push_back(',');
    }
  }
  std::string& out_;
  bool first_ = true;
};

}  // namespace detail

// Column names of T, comma-separated, each prefixed with `prefix` (e.g. "truth_").
template <class T>
std::string csv_header(std::string_view prefix = {}) {
  std::string out;
  detail::CsvHeader h(out, prefix);
  visit_fields(T{}, h);
  return out;
}

template <class T>
std::size_t csv_columns() {
  std::string out;
  detail::CsvHeader h(out, {});
  visit_fields(T{}, h);
  return h.columns();
}

// Appends the cells of `sample`, comma-separated (no leading or trailing comma).
template <class T>
void append_csv_row(std::string& out, const T& sample) {
  detail::CsvRow row(out);
  visit_fields(sample, row);
}

// Appends as many empty cells as T has columns (columns - 1 commas).
template <class T>
void append_csv_empty(std::string& out) {
  out.append(csv_columns<T>() - 1, ',');
}

}  // namespace adrc::dds
