// The bus-only metrics of a run on a CAN bus (metrics.json "bus_metrics"), taken from the two
// programs' summaries (hil/summary.hpp: controller-summary.json, plant-summary.json):
//   failsafes        controller failsafe.failsafes
//   lost_samples     controller imu.lost
//   rejected_frames  bus.rejected_frames of both
//   rt_allocations   allocations.count of both (null unless both were counted)
//   overruns         timing.overruns of both
//   records_dropped  node.records_dropped of both
//   response_p99_s, response_max_s   controller timing.response p99 / max
//   wake_p99_s       controller timing.wake_latency p99
// A figure a summary lacks is null, which a criterion on it fails ("not recorded"). The names are
// those of sim's metric catalogue (sim/criteria.hpp, source `bus`). Not RT-safe.
#pragma once

#include <nlohmann/json.hpp>

namespace adrc::verdict {

nlohmann::ordered_json bus_metrics(const nlohmann::ordered_json& controller_summary,
                                   const nlohmann::ordered_json& plant_summary);

}  // namespace adrc::verdict
