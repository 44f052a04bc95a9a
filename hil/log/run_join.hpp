// A HIL run's two logs joined into the offline simulator's log format (sim/log_row.hpp), so that
// its metrics are computed by sim's code and the log compares column by column with hil-sim's.
//
// Each controller record of a sample the law ran on (event sample, verdict ok, armed) is matched
// with the plant record of the step that sent that sample: same counter (modulo 2^8 classic,
// 2^32 CAN FD) and the nearest send time in CLOCK_MONOTONIC (both processes on one host) to the
// sample's kernel receive time, at most `max_skew_ns` away (which must stay below half the time
// the 8-bit counter takes to wrap: 128 samples). The joined row takes
//   t, q_WD, q_DB, w_d_D, w_e_B, gamma (law output), xi_hat, esc_raw, status  from the controller,
//   q_WB, w_WB_B, gamma_act, tau_ext                                           from the plant,
//   xi, eq (7), from the plant's truth (q_WB, w, dw/dt) and the controller's reference (q_WD,
//   w_d, dw_d) and the torque its ESO was fed (hil/node/lumped.hpp): what the ESO had to estimate,
//   transport delay included.
// Not RT-safe (tool code).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hil/node/records.hpp"
#include "sim/log_row.hpp"
#include "sim/metrics.hpp"
#include "sim/scenario.hpp"

namespace adrc::hil {

struct JoinOptions {
  unsigned counter_bits = 8;              // 8 classic, 32 CAN FD
  std::int64_t max_skew_ns = 50'000'000;  // largest |plant send - controller receive|
};

struct JoinedRun {
  std::vector<sim::LogRow> rows;
  std::uint64_t controller_records = 0;
  std::uint64_t used_samples = 0;  // records the law ran on
  std::uint64_t unmatched = 0;     // ... with no plant step within the skew
  std::uint64_t plant_records = 0;
};

JoinedRun join_logs(const std::vector<ControllerRecord>& controller,
                    const std::vector<PlantRecord>& plant, const control::Mat3& J_nominal,
                    const JoinOptions& options = {});

struct RunFiles {
  sim::Metrics metrics;
  JoinedRun join;
};

// Reads DIR/controller.csv and DIR/plant.csv, joins them, writes DIR/log.csv (sim's format) and
// DIR/metrics.json (sim::run_json of the scenario, plus a "hil" part with the join's counts and
// `extra`). Throws std::runtime_error / std::invalid_argument naming the file on failure.
RunFiles join_run_dir(const std::string& dir, const sim::ScenarioConfig& scenario, bool fd,
                      const nlohmann::ordered_json& extra = {});

}  // namespace adrc::hil
