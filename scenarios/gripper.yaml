# Aerial gripper (the paper's Fig. 1 a): a gripped load moves the centre of gravity 4 mm forward
# and 3 mm to the right, so the thrust acts off the CoG: the R_c T e3 term of eq (4),
# r_c x (0, 0, T) with r_c = (-0.004, 0.003, 0) m (thrust point relative to the CoG) and T the
# hover thrust, about (0.94, 1.26, 0) mN m, constant in B. On top of the paper's Section 5
# (reference, eq (12), gains: the defaults).
name: gripper
description: Section 5 plus a gripped payload that moves the CoG off the thrust axis
seed: 1
duration_s: 30
settle_time_s: 5

imu:
  preset: ideal

disturbances:
  - eq12: {}
  - cog_offset:
      r_c_B_m: [-0.004, 0.003, 0.0]

# The constant CoG torque is in the ESO's model: the paper's thresholds still hold
# (docs/results.md: 0.019 / 0.029 / 0.033 max |q~_v|, 2.3 % estimation error).
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: disturbance estimation error within 5 %, metric: xi_err_max_over_xi_max, max: 0.05}
  - {name: attitude error, metric: q_err_v.max, max: 0.05}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.05}
