// hil-plant SCENARIO --can IFACE [--mode realtime|lockstep] [...]: the plant emulator on a CAN bus
// (docs/hil.md). The program is hil/process/programs.hpp: its options, the wiring of its threads,
// its exit status.
#include "hil/process/programs.hpp"

int main(int argc, char** argv) {
  return adrc::hil::plant_main(argc, argv);
}
