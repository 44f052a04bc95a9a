// adrc-bridge-publisher --rate HZ --duration S [--domain D] [--topic-prefix P]: the controller's
// DDS path (hil/bridge/dds_bridge.hpp) driven by a periodic thread in place of the RT loop: every period
// a ControllerRecord is stamped (sent_ns = now, as the loop stamps it right before its push) and
// offered to the DdsNode's tap. The writer thread publishes it as Telemetry with that stamp as
// the source time, so a subscriber's latency is RT push -> reception. At the end it prints
// "offered=N written=N dropped=N". For scripts/bench-dds.
// --references: the node also takes AttitudeReference as the controller does (ReferenceGate ->
// mailbox) and the last line adds "references accepted=N rejected=N forwarded=N": the
// controller's reference path without a CAN bus, for the DDS Security tests (tests/dds).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "dds/cli.hpp"
#include "hil/bridge/dds_bridge.hpp"
#include "rt/clock.hpp"
#include "rt/periodic_timer.hpp"

int main(int argc, char** argv) {
  CLI::App app{"The controller's DDS path driven by a periodic thread (benchmark)",
               "adrc-bridge-publisher"};
  double rate_hz = 1000.0;
  double duration_s = 5.0;
  double wait_s = 20.0;
  adrc::dds::BusOptions bus;
  adrc::dds::add_bus_options(app, bus, "controller");
  app.add_option("--rate", rate_hz, "records per second")->check(CLI::Range(1.0, 1e6));
  app.add_option("--duration", duration_s, "seconds")->check(CLI::PositiveNumber);
  app.add_option("--wait-timeout", wait_s, "seconds to wait for a Telemetry reader (0: none)")
      ->check(CLI::NonNegativeNumber);
  bool references = false;
  app.add_flag("--references", references,
               "take AttitudeReference as the controller does, and report the counts");
  CLI11_PARSE(app, argc, argv);
  try {
    namespace hil = adrc::hil;
    hil::DdsNode<hil::ControllerRecord>::Config cfg;
    cfg.options.domain = bus.domain_id;
    cfg.options.topic_prefix = bus.topic_prefix;
    cfg.options.security = bus.security();
    cfg.options.topic_use = {.publish = {"Telemetry", "BenchStatus"}, .subscribe = {}};
    if (references) cfg.options.topic_use.subscribe = {"AttitudeReference"};
    cfg.options.validate();  // a bad credential: one line, before any participant
    cfg.options.queue_capacity = 1 << 16;
    cfg.start_ns = adrc::rt::monotonic_now_ns();
    hil::ReferenceMailbox mailbox;
    hil::DdsNode<hil::ControllerRecord> node(cfg, references ? &mailbox : nullptr,
                                             hil::ReferenceCommand{});
    if (wait_s > 0.0 && !node.sample_writer().wait_for_readers(
            1, std::chrono::milliseconds(static_cast<long>(wait_s * 1e3)))) {
      std::fprintf(stderr, "adrc-bridge-publisher: no Telemetry reader within %.0f s\n", wait_s);
      return 1;
    }
    hil::TelemetryTap<hil::ControllerRecord> tap = node.tap();
    const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / rate_hz));
    const auto n = static_cast<std::uint64_t>(std::llround(duration_s * rate_hz));
    adrc::rt::PeriodicTimer timer(period_ns);
    timer.start(adrc::rt::monotonic_now_ns());
    hil::ControllerRecord r;
    for (std::uint64_t k = 0; k < n; ++k) {
      const adrc::rt::Wakeup w = timer.wait();
      r.seq = r.step_index = k;
      r.rx_ns = w.woke_ns;
      r.t_s = static_cast<double>(k) / rate_hz;
      r.sent_ns = adrc::rt::monotonic_now_ns();
      tap.offer(r);
    }
    node.stop();
    std::printf("offered=%llu written=%llu dropped=%llu", static_cast<unsigned long long>(n),
                static_cast<unsigned long long>(node.counters().written.load()),
                static_cast<unsigned long long>(node.telemetry_dropped()));
    if (references) {
      std::printf(" references accepted=%u rejected=%u forwarded=%llu", node.gate().accepted(),
                  node.gate().rejected(),
                  static_cast<unsigned long long>(node.counters().references_forwarded.load()));
    }
    std::printf("\n");
    return 0;
  } catch (const std::invalid_argument& e) {  // a bad option or credential
    std::fprintf(stderr, "adrc-bridge-publisher: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adrc-bridge-publisher: error: %s\n", e.what());
    return 1;
  }
}
