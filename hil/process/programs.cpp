#include "hil/process/programs.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "can/interface.hpp"
#include "hil/log/record_log.hpp"
#include "hil/log/summary.hpp"
#include "hil/loop/controller_loop.hpp"
#include "hil/loop/plant_loop.hpp"
#include "hil/process/program.hpp"
#include "rt/clock.hpp"

namespace adrc::hil {

namespace {

constexpr std::size_t kCsvQueueRecords = 8192;
// The controller's listen before it starts (issue 12.2): several ArmingStatus periods (10 Hz).
constexpr std::int64_t kListenBeforeStart_ns = 350'000'000;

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

// Writes DIR/NAME-summary.json with the DDS and log parts (on stderr if it cannot be written)
// and prints the one line. False if the log or the summary could not be written.
template <class R>
bool finish(const ProcessOptions& p, const char* name, Json summary, std::string line,
            const DdsNode<R>* dds, const LogHealth& log) {
  summary["dds"] = dds_summary(dds);
  summary["log"] = log_health_json(log);
  const std::string path = p.log_dir + "/" + name + "-summary.json";
  bool ok = !log.failed;
  try {
    write_json(path, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-%s: error: %s; the summary follows here instead:\n%s\n", name,
                 e.what(), summary.dump(2).c_str());
    ok = false;
  }
  if (dds != nullptr) line += dds_line(*dds);
  std::fprintf(stderr, "%s\n", line.c_str());
  if (log.failed) {
    std::fprintf(stderr, "hil-%s: error: the log failed: %s (%llu records not written)\n", name,
                 log.error.c_str(), static_cast<unsigned long long>(log.rows_lost));
  }
  return ok;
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
    case PlantLoopStatus::esc_silent: {
      const EscSilence& e = r.esc_silence;
      char node[32] = "";
      if (!e.never_reported) std::snprintf(node, sizeof node, " (node %d)", e.last_node_id);
      std::fprintf(stderr,
                   "hil-plant: error: external ESC %zu%s %s for %.3f s at plant time %.3f s "
                   "(--esc-silence-timeout %.3f s); the run is stopped. Is the ESC powered, "
                   "allocated (hil-can nodes) and its ESC_INDEX set (hil-can param)?\n",
                   e.esc_index, node,
                   e.never_reported ? "sent no uavcan.equipment.esc.Status at all"
                                    : "sent no uavcan.equipment.esc.Status",
                   static_cast<double>(e.silent_ns) * 1e-9,
                   static_cast<double>(e.at_ns) * 1e-9, o.node.esc_silence_timeout_s);
      return ExitStatus::esc_lost;
    }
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
  app.add_option("--max-throttle", n.max_throttle,
                 "esc actuation: no motor command above this fraction of full scale (a bench "
                 "with real motors starts low; capped commands are counted)")
      ->capture_default_str();
  app.add_flag("--arm", n.arm,
               "esc actuation on a real (not virtual) CAN interface: arm the real ESCs (without "
               "it the controller refuses to start there; remove the propellers)");
  add_bus_service_options(app, o.services);
}

std::string real_bus_arming_refusal(const std::string& iface, bool esc_actuation,
                                    bool real_can_interface, bool arm) {
  if (!esc_actuation || !real_can_interface || arm) return "";
  return iface + " is a real CAN interface: esc actuation would arm real ESCs and spin their "
                 "motors; refusing without --arm (remove the propellers first; --max-throttle "
                 "caps the commands)";
}

namespace {

// Esc actuation on a real CAN interface drives real motors: only with --arm, and with a warning.
// An interface that cannot be queried is left to the bus's own error when it is opened.
void check_arming_on_a_real_bus(const ControllerProgramOptions& o,
                                const sim::ScenarioConfig& scenario) {
  const bool esc = scenario.controller.actuation == control::ActuationKind::esc;
  if (!esc) return;
  can::InterfaceInfo info;
  try {
    info = can::query_interface(o.process.iface);
  } catch (const std::exception&) {
    return;
  }
  const bool real = info.is_can() && !info.is_virtual();
  if (const std::string no = real_bus_arming_refusal(o.process.iface, esc, real, o.node.arm);
      !no.empty()) {
    throw std::invalid_argument(no);
  }
  if (!real) return;
  char cap[32];
  std::snprintf(cap, sizeof cap, "%.0f %%", o.node.max_throttle * 100.0);
  std::fprintf(stderr,
               "hil-controller: WARNING: arming the real ESCs on %s (--arm): the motors will spin, "
               "up to %s of full scale (--max-throttle). REMOVE THE PROPELLERS. Ctrl-C stops and "
               "disarms.\n",
               o.process.iface.c_str(), cap);
}

}  // namespace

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
         "DroneCAN node ID of emulated ESC 0 (ESC i is this + i): the ID each asks for in the "
         "allocation, or its static ID with --static-esc-ids")
      ->check(CLI::Range(1, 124))
      ->default_str(std::to_string(n.esc_node_id_base));
  app.add_flag("--static-esc-ids", n.static_esc_ids,
               "the emulated ESCs are static nodes --esc-node-id-base + i from the start (default: "
               "anonymous at start, allocated by the bus's allocation server -- hil-controller's, "
               "or hil-can dna -- as the firmware is; needed with hil-controller --no-dna)");
  app.add_option("--duration", o.duration_s,
                 "plant time to run [s] (default: the scenario's duration_s; realtime 0: until a "
                 "signal)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--plant-rate", n.plant_rate_hz,
                 "realtime: plant step rate [Hz], at least the IMU rate (default: the IMU rate)");
  app.add_option("--command-timeout", n.command_timeout_s,
                 "ESC / torque command timeout [s] (AM32: 0.25)")
      ->capture_default_str();
  add_escs_option(app, o.escs);
  app.add_option("--esc-status-late", n.esc_status_late_s,
                 "external ESCs: an esc.Status coming more than this after the previous one of "
                 "its ESC is counted late [s]")
      ->capture_default_str();
  app.add_option("--esc-silence-timeout", n.esc_silence_timeout_s,
                 "external ESCs: an ESC silent for longer than this stops the run (exit 5) [s]")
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
  // The RT loop <-> bus services link of the ESC watch (before DDS: its status thread reads it).
  EscLink esc_link;
  // DDS first: a DDS failure is reported as such, whatever the bus.
  const std::unique_ptr<DdsNode<ControllerRecord>> dds =
      start_dds_node<ControllerRecord>(p.dds, loop_cfg.period_ns, p.mode, &reference,
                                       to_command(cfg.controller.reference), hooks.dds_writer);
  CanBus bus = CanBus::open(p.iface, BusRole::controller, p.fd);
  // Before arming: is another node with this ID, or another controller, already there?
  const BusListen heard = listen_bus(bus, kListenBeforeStart_ns, cfg.node_id);
  if (heard.own_id_transfers + heard.commands > 0) {
    std::fprintf(stderr,
                 "hil-controller: error: %s already has %s (%llu transfers from node ID %d, %llu "
                 "commands heard in %.1f s); not started: stop the other bench or choose "
                 "--node-id\n",
                 p.iface.c_str(),
                 heard.own_id_transfers > 0 ? "a node with this node ID" : "another controller",
                 static_cast<unsigned long long>(heard.own_id_transfers), cfg.node_id,
                 static_cast<unsigned long long>(heard.commands), kListenBeforeStart_ns * 1e-9);
    return ExitStatus::failure;
  }
  // The non-RT DroneCAN services (allocation server, preflight, ESC telemetry and silence
  // watch) on their own socket and thread.
  const bool esc_actuation = cfg.controller.actuation == control::ActuationKind::esc;
  const int preflight_escs = preflight_esc_count(o.services, esc_actuation, cfg.esc_count);
  std::unique_ptr<BusServices> services;
  std::optional<PreflightResult> preflight;
  if (o.services.dna || preflight_escs > 0 || esc_actuation) {
    EscTelemetryConfig esc;
    if (esc_actuation) {
      esc.esc_count = cfg.esc_count;
      esc.csv_path = p.log_dir + "/esc.csv";
      esc.link = &esc_link;
      if (dds) {
        DdsNode<ControllerRecord>* node = dds.get();
        esc.publish = [node](const EscStatusRecord& r) { node->publish_esc(r); };
        node->set_esc_link(&esc_link);
      }
    }
    services = std::make_unique<BusServices>(o.services, p.iface,
                                             static_cast<std::uint8_t>(p.node_id), p.log_dir,
                                             std::move(esc));
    if (preflight_escs > 0) {
      preflight = services->preflight(preflight_escs, o.services.preflight_timeout_s,
                                      [&] { return signals.requested(); });
      if (!preflight->ok) {
        if (signals.requested()) {
          std::fprintf(stderr, "hil-controller: stopped during the preflight; nothing was run\n");
          return ExitStatus::ok;
        }
        std::fprintf(stderr, "hil-controller: error: %s%s\n", preflight->line(p.iface).c_str(),
                     o.services.require_escs < 0 ? "; --no-esc-check runs without them" : "");
        return ExitStatus::preflight_failed;
      }
      std::fprintf(stderr, "hil-controller: %s\n", preflight->line(p.iface).c_str());
    }
    services->start();
  }
  CsvSink<ControllerRecord> csv(p.log_dir + "/controller.csv");
  rt::SpscQueue<ControllerRecord> queue(kCsvQueueRecords);
  RecordDrain<ControllerRecord> drain(queue, {&csv});
  ControllerNode node(cfg, rt::monotonic_now_ns());
  node.set_reference_input(&reference);
  if (esc_actuation) node.set_esc_link(&esc_link);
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
  if (services) services->stop();  // before DDS: it publishes EscStatus
  drain.stop();
  if (dds) dds->stop();
  Json summary =
      controller_summary(info, thread.report(), node, loop.result(), bus, queue.dropped());
  if (services) {
    summary["bus_services"] = services->summary();
    if (esc_actuation) summary["esc_telemetry"] = services->esc_summary();
  }
  if (preflight) summary["preflight"] = preflight->json();
  const bool logged = finish(p, "controller", std::move(summary),
                             controller_line(info, node, loop.result()), dds.get(), drain.health());
  if (node.conflict_before_arming()) {
    std::fprintf(stderr,
                 "hil-controller: error: another node uses node ID %d on %s, or another controller "
                 "commands there (%llu transfers from ID %d, %llu commands not sent by this "
                 "node): not armed; stop the other bench or choose --node-id\n",
                 cfg.node_id, p.iface.c_str(),
                 static_cast<unsigned long long>(node.counters().id_conflicts), cfg.node_id,
                 static_cast<unsigned long long>(node.counters().foreign_commands));
    return ExitStatus::failure;
  }
  return logged ? ExitStatus::ok : ExitStatus::failure;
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
  const bool external_escs = cfg.plant.actuation.mode == plant::ActuationMode::esc &&
                             cfg.plant.actuation.escs == plant::EscSource::external;
  CanBus bus = CanBus::open(
      p.iface, external_escs ? BusRole::plant_external_escs : BusRole::plant, p.fd);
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
  const bool logged =
      finish(p, "plant", plant_summary(info, thread.report(), node, r, bus, queue.dropped()),
             plant_line(info, node, r), dds.get(), drain.health());
  const ExitStatus status = plant_exit_status(o, cfg, r);
  return logged || status != ExitStatus::ok ? status : ExitStatus::failure;
}

