// hil-telemetry stats: per topic and vehicle, the receive rate, the gaps in the sample counter
// and the latency from the DDS source timestamp (wall clock at dds_write) to reception (wall
// clock after dds_take). Publisher and subscriber on one host share the clock; across hosts
// the latency includes the clock offset (synchronise with PTP/NTP first).
// The last lines are machine-readable: "summary topic=... key=value ...".
#include <cstdio>
#include <map>
#include <string>
#include <utility>

#include "commands.hpp"
#include "dds/stream_stats.hpp"
#include "rt/clock.hpp"
#include "subscription.hpp"

namespace adrc::tools {

namespace {

constexpr auto kPollTimeout = std::chrono::milliseconds(20);

struct StatsSink : SinkBase {
  using SinkBase::on;
  // (topic, vehicle) -> stats
  std::map<std::pair<std::string, std::uint16_t>, dds::StreamStats> streams;
  std::uint64_t received = 0;
  std::int64_t warmup_ns = 0;
  std::int64_t first_rx_ns = 0;  // of any topic

  void add(const char* topic, std::uint16_t vehicle, std::uint64_t seq, const Rx& rx) {
    auto& s = streams[{topic, vehicle}];
    if (s.seq.received() == 0) s.latency.reserve(1 << 16);
    if (received++ == 0) first_rx_ns = rx.mono_ns;
    s.add(seq, rx.latency_ns(), rx.mono_ns, rx.mono_ns - first_rx_ns >= warmup_ns);
  }
  void on(const dds::Telemetry& t, const Rx& rx) {
    add("Telemetry", t.vehicle_id, t.sample_seq, rx);
  }
  void on(const dds::PlantTruth& t, const Rx& rx) {
    add("PlantTruth", t.vehicle_id, t.sample_seq, rx);
  }
  void on(const dds::BenchStatus& s, const Rx& rx) { add("BenchStatus", s.vehicle_id, s.seq, rx); }
};

void print_progress(const StatsSink& sink, double elapsed_s) {
  for (const auto& [key, s] : sink.streams) {
    std::printf(
        "[%8.3f s] %-11s v%u: %9.1f Hz, received %llu, lost %llu in %llu gaps (largest %llu), "
        "latency p50 %.1f us p99 %.1f us max %.1f us\n",
        elapsed_s, key.first.c_str(), key.second, s.rate_hz(),
        static_cast<unsigned long long>(s.seq.received()),
        static_cast<unsigned long long>(s.seq.lost()),
        static_cast<unsigned long long>(s.seq.gaps()),
        static_cast<unsigned long long>(s.seq.largest_gap()),
        static_cast<double>(s.latency.percentile_ns(50)) * 1e-3,
        static_cast<double>(s.latency.percentile_ns(99)) * 1e-3,
        static_cast<double>(s.latency.max_ns()) * 1e-3);
  }
  std::fflush(stdout);
}

void print_summary(const StatsSink& sink) {
  for (const auto& entry : sink.streams) {
    const auto& key = entry.first;
    const dds::StreamStats& s = entry.second;
    const auto us = [&s](double p) {
      return static_cast<double>(s.latency.percentile_ns(p)) * 1e-3;
    };
    std::printf(
        "summary topic=%s vehicle=%u received=%llu lost=%llu gaps=%llu largest_gap=%llu "
        "duplicates=%llu restarts=%llu first_seq=%llu last_seq=%llu rate_hz=%.2f "
        "lat_min_us=%.2f lat_mean_us=%.2f lat_p50_us=%.2f lat_p90_us=%.2f lat_p99_us=%.2f "
        "lat_max_us=%.2f\n",
        key.first.c_str(), key.second, static_cast<unsigned long long>(s.seq.received()),
        static_cast<unsigned long long>(s.seq.lost()),
        static_cast<unsigned long long>(s.seq.gaps()),
        static_cast<unsigned long long>(s.seq.largest_gap()),
        static_cast<unsigned long long>(s.seq.duplicates()),
        static_cast<unsigned long long>(s.seq.restarts()),
        static_cast<unsigned long long>(s.seq.first()),
        static_cast<unsigned long long>(s.seq.last()), s.rate_hz(),
        static_cast<double>(s.latency.min_ns()) * 1e-3, s.latency.mean_ns() * 1e-3, us(50), us(90),
        us(99), static_cast<double>(s.latency.max_ns()) * 1e-3);
  }
  std::fflush(stdout);
}

}  // namespace

int run_stats(const StatsOptions& o, rt::StopSignals& stop) {
  const TopicSelection topics{.telemetry = true, .truth = true, .status = true};
  const dds::BusConfig config = o.common.bus.resolve(topic_use(topics));
  Subscription sub(config, topics, vehicle_filter(o.common));
  std::fprintf(stderr, "hil-telemetry stats: %s (%s)\n", sub.topic_list().c_str(),
               dds::describe_bus(config).c_str());
  StatsSink sink;
  sink.warmup_ns = static_cast<std::int64_t>(o.warmup_s * 1e9);
  const std::int64_t start_ns = rt::monotonic_now_ns();
  const auto timeout_ns = static_cast<std::int64_t>(o.common.timeout_s * 1e9);
  const auto duration_ns = static_cast<std::int64_t>(o.common.duration_s * 1e9);
  const auto interval_ns = static_cast<std::int64_t>(o.interval_s * 1e9);
  std::int64_t next_print_ns = start_ns + interval_ns;
  while (!stop.requested()) {
    sub.poll(kPollTimeout, sink);
    const std::int64_t now = rt::monotonic_now_ns();
    if (sink.received == 0) {
      if (timeout_ns > 0 && now - start_ns >= timeout_ns) {
        std::fprintf(stderr, "%s\n",
                     no_data_message(sub.topic_list(), o.common.timeout_s, config).c_str());
        return 1;
      }
      continue;
    }
    if (interval_ns > 0 && now >= next_print_ns) {
      print_progress(sink, static_cast<double>(now - start_ns) * 1e-9);
      next_print_ns += interval_ns;
    }
    // The duration counts from the first sample received.
    if (duration_ns > 0 && now - sink.first_rx_ns >= duration_ns) break;
  }
  print_summary(sink);
  return 0;
}

}  // namespace adrc::tools
