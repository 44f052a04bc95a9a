#include "hil/process/options.hpp"

#include <cstdio>
#include <exception>
#include <map>

#include "hil/process/dds_cli.hpp"
#include "hil/process/scenario_nodes.hpp"

namespace adrc::hil {

CLI::Option* add_mode_option(CLI::App& app, RunMode& mode, const std::string& help) {
  return app.add_option("--mode", mode, help)
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, RunMode>{{to_string(RunMode::realtime), RunMode::realtime},
                                         {to_string(RunMode::lockstep), RunMode::lockstep}}))
      ->default_str(to_string(mode));
}

CLI::Option* add_actuation_option(CLI::App& app, std::optional<control::ActuationKind>& actuation) {
  return app
      .add_option("--actuation", actuation, "override the scenario's actuation: esc or torque")
      ->transform(CLI::CheckedTransformer(std::map<std::string, control::ActuationKind>{
          {"esc", control::ActuationKind::esc}, {"torque", control::ActuationKind::torque}}));
}

void add_process_options(CLI::App& app, ProcessOptions& o, const ProgramTraits& t) {
  o.node_id = t.default_node_id;
  app.add_option("SCENARIO", o.scenario, "scenario file (YAML), e.g. scenarios/paper.yaml")
      ->required();
  app.add_option("--set", o.overrides, "override a scenario value, PATH=VALUE (repeatable)");
  app.add_option("--can", o.iface, "CAN interface")->capture_default_str();
  app.add_option("--node-id", o.node_id, "DroneCAN node ID")
      ->check(CLI::Range(1, 127))
      ->capture_default_str();
  add_actuation_option(app, o.actuation);
  add_mode_option(app, o.mode, t.mode_help);
  app.add_flag("--fd", o.fd, "CAN FD bench frames (ImuFd, TorqueCommandFd)");
  app.add_option("--priority", o.priority, "SCHED_FIFO priority of the RT thread, 0 = none")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "pin the RT thread to this CPU");
  app.add_option("--log", o.log_dir, std::string("folder for ") + t.log_files)
      ->capture_default_str();
  app.add_option("--warmup", o.warmup,
                 std::string(t.warmup_unit) + " before the RT loop's allocations are counted")
      ->capture_default_str();
  add_dds_options(app, o.dds, o.dds_bus, t.publishes, t.takes_references);
  app.callback([&o] { apply_bus_options(o.dds, o.dds_bus); });
}

std::vector<std::string> scenario_overrides(const std::vector<std::string>& overrides,
                                            std::optional<control::ActuationKind> actuation) {
  std::vector<std::string> all = overrides;
  if (actuation) all.push_back(std::string("actuation.mode=") + actuation_name(*actuation));
  return all;
}

sim::ScenarioConfig load_scenario(const ProcessOptions& o) {
  return sim::load_scenario(o.scenario, scenario_overrides(o.overrides, o.actuation));
}

int program_main(CLI::App& app, int argc, char** argv, const char* name,
                 const std::function<void()>& check, const std::function<ExitStatus()>& run) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, or the error with a hint
    return code == 0 ? 0 : static_cast<int>(ExitStatus::usage);
  }
  try {
    check();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return static_cast<int>(ExitStatus::usage);
  }
  try {
    return static_cast<int>(run());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return static_cast<int>(ExitStatus::failure);
  }
}

}  // namespace adrc::hil
