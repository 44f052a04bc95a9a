// hil-esc IFACE [--count N] [--first-index I] [--node-id N] [...]: emulated DroneCAN ESC nodes
// on a SocketCAN bus, as the firmware behaves (docs/real-escs.md, "Emulated ESCs: hil-esc").
// The program is hil/esc/esc_bench.hpp; this main wires it. Exit: 0 stopped by SIGINT/SIGTERM,
// 1 a bus failure (no such interface, interface down), 2 bad options or scenario.
#include <cstdio>
#include <iostream>

#include "hil/esc/esc_bench.hpp"

int main(int argc, char** argv) {
  adrc::hil::EscBenchOptions o;
  CLI::App app{
      "hil-esc: one or more emulated DroneCAN ESC nodes on a SocketCAN bus (AM32 / libcanard's "
      "example ESC): anonymous and allocated (or a static ID), GetNodeInfo, parameters "
      "(ESC_INDEX, ...) saved per unique ID, RestartNode, ArmingStatus, RawCommand -> the "
      "plant's first-order motor -> uavcan.equipment.esc.Status, the 250 ms command timeout.",
      "hil-esc"};
  adrc::hil::add_esc_bench_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<adrc::hil::EscNodeConfig> configs;
  try {
    configs = adrc::hil::esc_node_configs(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-esc: error: %s\n", e.what());
    return 2;
  }
  try {
    adrc::rt::StopSignals signals;
    return adrc::hil::run_esc_bench(configs, o.first_index, signals, std::cout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-esc: error: %s\n", e.what());
    return 1;
  }
}
