name: bad_autonomy_key
world: ../../../scenarios/worlds/parking_loop.yaml
autonomy:
  mpc:
    weights: {position: 10, headng: 5}
phases:
  - kind: teach
