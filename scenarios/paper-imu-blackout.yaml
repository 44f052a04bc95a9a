# The paper's Section 5 (Diaz-Tellez, Guerrero-Castellanos, Villalpando-Portillo, "Robust attitude
# control of multi-rotors for aerial manipulation"): J, Gamma_bar of eq (11), the disturbance of
# eq (12), w_d = (0.1 sin 0.5t, 0.1 sin t, 0.1 sin 2t), ESO gains L = (791, 6026, 17160), the torque
# applied directly, 1 kHz control, an ideal IMU. Every key: docs/scenarios.md. Figures:
# docs/results.md.
name: paper-imu-blackout
description: the paper scenario with the IMU frames lost for 0.5 s on the way to the controller (a bus fault, hil-run --plant-can)
seed: 1
duration_s: 10
settle_time_s: 5

rates:
  control_rate_hz: 1000
  imu_rate_hz: 1000
  integrator_step_s: 2.5e-4

actuation:
  mode: torque            # the paper's Gamma is the plant's input

vehicle:                  # the true vehicle; J of Section 5, Gamma_bar of eq (11)
  J_B_kgm2: [1.0947e-5, 1.1019e-5, 2.112e-5]
  torque_limit_B_Nm: [9.6e-3, 9.6e-3, 4.6e-3]

controller:
  inertia_kg_m2: [1.0947e-5, 1.1019e-5, 2.112e-5]   # nominal J: the paper's ("known")
  # Eq (10). The paper leaves lambda, rho, M1, M2 open; with K0 = (0.004, 0.004, 0.002) its
  # conditions are M1 >= 3 lambda rho and K0 + M1 < M2 <= Gamma_bar. Linear region, disturbance
  # cancelled: s^2 + (lambda/J) s + lambda rho / (2 J), so lambda = 2 zeta w_n J, rho = w_n / zeta.
  # The conditions cap w_n^2 < (Gamma_bar - K0) / (6 J): 9.2 rad/s (x, y), 4.5 rad/s (z).
  # Chosen: critically damped, w_n = 8, 8, 4 rad/s (docs/control.md, docs/results.md).
  law:
    lambda_Nm_s_rad: [1.75e-4, 1.76e-4, 1.69e-4]
    rho_1_s: [8.0, 8.0, 4.0]
    m1_Nm: [5.0e-3, 5.0e-3, 2.4e-3]
    m2_Nm: [9.6e-3, 9.6e-3, 4.6e-3]
    gamma_bar_Nm: [9.6e-3, 9.6e-3, 4.6e-3]
    k0_Nm: [4.0e-3, 4.0e-3, 2.0e-3]
  eso:                    # eq (8), Section 5's gains on every axis
    l2_1_s: [791, 791, 791]
    l1_1_s2: [6026, 6026, 6026]
    l0_1_s3: [17160, 17160, 17160]
    discretisation: zoh_exact
  reference:
    kind: sinusoid        # w_d,i = a_i sin(omega_i t)
    amplitude_rad_s: [0.1, 0.1, 0.1]
    omega_rad_s: [0.5, 1.0, 2.0]
    q_WD_initial: [1, 0, 0, 0]

initial:                  # not given by the paper: start on the reference, at rest
  q_WB: [1, 0, 0, 0]
  w_WB_B: [0, 0, 0]

imu:
  preset: ideal           # no noise, no bias, no quantization

disturbances:
  - eq12: {scale: 1.0}    # eq (12)

# The paper's claims on Section 5 (docs/results.md), after the settling time; tests/sim and
# tests/apps/hil-run check the same thresholds. hil-sim and hil-run judge every run by them
# (docs/scenarios.md, "expect"); the bus counters apply to runs on a CAN bus only.
faults:                   # hil-fault between the controller's bus and the plant's (docs/faults.md)
  seed: 1
  rules:
    - name: IMU blackout
      direction: to_controller
      match: {id: 0x080, mask: 0x7F0}   # both IMU frames
      start_s: 4.0
      end_s: 4.5
      drop: {probability: 1.0}
expect:                   # the expected outcome: one failsafe (IMU timeout), then flying again
  - {name: the blackout trips a failsafe, metric: failsafes, min: 1, max: 2}
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
  # Through the blackout the vehicle is not held: the failsafe zeroes the torque for the rest of
  # the blackout, the re-arming and its ramp (about 1 s) while eq (12) pushes it, and max |q~_v|
  # over the run reached 0.95 (z) in the sandbox (2026-12-18). What is claimed is the recovery.
  - name: the attitude recovers after the re-arming
    metric: q_err_v.max
    max: 0.1
    claim: "max |q~_v,i| <= 0.1 after the settling time (0.034 measured)"
  - {name: the estimator recovers, metric: w_e_rad_s.rms, max: 0.2}
  - {name: no rejected frame, metric: rejected_frames, max: 0}
