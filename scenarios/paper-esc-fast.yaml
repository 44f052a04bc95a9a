# paper-esc.yaml with the fast observer: the ESO tuned by bandwidth (w_o = 60 rad/s, Gao's form,
# all three poles at -w_o), which the motor lag (tau = 20 ms) used to destabilise. The ESO is fed
# the torque the nominal motors deliver (controller.mixer.motor: the same bench motors as the
# plant's, tau_motor_s = 0.02), and the law's xi_hat is led by tau d(xi_hat)/dt
# (docs/control.md, "ESO input in esc mode"). Figures: docs/results.md.
name: paper-esc-fast
description: Section 5 through four lagged ESCs, the ESO tuned by bandwidth (60 rad/s) and fed the motors' torque
seed: 1
duration_s: 30
settle_time_s: 5

actuation:
  mode: esc               # the collective thrust defaults to hover (32 g: 0.314 N)

controller:
  eso:
    bandwidth_rad_s: [60, 60, 60]
  mixer:
    motor:
      tau_motor_s: 0.02   # the nominal motor lag the ESO models (0: fed the command, as before)

imu:
  preset: ideal

disturbances:
  - eq12: {}

# Issue 15's claims (docs/results.md, "The observer that knows the motors"): after 5 s, max
# |q~_v| at most 2x the torque-actuated figure at the same bandwidth (paper.yaml with w_o = 60:
# 5.4e-4 / 6.4e-4 / 7.8e-4; measured 5.7e-4 / 6.8e-4 / 8.0e-4), the torque within its bound over
# the whole run (0.38 / 0.38 / 0.25), no ringing (the rate error's RMS after 5 s: 4.7e-4 /
# 5.8e-4 / 7.5e-4 rad/s, torque mode 3.2e-4 / 4.8e-4 / 7.5e-4; the observer fed the command rang
# at 4.6 / 6.3 / 0.31 rad/s), and the disturbance estimated within 1 % (0.03 / 0.04 / 0.13 %).
# The bus counters apply to runs on a CAN bus only.
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - name: attitude error x within 2x torque mode
    metric: q_err_v.max
    axis: x
    max: 1.08e-3
    claim: "max |q~_v,x| after 5 s <= 2 x 5.4e-4 (paper.yaml at w_o = 60)"
  - name: attitude error y within 2x torque mode
    metric: q_err_v.max
    axis: y
    max: 1.28e-3
    claim: "max |q~_v,y| after 5 s <= 2 x 6.4e-4 (paper.yaml at w_o = 60)"
  - name: attitude error z within 2x torque mode
    metric: q_err_v.max
    axis: z
    max: 1.56e-3
    claim: "max |q~_v,z| after 5 s <= 2 x 7.8e-4 (paper.yaml at w_o = 60)"
  - name: no ringing
    metric: w_e_rad_s.rms
    max: 1.5e-3
    claim: "RMS |w_e,i| after 5 s <= 2 x torque mode's worst axis (7.5e-4 rad/s); the old observer rang at 0.3-6 rad/s"
  # Offline 0.13 % (z); over the bus with classic frames 1.48 % (z): at w_o = 60 rad/s the ESO's
  # L2 = 3 w_o^2 passes the frames' rate rounding (+-0.5e-3 rad/s) into xi_hat (docs/results.md,
  # "The same over the bus"), so the claim that holds for both is 2 %.
  - name: disturbance estimation error within 2 %
    metric: xi_err_max_over_xi_max
    max: 0.02
    claim: "max |xi_hat_i - xi_i| <= 2 % of max |xi_i| (eq 8, the ESO fed the motors' torque; 0.13 % offline, 1.5 % over classic CAN)"
  - {name: no failsafe, metric: failsafes, max: 0}
  - {name: no lost sample, metric: lost_samples, max: 0}
  - {name: no rejected frame, metric: rejected_frames, max: 0}
  - {name: no heap allocation in the RT loops, metric: rt_allocations, max: 0}
