# A misspelt pilot key (sped_mps): rejected with its location.
world: ../../../scenarios/worlds/parking_loop.yaml
phases:
  - kind: teach
    pilot:
      sped_mps: 1.0
