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
