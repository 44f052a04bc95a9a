// Shared by the hil/ unit tests: node configurations close to scenarios/paper.yaml, built from
// the libraries' defaults (the paper's J, ESO gains, law and reference; eq (12); an ideal IMU),
// and frame helpers.
#pragma once

#include <gtest/gtest.h>

#include <variant>
#include <vector>

#include "can/bench_frames.hpp"
#include "can/dronecan/messages.hpp"
#include "hil/node/controller_node.hpp"
#include "hil/node/frame_io.hpp"
#include "hil/node/plant_node.hpp"

namespace adrc::hil::test {

inline control::AttitudeControllerParams paper_controller(
    control::ActuationKind actuation = control::ActuationKind::torque, double rate_hz = 1000.0) {
  control::AttitudeControllerParams p;
  p.period_s = 1.0 / rate_hz;
  p.actuation = actuation;
  return p;
}

inline plant::PlantConfig paper_plant(bool esc = false, double rate_hz = 1000.0) {
  plant::PlantConfig c;
  c.actuation.mode = esc ? plant::ActuationMode::esc : plant::ActuationMode::torque;
  c.disturbances.push_back(plant::Eq12TorqueConfig{});
  c.imu = plant::ideal_imu();
  c.imu.gyro.rate_hz = rate_hz;
  c.imu.attitude.rate_hz = rate_hz;
  return c;
}

inline ControllerNodeConfig controller_config(bool esc = false, bool fd = false,
                                              double rate_hz = 1000.0) {
  ControllerNodeConfig c;
  c.controller =
      paper_controller(esc ? control::ActuationKind::esc : control::ActuationKind::torque, rate_hz);
  c.fd = fd;
  c.failsafe.imu_timeout_ns = static_cast<std::int64_t>(20e9 / rate_hz);
  return c;
}

inline PlantNodeConfig plant_config(bool esc = false, bool fd = false, double rate_hz = 1000.0) {
  PlantNodeConfig c;
  c.plant = paper_plant(esc, rate_hz);
  c.controller =
      paper_controller(esc ? control::ActuationKind::esc : control::ActuationKind::torque, rate_hz);
  c.step_period_s = 1.0 / rate_hz;
  c.imu_rate_hz = rate_hz;
  c.fd = fd;
  return c;
}

// The frames of one IMU sample as the plant sends them.
inline std::vector<can::Frame> imu_frames(std::uint32_t counter, bool fd = false,
                                          can::bench::Quat q = {1, 0, 0, 0},
                                          can::bench::Vec3 w = {0.01, -0.02, 0.03},
                                          bool valid = true) {
  can::bench::ImuSample s;
  s.sample_counter = counter;
  s.q_WB = q;
  s.w_WB_B_rad_s = w;
  s.valid = valid;
  const can::bench::ImuFrames f = can::bench::encode_imu_sample(s, fd, 0);
  return {f.frames.begin(), f.frames.begin() + static_cast<std::ptrdiff_t>(f.count)};
}

// Every frame of a batch decoded (bench frames and complete DroneCAN transfers), in order.
struct Decoded {
  std::vector<RxEvent> events;
  template <class T>
  std::vector<T> all() const {
    std::vector<T> out;
    for (const RxEvent& e : events) {
      if constexpr (std::is_same_v<T, can::bench::TorqueCommand> ||
                    std::is_same_v<T, can::bench::TorqueCommandFd> ||
                    std::is_same_v<T, can::bench::ImuRate> ||
                    std::is_same_v<T, can::bench::ImuAttitude> ||
                    std::is_same_v<T, can::bench::ImuFd>) {
        if (e.kind == RxEvent::Kind::bench)
          if (const T* m = std::get_if<T>(&e.bench)) out.push_back(*m);
      } else {
        if (e.kind == RxEvent::Kind::dronecan)
          if (const T* m = std::get_if<T>(&e.dronecan)) out.push_back(*m);
      }
    }
    return out;
  }
  // Kinds in order: "torque", "raw", "arming", "node", "esc_status", "imu".
  std::vector<std::string> kinds() const {
    std::vector<std::string> k;
    for (const RxEvent& e : events) {
      if (e.kind == RxEvent::Kind::bench) {
        if (std::holds_alternative<can::bench::TorqueCommand>(e.bench) ||
            std::holds_alternative<can::bench::TorqueCommandFd>(e.bench)) {
          k.push_back("torque");
        } else {
          k.push_back("imu");
        }
      } else if (e.kind == RxEvent::Kind::dronecan) {
        if (std::holds_alternative<can::dronecan::RawCommand>(e.dronecan)) k.push_back("raw");
        if (std::holds_alternative<can::dronecan::ArmingStatus>(e.dronecan)) k.push_back("arming");
        if (std::holds_alternative<can::dronecan::NodeStatus>(e.dronecan)) k.push_back("node");
        if (std::holds_alternative<can::dronecan::EscStatus>(e.dronecan)) k.push_back("esc_status");
      }
    }
    return k;
  }
};

inline Decoded decode(const TxBatch& tx, RxDispatcher& rx) {
  Decoded d;
  for (const can::Frame& f : tx.view()) {
    const RxEvent e = rx.dispatch(f, 0);
    if (e.kind == RxEvent::Kind::bench || e.kind == RxEvent::Kind::dronecan) d.events.push_back(e);
  }
  return d;
}

}  // namespace adrc::hil::test
