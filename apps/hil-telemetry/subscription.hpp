// The subscriber side shared by hil-telemetry's commands: one participant, readers for the
// selected topics, one waitset, and a poll() that hands every taken sample to a sink.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dds/clock.hpp"
#include "dds/topics.hpp"
#include "rt/clock.hpp"

namespace adrc::tools {

struct TopicSelection {
  bool telemetry = false;
  bool truth = false;
  bool status = false;
  bool reference = false;
};

// What a subscription to `topics` reads, for the DDS Security permission check.
inline dds::TopicUse topic_use(const TopicSelection& topics) {
  dds::TopicUse use;
  if (topics.telemetry) use.subscribe.push_back("Telemetry");
  if (topics.truth) use.subscribe.push_back("PlantTruth");
  if (topics.status) use.subscribe.push_back("BenchStatus");
  if (topics.reference) use.subscribe.push_back("AttitudeReference");
  return use;
}

// Reception context of one sample.
struct Rx {
  const dds_sample_info_t& info;
  std::int64_t wall_ns;  // dds_time() right after the take: latency = wall_ns - source ts
  std::int64_t mono_ns;  // CLOCK_MONOTONIC at the same moment
  std::int64_t latency_ns() const noexcept { return wall_ns - info.source_timestamp; }
};

// Sinks derive from this and hide the members they need.
struct SinkBase {
  void on(const dds::Telemetry&, const Rx&) {}
  void on(const dds::PlantTruth&, const Rx&) {}
  void on(const dds::BenchStatus&, const Rx&) {}
  void on(const dds::AttitudeReference&, const Rx&) {}
  void on_status_liveliness(const dds_liveliness_changed_status_t&) {}
};

class Subscription {
 public:
  // Throws DdsError / std::invalid_argument at set-up.
  Subscription(const dds::BusConfig& config, TopicSelection topics,
               std::optional<std::uint16_t> vehicle);

  // Waits at most `timeout` for data or a liveliness change, then takes everything available
  // and calls sink.on(sample, rx) for each valid sample of the selected vehicle. Returns the
  // number of samples handed over. Throws DdsError if the wait or a take fails.
  template <class Sink>
  std::size_t poll(std::chrono::nanoseconds timeout, Sink& sink);

  const dds::BusConfig& config() const noexcept { return bus_.config(); }
  // "adrc/Telemetry, adrc/PlantTruth" for the selected topics, for messages.
  std::string topic_list() const;

 private:
  template <class T, std::size_t N, class Sink>
  std::size_t drain(std::optional<dds::Reader<T>>& reader, dds::SampleBuffer<T, N>& buffer,
                    Sink& sink);
  void check_wait(const dds::Status& status) const;

  dds::Bus bus_;
  std::optional<std::uint16_t> vehicle_;
  std::optional<dds::Reader<dds::Telemetry>> telemetry_;
  std::optional<dds::Reader<dds::PlantTruth>> truth_;
  std::optional<dds::Reader<dds::BenchStatus>> status_;
  std::optional<dds::Reader<dds::AttitudeReference>> reference_;
  std::vector<dds::ReadCondition> conditions_;
  dds::WaitSet waitset_;
  // Large: on the heap, allocated once.
  std::unique_ptr<dds::SampleBuffer<dds::Telemetry, 64>> telemetry_buffer_;
  std::unique_ptr<dds::SampleBuffer<dds::PlantTruth, 64>> truth_buffer_;
  std::unique_ptr<dds::SampleBuffer<dds::BenchStatus, 8>> status_buffer_;
  std::unique_ptr<dds::SampleBuffer<dds::AttitudeReference, 8>> reference_buffer_;
};

template <class T, std::size_t N, class Sink>
std::size_t Subscription::drain(std::optional<dds::Reader<T>>& reader,
                                dds::SampleBuffer<T, N>& buffer, Sink& sink) {
  if (!reader) return 0;
  std::size_t handed = 0;
  for (;;) {
    const dds::TakeResult r = reader->take(buffer);
    if (!r.status.ok()) throw dds::DdsError("dds_take(" + reader->topic_name() + ")", r.status.rc);
    const Rx base{buffer.info(0), dds::wall_ns(), rt::monotonic_now_ns()};
    for (std::size_t i = 0; i < r.count; ++i) {
      if (!buffer.valid(i)) continue;
      if (vehicle_ && buffer[i].vehicle_id != *vehicle_) continue;
      sink.on(buffer[i], Rx{buffer.info(i), base.wall_ns, base.mono_ns});
      ++handed;
    }
    if (r.count < N) return handed;
  }
}

template <class Sink>
std::size_t Subscription::poll(std::chrono::nanoseconds timeout, Sink& sink) {
  dds_attach_t tokens[8];
  check_wait(waitset_.wait(tokens, timeout).status);
  if (status_) {
    const dds::LivelinessStatus l = status_->liveliness_changed();
    if (l.status.ok() && (l.value.alive_count_change != 0 || l.value.not_alive_count_change != 0)) {
      sink.on_status_liveliness(l.value);
    }
  }
  return drain(telemetry_, *telemetry_buffer_, sink) + drain(truth_, *truth_buffer_, sink) +
         drain(status_, *status_buffer_, sink) + drain(reference_, *reference_buffer_, sink);
}

}  // namespace adrc::tools
