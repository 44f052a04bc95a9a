// hil-controller SCENARIO --can IFACE [...]: the ADRC attitude controller on a CAN bus. Its RT
// thread is driven by the plant's IMU frames and answers each with a command; a log thread
// writes DIR/controller.csv; at exit (SIGINT / SIGTERM: zero command and disarm on the bus
// first) it writes DIR/controller-summary.json and prints one line. docs/hil.md.
// Exit status: 0 stopped normally, 1 a run-time failure (bus, files), 2 bad arguments/scenario.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "can/socketcan.hpp"
#include "hil/loop/controller_loop.hpp"
#include "hil/process/dds_cli.hpp"
#include "hil/process/program.hpp"
#include "hil/log/record_log.hpp"
#include "hil/process/scenario_nodes.hpp"
#include "hil/log/summary.hpp"
#include "rt/clock.hpp"
#include "sim/scenario.hpp"

namespace {

struct Options {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string iface = "vcan0";
  std::string actuation;
  std::string mode = "realtime";
  int priority = 80;
  std::optional<int> cpu;
  std::string log_dir = ".";
  double duration_s = 0.0;
  std::uint64_t warmup = 100;
  adrc::hil::ControllerOptions node;
  int node_id = adrc::can::bench::kControllerNodeId;
  adrc::hil::DdsOptions dds;
  adrc::dds::BusOptions dds_bus;
};

int run(const Options& o, const adrc::sim::ScenarioConfig& scenario) {
  namespace hil = adrc::hil;
  const hil::ControllerNodeConfig cfg = hil::controller_node_config(scenario, o.node);
  hil::ShutdownSignals signals;  // before any thread
  hil::make_log_dir(o.log_dir);
  hil::ControllerLoopConfig loop_cfg;
  loop_cfg.period_ns = static_cast<std::int64_t>(std::llround(cfg.controller.period_s * 1e9));
  loop_cfg.warmup_samples = o.warmup;
  loop_cfg.lockstep = o.node.lockstep;
  // The reference input: the scenario's, until DDS brings a valid AttitudeReference.
  hil::ReferenceMailbox reference(hil::to_command(cfg.controller.reference));
  // DDS first: a DDS failure is reported as such, whatever the bus.
  const std::unique_ptr<hil::DdsNode<hil::ControllerRecord>> dds =
      hil::start_dds_node<hil::ControllerRecord>(o.dds, loop_cfg.period_ns, o.node.lockstep,
                                                 &reference,
                                                 hil::to_command(cfg.controller.reference));
  hil::Bus bus = hil::Bus::open(o.iface, hil::BusRole::controller, o.node.fd);
  hil::CsvSink<hil::ControllerRecord> csv(o.log_dir + "/controller.csv");
  adrc::rt::SpscQueue<hil::ControllerRecord> queue(8192);
  hil::RecordDrain<hil::ControllerRecord> drain(queue, {&csv});
  hil::ControllerNode node(cfg, adrc::rt::monotonic_now_ns());
  node.set_reference_input(&reference);
  hil::ControllerLoop loop(node, bus, queue, loop_cfg);
  if (dds) loop.set_telemetry_tap(dds->tap());

  hil::RunInfo info =
      hil::run_info("hil-controller", scenario.name, scenario.source, o.mode, o.iface, o.node.fd,
                    hil::actuation_name(cfg.controller.actuation), scenario.rates.imu_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  adrc::rt::RtThread thread(hil::rt_thread_config("hil-controller", o.priority, o.cpu),
                            [&](const adrc::rt::StopFlag& stop) { loop.run(stop); });
  info.ended_by = hil::wait_for_end(thread, signals, o.duration_s);
  thread.join();
  info.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  drain.stop();
  if (dds) dds->stop();
  hil::Json summary =
      hil::controller_summary(info, thread.report(), node, loop.result(), bus, queue.dropped());
  summary["dds"] = hil::dds_summary(dds.get());
  hil::write_json(o.log_dir + "/controller-summary.json", summary);
  std::string line = hil::controller_line(info, node, loop.result());
  if (dds) line += hil::dds_line(*dds);
  std::fprintf(stderr, "%s\n", line.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The ADRC attitude controller of the bench on a CAN bus. Its real-time thread waits for "
      "the plant's IMU frames, checks each sample, runs reference + ESO + bounded law (+ mixer) "
      "and sends the command in the same cycle: the bench's TorqueCommand (--actuation torque) "
      "or DroneCAN RawCommand (esc); ArmingStatus at 10 Hz and NodeStatus at 1 Hz. Silence or "
      "invalid samples trip the failsafe (zero commands, ArmingStatus 0, health ERROR); it "
      "re-arms after --rearm-samples valid samples, ramping the command from zero. SIGINT / "
      "SIGTERM: zero command and disarm on the bus, then exit 0. Writes DIR/controller.csv and "
      "DIR/controller-summary.json (docs/hil.md).",
      "hil-controller"};
  Options o;
  app.add_option("SCENARIO", o.scenario, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--set", o.overrides, "override a scenario value, PATH=VALUE (repeatable)");
  app.add_option("--can", o.iface, "CAN interface")->capture_default_str();
  app.add_option("--node-id", o.node_id, "DroneCAN node ID")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  app.add_option("--actuation", o.actuation, "override the scenario's actuation")
      ->check(CLI::IsMember({"esc", "torque"}));
  app.add_option("--mode", o.mode,
                 "lockstep: answer every sample however slowly they come (IMU timeout "
                 "--lockstep-imu-timeout) and send no unasked command")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_flag("--fd", o.node.fd, "CAN FD bench frames (ImuFd, TorqueCommandFd)");
  app.add_option("--priority", o.priority, "SCHED_FIFO priority of the RT thread, 0 = none")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "pin the RT thread to this CPU");
  app.add_option("--log", o.log_dir, "folder for controller.csv and controller-summary.json")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: on a signal)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--imu-timeout-periods", o.node.imu_timeout_periods,
                 "IMU silence (in IMU periods) that trips the failsafe")
      ->capture_default_str();
  app.add_option("--lockstep-imu-timeout", o.node.lockstep_imu_timeout_s,
                 "in lockstep: IMU silence [s] that trips the failsafe")
      ->capture_default_str();
  app.add_option("--max-invalid", o.node.max_invalid_in_row,
                 "invalid samples in a row that trip the failsafe")
      ->capture_default_str();
  app.add_option("--rearm-samples", o.node.rearm_valid_samples,
                 "valid samples in a row to re-arm after a failsafe (0: never)")
      ->capture_default_str();
  app.add_option("--rearm-ramp", o.node.rearm_ramp_samples,
                 "samples over which the command ramps from zero after a re-arm")
      ->capture_default_str();
  app.add_option("--warmup", o.warmup, "samples before the RT loop's allocations are counted")
      ->capture_default_str();
  adrc::hil::add_dds_options(app, o.dds, o.dds_bus, "Telemetry", /*references=*/true);
  CLI11_PARSE(app, argc, argv);
  o.node.lockstep = o.mode == "lockstep";
  o.node.node_id = static_cast<std::uint8_t>(o.node_id);
  adrc::hil::apply_bus_options(o.dds, o.dds_bus);

  adrc::sim::ScenarioConfig scenario;
  try {
    std::vector<std::string> overrides = o.overrides;
    if (!o.actuation.empty()) overrides.push_back("actuation.mode=" + o.actuation);
    scenario = adrc::sim::load_scenario(o.scenario, overrides);
    adrc::hil::controller_node_config(scenario, o.node);  // validates the options too
    if (o.dds.enabled) o.dds.validate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-controller: error: %s\n", e.what());
    return 2;
  }
  try {
    return run(o, scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-controller: error: %s\n", e.what());
    return 1;
  }
}
