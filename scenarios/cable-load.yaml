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
