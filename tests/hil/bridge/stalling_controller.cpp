// hil-controller with its DDS writer thread stalled once on purpose, for
// test_hil_dds_processes: `hil-controller-stalling STALL_MS ARGS...` runs hil-controller ARGS
// with the writer sleeping STALL_MS once, 1 s after its first sample, and prints
// "test: DDS writer stalled N ms (M times)" at exit. The shipped hil-controller has no such option.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "hil/process/programs.hpp"
#include "stall_hook.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: hil-controller-stalling STALL_MS HIL-CONTROLLER-ARGS...\n");
    return 2;
  }
  const long stall_ms = std::strtol(argv[1], nullptr, 10);
  const adrc::test::WriterStall stall{std::chrono::milliseconds(stall_ms), std::chrono::seconds(1)};
  adrc::hil::ProgramHooks hooks;
  hooks.dds_writer = stall.hook();
  std::vector<char*> args = {argv[0]};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  const int code = adrc::hil::controller_main(static_cast<int>(args.size()), args.data(), hooks);
  std::fprintf(stderr, "test: DDS writer stalled %ld ms (%llu times)\n", stall_ms,
               static_cast<unsigned long long>(stall.stalls()));
  return code;
}
