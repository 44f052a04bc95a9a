// QoS: a move-only owner of a dds_qos_t, and the project's QoS profiles.
//
// Profiles (docs/dds.md has the reasoning):
//   Telemetry, PlantTruth  best-effort, volatile, keep-last: a late sample is worth nothing,
//                          and a slow reader must never slow the controller. Writers keep 1;
//                          readers keep kTelemetryReaderDepth samples per vehicle, so a reader
//                          that is descheduled for up to ~2 s at 1 kHz still loses nothing.
//   AttitudeReference      reliable, transient-local, keep-last 1: a controller that starts
//                          after the sender still gets the current reference.
//   BenchStatus            reliable, transient-local, keep-last 1, liveliness MANUAL_BY_TOPIC
//                          with a lease (default kStatusLease): the writer must publish (or
//                          assert liveliness) at least once per lease, so a dead or hung node
//                          is noticed by every reader within the lease.
// Everything here runs at set-up: not RT-safe.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace adrc::dds {

inline constexpr std::int32_t kTelemetryWriterDepth = 1;
inline constexpr std::int32_t kTelemetryReaderDepth = 2048;  // samples per instance
inline constexpr std::int32_t kMaxHistoryDepth = 100000;
inline constexpr std::chrono::milliseconds kStatusLease{1000};
// Reliable writers block at most this long in write() when a reader's queue is full.
inline constexpr std::chrono::milliseconds kReliableMaxBlocking{100};

class Qos {
 public:
  Qos();  // Cyclone's defaults
  ~Qos();
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;

  const dds_qos_t* get() const noexcept { return qos_; }
  dds_qos_t* get() noexcept { return qos_; }

  Qos& best_effort();
  Qos& reliable(std::chrono::nanoseconds max_blocking = kReliableMaxBlocking);
  Qos& volatile_durability();
  Qos& transient_local();
  // Throws std::invalid_argument unless 1 <= depth <= kMaxHistoryDepth.
  Qos& keep_last(std::int32_t depth);
  Qos& keep_all();
  // Throws std::invalid_argument unless lease > 0.
  Qos& liveliness(dds_liveliness_kind_t kind, std::chrono::nanoseconds lease);
  // A property (participant QoS: e.g. the dds.sec.* of DDS Security, dds/security.hpp).
  Qos& property(const std::string& name, const std::string& value);

 private:
  dds_qos_t* qos_;
};

// Profiles, for writers and readers alike unless stated.
Qos telemetry_qos(std::int32_t depth);
Qos reference_qos();
Qos status_writer_qos(std::chrono::nanoseconds lease = kStatusLease);
// Requests AUTOMATIC liveliness with an infinite lease: compatible with any status writer, and
// the writer's own lease is the one whose expiry the reader reports.
Qos status_reader_qos();

// Duration in Cyclone's unit [ns], saturating at DDS_INFINITY.
dds_duration_t to_dds_duration(std::chrono::nanoseconds d) noexcept;

}  // namespace adrc::dds
