// hil-telemetry echo: the latest sample of each topic, at most --rate lines per second each.
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "format.hpp"
#include "rt/clock.hpp"
#include "subscription.hpp"

namespace adrc::tools {

namespace {

constexpr auto kPollTimeout = std::chrono::milliseconds(50);

template <class T>
struct Latest {
  std::optional<T> sample;
  std::uint64_t since_print = 0;
  std::int64_t last_print_ns = 0;
};

struct EchoSink : SinkBase {
  using SinkBase::on;
  Latest<dds::Telemetry> telemetry;
  Latest<dds::PlantTruth> truth;
  Latest<dds::BenchStatus> status;
  Latest<dds::AttitudeReference> reference;
  std::int64_t start_ns = rt::monotonic_now_ns();
  std::int64_t last_rx_ns = 0;
  std::uint64_t received = 0;

  template <class T>
  void keep(Latest<T>& l, const T& sample, const Rx& rx) {
    l.sample = sample;
    ++l.since_print;
    last_rx_ns = rx.mono_ns;
    ++received;
  }
  void on(const dds::Telemetry& s, const Rx& rx) { keep(telemetry, s, rx); }
  void on(const dds::PlantTruth& s, const Rx& rx) { keep(truth, s, rx); }
  void on(const dds::BenchStatus& s, const Rx& rx) { keep(status, s, rx); }
  void on(const dds::AttitudeReference& s, const Rx& rx) { keep(reference, s, rx); }
  void on_status_liveliness(const dds_liveliness_changed_status_t& l) {
    std::printf(
        "[%8.3f s] BenchStatus writers: %u alive, %u not alive%s\n", elapsed_s(), l.alive_count,
        l.not_alive_count,
        l.not_alive_count_change > 0 ? " (LIVELINESS LOST: a node stopped publishing)" : "");
    std::fflush(stdout);
  }

  double elapsed_s() const { return static_cast<double>(rt::monotonic_now_ns() - start_ns) * 1e-9; }

  // Prints the topic's latest sample when it has news and its rate limit allows.
  template <class T>
  void print(Latest<T>& l, std::int64_t now_ns, std::int64_t min_interval_ns) {
    if (l.since_print == 0 || !l.sample || now_ns - l.last_print_ns < min_interval_ns) return;
    const double dt =
        l.last_print_ns > 0 ? static_cast<double>(now_ns - l.last_print_ns) * 1e-9 : 0;
    std::printf("[%8.3f s] %s", elapsed_s(), format_sample(*l.sample).c_str());
    if (dt > 0) std::printf("  [%.1f Hz]", static_cast<double>(l.since_print) / dt);
    std::printf("\n");
    l.since_print = 0;
    l.last_print_ns = now_ns;
  }
};

}  // namespace

int run_echo(const EchoOptions& o, rt::StopSignals& stop) {
  const TopicSelection topics{o.telemetry, o.truth, o.status, o.reference};
  const dds::BusConfig config = o.common.bus.resolve(topic_use(topics));
  Subscription sub(config, topics, vehicle_filter(o.common));
  std::fprintf(stderr, "hil-telemetry echo: %s (%s)\n", sub.topic_list().c_str(),
               dds::describe_bus(config).c_str());
  EchoSink sink;
  const auto min_interval_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const auto timeout_ns = static_cast<std::int64_t>(o.common.timeout_s * 1e9);
  const auto duration_ns = static_cast<std::int64_t>(o.common.duration_s * 1e9);
  bool silent_warned = false;
  while (!stop.requested()) {
    sub.poll(kPollTimeout, sink);
    const std::int64_t now = rt::monotonic_now_ns();
    sink.print(sink.telemetry, now, min_interval_ns);
    sink.print(sink.truth, now, min_interval_ns);
    sink.print(sink.status, now, min_interval_ns);
    sink.print(sink.reference, now, min_interval_ns);
    std::fflush(stdout);
    if (duration_ns > 0 && now - sink.start_ns >= duration_ns) break;
    if (timeout_ns > 0 && sink.received == 0 && now - sink.start_ns >= timeout_ns) {
      std::fprintf(stderr, "%s\n",
                   no_data_message(sub.topic_list(), o.common.timeout_s, config).c_str());
      return 1;
    }
    if (timeout_ns > 0 && sink.received > 0) {
      const bool silent = now - sink.last_rx_ns >= timeout_ns;
      if (silent && !silent_warned) {
        std::fprintf(stderr, "hil-telemetry echo: nothing received for %.1f s\n",
                     o.common.timeout_s);
      }
      silent_warned = silent;
    }
  }
  std::fprintf(stderr, "hil-telemetry echo: %llu samples received\n",
               static_cast<unsigned long long>(sink.received));
  return 0;
}

std::optional<std::uint16_t> vehicle_filter(const CommonOptions& options) {
  if (!options.vehicle) return std::nullopt;
  return static_cast<std::uint16_t>(*options.vehicle);
}

std::string no_data_message(const std::string& topics, double seconds, const dds::BusConfig& bus) {
  char secs[32];
  std::snprintf(secs, sizeof(secs), "%g", seconds);
  return "hil-telemetry: no data on " + topics + " for " + secs + " s on " +
         dds::describe_bus(bus) +
         ": is hil-controller (or the plant) running, on the same domain and topic prefix '" +
         bus.topic_prefix + "'?";
}

}  // namespace adrc::tools
