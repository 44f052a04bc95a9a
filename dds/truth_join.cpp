#include "dds/truth_join.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::dds {

void JoinOptions::validate() const {
  if (tolerance_ns < 0) {
    throw ConfigError({"JoinOptions", "tolerance", -1, value_text(std::int64_t{tolerance_ns}),
                       ">= 0", "ns"});
  }
  if (hold_ns < 0) {
    throw ConfigError({"JoinOptions", "hold", -1, value_text(std::int64_t{hold_ns}), ">= 0", "ns"});
  }
  if (max_truth < 2) {
    throw ConfigError({"JoinOptions", "max_truth", -1,
                       value_text(static_cast<std::int64_t>(max_truth)), ">= 2", ""});
  }
  if (max_pending < 1) {
    throw ConfigError({"JoinOptions", "max_pending", -1,
                       value_text(static_cast<std::int64_t>(max_pending)), ">= 1", ""});
  }
}

TruthJoiner::TruthJoiner(const JoinOptions& options) : options_(options) {
  options_.validate();
}

void TruthJoiner::add_truth(const PlantTruth& truth) {
  std::deque<PlantTruth>& d = truth_[truth.vehicle_id];
  // Time went back: the plant restarted (or another plant took over); start again.
  if (!d.empty() && truth.stamp_ns < d.back().stamp_ns) d.clear();
  d.push_back(truth);
  if (d.size() > options_.max_truth) d.pop_front();
}

void TruthJoiner::add_telemetry(const Telemetry& sample, std::int64_t rx_ns,
                                std::int64_t latency_ns) {
  pending_.push_back(PendingTelemetry{sample, rx_ns, latency_ns});
}

bool TruthJoiner::ready(const PendingTelemetry& p, std::int64_t now_ns) const noexcept {
  if (pending_.size() > options_.max_pending) return true;
  if (now_ns - p.rx_ns >= options_.hold_ns) return true;
  const auto it = truth_.find(p.sample.vehicle_id);
  return it != truth_.end() && !it->second.empty() &&
         it->second.back().stamp_ns >= p.sample.stamp_ns;
}

const PlantTruth* TruthJoiner::nearest(const Telemetry& sample) const noexcept {
  const auto it = truth_.find(sample.vehicle_id);
  if (it == truth_.end() || it->second.empty()) return nullptr;
  const std::deque<PlantTruth>& d = it->second;
  const std::int64_t s = sample.stamp_ns;
  auto after = std::lower_bound(d.begin(), d.end(), s,
                                [](const PlantTruth& t, std::int64_t v) { return t.stamp_ns < v; });
  const PlantTruth* best = nullptr;
  std::int64_t best_dt = 0;
  auto consider = [&](const PlantTruth& t) {
    const std::int64_t dt = t.stamp_ns > s ? t.stamp_ns - s : s - t.stamp_ns;
    if (best == nullptr || dt < best_dt) {
      best = &t;
      best_dt = dt;
    }
  };
  if (after != d.end()) consider(*after);
  if (after != d.begin()) consider(*std::prev(after));
  return best != nullptr && best_dt <= options_.tolerance_ns ? best : nullptr;
}

}  // namespace adrc::dds
