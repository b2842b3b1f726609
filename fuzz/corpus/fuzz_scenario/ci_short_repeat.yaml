# CI: teach the first 25 m of the Parking Loop (a straight, a turn), then repeat it twice with the
# Navigator driving: the closed loop end to end in well under a minute.
name: short_repeat
world: ../worlds/parking_loop.yaml
seed: 11
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot:
      speed_mps: 1.0
      distance_m: 25
  - kind: repeat
    count: 2
recording:
  radar: true
