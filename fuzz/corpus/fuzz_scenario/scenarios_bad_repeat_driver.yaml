name: bad_repeat_driver
world: ../../../scenarios/worlds/parking_loop.yaml
phases:
  - kind: teach
  - kind: repeat
    driver: autopilot
