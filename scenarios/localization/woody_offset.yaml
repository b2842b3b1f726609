# Localization against the teach map with the pilot driving 0.2, 0.35 and 0.5 m to the left and
# to the right of the taught line (issue: map and localization). Woody Loop (373 m): dense vegetation, tight turns, < 30 cm clearance in places.
# The stack only localizes (driver: pilot); `rtr localization score RUN_DIR` gives the
# localization's lateral error (believed minus true) per repeat. Target on the Parking Loop: RMSE
# at most 5 cm.
# The offsets follow the route's clearance (offset_follows_clearance): the trail leaves 0.16 m of
# free space beyond the robot's half width at its tightest and under 0.30 m on 11.7 % of it
# (`rtr world stats`), so a fixed 0.2-0.5 m offset drives into the trunks and bushes that line it
# (the pilot got stuck 4-236 m into every offset repeat). Where the route is tight the pilot cuts
# its offset to the clearance minus 0.1 m, least over 2.5 m behind to 3 m ahead of its pursuit
# point, and returns to the requested offset beyond: the drive is then as far off the taught
# line as the trail allows (about 0.35 m on average in the 0.5 m repeats, near 0.1 m in the four
# tight passages), as a person driving it offset on purpose would. The labels name the
# requested offset.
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
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: 0.2}
  - kind: repeat
    label: 0.20 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: -0.2}
  - kind: repeat
    label: 0.35 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: 0.35}
  - kind: repeat
    label: 0.35 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: -0.35}
  - kind: repeat
    label: 0.50 m left
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: 0.5}
  - kind: repeat
    label: 0.50 m right
    driver: pilot
    pilot: {speed_mps: 1.0, wander_m: 0.02, max_yaw_rate_radps: 0.4, offset_follows_clearance: true, lateral_offset_m: -0.5}
recording:
  radar: false
  points: false
