#include "dds/qos.hpp"

#include <new>
#include <stdexcept>
#include <string>

#include "common/config_error.hpp"

namespace adrc::dds {

Qos::Qos() : qos_(dds_create_qos()) {
  if (qos_ == nullptr) throw std::bad_alloc();
}

Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}

Qos::Qos(Qos&& other) noexcept : qos_(other.qos_) {
  other.qos_ = nullptr;
}

Qos& Qos::operator=(Qos&& other) noexcept {
  if (this != &other) {
    if (qos_ != nullptr) dds_delete_qos(qos_);
    qos_ = other.qos_;
    other.qos_ = nullptr;
  }
  return *this;
}

Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}

Qos& Qos::reliable(std::chrono::nanoseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, to_dds_duration(max_blocking));
  return *this;
}

Qos& Qos::volatile_durability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}

Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}

Qos& Qos::keep_last(std::int32_t depth) {
  require_range("Qos", "history depth", depth, 1, kMaxHistoryDepth);
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(qos_, name.c_str(), value.c_str());
  return *this;
}

Qos& Qos::keep_all() {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
  return *this;
}

Qos& Qos::liveliness(dds_liveliness_kind_t kind, std::chrono::nanoseconds lease) {
  if (lease.count() <= 0) {
    throw ConfigError({"Qos", "liveliness lease", -1, value_text(std::int64_t{lease.count()}),
                       "> 0", "ns"});
  }
  dds_qset_liveliness(qos_, kind, to_dds_duration(lease));
  return *this;
}

Qos telemetry_qos(std::int32_t depth) {
  Qos q;
  q.best_effort().volatile_durability().keep_last(depth);
  return q;
}

Qos reference_qos() {
  Qos q;
  q.reliable().transient_local().keep_last(1);
  return q;
}

Qos status_writer_qos(std::chrono::nanoseconds lease) {
  Qos q;
  q.reliable().transient_local().keep_last(1).liveliness(DDS_LIVELINESS_MANUAL_BY_TOPIC, lease);
  return q;
}

Qos status_reader_qos() {
  Qos q;
  q.reliable().transient_local().keep_last(1);
  dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return q;
}

dds_duration_t to_dds_duration(std::chrono::nanoseconds d) noexcept {
  if (d.count() >= DDS_INFINITY) return DDS_INFINITY;
  return d.count() < 0 ? 0 : d.count();
}

}  // namespace adrc::dds
