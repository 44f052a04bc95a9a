// hil-controller SCENARIO --can IFACE [...]: the ADRC attitude controller on a CAN bus
// (docs/hil.md). The program is hil/process/programs.hpp: its options, the wiring of its threads,
// its exit status.
#include "hil/process/programs.hpp"

int main(int argc, char** argv) {
  return adrc::hil::controller_main(argc, argv);
}
