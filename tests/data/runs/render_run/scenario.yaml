# Fixture of a run directory for `rtr render` (tests/tools/render/): the world path is relative to
# this file (`rtr run` writes an absolute one; both work).
name: render_run
world: ../../worlds/render_world.yaml
seed: 1
phases:
  - kind: teach
    pilot: {distance_m: 8}
  - kind: repeat
    count: 1
