#include "hil/log/run_join.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

#include "hil/node/controller_node.hpp"
#include "hil/log/csv.hpp"
#include "hil/node/lumped.hpp"
#include "sim/simulation.hpp"

namespace adrc::hil {

namespace {

template <std::size_t N>
Eigen::Matrix<double, static_cast<int>(N), 1> eig(const std::array<double, N>& a) {
  Eigen::Matrix<double, static_cast<int>(N), 1> v;
  for (std::size_t i = 0; i < N; ++i) v(static_cast<Eigen::Index>(i)) = a[i];
  return v;
}

}  // namespace

JoinedRun join_logs(const std::vector<ControllerRecord>& controller,
                    const std::vector<PlantRecord>& plant, const control::Mat3& J_nominal,
                    const JoinOptions& options) {
  JoinedRun out;
  out.controller_records = controller.size();
  out.plant_records = plant.size();
  const std::uint64_t mask =
      options.counter_bits >= 32 ? 0xFFFFFFFFull : (1ull << options.counter_bits) - 1;
  // Plant steps that sent a sample, by wire counter, in time order.
  std::map<std::uint64_t, std::vector<const PlantRecord*>> by_counter;
  for (const PlantRecord& p : plant) {
    if (p.imu_sent) by_counter[p.imu_index & mask].push_back(&p);
  }
  out.rows.reserve(controller.size());
  for (const ControllerRecord& c : controller) {
    if (c.event != static_cast<std::uint8_t>(ControllerEvent::sample) ||
        c.verdict != static_cast<std::uint8_t>(SampleVerdict::ok) || !c.armed) {
      continue;
    }
    ++out.used_samples;
    const auto it = by_counter.find(c.sample_counter & mask);
    const PlantRecord* best = nullptr;
    if (it != by_counter.end()) {
      // The nearest step in time: the first at or after rx, or the one before it.
      const auto& v = it->second;
      auto pos =
          std::lower_bound(v.begin(), v.end(), c.rx_ns,
                           [](const PlantRecord* p, std::int64_t t) { return p->imu_sent_ns < t; });
      std::int64_t best_skew = options.max_skew_ns + 1;
      for (auto cand : {pos, pos == v.begin() ? v.end() : pos - 1}) {
        if (cand == v.end()) continue;
        const std::int64_t skew = std::abs((*cand)->imu_sent_ns - c.rx_ns);
        if (skew < best_skew) {
          best_skew = skew;
          best = *cand;
        }
      }
      if (best_skew > options.max_skew_ns) best = nullptr;
    }
    if (best == nullptr) {
      ++out.unmatched;
      continue;
    }
    sim::LogRow r;
    r.t_s = c.t_s;
    r.q_WB = eig(best->q_WB);
    r.q_WD = eig(c.q_WD);
    r.q_DB = eig(c.q_DB);
    r.w_WB_B = eig(best->w_WB_B);
    r.w_d_D = eig(c.w_d_D);
    r.w_e_B = eig(c.w_e_B);
    r.gamma_B_Nm = eig(c.torque_cmd_B);
    r.gamma_act_B_Nm = eig(best->torque_actuator_B);
    r.tau_ext_B_Nm = eig(best->torque_external_B);
    r.xi_B_Nm =
        lumped_disturbance_Nm(eig(best->q_WB), eig(best->w_WB_B), eig(best->dw_WB_B), eig(c.q_WD),
                              eig(c.w_d_D), eig(c.dw_d_D), J_nominal, eig(c.torque_applied_B));
    r.xi_hat_B_Nm = eig(c.xi_hat_B);
    for (std::size_t i = 0; i < 4; ++i) r.esc_raw[i] = c.esc_raw_sent[i];
    r.status = c.step_status;
    out.rows.push_back(r);
  }
  return out;
}

RunFiles join_run_dir(const std::string& dir, const sim::ScenarioConfig& scenario, bool fd,
                      const nlohmann::ordered_json& extra) {
  const std::vector<ControllerRecord> controller =
      read_records<ControllerRecord>(CsvTable::read(dir + "/controller.csv"));
  const std::vector<PlantRecord> plant =
      read_records<PlantRecord>(CsvTable::read(dir + "/plant.csv"));
  JoinOptions options;
  options.counter_bits = fd ? 32 : 8;
  // Well below half the 8-bit counter's wrap time (it wraps no faster than 256 periods).
  options.max_skew_ns =
      fd ? 10'000'000'000
         : static_cast<std::int64_t>(0.4 * 256 * scenario.control_period_s() * 1e9);
  RunFiles out;
  out.join = join_logs(controller, plant, scenario.controller.inertia_kg_m2.asDiagonal(), options);
  sim::MetricsAccumulator acc = sim::make_metrics(scenario);
  sim::CsvLogWriter log(dir + "/log.csv");
  for (const sim::LogRow& r : out.join.rows) {
    acc.add(sim::metrics_sample(r));
    log.write(r);
  }
  log.close();
  out.metrics = acc.result();
  nlohmann::ordered_json j = sim::run_json(scenario, out.metrics);
  nlohmann::ordered_json h = extra.is_object() ? extra : nlohmann::ordered_json::object();
  h["controller_records"] = out.join.controller_records;
  h["plant_records"] = out.join.plant_records;
  h["samples_used"] = out.join.used_samples;
  h["samples_unmatched"] = out.join.unmatched;
  h["rows"] = out.join.rows.size();
  j["hil"] = h;
  std::ofstream f(dir + "/metrics.json", std::ios::binary | std::ios::trunc);
  f << j.dump(2) << "\n";
  f.close();
  if (!f) throw std::runtime_error(dir + "/metrics.json: write failed");
  return out;
}

}  // namespace adrc::hil
