# The paper's Section 5 through four ESCs instead of a torque-controlled plant: the controller's
# mixer turns Gamma into DroneCAN RawCommand values (0..8191), the plant's motors follow with a
# first-order lag (tau = 20 ms), k_f w^2 thrust, k_m w^2 drag and rotor inertia (gyroscopic torque
# and spin-up reaction). Vehicle and motors: the bench vehicle (docs/plant.md, "Default vehicle"),
# the same values for the controller's nominal mixer and the plant. The law, the ESO and the
# reference are the defaults, which are paper.yaml's.
name: paper-esc
description: Section 5 of the paper, actuated by four ESC-driven motors (RawCommand)
seed: 1
duration_s: 30
settle_time_s: 5

actuation:
  mode: esc               # the collective thrust defaults to hover (32 g: 0.314 N)

imu:
  preset: ideal

disturbances:
  - eq12: {}

# The paper's thresholds hold through the ESCs too (docs/results.md, "The other scenarios").
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: disturbance estimation error within 5 %, metric: xi_err_max_over_xi_max, max: 0.05}
  - {name: attitude error, metric: q_err_v.max, max: 0.05}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.05}
  - {name: no failsafe, metric: failsafes, max: 0}
  - {name: no lost sample, metric: lost_samples, max: 0}
  - {name: no heap allocation in the RT loops, metric: rt_allocations, max: 0}
