// hil-can: tools for the bench's CAN traffic. Only wiring: the commands live in their files.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "apps/cli_parse.hpp"
#include "apps/hil-can/busload_command.hpp"
#include "apps/hil-can/decode_command.hpp"
#include "apps/hil-can/dna_command.hpp"
#include "apps/hil-can/nodes_command.hpp"
#include "apps/hil-can/param_command.hpp"
#include "apps/hil-can/restart_command.hpp"
#include "apps/hil-can/status_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "hil-can: decode and plan the CAN traffic of the adrc-hil bench, and bring DroneCAN nodes "
      "up on it: allocate node IDs, list nodes, set parameters, restart, test a motor "
      "(docs/protocol.md)"};
  app.require_subcommand(1);
  int exit_code = 0;
  adrc::hil_can::add_decode_command(app, exit_code);
  adrc::hil_can::add_busload_command(app, exit_code);
  adrc::hil_can::add_status_command(app, exit_code);
  adrc::hil_can::add_dna_command(app, exit_code);
  adrc::hil_can::add_nodes_command(app, exit_code);
  adrc::hil_can::add_param_command(app, exit_code);
  adrc::hil_can::add_restart_command(app, exit_code);
  adrc::hil_can::add_esc_test_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // help: 0; a bad option: 2, as every program (apps/cli_parse.hpp)
    return code == 0 ? 0 : adrc::apps::kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "hil-can: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
