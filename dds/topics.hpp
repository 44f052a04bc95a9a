// The project's topics: type <-> descriptor, names, default QoS, and the bus configuration
// (domain id, topic prefix) shared by every bench process and tool.
//
// Topic names are "<prefix>/<Type>", prefix "adrc" by default: adrc/Telemetry,
// adrc/PlantTruth, adrc/AttitudeReference, adrc/BenchStatus. The prefix keeps parallel benches
// (or tests) on one domain apart.
//
// Environment (read by BusConfig::from_env, overridden by command-line options):
//   ADRC_DDS_DOMAIN        domain id, 0..kMaxDomainId (default 0)
//   ADRC_DDS_TOPIC_PREFIX  topic prefix (default "adrc")
//   CYCLONEDDS_URI         Cyclone's own configuration (see dds/config/ and docs/dds.md)
// Everything here runs at set-up: not RT-safe.
#pragma once

#include <dds/dds.h>

#include <optional>
#include <string>
#include <string_view>

#include "dds/entity.hpp"
#include "dds/idl/adrc_hil.h"
#include "dds/qos.hpp"
#include "dds/security.hpp"

namespace adrc::dds {

using Telemetry = adrc_msg_Telemetry;
using PlantTruth = adrc_msg_PlantTruth;
using AttitudeReference = adrc_msg_AttitudeReference;
using BenchStatus = adrc_msg_BenchStatus;

template <>
struct TopicTraits<Telemetry> {
  static constexpr std::string_view kTypeName = "Telemetry";
  static const dds_topic_descriptor_t* descriptor() noexcept { return &adrc_msg_Telemetry_desc; }
  static Qos writer_qos() { return telemetry_qos(kTelemetryWriterDepth); }
  static Qos reader_qos() { return telemetry_qos(kTelemetryReaderDepth); }
};

template <>
struct TopicTraits<PlantTruth> {
  static constexpr std::string_view kTypeName = "PlantTruth";
  static const dds_topic_descriptor_t* descriptor() noexcept { return &adrc_msg_PlantTruth_desc; }
  static Qos writer_qos() { return telemetry_qos(kTelemetryWriterDepth); }
  static Qos reader_qos() { return telemetry_qos(kTelemetryReaderDepth); }
};

template <>
struct TopicTraits<AttitudeReference> {
  static constexpr std::string_view kTypeName = "AttitudeReference";
  static const dds_topic_descriptor_t* descriptor() noexcept {
    return &adrc_msg_AttitudeReference_desc;
  }
  static Qos writer_qos() { return reference_qos(); }
  static Qos reader_qos() { return reference_qos(); }
};

template <>
struct TopicTraits<BenchStatus> {
  static constexpr std::string_view kTypeName = "BenchStatus";
  static const dds_topic_descriptor_t* descriptor() noexcept { return &adrc_msg_BenchStatus_desc; }
  static Qos writer_qos() { return status_writer_qos(); }
  static Qos reader_qos() { return status_reader_qos(); }
};

inline constexpr std::string_view kDefaultTopicPrefix = "adrc";
// Highest domain id with Cyclone's default port mapping (7400 + 250 * domain + ...).
inline constexpr int kMaxDomainId = 230;

struct BusConfig {
  int domain_id = 0;
  std::string topic_prefix{kDefaultTopicPrefix};
  // DDS Security on (the credentials of one role, dds/security.hpp) or off (default).
  std::optional<Security> security;

  // Defaults overridden by ADRC_DDS_DOMAIN / ADRC_DDS_TOPIC_PREFIX; throws like validate().
  static BusConfig from_env();
  // Throws std::invalid_argument naming the bad value and the allowed range: domain id in
  // [0, kMaxDomainId]; prefix of 1..64 characters from [A-Za-z0-9_], '/'-separated, no empty part.
  void validate() const;
  // "<prefix>/<type_name>".
  std::string topic_name(std::string_view type_name) const;
  template <class T>
  std::string topic_name() const {
    return topic_name(TopicTraits<T>::kTypeName);
  }
};

// Parses a domain id ("0".."230"); throws std::invalid_argument naming `what` and the range.
int parse_domain_id(std::string_view text, std::string_view what);

// "domain 0, CYCLONEDDS_URI=<value or 'unset (Cyclone defaults)'>[, DDS Security role R from
// DIR]": for error messages.
std::string describe_bus(const BusConfig& config);

// One participant on the configured domain (with DDS Security if configured: call
// check_security() first for a clear error) and the four topics.
class Bus {
 public:
  explicit Bus(const BusConfig& config);

  const BusConfig& config() const noexcept { return config_; }
  const Participant& participant() const noexcept { return participant_; }
  const Topic<Telemetry>& telemetry() const noexcept { return telemetry_; }
  const Topic<PlantTruth>& truth() const noexcept { return truth_; }
  const Topic<AttitudeReference>& reference() const noexcept { return reference_; }
  const Topic<BenchStatus>& status() const noexcept { return status_; }

  template <class T>
  const Topic<T>& topic() const noexcept;

  // Writer / reader with the topic's default QoS (TopicTraits<T>), or the one given.
  template <class T>
  Writer<T> writer() const {
    return Writer<T>(participant_, topic<T>(), TopicTraits<T>::writer_qos());
  }
  template <class T>
  Writer<T> writer(const Qos& qos) const {
    return Writer<T>(participant_, topic<T>(), qos);
  }
  template <class T>
  Reader<T> reader() const {
    return Reader<T>(participant_, topic<T>(), TopicTraits<T>::reader_qos());
  }
  template <class T>
  Reader<T> reader(const Qos& qos) const {
    return Reader<T>(participant_, topic<T>(), qos);
  }

 private:
  BusConfig config_;
  Participant participant_;
  Topic<Telemetry> telemetry_;
  Topic<PlantTruth> truth_;
  Topic<AttitudeReference> reference_;
  Topic<BenchStatus> status_;
};

template <>
inline const Topic<Telemetry>& Bus::topic<Telemetry>() const noexcept {
  return telemetry_;
}
template <>
inline const Topic<PlantTruth>& Bus::topic<PlantTruth>() const noexcept {
  return truth_;
}
template <>
inline const Topic<AttitudeReference>& Bus::topic<AttitudeReference>() const noexcept {
  return reference_;
}
template <>
inline const Topic<BenchStatus>& Bus::topic<BenchStatus>() const noexcept {
  return status_;
}

}  // namespace adrc::dds
