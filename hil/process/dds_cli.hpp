// The DDS options of hil-controller and hil-plant (CLI11, header-only; for the mains only).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>

#include "dds/cli.hpp"
#include "hil/bridge/dds_bridge.hpp"

namespace adrc::hil {

// `publishes`: what the writer thread writes ("Telemetry", "PlantTruth"); `references`: the
// program takes AttitudeReference (the controller): its limits become options too.
inline void add_dds_options(CLI::App& app, DdsOptions& o, dds::BusOptions& bus,
                            const std::string& publishes, bool references = false) {
  app.add_flag("--dds,!--no-dds", o.enabled,
               "publish " + publishes + " and BenchStatus over DDS (default on; --no-dds: none)");
  dds::add_bus_options(app, bus, references ? "controller" : "plant");
  o.topic_use.publish = {publishes, "BenchStatus"};
  if (references) o.topic_use.subscribe = {"AttitudeReference"};
  app.add_option("--vehicle-id", o.vehicle_id,
                 "vehicle id of the DDS samples (the controller accepts references for this id "
                 "only)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--telemetry-decimation", o.telemetry_decimation,
                 "publish " + publishes + " every N-th cycle (the CSV keeps every cycle)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--telemetry-queue", o.queue_capacity,
                 "samples the DDS writer's queue holds (power of two; a full queue drops and "
                 "counts, the RT loop never waits)")
      ->capture_default_str();
  if (references) {
    dds::ReferenceLimits& l = o.reference_limits;
    app.add_option_function<double>(
           "--reference-max-tilt-deg", [&l](double deg) { l.max_tilt_rad = deg * M_PI / 180.0; },
           "AttitudeReference: largest target tilt [deg] (default 60)")
        ->check(CLI::Range(0.0, 180.0));
    app.add_option("--reference-max-rate", l.max_rate_rad_s,
                   "AttitudeReference: largest profile rate |offset| + |amplitude| [rad/s]")
        ->capture_default_str();
    app.add_option("--reference-max-slew-rate", l.max_slew_rate_rad_s,
                   "AttitudeReference: largest slew rate of an attitude target [rad/s]")
        ->capture_default_str();
    app.add_option("--reference-max-accel", l.max_accel_rad_s2,
                   "AttitudeReference: largest slew / profile acceleration [rad/s^2]")
        ->capture_default_str();
    app.add_option("--reference-unit-tolerance", l.unit_tolerance,
                   "AttitudeReference: largest | |q| - 1 | of a target")
        ->capture_default_str();
  }
}

// Copies the bus options in (after parsing).
inline void apply_bus_options(DdsOptions& o, const dds::BusOptions& bus) {
  o.domain = bus.domain_id;
  o.topic_prefix = bus.topic_prefix;
  o.security = bus.security();
}

}  // namespace adrc::hil
