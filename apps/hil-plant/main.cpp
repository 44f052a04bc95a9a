// hil-plant SCENARIO --can IFACE [--mode realtime|lockstep] [...]: the plant emulator on a CAN
// bus: the simulated multirotor with its IMU and its ESCs (or torque actuator). Its RT thread
// steps the plant on the wall clock (realtime) or sample by sample against the controller's
// answers (lockstep); a log thread writes the truth to DIR/plant.csv; at exit it writes
// DIR/plant-summary.json and prints one line. With DDS (default; --no-dds: none) it publishes
// PlantTruth and BenchStatus (hil/bridge/dds_bridge.hpp). docs/hil.md, docs/dds.md.
// Exit status: 0 finished or stopped by a signal, 1 a run-time failure (bus, files), 2 bad
// arguments or scenario, 3 the run failed (no controller, a lockstep sample left unanswered).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "can/socketcan.hpp"
#include "hil/process/dds_cli.hpp"
#include "hil/loop/plant_loop.hpp"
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
  std::optional<double> duration_s;
  bool no_wait = false;
  double start_timeout_s = 30.0;
  double lockstep_timeout_s = 0.5;
  std::uint32_t lockstep_retries = 5;
  std::uint64_t warmup = 100;
  adrc::hil::PlantOptions node;
  int node_id = adrc::can::bench::kPlantNodeId;
  int controller_node_id = adrc::can::bench::kControllerNodeId;
  int esc_node_id_base = adrc::can::bench::kEscNodeIdBase;
  adrc::hil::DdsOptions dds;
  adrc::dds::BusOptions dds_bus;
};

