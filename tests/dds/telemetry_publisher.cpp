// adrc-test-publisher: publishes Telemetry (and optionally PlantTruth and BenchStatus) with a
// sample counter at a fixed rate, through the project's dds library. Used by the cross-process
// tests and scripts/bench-dds in place of the controller.
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <thread>

#include "dds/cli.hpp"
#include "dds/clock.hpp"
#include "dds/topics.hpp"
#include "rt/clock.hpp"
#include "rt/stop_signals.hpp"
#include "test_samples.hpp"

namespace {

using namespace adrc;

struct Options {
  dds::BusOptions bus;
  double rate_hz = 1000.0;
  std::uint64_t count = 0;  // 0: until --duration or SIGINT
  double duration_s = 0.0;
  int vehicle_id = 1;
  std::uint32_t wait_readers = 0;
  double wait_timeout_s = 10.0;
  bool truth = false;
  double status_hz = 0.0;
  int status_lease_ms = 1000;
  int linger_ms = 200;
};

std::int64_t add_ns(timespec& ts, std::int64_t ns) {
  const std::int64_t total = ts.tv_nsec + ns;
  ts.tv_sec += static_cast<time_t>(total / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(total % 1'000'000'000);
  return total;
}

int run(const Options& o, rt::StopSignals& stop) {
  dds::TopicUse use{.publish = {"Telemetry"}, .subscribe = {}};
  if (o.truth) use.publish.push_back("PlantTruth");
  if (o.status_hz > 0.0) use.publish.push_back("BenchStatus");
  const dds::BusConfig config = o.bus.resolve(use);
  dds::Bus bus(config);
  auto tel_writer = bus.writer<dds::Telemetry>();
  std::optional<dds::Writer<dds::PlantTruth>> truth_writer;
  if (o.truth) truth_writer.emplace(bus.writer<dds::PlantTruth>());
  std::optional<dds::Writer<dds::BenchStatus>> status_writer;
  if (o.status_hz > 0.0) {
    status_writer.emplace(bus.writer<dds::BenchStatus>(
        dds::status_writer_qos(std::chrono::milliseconds(o.status_lease_ms))));
  }

  if (o.wait_readers > 0 &&
      !tel_writer.wait_for_readers(o.wait_readers,
                                   std::chrono::duration_cast<std::chrono::nanoseconds>(
                                       std::chrono::duration<double>(o.wait_timeout_s)))) {
    std::cerr << "adrc-test-publisher: fewer than " << o.wait_readers << " reader(s) of "
              << tel_writer.topic_name() << " within " << o.wait_timeout_s << " s ("
              << dds::describe_bus(config) << ")\n";
    return 1;
  }
  std::cerr << "adrc-test-publisher: publishing " << tel_writer.topic_name() << " at " << o.rate_hz
            << " Hz\n";

  const auto vehicle = static_cast<std::uint16_t>(o.vehicle_id);
  const auto period_ns = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::uint64_t status_every =
      o.status_hz > 0.0
          ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(o.rate_hz / o.status_hz))
          : 0;
  const std::uint64_t count_limit =
      o.count > 0 ? o.count
                  : (o.duration_s > 0.0 ? static_cast<std::uint64_t>(o.duration_s * o.rate_hz) : 0);
  std::uint64_t write_errors = 0;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const std::int64_t start_ns = rt::monotonic_now_ns();
  std::uint64_t k = 0;
  for (; !stop.requested() && (count_limit == 0 || k < count_limit); ++k) {
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    add_ns(next, period_ns);
    const std::int64_t stamp = rt::monotonic_now_ns();
    if (!tel_writer.write(test::make_test_telemetry(vehicle, k, stamp, o.rate_hz)).ok()) {
      ++write_errors;
    }
    if (truth_writer &&
        !truth_writer->write(test::make_test_truth(vehicle, k, stamp, o.rate_hz)).ok()) {
      ++write_errors;
    }
    if (status_writer && k % status_every == 0) {
      dds::BenchStatus s{};
      s.vehicle_id = vehicle;
      s.node = adrc_msg_NODE_CONTROLLER;
      s.seq = k / status_every;
      s.stamp_ns = stamp;
      s.uptime_s = static_cast<double>(stamp - start_ns) * 1e-9;
      s.armed = true;
      s.health = adrc_msg_HEALTH_OK;
      s.steps = k;
      if (!status_writer->write(s).ok()) ++write_errors;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(o.linger_ms));
  std::cerr << "adrc-test-publisher: " << k << " samples, " << write_errors << " write errors\n";
  return write_errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Publishes test Telemetry with a sample counter (adrc-hil DDS tests)"};
  dds::add_bus_options(app, o.bus, "controller");
  app.add_option("--rate", o.rate_hz, "samples per second")->check(CLI::Range(0.1, 1e6));
  app.add_option("--count", o.count, "samples to publish (0: until --duration or SIGINT)");
  app.add_option("--duration", o.duration_s, "seconds to publish (if --count is 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--vehicle", o.vehicle_id, "vehicle id")->check(CLI::Range(0, 65535));
  app.add_option("--wait-readers", o.wait_readers, "wait for this many Telemetry readers first");
  app.add_option("--wait-timeout", o.wait_timeout_s, "seconds to wait for them");
  app.add_flag("--truth", o.truth, "also publish PlantTruth with the same stamps");
  app.add_option("--status-hz", o.status_hz, "also publish BenchStatus at this rate (0: no)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--status-lease-ms", o.status_lease_ms, "BenchStatus liveliness lease [ms]")
      ->check(CLI::Range(1, 3600000));
  app.add_option("--linger-ms", o.linger_ms, "stay alive this long after the last sample")
      ->check(CLI::Range(0, 60000));
  CLI11_PARSE(app, argc, argv);
  rt::StopSignals stop;  // before any thread (DDS starts its own)
  try {
    return run(o, stop);
  } catch (const std::exception& e) {
    std::cerr << "adrc-test-publisher: " << e.what() << "\n";
    return 2;
  }
}
