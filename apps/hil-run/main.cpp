// hil-run SCENARIO [--can IFACE] [--mode realtime|lockstep] [--out DIR] [...]: the launcher. Starts
// hil-plant and hil-controller on one bus for a scenario, waits for the end, stops both cleanly and
// gathers both logs, summaries, the run's metrics and its verdict (junit.xml) in DIR
// (hil/process/launcher.hpp, docs/hil.md). Exit status: 0 passed, 3 ran and a criterion failed,
// 2 bad options or scenario, 1 the run failed or did not complete, 130 interrupted. scripts/hil is the same with the build tree found for you.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <string>

#include "common/data_files.hpp"
#include "hil/process/launcher.hpp"
#include "hil/process/options.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Runs a scenario on a CAN bus with both HIL processes: starts hil-plant, then "
      "hil-controller, waits until the plant has run the scenario (its duration on the wall "
      "clock in realtime, every sample in lockstep), stops the controller with SIGTERM (zero "
      "command and disarm on the bus), checks both exit codes, joins the two logs into "
      "DIR/log.csv (hil-sim's format), judges the run against the scenario's expect: criteria "
      "and writes DIR/metrics.json (metrics and verdict), DIR/junit.xml and DIR/report.html. "
      "Exit status: 0 every criterion passed, 3 a criterion failed, 2 bad options or scenario "
      "(or a non-empty DIR without --force), 1 the run failed or did not complete, 130 "
      "interrupted. Works on vcan (scripts/vcan-sandbox -- scripts/hil ...) and on a real "
      "interface.",
      "hil-run"};
  adrc::hil::LaunchConfig c;
  // Installed, the two programs are next to hil-run; in a build tree, where CMake built them.
  c.plant_exe = adrc::sibling_program("hil-plant", HIL_PLANT_EXE);
  c.controller_exe = adrc::sibling_program("hil-controller", HIL_CONTROLLER_EXE);
  c.fault_exe = adrc::sibling_program("hil-fault", HIL_FAULT_EXE);
  c.out_dir = "hil-run";
  app.add_option("SCENARIO", c.scenario, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--can", c.iface, "CAN interface (the controller's when the scenario has faults)")
      ->capture_default_str();
  app.add_option("--plant-can", c.plant_iface,
                 "the plant's CAN interface, for a scenario with faults: hil-fault forwards "
                 "between --can and it with the scenario's faults (docs/faults.md)");
  app.add_option("--fault-exe", c.fault_exe, "the hil-fault program")->capture_default_str();
  app.add_option("--fault-arg", c.fault_args, "an extra argument for hil-fault (repeatable)")
      ->allow_extra_args(false);
  adrc::hil::add_mode_option(app, c.mode, "realtime (wall clock) or lockstep (sample by sample)");
  app.add_option("--out,-o", c.out_dir, "run folder: new or empty (see --force)")
      ->capture_default_str();
  adrc::hil::add_actuation_option(app, c.actuation);
  adrc::hil::add_escs_option(app, c.escs);
  app.add_flag("--fd", c.fd, "CAN FD bench frames (the interface must be FD capable)");
  app.add_option("--set", c.overrides, "override a scenario value, PATH=VALUE (repeatable)");
  app.add_option("--plant-arg", c.plant_args, "an extra argument for hil-plant (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--controller-arg", c.controller_args,
                 "an extra argument for hil-controller (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--timeout", c.timeout_s,
                 "give up if the plant has not finished after this many seconds (default: "
                 "duration + 60 s in realtime, 20 x duration + 60 s in lockstep)")
      ->check(adrc::hil::positive_seconds());
  app.add_flag("--force", c.force, "empty the run folder first if it is not empty (else refused)");
  app.add_flag("--no-report", [&c](std::int64_t) { c.report = false; },
               "do not write report.html (it needs /usr/bin/python3 with matplotlib)");
  app.add_flag("--no-progress", [&c](std::int64_t) { c.progress = false; },
               "no progress line (it is shown on a terminal only)");
  app.add_option("--plant-exe", c.plant_exe, "the hil-plant program")->capture_default_str();
  app.add_option("--controller-exe", c.controller_exe, "the hil-controller program")
      ->capture_default_str();
  app.add_flag("--dds,!--no-dds", c.dds,
               "both programs publish over DDS (Telemetry, PlantTruth, BenchStatus; default on)");
  app.add_option("-d,--domain", c.dds_domain, "DDS domain id for both programs")
      ->check(CLI::Range(0, 230));
  app.add_option("--topic-prefix", c.dds_topic_prefix, "DDS topic prefix for both programs");
  app.add_option("--dds-security", c.dds_security,
                 "DDS Security on: both programs use the credentials in DIR (scripts/dds-security "
                 "init), roles controller and plant")
      ->type_name("DIR");
  app.add_option("--vehicle-id", c.vehicle_id, "DDS vehicle id for both programs")
      ->check(CLI::Range(0, 65535));
  app.add_option("--telemetry-decimation", c.telemetry_decimation,
                 "both programs publish every N-th cycle over DDS")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--quiet,-q", c.quiet, "print only errors");
  return adrc::hil::program_main(
      app, argc, argv, "hil-run", [] {},
      [&c] { return static_cast<adrc::hil::ExitStatus>(adrc::hil::launch(c, stdout, stderr)); });
}