int controller_main(int argc, char** argv, const ProgramHooks& hooks) {
  CLI::App app{
      "The ADRC attitude controller of the bench on a CAN bus. Its real-time thread waits for "
      "the plant's IMU frames, checks each sample, runs reference + ESO + bounded law (+ mixer) "
      "and sends the command in the same cycle: the bench's TorqueCommand (--actuation torque) "
      "or DroneCAN RawCommand (esc); ArmingStatus at 10 Hz and NodeStatus at 1 Hz. Silence or "
      "invalid samples trip the failsafe (zero commands, ArmingStatus 0, health ERROR); it "
      "re-arms after --rearm-samples valid samples, ramping the command from zero. SIGINT / "
      "SIGTERM: zero command and disarm on the bus, then exit 0. A non-real-time thread runs "
      "the DroneCAN node-ID allocation server for ESCs that start anonymous (--no-dna: off) and, "
      "in esc actuation, a preflight before anything is sent (esc.Status from every ESC the "
      "mixer drives; --no-esc-check, --require-escs N), the ESC telemetry (DIR/esc.csv, DDS "
      "EscStatus) and the ESC silence watch while armed (--esc-timeout, --esc-silence-failsafe; "
      "docs/real-escs.md). Writes DIR/controller.csv and DIR/controller-summary.json "
      "(docs/hil.md). Exit status: 0 stopped normally, 1 a run-time failure (bus, files, DDS), 2 "
      "bad options or scenario, 4 the preflight found an ESC missing (nothing was run).",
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
        check_arming_on_a_real_bus(o, scenario);
      },
      [&] { return run_controller(o, scenario, hooks); });
}

