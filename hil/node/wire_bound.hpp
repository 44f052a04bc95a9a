// How far a lockstep HIL run may drift from the offline simulation (hil-sim) of the same
// scenario because of the wire alone: the bound docs/hil.md ("Lockstep and hil-sim") derives and
// the tests check (in memory: tests/hil/test_loopback.cpp; over vcan: tests/apps/hil-run).
//
// A lockstep run is the offline loop with every sample and command passed through the bench
// frames: the controller sees the attitude rounded by the smallest-three code (at most
// can::bench::kQuatMaxAngleError_rad = 7.5e-5 rad) and the rate rounded to 1e-3 rad/s (+-0.5e-3),
// and the plant gets the torque rounded to 1e-6 N m (+-0.5e-6); CAN FD carries float32 instead
// (relative 6e-8). The closed loop turns these bounded input errors into bounded state errors:
//   attitude: the law regulates the *measured* attitude, so an attitude error e in the measurement
//             moves the true attitude by up to about e, plus the integrated effect of the rate and
//             torque rounding through the ESO (L2 = 791 1/s passes the rate rounding almost
//             unfiltered into w_e_hat, hence into Gamma); measured on scenarios/paper.yaml: at most
//             9e-5 rad (classic), 5e-8 rad (FD) over the 30 s;
//   rate:     at most 1.3e-3 rad/s (classic), 1e-7 rad/s (FD), i.e. about one gyro LSB.
// The bounds below keep a factor of about 2.5 over those measurements (and the attitude one is
// 3.3 kQuatMaxAngleError_rad); a lockstep run outside them has something other than the wire in
// it (a lost or reordered command, a sample used twice, timing).
#pragma once

#include "can/bench_frames.hpp"

namespace adrc::hil {

inline constexpr double kClassicAttitudeBound_rad = 2.5e-4;
inline constexpr double kClassicRateBound_rad_s = 3e-3;
inline constexpr double kFdAttitudeBound_rad = 1e-6;
inline constexpr double kFdRateBound_rad_s = 1e-5;

}  // namespace adrc::hil
