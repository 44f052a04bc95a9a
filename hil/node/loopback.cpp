#include "hil/node/loopback.hpp"

namespace adrc::hil {

LoopbackRun run_loopback(const ControllerNodeConfig& controller_config,
                         const PlantNodeConfig& plant_config, std::uint64_t steps) {
  LoopbackRun run;
  run.controller.reserve(steps + 2);
  run.plant.reserve(steps);
  ControllerNode controller(controller_config, 0);
  PlantNode plant(plant_config);
  LockstepMatcher matcher(plant_config.plant.actuation.mode == plant::ActuationMode::esc,
                          plant_config.fd ? 32 : 8);
  TxBatch to_plant;
  TxBatch to_controller;
  ControllerRecord crec;
  PlantRecord prec;
  const double dt_s = plant_config.step_period_s;

  // Every frame of `batch` to the plant; true if one answered the awaited sample.
  const auto deliver_to_plant = [&](std::int64_t now_ns) {
    bool answered = false;
    for (const can::Frame& f : to_plant.view()) {
      answered = matcher.on_rx(plant.on_frame(f, now_ns)) || answered;
    }
    to_plant.clear();
    return answered;
  };
  const auto deliver_to_controller = [&](std::int64_t now_ns) {
    const RxTime t{0, now_ns, now_ns};
    for (const can::Frame& f : to_controller.view()) {
      if (controller.on_frame(f, t, to_plant, crec) != FrameOutcome::none) {
        run.controller.push_back(crec);
      }
    }
    to_controller.clear();
  };

  // The controller announces itself first, as it does on a bus.
  controller.housekeeping(0, to_plant);
  deliver_to_plant(0);
  for (std::uint64_t k = 0; k < steps; ++k) {
    const std::int64_t now = plant.plant_time_ns();
    bool answered = true;
    if (plant.poll_imu(to_controller, static_cast<std::uint64_t>(now / 1000))) {
      matcher.expect(plant.last_imu_index());
      deliver_to_controller(now);
      controller.housekeeping(now, to_plant);
      answered = deliver_to_plant(now);
    }
    if (!answered) ++run.unanswered;
    plant.step(dt_s, prec);
    prec.tick_ns = now;
    prec.imu_sent_ns = now;

    run.plant.push_back(prec);
    plant.housekeeping(now, to_controller);
    deliver_to_controller(now);
    deliver_to_plant(now);
  }
  run.lockstep = matcher.counters();
  return run;
}

}  // namespace adrc::hil