int plant_main(int argc, char** argv, const ProgramHooks& hooks) {
  CLI::App app{
      "The plant emulator of the bench on a CAN bus: the simulated multirotor (eq 4), its IMU "
      "(bench IMU frames at the IMU rate) and its actuators: four DroneCAN ESCs that ignore "
      "RawCommand until ArmingStatus 255 and stop 250 ms after the last command (esc), or the "
      "bench's torque command (torque). With --escs external it emulates no ESC: real ESCs on "
      "the bus take the controller's RawCommand and each motor turns at the rpm its ESC reports "
      "in esc.Status (realtime only; docs/real-escs.md). realtime: steps on the wall clock, "
      "commands zero-order held. lockstep: sends sample k, waits for the command answering it, "
      "steps; deterministic. It waits for the controller before t = 0. Writes DIR/plant.csv (the "
      "truth) and DIR/plant-summary.json (docs/hil.md). Exit status: 0 finished or stopped by a "
      "signal, 1 a run-time failure (bus, files, DDS), 2 bad options or scenario, 3 the run "
      "failed (no controller, a lockstep sample left unanswered), 5 an external ESC stopped "
      "reporting for longer than --esc-silence-timeout.",
      "hil-plant"};
  PlantProgramOptions o;
  add_plant_options(app, o);
  sim::ScenarioConfig scenario;
  return program_main(
      app, argc, argv, "hil-plant",
      [&] {
        scenario = load_scenario(o.process, o.escs);
        plant_node_config(scenario, with_process(o.node, o.process));  // validates options
        if (o.process.dds.enabled) o.process.dds.validate();
      },
      [&] { return run_plant(o, scenario, hooks); });
}

}  // namespace adrc::hil
