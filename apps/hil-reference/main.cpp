// hil-reference: publishes an AttitudeReference for the controller.
//   hil-reference attitude --rpy-deg 10 0 45 [--slew-rate-deg-s 30]   fixed target attitude
//   hil-reference attitude --quat 1 0 0 0                             (scalar first)
//   hil-reference rate --deg-s 0 0 10                                  constant body rate
//   hil-reference profile --amplitude 0.1 0.1 0.1 --omega 0.5 1 2      w_d = a sin(omega t + phase)
//   + offset hil-reference paper                                                the paper's w_d
//   (Section 5) hil-reference hold
// --once (default) publishes one sample and waits until the controller acknowledged it;
// --rate HZ publishes repeatedly until --count, --duration or Ctrl-C. The reference is checked
// against the default limits first (dds/reference_validation.hpp); --no-check sends it anyway,
// to test the controller's own validation.
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <thread>

#include "control/quaternion.hpp"
#include "dds/cli.hpp"
#include "dds/clock.hpp"
#include "dds/reference_builders.hpp"
#include "dds/reference_validation.hpp"
#include "dds/topics.hpp"
#include "rt/clock.hpp"
#include "rt/stop_signals.hpp"

namespace {

using namespace adrc;

constexpr double kDegToRad = std::numbers::pi / 180.0;

struct Options {
  dds::BusOptions bus;
  int vehicle_id = 1;
  double rate_hz = 0.0;  // 0: --once
  std::uint64_t count = 0;
  double duration_s = 0.0;
  double wait_s = 5.0;
  bool no_check = false;
  std::string sender = "hil-reference";

