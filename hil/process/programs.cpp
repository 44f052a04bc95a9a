#include "hil/process/programs.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "hil/log/record_log.hpp"
#include "hil/log/summary.hpp"
#include "hil/loop/controller_loop.hpp"
#include "hil/loop/plant_loop.hpp"
#include "hil/process/program.hpp"
#include "rt/clock.hpp"

namespace adrc::hil {

namespace {

constexpr std::size_t kCsvQueueRecords = 8192;

std::int64_t to_ns(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

template <class NodeOptions>
NodeOptions with_process(NodeOptions node, const ProcessOptions& p) {
  node.node_id = static_cast<std::uint8_t>(p.node_id);
  node.fd = p.fd;
  node.mode = p.mode;
  return node;
}

// Writes DIR/NAME-summary.json with the DDS part and prints the one line.
template <class R>
void finish(const ProcessOptions& p, const char* name, Json summary, std::string line,
            const DdsNode<R>* dds) {
  summary["dds"] = dds_summary(dds);
  write_json(p.log_dir + "/" + name + "-summary.json", summary);
  if (dds != nullptr) line += dds_line(*dds);
  std::fprintf(stderr, "%s\n", line.c_str());
}

ExitStatus plant_exit_status(const PlantProgramOptions& o, const PlantNodeConfig& cfg,
                             const PlantLoopResult& r) {
  switch (r.status) {
    case PlantLoopStatus::no_controller:
      std::fprintf(stderr,
                   "hil-plant: error: no frame from the controller (node %d) on %s within %.1f s; "
                   "is hil-controller running on the same bus?\n",
                   cfg.controller_node_id, o.process.iface.c_str(), o.start_timeout_s);
      return ExitStatus::run_failed;
    case PlantLoopStatus::lockstep_timeout:
      std::fprintf(stderr,
                   "hil-plant: error: lockstep: IMU sample %llu was not answered within %.3f s, "
                   "%u times; did the controller stop, or does it run with other --fd/--mode?\n",
                   static_cast<unsigned long long>(r.failed_step), o.lockstep_timeout_s,
                   o.lockstep_retries + 1);
      return ExitStatus::run_failed;
    case PlantLoopStatus::finished:
    case PlantLoopStatus::stopped:
      return ExitStatus::ok;
  }
  return ExitStatus::ok;
}

PlantLoopConfig plant_loop_config(const PlantProgramOptions& o, const PlantNodeConfig& cfg,
                                  const sim::ScenarioConfig& scenario) {
  PlantLoopConfig c;
  c.mode = o.process.mode;
  c.period_ns = to_ns(cfg.step_period_s);
  const double duration_s = o.duration_s.value_or(scenario.duration_s);
  if (c.mode == RunMode::lockstep) {
    c.steps = static_cast<std::uint64_t>(std::llround(duration_s * scenario.rates.control_rate_hz));
  } else {
    c.duration_ns = to_ns(duration_s);
  }
  c.wait_for_controller = !o.no_wait;
  c.start_timeout_ns = to_ns(o.start_timeout_s);
  c.lockstep_timeout_ns = to_ns(o.lockstep_timeout_s);
  c.lockstep_retries = o.lockstep_retries;
  c.warmup_steps = o.process.warmup;
  return c;
}

}  // namespace

void add_controller_options(CLI::App& app, ControllerProgramOptions& o) {
  add_process_options(
      app, o.process,
      {"hil-controller", "controller.csv and controller-summary.json",
       "realtime, or lockstep: answer every sample however slowly they come (IMU timeout "
       "--lockstep-imu-timeout) and send no unasked command",
       "samples", "Telemetry", /*takes_references=*/true, can::bench::kControllerNodeId});
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: on a signal)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ControllerOptions& n = o.node;
  app.add_option("--imu-timeout-periods", n.imu_timeout_periods,
                 "IMU silence (in IMU periods) that trips the failsafe")
      ->capture_default_str();
  app.add_option("--lockstep-imu-timeout", n.lockstep_imu_timeout_s,
                 "in lockstep: IMU silence [s] that trips the failsafe")
      ->capture_default_str();
  app.add_option("--max-invalid", n.max_invalid_in_row,
                 "invalid samples in a row that trip the failsafe")
      ->capture_default_str();
  app.add_option("--rearm-samples", n.rearm_valid_samples,
                 "valid samples in a row to re-arm after a failsafe (0: never)")
      ->capture_default_str();
  app.add_option("--rearm-ramp", n.rearm_ramp_samples,
                 "samples over which the command ramps from zero after a re-arm")
      ->capture_default_str();
}

void add_plant_options(CLI::App& app, PlantProgramOptions& o) {
  add_process_options(app, o.process,
                      {"hil-plant", "plant.csv and plant-summary.json",
                       "realtime (wall clock) or lockstep (sample by sample)", "steps",
                       "PlantTruth", /*takes_references=*/false, can::bench::kPlantNodeId});
  PlantOptions& n = o.node;
  app.add_option_function<int>(
         "--controller-node-id",
         [&n](int id) { n.controller_node_id = static_cast<std::uint8_t>(id); },
         "DroneCAN node ID of the controller (its frames start the run)")
      ->check(CLI::Range(1, 127))
      ->default_str(std::to_string(n.controller_node_id));
  app.add_option_function<int>(
         "--esc-node-id-base", [&n](int id) { n.esc_node_id_base = static_cast<std::uint8_t>(id); },
         "DroneCAN node ID of ESC 0 (ESC i is this + i)")
      ->check(CLI::Range(1, 124))
      ->default_str(std::to_string(n.esc_node_id_base));
  app.add_option("--duration", o.duration_s,
                 "plant time to run [s] (default: the scenario's duration_s; realtime 0: until a "
                 "signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plant-rate", n.plant_rate_hz,
                 "realtime: plant step rate [Hz], at least the IMU rate (default: the IMU rate)");
  app.add_option("--command-timeout", n.command_timeout_s,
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
}

ExitStatus run_controller(const ControllerProgramOptions& o, const sim::ScenarioConfig& scenario,
                          const ProgramHooks& hooks) {
  const ProcessOptions& p = o.process;
  const ControllerNodeConfig cfg = controller_node_config(scenario, with_process(o.node, p));
  rt::StopSignals signals;  // before any thread
  make_log_dir(p.log_dir);
  ControllerLoopConfig loop_cfg;
  loop_cfg.period_ns = to_ns(cfg.controller.period_s);
  loop_cfg.warmup_samples = p.warmup;
  loop_cfg.mode = p.mode;
  // The reference input: the scenario's, until DDS brings a valid AttitudeReference.
  ReferenceMailbox reference(to_command(cfg.controller.reference));
  // DDS first: a DDS failure is reported as such, whatever the bus.
  const std::unique_ptr<DdsNode<ControllerRecord>> dds =
      start_dds_node<ControllerRecord>(p.dds, loop_cfg.period_ns, p.mode, &reference,
                                       to_command(cfg.controller.reference), hooks.dds_writer);
  CanBus bus = CanBus::open(p.iface, BusRole::controller, p.fd);
  CsvSink<ControllerRecord> csv(p.log_dir + "/controller.csv");
  rt::SpscQueue<ControllerRecord> queue(kCsvQueueRecords);
  RecordDrain<ControllerRecord> drain(queue, {&csv});
  ControllerNode node(cfg, rt::monotonic_now_ns());
  node.set_reference_input(&reference);
  ControllerLoop loop(node, bus, queue, loop_cfg);
  if (dds) loop.set_telemetry_tap(dds->tap());

  RunInfo info = run_info("hil-controller", scenario.name, scenario.source, p.mode, p.iface, p.fd,
                          actuation_name(cfg.controller.actuation), scenario.rates.imu_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  rt::RtThread thread(rt_thread_config("hil-controller", p.priority, p.cpu),
                      [&](const rt::StopFlag& stop) { loop.run(stop); });
  info.ended_by = wait_for_end(thread, signals, o.duration_s);
  thread.join();
  info.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  drain.stop();
  if (dds) dds->stop();
  finish(p, "controller",
         controller_summary(info, thread.report(), node, loop.result(), bus, queue.dropped()),
         controller_line(info, node, loop.result()), dds.get());
  return ExitStatus::ok;
}

ExitStatus run_plant(const PlantProgramOptions& o, const sim::ScenarioConfig& scenario,
                     const ProgramHooks& hooks) {
  const ProcessOptions& p = o.process;
  const PlantNodeConfig cfg = plant_node_config(scenario, with_process(o.node, p));
  rt::StopSignals signals;  // before any thread
  make_log_dir(p.log_dir);
  const PlantLoopConfig loop_cfg = plant_loop_config(o, cfg, scenario);
  // DDS first: a DDS failure is reported as such, whatever the bus.
  const std::unique_ptr<DdsNode<PlantRecord>> dds = start_dds_node<PlantRecord>(
      p.dds, loop_cfg.period_ns, p.mode, nullptr, ReferenceCommand{}, hooks.dds_writer);
  CanBus bus = CanBus::open(p.iface, BusRole::plant, p.fd);
  CsvSink<PlantRecord> csv(p.log_dir + "/plant.csv");
  rt::SpscQueue<PlantRecord> queue(kCsvQueueRecords);
  RecordDrain<PlantRecord> drain(queue, {&csv});
  PlantNode node(cfg);
  PlantLoop loop(node, bus, queue, loop_cfg);
  if (dds) loop.set_telemetry_tap(dds->tap());

  RunInfo info =
      run_info("hil-plant", scenario.name, scenario.source, p.mode, p.iface, p.fd,
               actuation_name(scenario.controller.actuation), scenario.rates.imu_rate_hz);
  const auto start = std::chrono::steady_clock::now();
  rt::RtThread thread(rt_thread_config("hil-plant", p.priority, p.cpu),
                      [&](const rt::StopFlag& stop) { loop.run(stop); });
  info.ended_by = wait_for_end(thread, signals, 0.0);
  thread.join();
  info.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const PlantLoopResult& r = loop.result();
  if (info.ended_by == "finished") info.ended_by = to_string(r.status);
  drain.stop();
  if (dds) dds->stop();
  finish(p, "plant", plant_summary(info, thread.report(), node, r, bus, queue.dropped()),
         plant_line(info, node, r), dds.get());
  return plant_exit_status(o, cfg, r);
}

int controller_main(int argc, char** argv, const ProgramHooks& hooks) {
  CLI::App app{
      "The ADRC attitude controller of the bench on a CAN bus. Its real-time thread waits for "
      "the plant's IMU frames, checks each sample, runs reference + ESO + bounded law (+ mixer) "
      "and sends the command in the same cycle: the bench's TorqueCommand (--actuation torque) "
      "or DroneCAN RawCommand (esc); ArmingStatus at 10 Hz and NodeStatus at 1 Hz. Silence or "
      "invalid samples trip the failsafe (zero commands, ArmingStatus 0, health ERROR); it "
      "re-arms after --rearm-samples valid samples, ramping the command from zero. SIGINT / "
      "SIGTERM: zero command and disarm on the bus, then exit 0. Writes DIR/controller.csv and "
      "DIR/controller-summary.json (docs/hil.md). Exit status: 0 stopped normally, 1 a run-time "
      "failure (bus, files, DDS), 2 bad options or scenario.",
      "hil-controller"};
  ControllerProgramOptions o;
  add_controller_options(app, o);
  sim::ScenarioConfig scenario;
  return program_main(
      app, argc, argv, "hil-controller",
      [&] {
        scenario = load_scenario(o.process);
        controller_node_config(scenario, with_process(o.node, o.process));  // validates options
        if (o.process.dds.enabled) o.process.dds.validate();
      },
      [&] { return run_controller(o, scenario, hooks); });
}

int plant_main(int argc, char** argv, const ProgramHooks& hooks) {
  CLI::App app{
      "The plant emulator of the bench on a CAN bus: the simulated multirotor (eq 4), its IMU "
      "(bench IMU frames at the IMU rate) and its actuators: four DroneCAN ESCs that ignore "
      "RawCommand until ArmingStatus 255 and stop 250 ms after the last command (esc), or the "
      "bench's torque command (torque). realtime: steps on the wall clock, commands zero-order "
      "held. lockstep: sends sample k, waits for the command answering it, steps; deterministic. "
      "It waits for the controller before t = 0. Writes DIR/plant.csv (the truth) and "
      "DIR/plant-summary.json (docs/hil.md). Exit status: 0 finished or stopped by a signal, 1 a "
      "run-time failure (bus, files, DDS), 2 bad options or scenario, 3 the run failed (no "
      "controller, a lockstep sample left unanswered).",
      "hil-plant"};
  PlantProgramOptions o;
  add_plant_options(app, o);
  sim::ScenarioConfig scenario;
  return program_main(
      app, argc, argv, "hil-plant",
      [&] {
        scenario = load_scenario(o.process);
        plant_node_config(scenario, with_process(o.node, o.process));  // validates options
        if (o.process.dds.enabled) o.process.dds.validate();
      },
      [&] { return run_plant(o, scenario, hooks); });
}

}  // namespace adrc::hil
