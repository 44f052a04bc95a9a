# Every fault of the bus fault injector once, with every key (docs/faults.md):
#   hil-fault vcan0 vcan1 --config scenarios/faults/every-fault.yaml
# Times count from the injector's start (or its first frame: --time-zero first-frame).
seed: 7               # the random faults' seed: the same seed and frames give the same run
queue_frames: 4096    # frames each direction may hold (delayed, duplicated, injected)
rules:
  - name: IMU drops in bursts
    direction: to_controller          # plant -> controller
    match: {id: 0x080, mask: 0x7F0, format: standard, kind: classic}   # 0x080..0x08F
    start_s: 2.0
    end_s: 4.0
    drop:
      probability: 0.01                # outside bursts
      burst: {p_enter: 0.005, p_exit: 0.2, loss: 1.0}   # Gilbert-Elliott, mean burst 5 frames
  - name: late commands
    direction: to_plant
    match: {id: 0x0C0}                 # one ID: every bit compared
    delay: {delay_s: 2.0e-3, jitter_s: 0.5e-3, probability: 1.0, keep_order: true}
  - name: ESC command copies
    direction: to_plant
    match: {dronecan_type: 1030, source_node: 10}    # RawCommand from the controller
    duplicate: {probability: 0.05, copies: 1, gap_s: 1.0e-4}
  - name: IMU halves swapped
    direction: to_controller
    match: {id: 0x080, mask: 0x7FE}
    reorder: {probability: 0.01, distance: 1, max_hold_s: 0.01}
  - name: bit errors in ESC status
    direction: to_controller
    match: {dronecan_type: 1034}
    corrupt: {probability: 0.01, target: payload, bits: 1, bytes: [0, 6]}
  - name: toggle errors
    match: {format: extended, id: 0, mask: 0}
    corrupt: {probability: 0.001, target: toggle}
  - name: frozen attitude
    direction: to_controller
    match: {id: 0x081}
    start_s: 6.0
    end_s: 6.5
    stuck: {mode: freeze}
  - name: babbling node
    direction: to_plant
    start_s: 8.0
    end_s: 9.0
    babble: {id: 0x000, len: 8, data: "DEADBEEF00000000", pattern: counter, load: 0.3,
             bitrate_bps: 1000000}
