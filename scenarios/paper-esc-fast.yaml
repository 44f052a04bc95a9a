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
