# The world file does not exist.
world: ../../../scenarios/worlds/no_such_world.yaml
phases:
  - kind: teach
