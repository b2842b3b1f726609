# CI: 8 m of the Parking Loop teach, for the byte-identical rerun test.
name: tiny_teach
world: ../worlds/parking_loop.yaml
seed: 13
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot:
      distance_m: 8
