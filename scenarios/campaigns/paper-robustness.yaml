# The robustness the paper claims for aerial manipulation (Sections 1 and 5): the controller keeps
# its nominal model (J of Section 5, no payload) while the vehicle it flies differs: its inertia
# from half to three times the nominal, carrying a payload of 1 to 50 g (the vehicle is 32 g)
# whose centre of gravity sits up to 10 mm off the thrust axis, forward or back, and 2 cm below.
# (The issue's question, "30 % less inertia, a 20 g payload and a 5 mm CoG offset", is inside.)
# Every point is judged by paper.yaml's own claims (torque bound, estimation error within 5 %,
# max |q~_v| <= 0.05, RMS |w_e| <= 0.05 rad/s after 5 s). Result: docs/results.md, "Robustness".
#   build/apps/hil-campaign/hil-campaign scenarios/campaigns/paper-robustness.yaml --out runs/robustness
name: paper-robustness
description: inertia 0.5-3x nominal, payload 1-50 g with its CoG up to 10 mm off axis, the paper's claims
scenario: ../paper.yaml
set:
  - "disturbances=[{eq12: {scale: 1.0}}, {payload: {mass_kg: 0.01, position_B_m: [0, 0, -0.02]}}]"
seed: 1
draws: 8
parameters:
  - name: inertia_scale             # the true J over the controller's nominal J
    path: vehicle.J_B_kgm2
    scale: [1.0947e-5, 1.1019e-5, 2.112e-5]
    grid: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
  - name: payload_kg
    path: disturbances[1].payload.mass_kg
    uniform: [0.001, 0.05]
  - name: payload_x_m               # the payload's CoG forward of the body's centre
    path: disturbances[1].payload.position_B_m[0]
    uniform: [-0.01, 0.01]
plot: {x: inertia_scale, y: payload_kg, metric: q_err_v.max}
