// hil-fault CONTROLLER_IFACE PLANT_IFACE [options]: the bench's bus fault injector. It forwards
// every frame between the controller's CAN interface and the plant's, in both directions, and
// applies the faults of a plan (docs/faults.md) on the way: drop (random, bursts), delay and
// jitter, duplication, reordering, corruption, a stuck sender, a babbling node. At exit
// (SIGINT / SIGTERM, --duration, or a bus failure) it writes a JSON summary of what it did.
// Only wiring: the plan is read by sim/fault_plan_yaml, the faults are fault/, the sockets
// apps/hil-fault/bus_forwarder.
// Exit status: 0 stopped normally, 1 a run-time failure (bus, summary file), 2 bad usage or plan.
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "apps/hil-fault/bus_forwarder.hpp"
#include "apps/hil-fault/summary.hpp"
#include "can/socketcan.hpp"
#include "rt/alloc_counter.hpp"
#include "rt/rt_thread.hpp"
#include "sim/fault_plan_yaml.hpp"

namespace {

namespace hf = adrc::hil_fault;

constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;

struct Options {
  hf::ForwarderConfig forwarder;
  std::string config;
  std::string section;
  std::vector<std::string> rules;
  std::optional<std::uint64_t> seed;
  std::string summary = "-";
  int priority = 0;
  std::optional<int> cpu;
  std::string time_zero = "start";
  std::string fd = "auto";
  bool check = false;
  bool quiet = false;
};

// A number in [lo, hi] and finite (CLI11's own range check lets NaN through).
CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v) || v < lo || v > hi) {
          return "'" + s + "' is not a number in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        }
        return "";
      },
      "NUMBER in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

// SIGINT, SIGTERM and SIGHUP blocked in every thread and read from a signalfd by the loop.
int block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) throw std::runtime_error("pthread_sigmask");
  const int fd = ::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
  if (fd < 0) throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
  return fd;
}

adrc::fault::FaultPlan read_plan(const Options& o) {
  adrc::fault::FaultPlan plan =
      o.config.empty() ? adrc::sim::parse_fault_plan("", "command line", "", o.rules)
                       : adrc::sim::load_fault_plan(o.config, o.section, o.rules);
  if (o.seed) plan.seed = *o.seed;
  return plan;
}

