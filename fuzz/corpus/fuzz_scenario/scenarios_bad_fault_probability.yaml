name: bad_fault_probability
world: ../../../scenarios/worlds/parking_loop.yaml
phases:
  - kind: teach
  - kind: repeat
    faults:
      radar_drop_probability: 1.5
