// Uses the installed ADRC and CAN codec as another project would: one second of the paper's
// controller on a vehicle at rest (the torque must stay within the bounded law's M2), a DroneCAN
// RawCommand encoded and decoded back, and a bad parameter reported as adrc::ConfigError.
// Prints "consumer: ok ..." and exits 0, or says what failed and exits 1.
#include <cmath>
#include <cstdio>

#include "can/dronecan/messages.hpp"
#include "common/config_error.hpp"
#include "control/attitude_controller.hpp"

int main() {
  using namespace adrc;
  control::AttitudeControllerParams params;
  control::AttitudeController controller(params);
  double max_torque_Nm = 0.0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const control::ControllerOutput& out =
        controller.step(k, control::quat_identity(), control::Vec3::Zero());
    if (!out.torque_cmd_B_Nm.allFinite()) {
      std::puts("consumer: torque not finite");
      return 1;
    }
    max_torque_Nm = std::fmax(max_torque_Nm, out.torque_cmd_B_Nm.cwiseAbs().maxCoeff());
  }
  if (!(max_torque_Nm > 0.0) || max_torque_Nm > params.law.m2_Nm.maxCoeff() + 1e-12) {
    std::printf("consumer: max |torque| %g N m outside (0, M2]\n", max_torque_Nm);
    return 1;
  }

  can::dronecan::RawCommand cmd;
  cmd.count = 4;
  cmd.cmd = {100, 2000, -3, 8191};
  can::dronecan::Payload payload{};
  const auto n = can::dronecan::encode(cmd, payload);
  can::dronecan::RawCommand back;
  if (!n || can::dronecan::decode(std::span(payload.data(), *n), back) !=
                can::dronecan::DecodeStatus::ok ||
      back.count != 4 || back.cmd[1] != 2000 || back.cmd[2] != -3) {
    std::puts("consumer: RawCommand did not round-trip");
    return 1;
  }

  params.eso_gains.l0_1_s3.x() = -1.0;
  try {
    control::AttitudeController bad(params);
    std::puts("consumer: a negative ESO gain was accepted");
    return 1;
  } catch (const ConfigError& e) {
    std::printf("consumer: ok (max |torque| %.4f N m, RawCommand %zu bytes, rejected: %s)\n",
                max_torque_Nm, *n, e.what());
  }
  return 0;
}
