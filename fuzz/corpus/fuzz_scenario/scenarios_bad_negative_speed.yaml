# A negative target speed.
world: ../../../scenarios/worlds/parking_loop.yaml
phases:
  - kind: teach
    pilot:
      speed_mps: -0.5
