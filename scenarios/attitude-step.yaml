# Attitude steps instead of the paper's sinusoid: from level, turn to roll 0.5 rad, pitch -0.3 rad,
# yaw 1.2 rad with a rate limit of 1 rad/s and an acceleration limit of 5 rad/s^2 (the reference
# generator's time-optimal square-root profile), then hold. Through the ESCs, with the paper's
# disturbance and a MEMS IMU.
name: attitude-step
description: rate- and acceleration-limited turn to a fixed attitude, esc actuation, MEMS IMU
seed: 3
duration_s: 10
settle_time_s: 4

actuation:
  mode: esc

controller:
  reference:
    kind: attitude_target
    # roll 0.5, pitch -0.3, yaw 1.2 rad (ZYX): q_WT = (w, x, y, z)
    q_WT: [0.769823, 0.283654, 0.018624, 0.571460]
    rate_limit_rad_s: 1.0
    accel_limit_rad_s2: 5.0

imu:
  preset: mems

disturbances:
  - eq12: {}

# After the turn (t >= 4 s) the hold meets the paper's thresholds (docs/results.md: 0.034 max
# |q~_v| about z); during the turn the torque stays within its bound.
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: attitude error after the turn, metric: q_err_v.max, max: 0.05}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.05}
  - {name: disturbance estimation error within 5 %, metric: xi_err_max_over_xi_max, max: 0.05}
