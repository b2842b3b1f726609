# The first 50 m of the Parking Loop taught, then driven by the pilot 0.2, 0.35 and 0.5 m to the
# left and to the right while the stack localizes (a few minutes; the full route is
# parking_offset.yaml). `rtr localization score RUN_DIR` scores it.
name: parking_offset_short
world: ../worlds/parking_loop.yaml
seed: 11
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot: {speed_mps: 1.0, wander_m: 0.03, distance_m: 50}
  - kind: repeat
    label: 0.20 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: 0.2, distance_m: 48}
  - kind: repeat
    label: 0.20 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: -0.2, distance_m: 48}
  - kind: repeat
    label: 0.35 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: 0.35, distance_m: 48}
  - kind: repeat
    label: 0.35 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: -0.35, distance_m: 48}
  - kind: repeat
    label: 0.50 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: 0.5, distance_m: 48}
  - kind: repeat
    label: 0.50 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.03, lateral_offset_m: -0.5, distance_m: 48}
recording:
  radar: false
  points: false
