# The paper's Section 5 with a real sensor and wind: a MEMS-class IMU (gyro noise 1.75e-4
# rad/s/sqrt(Hz), 16-bit quantization; attitude noise 1 mrad rms; docs/plant.md) and a
# band-limited random gust torque (0.3 mN m rms per axis, 2 Hz cut-off). The ESO is tuned by
# bandwidth (w_o = 60 rad/s). Random, but reproducible: the seed fixes the IMU noise and the gust.
name: gust-noisy-imu
description: Section 5 with IMU noise and a random gust, bandwidth-tuned ESO
seed: 7
duration_s: 30
settle_time_s: 5

controller:
  eso:
    bandwidth_rad_s: [60, 60, 60]

imu:
  preset: mems

disturbances:
  - eq12: {}
  - gust:
      std_Nm: [3.0e-4, 3.0e-4, 1.5e-4]
      cutoff_hz: 2.0
      sample_period_s: 1.0e-3

# With w_o = 60 rad/s (docs/results.md): max |q~_v| 0.021, RMS |w_e| 0.18 rad/s, 8.2 % estimation
# error; the bounds keep a margin of about 1.6x over this seed.
expect:
  - name: torque within its bound
    metric: gamma_over_bar_max
    max: 1.0
    claim: "|Gamma_i| <= Gamma_bar_i at every sample, eq (11)"
  - {name: attitude error in the gust, metric: q_err_v.max, max: 0.05}
  - {name: rate error, metric: w_e_rad_s.rms, max: 0.3}
  - {name: estimation error within 15 %, metric: xi_err_max_over_xi_max, max: 0.15}
