# Load delivery / retrieving (the paper's Fig. 1 c): an 8 g parcel is picked up at t = 10 s and
# dropped at t = 20 s. Attached, it sits 5 mm forward of and 30 mm below the body's centre: the
# rigid inertia about the shifted CoG grows by about 60 % about x and y, the mass by 25 %, and the
# CoG shift puts a pitch torque of about 0.4 mN m under the thrust. The controller keeps its
# nominal J (the paper's): the ESO has to absorb the mismatch. The metrics include both
# transients. On top of the paper's Section 5.
name: delivery
description: Section 5 plus a parcel picked up at 10 s and dropped at 20 s
seed: 1
duration_s: 30
settle_time_s: 5

imu:
  preset: ideal

disturbances:
  - eq12: {}
  - payload:
      mass_kg: 0.008
      position_B_m: [0.005, 0.0, -0.03]
      inertia_B_kgm2: [1.0e-7, 1.0e-7, 1.0e-7]   # a 2 cm cube, about its own CoG
      attach_s: 10
      release_s: 20

# The pick-up and the drop are steps the paper's slow observer lags (docs/results.md: max |q~_v|
# 0.079 about y, 17 % peak estimation error): bounded, with a margin of about 1.3x.
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: attitude error through pick-up and drop, metric: q_err_v.max, max: 0.1}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.2}
  - {name: estimation error within 25 %, metric: xi_err_max_over_xi_max, max: 0.25}
