# CI: explicit commands instead of the pilot: 4 s straight, then a 12 s left turn at 0.3 rad/s
# (about 206 degrees of heading change for the gyro check), then a stop.
name: scripted_turn
world: ../worlds/parking_loop.yaml
seed: 12
vehicle:
  model: warthog
phases:
  - kind: teach
    commands:
      - {duration_s: 4.0, v_mps: 0.8, w_radps: 0.0}
      - {duration_s: 12.0, v_mps: 0.8, w_radps: 0.3}
      - {duration_s: 2.0, v_mps: 0.0, w_radps: 0.0}
recording:
  radar: true
  truth_rate_hz: 100
