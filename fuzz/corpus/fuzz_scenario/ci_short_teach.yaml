# CI: the first 25 m of the Parking Loop teach (a straight, a turn) with every sensor recorded.
name: short_teach
world: ../worlds/parking_loop.yaml
seed: 11
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot:
      speed_mps: 1.0
      distance_m: 25
recording:
  radar: true
  truth_rate_hz: 100