int run(const Options& o, const adrc::fault::FaultPlan& plan) {
  const int signal_fd = block_stop_signals();  // before any thread
  adrc::fault::Injector injector(plan);
  hf::BusForwarder forwarder = hf::BusForwarder::open(o.forwarder);
  if (!o.quiet) {
    std::fprintf(stderr,
                 "hil-fault: forwarding %s (controller) <-> %s (plant)%s, %zu rule%s, seed %llu; "
                 "SIGINT or SIGTERM to stop\n",
                 o.forwarder.controller_iface.c_str(), o.forwarder.plant_iface.c_str(),
                 forwarder.fd_enabled() ? ", CAN FD" : "", plan.rules.size(),
                 plan.rules.size() == 1 ? "" : "s", static_cast<unsigned long long>(plan.seed));
  }
  hf::RunResult result;
  hf::RunInfo info;
  info.config = o.config;
  info.section = o.section;
  info.time_zero = o.forwarder.time_zero;
  info.fd = forwarder.fd_enabled();
  const auto start = std::chrono::steady_clock::now();
  auto body = [&] {
    adrc::rt::AllocationCounter allocations;
    result = forwarder.run(injector, signal_fd);
    info.loop_allocations = allocations.count();
  };
  if (o.priority > 0 || o.cpu) {
    adrc::rt::RtThreadConfig cfg;
    cfg.name = "hil-fault";
    cfg.priority = o.priority;
    cfg.cpu = o.cpu;
    cfg.lock_memory = o.priority > 0;
    cfg.dma_latency_zero = o.priority > 0;
    adrc::rt::RtThread thread(cfg, [&](const adrc::rt::StopFlag&) { body(); });
    thread.join();
  } else {
    body();
  }
  info.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::close(signal_fd);
  hf::write_json_file(o.summary, hf::summary_json(o.forwarder, info, result, injector));
  if (!o.quiet || result.ended_by == hf::RunResult::End::error) {
    std::fprintf(stderr, "%s\n", hf::summary_line(result, injector).c_str());
  }
  return result.ended_by == hf::RunResult::End::error ? kExitRunFailed : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The bench's bus fault injector: forwards every CAN frame between the controller's "
      "interface and the plant's, in both directions, and applies the faults of a plan on the "
      "way (drop, bursts, delay, jitter, duplicate, reorder, corrupt, stuck, babble), per "
      "direction, per ID filter and time window, seeded. The plan comes from --config (YAML, "
      "docs/faults.md) and/or --rule. At exit (SIGINT, SIGTERM, --duration) it writes a JSON "
      "summary of every counter. Examples:\n"
      "  hil-fault vcan0 vcan1 --config scenarios/faults/lossy-imu.yaml --summary faults.json\n"
      "  hil-fault vcan0 vcan1 --rule '{direction: to_plant, match: {id: 0x0C0}, "
      "drop: {probability: 0.1}}'\n"
      "  hil-fault vcan0 vcan1 --config scenario.yaml --section faults --check",
      "hil-fault"};
  Options o;
  app.add_option("CONTROLLER_IFACE", o.forwarder.controller_iface,
                 "the controller's CAN interface (frames from it go to_plant)")
      ->required();
  app.add_option("PLANT_IFACE", o.forwarder.plant_iface,
                 "the plant's CAN interface (frames from it go to_controller)")
      ->required();
  app.add_option("--config", o.config, "fault plan, YAML (docs/faults.md)");
  app.add_option("--section", o.section,
                 "read the plan from this top-level key of the --config file (a scenario's "
                 "'faults')");
  app.add_option("--rule", o.rules,
                 "one more rule as YAML, e.g. '{direction: to_plant, drop: {probability: 0.1}}' "
                 "(repeatable; after the file's rules)");
  app.add_option("--seed", o.seed, "the random faults' seed (overrides the plan's), 0..2^64-1")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            // CLI11 would take "-1" as 2^64 - 1.
            std::uint64_t v = 0;
            const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
              return "'" + s + "' is not a whole number in [0, 2^64 - 1]";
            }
            return "";
          },
          "UINT64"));
  app.add_option("--time-zero", o.time_zero,
                 "what the rules' windows count from: the program's start, the first frame, or "
                 "the first frame from the controller's bus (what starts the plant's t = 0; the "
                 "plant's frames before it pass unchanged)")
      ->check(CLI::IsMember({"start", "first-frame", "first-controller-frame"}))
      ->capture_default_str();
  app.add_option("--duration", o.forwarder.duration_s,
                 "stop after this many seconds (0: at SIGINT / SIGTERM)")
      ->check(finite_in(0, 1e7))
      ->capture_default_str();
  app.add_option("--summary", o.summary, "write the JSON summary to this file ('-': stdout)")
      ->capture_default_str();
  app.add_option("--progress", o.forwarder.progress_s,
                 "a line of counters on stderr every this many seconds (0: none)")
      ->check(finite_in(0, 1e6))
      ->capture_default_str();
  app.add_option("--fd", o.fd, "CAN FD: on, off, or auto (on when both interfaces can)")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  app.add_option("--rcvbuf", o.forwarder.rcvbuf_bytes,
                 "receive buffer asked per socket [bytes] (the kernel caps it)")
      ->check(CLI::Range(4096, 1 << 28))
      ->capture_default_str();
  app.add_option("--priority", o.priority,
                 "SCHED_FIFO priority of the forwarding loop, 0 = none (plain scheduling)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "pin the forwarding loop to this CPU")
      ->check(CLI::Range(0, 1023));
  app.add_flag("--check", o.check, "read and check the plan, print it as JSON, exit");
  app.add_flag("-q,--quiet", o.quiet, "no start and end lines on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hil-fault: %s (try --help)\n", e.what());
    return kExitUsage;
  }
  o.forwarder.time_zero = o.time_zero == "start"         ? hf::TimeZero::start
                          : o.time_zero == "first-frame" ? hf::TimeZero::first_frame
                                                         : hf::TimeZero::first_controller_frame;
  o.forwarder.fd = o.fd == "on" ? hf::FdMode::on : o.fd == "off" ? hf::FdMode::off
                                                                  : hf::FdMode::automatic;
  if (o.forwarder.controller_iface == o.forwarder.plant_iface) {
    std::fprintf(stderr,
                 "hil-fault: the controller and plant interfaces are both '%s': the injector sits "
                 "between two buses (e.g. vcan0 and vcan1)\n",
                 o.forwarder.controller_iface.c_str());
    return kExitUsage;
  }
  if (!o.section.empty() && o.config.empty()) {
    std::fprintf(stderr, "hil-fault: --section needs --config FILE\n");
    return kExitUsage;
  }

  adrc::fault::FaultPlan plan;
  try {
    plan = read_plan(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-fault: %s\n", e.what());
    return kExitUsage;
  }
  if (o.check) {
    hf::write_json_file("-", adrc::sim::fault_plan_json(plan));
    return 0;
  }
  try {
    return run(o, plan);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-fault: error: %s\n", e.what());
    // What a failed start leaves says that it failed.
    try {
      hf::write_json_file(o.summary, hf::Json{{"program", "hil-fault"},
                                              {"status", "error"},
                                              {"error", e.what()},
                                              {"controller_iface", o.forwarder.controller_iface},
                                              {"plant_iface", o.forwarder.plant_iface}});
    } catch (const std::exception& w) {
      std::fprintf(stderr, "hil-fault: error: %s\n", w.what());
    }
    return kExitRunFailed;
  }
}
