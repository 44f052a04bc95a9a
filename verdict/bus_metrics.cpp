#include "verdict/bus_metrics.hpp"

#include <optional>
#include <string>

namespace adrc::verdict {

namespace {

using Json = nlohmann::ordered_json;

std::optional<double> number(const Json& root, const char* a, const char* b,
                             const char* c = nullptr) {
  const Json* n = &root;
  for (const char* key : {a, b, c}) {
    if (key == nullptr) break;
    if (!n->is_object() || !n->contains(key)) return std::nullopt;
    n = &(*n)[key];
  }
  if (!n->is_number()) return std::nullopt;
  return n->get<double>();
}

Json sum(std::optional<double> a, std::optional<double> b) {
  if (!a || !b) return Json();
  return *a + *b;
}

Json value(std::optional<double> v, double scale = 1.0) {
  return v ? Json(*v * scale) : Json();
}

bool counted(const Json& s) {
  return s.contains("allocations") && s["allocations"].value("counted", false);
}

}  // namespace

Json bus_metrics(const Json& c, const Json& p) {
  Json j;
  j["failsafes"] = value(number(c, "failsafe", "failsafes"));
  j["lost_samples"] = value(number(c, "imu", "lost"));
  j["rejected_frames"] = sum(number(c, "bus", "rejected_frames"), number(p, "bus", "rejected_frames"));
  j["rt_allocations"] = counted(c) && counted(p)
                            ? sum(number(c, "allocations", "count"), number(p, "allocations", "count"))
                            : Json();
  j["overruns"] = sum(number(c, "timing", "overruns"), number(p, "timing", "overruns"));
  j["records_dropped"] =
      sum(number(c, "node", "records_dropped"), number(p, "node", "records_dropped"));
  j["response_p99_s"] = value(number(c, "timing", "response", "p99_ns"), 1e-9);
  j["response_max_s"] = value(number(c, "timing", "response", "max_ns"), 1e-9);
  j["wake_p99_s"] = value(number(c, "timing", "wake_latency", "p99_ns"), 1e-9);
  return j;
}

}  // namespace adrc::verdict
