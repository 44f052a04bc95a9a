// Controller node and plant node in one thread, every frame passed between them in memory,
// stepped in lockstep on the plant's clock: the plant sends IMU sample k, the controller answers,
// the plant applies the answer (hil/node/lockstep.hpp) and steps. Exactly what a lockstep run over a
// bus computes (the same nodes, the same frames, so the same wire quantisation), without the bus
// and without any timing: it is the reference a vcan lockstep run is compared with, and, against
// the offline simulation (sim::Simulation, no wire), it shows what the wire's quantisation alone
// changes. Not RT-safe (it collects the records in vectors); deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "hil/node/controller_node.hpp"
#include "hil/node/lockstep.hpp"
#include "hil/node/plant_node.hpp"

namespace adrc::hil {

struct LoopbackRun {
  std::vector<ControllerRecord> controller;  // one per controller record (samples, ...)
  std::vector<PlantRecord> plant;            // one per plant step
  std::uint64_t unanswered = 0;              // samples the controller did not answer (a defect)
  LockstepCounters lockstep;
};

// Runs `steps` plant steps. Throws std::invalid_argument for invalid configurations.
LoopbackRun run_loopback(const ControllerNodeConfig& controller, const PlantNodeConfig& plant,
                         std::uint64_t steps);

}  // namespace adrc::hil
