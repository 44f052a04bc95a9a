# Cable-suspended load (the paper's Fig. 1 b): 6 g on a 25 cm cable hooked 1 cm forward of and
# 3 cm below the CoG, released swinging 0.3 rad from the vertical. The cable pulls the hook with
# its tension (gravity plus the swing), a torque of about 0.6 mN m about y at rest, oscillating at
# the pendulum's 1 Hz, lightly damped. On top of the paper's Section 5.
name: cable-load
description: Section 5 plus a swinging cable-suspended load
seed: 1
duration_s: 30
settle_time_s: 5

imu:
  preset: ideal

disturbances:
  - eq12: {}
  - cable_load:
      mass_kg: 0.006
      length_m: 0.25
      hook_B_m: [0.01, 0.0, -0.03]
      initial_direction_W: [0.29552, 0.0, -0.95534]   # 0.3 rad from the vertical, in x-z
      damping_1_s: 0.05

# The 1 Hz swing is beyond the paper's observer (docs/results.md: max |q~_v| 0.10 about y, RMS
# |w_e| 0.55 rad/s): what it must keep, with a margin of about 1.5x.
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: attitude error with the swinging load, metric: q_err_v.max, max: 0.15}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.8}
  - {name: estimation error within 15 %, metric: xi_err_max_over_xi_max, max: 0.15}
