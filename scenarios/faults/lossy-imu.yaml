# 5 % of the IMU frames lost, from t = 1 s on (docs/faults.md).
#   hil-fault vcan0 vcan1 --config scenarios/faults/lossy-imu.yaml
rules:
  - direction: to_controller
    match: {id: 0x080, mask: 0x7F0}
    start_s: 1.0
    drop: {probability: 0.05}
