#include "subscription.hpp"

namespace adrc::tools {

Subscription::Subscription(const dds::BusConfig& config, TopicSelection topics,
                           std::optional<std::uint16_t> vehicle)
    : bus_(config),
      vehicle_(vehicle),
      waitset_(bus_.participant()),
      telemetry_buffer_(std::make_unique<dds::SampleBuffer<dds::Telemetry, 64>>()),
      truth_buffer_(std::make_unique<dds::SampleBuffer<dds::PlantTruth, 64>>()),
      status_buffer_(std::make_unique<dds::SampleBuffer<dds::BenchStatus, 8>>()),
      reference_buffer_(std::make_unique<dds::SampleBuffer<dds::AttitudeReference, 8>>()),
      esc_buffer_(std::make_unique<dds::SampleBuffer<dds::EscStatus, 64>>()) {
  conditions_.reserve(5);
  auto watch = [this](const dds::ReaderBase& reader) {
    conditions_.emplace_back(reader);
    waitset_.attach(conditions_.back(), static_cast<dds_attach_t>(conditions_.size()));
  };
  if (topics.telemetry) watch(telemetry_.emplace(bus_.reader<dds::Telemetry>()));
  if (topics.truth) watch(truth_.emplace(bus_.reader<dds::PlantTruth>()));
  if (topics.reference) watch(reference_.emplace(bus_.reader<dds::AttitudeReference>()));
  if (topics.esc) watch(esc_.emplace(bus_.reader<dds::EscStatus>()));
  if (topics.status) {
    watch(status_.emplace(bus_.reader<dds::BenchStatus>()));
    // The reader itself triggers the waitset on liveliness changes.
    status_->set_status_mask(DDS_LIVELINESS_CHANGED_STATUS);
    waitset_.attach(*status_, 0);
  }
}

void Subscription::check_wait(const dds::Status& status) const {
  if (!status.ok()) throw dds::DdsError("dds_waitset_wait", status.rc);
}

std::string Subscription::topic_list() const {
  std::string out;
  auto add = [&out](bool on, const std::string& name) {
    if (!on) return;
    if (!out.empty()) out += ", ";
    out += name;
  };
  add(telemetry_.has_value(), bus_.telemetry().name());
  add(truth_.has_value(), bus_.truth().name());
  add(status_.has_value(), bus_.status().name());
  add(reference_.has_value(), bus_.reference().name());
  add(esc_.has_value(), bus_.esc().name());
  return out;
}

}  // namespace adrc::tools
