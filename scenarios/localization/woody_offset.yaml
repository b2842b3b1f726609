# Localization against the teach map with the pilot driving 0.2, 0.35 and 0.5 m to the left and
# to the right of the taught line (issue: map and localization). Woody Loop (373 m): dense vegetation, tight turns, < 30 cm clearance in places.
# The stack only localizes (driver: pilot); `rtr localization score RUN_DIR` gives the
# localization's lateral error (believed minus true) per repeat. Target on the Parking Loop: RMSE
# at most 5 cm.
name: woody_offset
world: ../worlds/woody_loop.yaml
seed: 4
vehicle:
  model: warthog
phases:
  - kind: teach
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4}
  - kind: repeat
    label: 0.20 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: 0.2}
  - kind: repeat
    label: 0.20 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: -0.2}
  - kind: repeat
    label: 0.35 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: 0.35}
  - kind: repeat
    label: 0.35 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: -0.35}
  - kind: repeat
    label: 0.50 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: 0.5}
  - kind: repeat
    label: 0.50 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, lateral_offset_m: -0.5}
recording:
  radar: false
  points: false