  std::vector<double> quat, rpy_deg, rate_deg_s;
  double slew_rate_deg_s = dds::kDefaultSlewRate_rad_s / kDegToRad;
  double slew_accel_deg_s2 = dds::kDefaultSlewAccel_rad_s2 / kDegToRad;
  std::vector<double> amplitude{0.0, 0.0, 0.0}, omega{0.0, 0.0, 0.0}, phase{0.0, 0.0, 0.0},
      offset{0.0, 0.0, 0.0};
};

dds::Array3 arr3(const std::vector<double>& v) {
  return {v.at(0), v.at(1), v.at(2)};
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

int publish(const Options& o, adrc_msg_AttitudeReference reference, rt::StopSignals& stop) {
  dds::set_sender(reference, o.sender);
  if (!o.no_check) {
    dds::ReferenceLimits limits;
    limits.vehicle_id = reference.vehicle_id;
    if (const auto rejection = dds::validate_reference(reference, limits)) {
      char text[128];
      dds::describe_rejection(*rejection, text);
      std::cerr << "hil-reference: the default limits would reject this reference (" << text
                << "); use --no-check to send it anyway\n";
      return 2;
    }
  }
  const dds::BusConfig config = o.bus.resolve({.publish = {"AttitudeReference"}, .subscribe = {}});
  dds::Bus bus(config);
  auto writer = bus.writer<dds::AttitudeReference>();
  if (o.rate_hz <= 0.0) {
    if (!writer.wait_for_readers(1, seconds(o.wait_s))) {
      std::cerr << "hil-reference: no subscriber to " << writer.topic_name() << " within "
                << o.wait_s << " s on " << dds::describe_bus(config)
                << ": is hil-controller running?\n";
      return 1;
    }
    reference.stamp_ns = rt::monotonic_now_ns();
    const dds::Status w = writer.write(reference);
    if (!w.ok()) {
      std::cerr << "hil-reference: dds_write failed: " << w.text() << "\n";
      return 1;
    }
    const dds::Status ack = writer.wait_for_acks(seconds(o.wait_s));
    if (!ack.ok()) {
      std::cerr << "hil-reference: not acknowledged within " << o.wait_s << " s (" << ack.text()
                << ")\n";
      return 1;
    }
    std::cerr << "hil-reference: delivered to " << writer.matched_readers().count
              << " reader(s) of " << writer.topic_name() << "\n";
    return 0;
  }
  // Repeating: publish from the start (transient-local: a later subscriber still gets the
  // latest sample); warn once if nobody subscribed within --wait.
  const auto period = seconds(1.0 / o.rate_hz);
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  std::uint64_t n = 0;
  bool warned = false;
  while (
      !stop.requested() && (o.count == 0 || n < o.count) &&
      (o.duration_s <= 0.0 || std::chrono::steady_clock::now() - start < seconds(o.duration_s))) {
    reference.seq = static_cast<std::uint32_t>(n);
    reference.stamp_ns = rt::monotonic_now_ns();
    if (const dds::Status w = writer.write(reference); !w.ok()) {
      std::cerr << "hil-reference: dds_write failed: " << w.text() << "\n";
      return 1;
    }
    ++n;
    if (!warned && std::chrono::steady_clock::now() - start >= seconds(o.wait_s) &&
        writer.matched_readers().count == 0) {
      std::cerr << "hil-reference: warning: no subscriber to " << writer.topic_name() << " after "
                << o.wait_s << " s (" << dds::describe_bus(config) << "); still publishing\n";
      warned = true;
    }
    next += period;
    std::this_thread::sleep_until(next);
  }
  (void)writer.wait_for_acks(seconds(1.0));
  std::cerr << "hil-reference: published " << n << " sample(s) on " << writer.topic_name() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"hil-reference: publish an attitude reference to the adrc-hil controller"};
  app.option_defaults()->always_capture_default();
  app.require_subcommand(1);
  app.fallthrough();
  dds::add_bus_options(app, o.bus, "operator");
  app.add_option("--vehicle", o.vehicle_id, "vehicle id")->check(CLI::Range(0, 65535));
  bool once_flag = false;
  auto* once = app.add_flag("--once", once_flag,
                            "publish one sample, wait for the acknowledgement (default)");
  app.add_option("--rate", o.rate_hz, "publish repeatedly at this rate [Hz]")
      ->check(CLI::Range(0.01, 1000.0))
      ->excludes(once);
  app.add_option("--count", o.count, "with --rate: samples to publish (0: no limit)");
  app.add_option("--duration", o.duration_s, "with --rate: seconds to publish (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait", o.wait_s, "seconds to wait for a subscriber / acknowledgement")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_flag("--no-check", o.no_check, "send even if the default limits would reject it");
  app.add_option("--sender", o.sender, "name put in the sample's sender field");

  auto* att = app.add_subcommand("attitude", "go to a fixed attitude, slewing with a rate limit");
  auto* q = att->add_option("--quat", o.quat, "target q_WD as w x y z")->expected(4);
  auto* rpy =
      att->add_option("--rpy-deg", o.rpy_deg, "target roll pitch yaw [deg] (Z-Y-X)")->expected(3);
  q->excludes(rpy);
  att->add_option("--slew-rate-deg-s", o.slew_rate_deg_s, "rate limit while slewing [deg/s]");
  att->add_option("--slew-accel-deg-s2", o.slew_accel_deg_s2,
                  "acceleration limit while slewing [deg/s^2]");
  auto* rate = app.add_subcommand("rate", "constant angular velocity w_d in D");
  rate->add_option("--deg-s", o.rate_deg_s, "w_d x y z [deg/s]")->expected(3)->required();
  auto* profile = app.add_subcommand(
      "profile", "per axis w_d,i = amplitude_i sin(omega_i t + phase_i) + offset_i");
  profile->add_option("--amplitude", o.amplitude, "[rad/s] x y z")->expected(3);
  profile->add_option("--omega", o.omega, "[rad/s] x y z")->expected(3);
  profile->add_option("--phase", o.phase, "[rad] x y z")->expected(3);
  profile->add_option("--offset", o.offset, "[rad/s] x y z")->expected(3);
  auto* paper = app.add_subcommand(
      "paper", "the paper's trajectory: w_d = (0.1 sin 0.5t, 0.1 sin t, 0.1 sin 2t) rad/s");
  auto* hold = app.add_subcommand("hold", "hold the current desired attitude (w_d = 0)");
  CLI11_PARSE(app, argc, argv);

  rt::StopSignals stop;  // before any thread (DDS starts its own)
  try {
    const auto v = static_cast<std::uint16_t>(o.vehicle_id);
    adrc_msg_AttitudeReference r{};
    if (att->parsed()) {
      if (o.quat.empty() && o.rpy_deg.empty()) {
        std::cerr << "hil-reference attitude: give --quat W X Y Z or --rpy-deg R P Y\n";
        return 2;
      }
      dds::Array4 q_WD{};
      if (!o.quat.empty()) {
        q_WD = {o.quat[0], o.quat[1], o.quat[2], o.quat[3]};
      } else {
        const control::Quat qe = control::quat_from_euler_rpy(
            o.rpy_deg[0] * kDegToRad, o.rpy_deg[1] * kDegToRad, o.rpy_deg[2] * kDegToRad);
        q_WD = {qe(0), qe(1), qe(2), qe(3)};
      }
      r = dds::make_attitude_reference(v, q_WD, o.slew_rate_deg_s * kDegToRad,
                                       o.slew_accel_deg_s2 * kDegToRad);
    } else if (rate->parsed()) {
      const dds::Array3 w = arr3(o.rate_deg_s);
      r = dds::make_constant_rate_reference(v,
                                            {w[0] * kDegToRad, w[1] * kDegToRad, w[2] * kDegToRad});
    } else if (profile->parsed()) {
      r = dds::make_rate_profile_reference(v, arr3(o.amplitude), arr3(o.omega), arr3(o.phase),
                                           arr3(o.offset));
    } else if (paper->parsed()) {
      r = dds::make_paper_reference(v);
    } else if (hold->parsed()) {
      r = dds::make_hold_reference(v);
    }
    return publish(o, r, stop);
  } catch (const std::invalid_argument& e) {
    std::cerr << "hil-reference: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hil-reference: " << e.what() << "\n";
    return 1;
  }
}
