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
