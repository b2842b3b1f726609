# Parking Loop with 20% of the radar scans dropped at random in the repeat (issue: closed loop,
# fault scenarios). Expected behaviour: keep going. Odometry bridges a missing scan with the gyro
# and its motion prior, localization resumes with the next scan; no intervention, no corridor
# breach. Checked by the ctest `run.parking_scan_drop` (label long).
name: parking_scan_drop
world: ../worlds/parking_loop.yaml
seed: 1
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot:
      speed_mps: 1.0
      wander_m: 0.03
  - kind: repeat
    label: 20% scans dropped
    faults:
      radar_drop_probability: 0.2
recording:
  radar: true
  points: false
