# Tuning example: 3 BFAR offsets x 3 MPC lateral (position) weights on the short CI repeat
# (25 m taught, 2 repeats), 2 seeds: 18 runs of about a minute each.
#   rtr sweep scenarios/sweeps/bfar_mpc_short.yaml --jobs 2
# then sweeps/bfar_mpc_short/ranking.md (rtr sweep merge sweeps/bfar_mpc_short to re-rank).
name: bfar_mpc_short
scenarios: [../ci/short_repeat.yaml]
seeds: [11, 12]
grid:
  # BFAR offset b (linear power units of powerOfByte(); the stack's default is 316).
  autonomy.detector.bfar_b: [250, 316, 400]
  # q_p, the MPC's weight on the squared position (lateral) error per m^2 (default 10).
  autonomy.mpc.weights.position: [5, 10, 20]
rank:
  metric: summary.gt_lateral_rmse_m
  order: ascending
