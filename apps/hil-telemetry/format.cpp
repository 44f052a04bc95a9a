#include "format.hpp"

#include <cstdio>

#include "control/quaternion.hpp"
#include "dds/names.hpp"

namespace adrc::tools {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

template <std::size_t N>
std::string vec(const double (&v)[N], double scale = 1.0, const char* fmt = "%.3f") {
  std::string out = "(";
  char buf[32];
  for (std::size_t i = 0; i < N; ++i) {
    std::snprintf(buf, sizeof(buf), fmt, v[i] * scale);
    if (i > 0) out += ",";
    out += buf;
  }
  return out + ")";
}

std::string rpy_deg(const double (&q)[4]) {
  const control::Vec3 rpy = control::quat_to_euler_rpy(control::Quat(q[0], q[1], q[2], q[3]));
  const double v[3] = {rpy.x(), rpy.y(), rpy.z()};
  return vec(v, kDeg, "%.1f");
}

std::string printf_string(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

}  // namespace

std::string format_sample(const dds::Telemetry& t) {
  return printf_string("Telemetry v%u #%llu t=%.3fs", t.vehicle_id,
                       static_cast<unsigned long long>(t.sample_seq), t.t_s) +
         " rpy=" + rpy_deg(t.q_WB) + "deg rpy_d=" + rpy_deg(t.q_WD) + "deg q~=" + vec(t.q_DB) +
         " w=" + vec(t.w_WB_B_rad_s) + " w_d=" + vec(t.w_d_D_rad_s) + " w_e=" + vec(t.w_e_B_rad_s) +
         "rad/s Gamma=" + vec(t.torque_cmd_B_Nm, 1e3, "%.2f") +
         "mNm xi_hat=" + vec(t.xi_hat_B_Nm, 1e3, "%.2f") + "mNm u=" + vec(t.motor_u, 1.0, "%.2f") +
         printf_string(" wake=%ld/%ldus exec=%lu/%luus overruns=%llu %s failsafe=%s",
                       static_cast<long>(t.timing.wake_latency_ns / 1000),
                       static_cast<long>(t.timing.wake_latency_max_ns / 1000),
                       static_cast<unsigned long>(t.timing.exec_ns / 1000),
                       static_cast<unsigned long>(t.timing.exec_max_ns / 1000),
                       static_cast<unsigned long long>(t.timing.overruns),
                       t.armed ? "ARMED" : "disarmed", dds::failsafe_name(t.failsafe));
}

std::string format_sample(const dds::PlantTruth& t) {
  return printf_string("PlantTruth v%u #%llu t=%.3fs", t.vehicle_id,
                       static_cast<unsigned long long>(t.sample_seq), t.t_s) +
         " rpy=" + rpy_deg(t.q_WB) + "deg w=" + vec(t.w_WB_B_rad_s) +
         "rad/s xi=" + vec(t.xi_B_Nm, 1e3, "%.2f") +
         "mNm ext=" + vec(t.torque_ext_B_Nm, 1e3, "%.2f") +
         "mNm applied=" + vec(t.torque_applied_B_Nm, 1e3, "%.2f") +
         "mNm motors=" + vec(t.motor_speed_rad_s, 1.0, "%.0f") + "rad/s";
}

std::string format_sample(const dds::BenchStatus& s) {
  std::string out = printf_string(
      "BenchStatus v%u %s #%llu up=%.1fs %s failsafe=%s health=%s steps=%llu overruns=%llu "
      "can_dropped=%llu can_rejected=%llu telemetry_dropped=%llu references=%lu accepted/%lu "
      "rejected",
      s.vehicle_id, dds::node_name(s.node), static_cast<unsigned long long>(s.seq), s.uptime_s,
      s.armed ? "ARMED" : "disarmed", dds::failsafe_name(s.failsafe), dds::health_name(s.health),
      static_cast<unsigned long long>(s.steps), static_cast<unsigned long long>(s.overruns),
      static_cast<unsigned long long>(s.can_rx_dropped),
      static_cast<unsigned long long>(s.can_rejected_frames),
      static_cast<unsigned long long>(s.telemetry_dropped),
      static_cast<unsigned long>(s.references_accepted),
      static_cast<unsigned long>(s.references_rejected));
  if (s.node == adrc_msg_NODE_CONTROLLER) {
    out += printf_string(" esc_statuses=%llu esc_silences=%llu",
                         static_cast<unsigned long long>(s.esc_statuses),
                         static_cast<unsigned long long>(s.esc_silences));
    if (s.esc_silent_mask != 0) {
      out += " ESC_SILENT=";
      bool first = true;
      for (unsigned i = 0; i < 32; ++i) {
        if ((s.esc_silent_mask & (1u << i)) == 0) continue;
        out += (first ? "" : ",") + std::to_string(i);
        first = false;
      }
    }
  }
  if (s.last_reject_reason != adrc_msg_REJECT_NONE) {
    out += std::string(" last_reject=") + dds::reject_reason_name(s.last_reject_reason) + " \"" +
           s.last_reject_text + "\"";
  }
  return out;
}

std::string format_sample(const dds::AttitudeReference& r) {
  std::string out =
      printf_string("AttitudeReference v%u #%lu from '%s' mode=%s", r.vehicle_id,
                    static_cast<unsigned long>(r.seq), r.sender, dds::mode_name(r.mode));
  switch (r.mode) {
    case adrc_msg_REF_ATTITUDE:
      out += " q=" + vec(r.q_WD_target, 1.0, "%.4f") + " rpy=" + rpy_deg(r.q_WD_target) +
             printf_string("deg slew=%.1fdeg/s accel=%.1fdeg/s^2", r.slew_rate_rad_s * kDeg,
                           r.slew_accel_rad_s2 * kDeg);
      break;
    case adrc_msg_REF_RATE_PROFILE:
      out += " amplitude=" + vec(r.amplitude_rad_s) + "rad/s omega=" + vec(r.omega_rad_s) +
             "rad/s phase=" + vec(r.phase_rad) + "rad offset=" + vec(r.offset_rad_s) + "rad/s";
      break;
    default:
      break;
  }
  return out;
}

std::string format_sample(const dds::EscStatus& e) {
  return printf_string(
      "EscStatus v%u ESC %u (node %u) #%llu %.2fV %.2fA %.1fK rpm=%ld power=%u%% errors=%lu "
      "interval=%.1fms %s",
      e.vehicle_id, e.esc_index, e.node_id, static_cast<unsigned long long>(e.seq),
      static_cast<double>(e.voltage_V), static_cast<double>(e.current_A),
      static_cast<double>(e.temperature_K), static_cast<long>(e.rpm), e.power_rating_pct,
      static_cast<unsigned long>(e.error_count), static_cast<double>(e.interval_ns) * 1e-6,
      e.armed ? "ARMED" : "disarmed");
}

}  // namespace adrc::tools