int run(const Options& o, const adrc::sim::ScenarioConfig& scenario) {
  namespace hil = adrc::hil;
  const hil::PlantNodeConfig cfg = hil::plant_node_config(scenario, o.node);
  hil::ShutdownSignals signals;  // before any thread
  hil::make_log_dir(o.log_dir);
  hil::PlantLoopConfig loop_cfg;
  loop_cfg.mode = o.node.lockstep ? hil::PlantRunMode::lockstep : hil::PlantRunMode::realtime;
  loop_cfg.period_ns = static_cast<std::int64_t>(std::llround(cfg.step_period_s * 1e9));
  // DDS first: a DDS failure is reported as such, whatever the bus.
  const std::unique_ptr<hil::DdsNode<hil::PlantRecord>> dds = hil::start_dds_node<hil::PlantRecord>(
      o.dds, loop_cfg.period_ns, o.node.lockstep, nullptr, hil::ReferenceCommand{});
  hil::Bus bus = hil::Bus::open(o.iface, hil::BusRole::plant, o.node.fd);
  hil::CsvSink<hil::PlantRecord> csv(o.log_dir + "/plant.csv");
  adrc::rt::SpscQueue<hil::PlantRecord> queue(8192);
  hil::RecordDrain<hil::PlantRecord> drain(queue, {&csv});
  hil::PlantNode node(cfg);
  const double duration = o.duration_s.value_or(scenario.duration_s);
  if (o.node.lockstep) {
    loop_cfg.steps =
        static_cast<std::uint64_t>(std::llround(duration * scenario.rates.control_rate_hz));
  } else {
    loop_cfg.duration_ns = static_cast<std::int64_t>(std::llround(duration * 1e9));
  }
  loop_cfg.wait_for_controller = !o.no_wait;
  loop_cfg.start_timeout_ns = static_cast<std::int64_t>(std::llround(o.start_timeout_s * 1e9));
  loop_cfg.lockstep_timeout_ns =
      static_cast<std::int64_t>(std::llround(o.lockstep_timeout_s * 1e9));
  loop_cfg.lockstep_retries = o.lockstep_retries;
  loop_cfg.warmup_steps = o.warmup;
  hil::PlantLoop loop(node, bus, queue, loop_cfg);
  if (dds) loop.set_telemetry_tap(dds->tap());

  hil::RunInfo info =
      hil::run_info("hil-plant", scenario.name, scenario.source, o.mode, o.iface, o.node.fd,
                    hil::actuation_name(scenario.controller.actuation), scenario.rates.imu_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  adrc::rt::RtThread thread(hil::rt_thread_config("hil-plant", o.priority, o.cpu),
                            [&](const adrc::rt::StopFlag& stop) { loop.run(stop); });
  info.ended_by = hil::wait_for_end(thread, signals, 0.0);
  thread.join();
  info.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const hil::PlantLoopResult& r = loop.result();
  if (info.ended_by == "finished") info.ended_by = hil::to_string(r.status);
  drain.stop();
  if (dds) dds->stop();
  hil::Json summary = hil::plant_summary(info, thread.report(), node, r, bus, queue.dropped());
  summary["dds"] = hil::dds_summary(dds.get());
  hil::write_json(o.log_dir + "/plant-summary.json", summary);
  std::string line = hil::plant_line(info, node, r);
  if (dds) line += hil::dds_line(*dds);
  std::fprintf(stderr, "%s\n", line.c_str());
  switch (r.status) {
    case hil::PlantLoopStatus::no_controller:
      std::fprintf(stderr,
                   "hil-plant: error: no frame from the controller (node %d) on %s within %.1f s; "
                   "is hil-controller running on the same bus?\n",
                   cfg.controller_node_id, o.iface.c_str(), o.start_timeout_s);
      return 3;
    case hil::PlantLoopStatus::lockstep_timeout:
      std::fprintf(stderr,
                   "hil-plant: error: lockstep: IMU sample %llu was not answered within %.3f s, "
                   "%u times; did the controller stop, or does it run with other --fd/--mode?\n",
                   static_cast<unsigned long long>(r.failed_step), o.lockstep_timeout_s,
                   o.lockstep_retries + 1);
      return 3;
    case hil::PlantLoopStatus::finished:
    case hil::PlantLoopStatus::stopped:
      return 0;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The plant emulator of the bench on a CAN bus: the simulated multirotor (eq 4), its IMU "
      "(bench IMU frames at the IMU rate) and its actuators: four DroneCAN ESCs that ignore "
      "RawCommand until ArmingStatus 255 and stop 250 ms after the last command (esc), or the "
      "bench's torque command (torque). realtime: steps on the wall clock, commands zero-order "
      "held. lockstep: sends sample k, waits for the command answering it, steps; deterministic. "
      "It waits for the controller before t = 0. Writes DIR/plant.csv (the truth) and "
      "DIR/plant-summary.json (docs/hil.md).",
      "hil-plant"};
  Options o;
  app.add_option("SCENARIO", o.scenario, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--set", o.overrides, "override a scenario value, PATH=VALUE (repeatable)");
  app.add_option("--can", o.iface, "CAN interface")->capture_default_str();
  app.add_option("--node-id", o.node_id, "DroneCAN node ID of the plant")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  app.add_option("--controller-node-id", o.controller_node_id,
                 "DroneCAN node ID of the controller (its frames start the run)")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  app.add_option("--esc-node-id-base", o.esc_node_id_base,
                 "DroneCAN node ID of ESC 0 (ESC i is this + i)")
      ->check(CLI::Range(1, 124))
      ->capture_default_str();
  app.add_option("--actuation", o.actuation, "override the scenario's actuation")
      ->check(CLI::IsMember({"esc", "torque"}));
  app.add_option("--mode", o.mode, "realtime (wall clock) or lockstep (sample by sample)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_flag("--fd", o.node.fd, "CAN FD bench frames (ImuFd, TorqueCommandFd)");
  app.add_option("--priority", o.priority, "SCHED_FIFO priority of the RT thread, 0 = none")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "pin the RT thread to this CPU");
  app.add_option("--log", o.log_dir, "folder for plant.csv and plant-summary.json")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s,
                 "plant time to run [s] (default: the scenario's duration_s; realtime 0: until a "
                 "signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plant-rate", o.node.plant_rate_hz,
                 "realtime: plant step rate [Hz], at least the IMU rate (default: the IMU rate)");
  app.add_option("--command-timeout", o.node.command_timeout_s,
                 "ESC / torque command timeout [s] (AM32: 0.25)")
      ->capture_default_str();
  app.add_flag("--no-wait", o.no_wait, "start at once, without waiting for the controller");
  app.add_option("--start-timeout", o.start_timeout_s, "how long to wait for the controller [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lockstep-timeout", o.lockstep_timeout_s,
                 "lockstep: wait for an answer this long [s] before re-sending the sample")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--lockstep-retries", o.lockstep_retries,
                 "lockstep: re-sends of an unanswered sample before giving up")
      ->capture_default_str();
  app.add_option("--warmup", o.warmup, "steps before the RT loop's allocations are counted")
      ->capture_default_str();
  adrc::hil::add_dds_options(app, o.dds, o.dds_bus, "PlantTruth");
  CLI11_PARSE(app, argc, argv);
  o.node.lockstep = o.mode == "lockstep";
  adrc::hil::apply_bus_options(o.dds, o.dds_bus);
  o.node.node_id = static_cast<std::uint8_t>(o.node_id);
  o.node.controller_node_id = static_cast<std::uint8_t>(o.controller_node_id);
  o.node.esc_node_id_base = static_cast<std::uint8_t>(o.esc_node_id_base);

  adrc::sim::ScenarioConfig scenario;
  try {
    std::vector<std::string> overrides = o.overrides;
    if (!o.actuation.empty()) overrides.push_back("actuation.mode=" + o.actuation);
    scenario = adrc::sim::load_scenario(o.scenario, overrides);
    adrc::hil::plant_node_config(scenario, o.node);  // validates the options too
    if (o.dds.enabled) o.dds.validate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-plant: error: %s\n", e.what());
    return 2;
  }
  try {
    return run(o, scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-plant: error: %s\n", e.what());
    return 1;
  }
}
